// SPDX-License-Identifier: BSD-3-Clause
#include "core/closedspline.h"
#include "core/landmarkcsv.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

using namespace coil;

namespace {

std::string readText(const std::string &path)
{
    std::ifstream in(path);
    EXPECT_TRUE(in.good()) << path;
    std::stringstream buffer;
    buffer << in.rdbuf();
    return buffer.str();
}

std::string dataPath(const std::string &name)
{
    return std::string(COILPILOT_TEST_DATA_DIR) + "/spline/" + name;
}

std::vector<Eigen::Vector3d> landmarks(const std::string &name)
{
    auto points = parseLandmarkCsv(readText(dataPath(name + ".csv")));
    EXPECT_TRUE(points.ok());
    return points.value();
}

/// Rows of numbers after a header line.
std::vector<std::vector<double>> numericRows(const std::string &path)
{
    std::vector<std::vector<double>> rows;
    std::istringstream in(readText(path));
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
        std::vector<double> row;
        std::istringstream fields(line);
        std::string field;
        while (std::getline(fields, field, ','))
            row.push_back(std::stod(field));
        rows.push_back(row);
    }
    return rows;
}

struct Case {
    const char *input;
    const char *knots;
    KnotSpacing spacing;
    int count;
};

class SplineReference : public ::testing::TestWithParam<Case> {};

} // namespace

TEST_P(SplineReference, EvaluationMatchesScipy)
{
    const Case c = GetParam();
    const auto spline = ClosedSpline::fit(landmarks(c.input), c.spacing);
    ASSERT_TRUE(spline.ok()) << spline.error();
    const auto rows = numericRows(dataPath(std::string(c.input) + "_" + c.knots + "_eval.csv"));
    ASSERT_FALSE(rows.empty());
    for (const auto &row : rows) {
        const Eigen::Vector3d expected(row[1], row[2], row[3]);
        EXPECT_LT((spline.value().pointMm(row[0]) - expected).norm(), 1e-9) << "t = " << row[0];
    }
}

// To 1e-9 mm: scipy's points are good to ~1e-12 mm (quad at 1e-13 between |S'|'s minima,
// brentq at 1e-14), the adaptive table and its inverse to ~1e-13 mm on these curves. The
// near-cusp case (cusp16, uniform knots) was 6.7e-5 mm off with the fixed 5-point rule on
// sixteenths of a segment.
TEST_P(SplineReference, ResamplingMatchesScipyToAPicometre)
{
    const Case c = GetParam();
    const auto spline = ClosedSpline::fit(landmarks(c.input), c.spacing);
    ASSERT_TRUE(spline.ok());
    const auto path = spline.value().resample(c.count);
    ASSERT_TRUE(path.ok());
    const auto rows = numericRows(dataPath(std::string(c.input) + "_" + c.knots + "_resampled.csv"));
    ASSERT_EQ(path.value().size(), rows.size());
    double worst = 0.0;
    for (std::size_t i = 0; i < rows.size(); ++i) {
        const Eigen::Vector3d expected(rows[i][0], rows[i][1], rows[i][2]);
        worst = std::max(worst, (path.value()[i] - expected).norm());
    }
    EXPECT_LT(worst, 1e-9);
    RecordProperty("worstResampleErrorMm", ::testing::PrintToString(worst));
}

INSTANTIATE_TEST_SUITE_P(
    Scipy, SplineReference,
    ::testing::Values(Case{"annulus15", "uniform", KnotSpacing::Uniform, 500},
                      Case{"annulus15", "chord", KnotSpacing::ChordLength, 500},
                      Case{"annulus15", "centripetal", KnotSpacing::Centripetal, 500},
                      Case{"irregular7", "uniform", KnotSpacing::Uniform, 37},
                      Case{"irregular7", "chord", KnotSpacing::ChordLength, 37},
                      Case{"irregular7", "centripetal", KnotSpacing::Centripetal, 37},
                      Case{"triangle3", "uniform", KnotSpacing::Uniform, 12},
                      Case{"triangle3", "chord", KnotSpacing::ChordLength, 12},
                      Case{"triangle3", "centripetal", KnotSpacing::Centripetal, 12},
                      Case{"cusp16", "uniform", KnotSpacing::Uniform, 500},
                      Case{"cusp16", "chord", KnotSpacing::ChordLength, 500},
                      Case{"cusp16", "centripetal", KnotSpacing::Centripetal, 500}),
    [](const auto &info) {
        return std::string(info.param.input) + "_" + info.param.knots;
    });

TEST(ClosedSpline, InterpolatesEveryLandmarkAndIsC2AtEachKnot)
{
    const auto points = landmarks("irregular7");
    for (auto spacing : {KnotSpacing::Uniform, KnotSpacing::ChordLength, KnotSpacing::Centripetal}) {
        const auto fit = ClosedSpline::fit(points, spacing);
        ASSERT_TRUE(fit.ok());
        const ClosedSpline &s = fit.value();
        for (std::size_t i = 0; i < points.size(); ++i) {
            const double t = s.knots()[i];
            EXPECT_LT((s.pointMm(t) - points[i]).norm(), 1e-12);
            // First and second derivative continuous across the knot, the seam included: a
            // jump would show as a difference of the order of the derivative itself.
            const double h1 = 1e-9 * s.period();
            const Eigen::Vector3d left = s.derivativeMm(t - h1), right = s.derivativeMm(t + h1);
            EXPECT_LT((left - right).norm(), 1e-6 * (1.0 + left.norm()));
            const double h2 = 1e-5 * s.period();
            const Eigen::Vector3d secondLeft = (s.derivativeMm(t - h2) - s.derivativeMm(t - 2 * h2)) / h2;
            const Eigen::Vector3d secondRight = (s.derivativeMm(t + 2 * h2) - s.derivativeMm(t + h2)) / h2;
            EXPECT_LT((secondLeft - secondRight).norm(), 1e-2 * (1.0 + secondLeft.norm()));
        }
        EXPECT_LT((s.pointMm(s.period()) - points[0]).norm(), 1e-12);
    }
}

TEST(ClosedSpline, ResampledPointsAreEquallySpacedAcrossTheSeam)
{
    const auto fit = ClosedSpline::fit(landmarks("annulus15"));
    ASSERT_TRUE(fit.ok());
    const auto path = fit.value().resample(500);
    ASSERT_TRUE(path.ok());
    const PathSpacing spacing = closedPathSpacing(path.value());
    // Chords of equal arcs on a smooth curve of ~12 mm radius differ by far less than 1 µm.
    EXPECT_NEAR(spacing.minSpacingMm, spacing.maxSpacingMm, 1e-3);
    EXPECT_NEAR(spacing.perimeterMm, fit.value().lengthMm(), 1e-3);
    EXPECT_LT((path.value().front() - landmarks("annulus15").front()).norm(), 1e-12);
    const double seam = (path.value().back() - path.value().front()).norm();
    EXPECT_NEAR(seam, spacing.perimeterMm / 500, 1e-3);
}

TEST(ClosedSpline, RefusesBadLandmarks)
{
    std::vector<Eigen::Vector3d> two{{0, 0, 0}, {1, 0, 0}};
    auto fit = ClosedSpline::fit(two);
    ASSERT_FALSE(fit.ok());
    EXPECT_NE(fit.error().find("at least 3"), std::string::npos);

    std::vector<Eigen::Vector3d> repeated{{0, 0, 0}, {1, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    fit = ClosedSpline::fit(repeated);
    ASSERT_FALSE(fit.ok());
    EXPECT_NE(fit.error().find("landmarks 2 and 3"), std::string::npos);

    std::vector<Eigen::Vector3d> closedTwice{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 0}};
    fit = ClosedSpline::fit(closedTwice, KnotSpacing::ChordLength);
    ASSERT_FALSE(fit.ok());
    EXPECT_NE(fit.error().find("repeats the first"), std::string::npos);

    std::vector<Eigen::Vector3d> nan{{0, 0, 0}, {1, std::nan(""), 0}, {0, 1, 0}};
    fit = ClosedSpline::fit(nan);
    ASSERT_FALSE(fit.ok());
    EXPECT_NE(fit.error().find("landmark 2"), std::string::npos);

    const auto ok = ClosedSpline::fit(landmarks("triangle3"));
    ASSERT_TRUE(ok.ok());
    const auto tooFew = ok.value().resample(2);
    ASSERT_FALSE(tooFew.ok());
    EXPECT_NE(tooFew.error().find("at least 3"), std::string::npos);
}

TEST(ClosedSpline, KnotSpacingNames)
{
    EXPECT_EQ(parseKnotSpacing("uniform").value(), KnotSpacing::Uniform);
    EXPECT_EQ(parseKnotSpacing("chord").value(), KnotSpacing::ChordLength);
    EXPECT_EQ(parseKnotSpacing("centripetal").value(), KnotSpacing::Centripetal);
    const auto bad = parseKnotSpacing("bezier");
    ASSERT_FALSE(bad.ok());
    EXPECT_NE(bad.error().find("'bezier'"), std::string::npos);
}

TEST(ClosedSpline, RefusesLandmarksOnALineOrPlacedTwiceOrOutOfRange)
{
    // Three (or fifteen) landmarks on a line: the closed spline doubles back at both ends.
    std::vector<Eigen::Vector3d> line{{-5, 0, 37}, {0, 0, 37}, {5, 0, 37}};
    auto fit = ClosedSpline::fit(line);
    ASSERT_FALSE(fit.ok());
    EXPECT_NE(fit.error().find("lie on a line"), std::string::npos) << fit.error();
    std::vector<Eigen::Vector3d> almost;
    for (int i = 0; i < 15; ++i)
        almost.emplace_back(i * 5.0, 0.03 * (i % 3), 37.0);
    fit = ClosedSpline::fit(almost);
    ASSERT_FALSE(fit.ok());
    EXPECT_NE(fit.error().find("15 landmarks lie on a line"), std::string::npos) << fit.error();
    // A thin but real loop (10 % as wide as long) is a curve.
    std::vector<Eigen::Vector3d> thin;
    for (int i = 0; i < 12; ++i) {
        const double a = 2 * M_PI * i / 12;
        thin.emplace_back(20 * std::cos(a), 2 * std::sin(a), 37);
    }
    EXPECT_TRUE(ClosedSpline::fit(thin).ok());

    // A landmark placed twice, 0.01 mm apart where they are 5 mm apart on average.
    auto twice = landmarks("annulus15");
    twice.insert(twice.begin() + 5, twice[4] + Eigen::Vector3d(0.01, 0, 0));
    fit = ClosedSpline::fit(twice);
    ASSERT_FALSE(fit.ok());
    EXPECT_NE(fit.error().find("landmarks 5 and 6 are at the same place"), std::string::npos) << fit.error();

    for (double far : {1e308, 1e6, -2e5}) {
        auto out = landmarks("annulus15");
        out[3].y() = far;
        fit = ClosedSpline::fit(out);
        ASSERT_FALSE(fit.ok());
        EXPECT_NE(fit.error().find("landmark 4"), std::string::npos) << fit.error();
        EXPECT_NE(fit.error().find("beyond"), std::string::npos) << fit.error();
    }
}

TEST(ClosedSpline, ChordDeviationSaysHowFarAFewPointPathCutsTheCurve)
{
    // A circle of radius r resampled at n points: the chords' sagitta is r (1 − cos(π/n)).
    std::vector<Eigen::Vector3d> circle;
    const double r = 12.0;
    for (int i = 0; i < 24; ++i) {
        const double a = 2 * M_PI * i / 24;
        circle.emplace_back(r * std::cos(a), r * std::sin(a), 40);
    }
    const auto spline = ClosedSpline::fit(circle);
    ASSERT_TRUE(spline.ok());
    for (int n : {3, 6, 50, 500}) {
        const auto deviation = spline.value().chordDeviationMm(n);
        ASSERT_TRUE(deviation.ok());
        const double sagitta = r * (1 - std::cos(M_PI / n));
        // The midpoint is among the 8 samples a chord; the spline's curvature is the
        // circle's to within its interpolation error (under 1 % at 24 landmarks).
        EXPECT_NEAR(deviation.value(), sagitta, 0.03 * sagitta) << n;
    }
    EXPECT_FALSE(spline.value().chordDeviationMm(2).ok());
}
