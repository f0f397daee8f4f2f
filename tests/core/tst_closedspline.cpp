// SPDX-License-Identifier: BSD-3-Clause
#include "core/path/closedspline.h"
#include "core/path/landmarkcsv.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <random>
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

namespace {

/// 20-point Gauss–Legendre nodes and weights on [−1, 1] in long double, by Newton on P₂₀:
/// the reference below shares no constant with the implementation.
struct Gauss20 {
    std::array<long double, 20> x{}, w{};
    Gauss20()
    {
        constexpr int n = 20;
        for (int i = 0; i < n; ++i) {
            long double z = std::cos(M_PI * (i + 0.75) / (n + 0.5)), dp = 0;
            for (int iter = 0; iter < 100; ++iter) {
                long double p0 = 1, p1 = z;
                for (int k = 2; k <= n; ++k) {
                    const long double p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
                    p0 = p1;
                    p1 = p2;
                }
                dp = n * (z * p1 - p0) / (z * z - 1);
                const long double step = p1 / dp;
                z -= step;
                if (std::abs(step) < 1e-19L)
                    break;
            }
            x[std::size_t(i)] = z;
            w[std::size_t(i)] = 2 / ((1 - z * z) * dp * dp);
        }
    }
};

/// S'(u) = a + b u + c u² on one segment, rebuilt in long double from three derivatives
/// inside it, so that the reference evaluates the curve's speed at any u exactly.
struct SegmentDerivative {
    Eigen::Matrix<long double, 3, 1> a, b, c;
    long double h = 0;

    SegmentDerivative(const ClosedSpline &s, int i)
    {
        const double t0 = s.knots()[std::size_t(i)];
        h = s.knots()[std::size_t(i) + 1] - t0;
        const long double u1 = h / 4, u2 = h / 2, u3 = 3 * h / 4;
        const Eigen::Matrix<long double, 3, 1> d1 = s.derivativeMm(t0 + double(u1)).cast<long double>();
        const Eigen::Matrix<long double, 3, 1> d2 = s.derivativeMm(t0 + double(u2)).cast<long double>();
        const Eigen::Matrix<long double, 3, 1> d3 = s.derivativeMm(t0 + double(u3)).cast<long double>();
        // The sample points as the implementation sees them (t0 + u rounded, minus t0).
        const long double v1 = (t0 + double(u1)) - t0, v2 = (t0 + double(u2)) - t0, v3 = (t0 + double(u3)) - t0;
        // Newton's divided differences.
        const Eigen::Matrix<long double, 3, 1> f12 = (d2 - d1) / (v2 - v1), f23 = (d3 - d2) / (v3 - v2);
        c = (f23 - f12) / (v3 - v1);
        b = f12 - c * (v1 + v2);
        a = d1 - b * v1 - c * v1 * v1;
    }
    long double speed(long double u) const { return (a + u * (b + u * c)).norm(); }
};

/// Where |S'| has a local minimum in (0, end): sampled, then golden section on |S'|².
std::vector<long double> speedMinima(const SegmentDerivative &d, long double end)
{
    auto g = [&](long double u) { return (d.a + u * (d.b + u * d.c)).squaredNorm(); };
    std::vector<long double> minima;
    constexpr int kSamples = 256;
    for (int k = 1; k < kSamples; ++k) {
        const long double u0 = end * (k - 1) / kSamples, u = end * k / kSamples, u1 = end * (k + 1) / kSamples;
        if (!(g(u) <= g(u0) && g(u) <= g(u1)))
            continue;
        long double lo = u0, hi = u1;
        const long double r = (std::sqrt(5.0L) - 1) / 2;
        for (int iter = 0; iter < 120 && hi - lo > 1e-30L; ++iter) {
            const long double m1 = hi - r * (hi - lo), m2 = lo + r * (hi - lo);
            if (g(m1) < g(m2))
                hi = m2;
            else
                lo = m1;
        }
        const long double m = (lo + hi) / 2;
        if (minima.empty() || m > minima.back())
            minima.push_back(m);
    }
    return minima;
}

/// Arc length of the segment from u = 0 to `end`, in long double: split where |S'| has a
/// local minimum, and each part graded by halving towards both its ends (60 levels, 20
/// points each), so that a cusp or near-cusp sits at the end of intervals that shrink
/// geometrically towards it.
long double referenceArc(const SegmentDerivative &d, long double end)
{
    static const Gauss20 gauss;
    std::vector<long double> cuts{0};
    for (long double m : speedMinima(d, end))
        if (m > cuts.back() && m < end)
            cuts.push_back(m);
    if (end > cuts.back())
        cuts.push_back(end);
    auto gaussOn = [&](long double lo, long double hi) {
        const long double mid = (lo + hi) / 2, half = (hi - lo) / 2;
        long double sum = 0;
        for (std::size_t k = 0; k < 20; ++k)
            sum += gauss.w[k] * d.speed(mid + half * gauss.x[k]);
        return sum * half;
    };
    long double total = 0;
    for (std::size_t j = 0; j + 1 < cuts.size(); ++j) {
        const long double x = cuts[j], y = cuts[j + 1], m = (x + y) / 2;
        long double scale = 1;
        for (int level = 0; level < 60; ++level, scale /= 2) {
            total += gaussOn(x + (m - x) * scale / 2, x + (m - x) * scale);
            total += gaussOn(y - (y - m) * scale, y - (y - m) * scale / 2);
        }
        total += gaussOn(x, x + (m - x) * scale) + gaussOn(y - (y - m) * scale, y);
    }
    return total;
}

/// A random landmark set: `n` points around a ring of radius `r` (jittered in angle, radius
/// and height), moved by `offset`.
std::vector<Eigen::Vector3d> randomRing(std::mt19937_64 &rng, int n, double r, const Eigen::Vector3d &offset,
                                        bool planar)
{
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    std::vector<Eigen::Vector3d> out;
    for (int i = 0; i < n; ++i) {
        const double a = 2 * M_PI * (i + 0.35 * unit(rng)) / n;
        const double radius = r * (1 + 0.3 * unit(rng));
        out.push_back(offset
                      + Eigen::Vector3d(radius * std::cos(a), radius * std::sin(a), planar ? 0.0 : 0.3 * r * unit(rng)));
    }
    return out;
}

/// The smallest |S'| on the curve against its mean: near 0 at a near-cusp.
double smallestSpeedRatio(const ClosedSpline &s)
{
    double smallest = std::numeric_limits<double>::infinity();
    const int n = int(s.knots().size()) - 1;
    for (int i = 0; i < n; ++i) {
        const SegmentDerivative d(s, i);
        smallest = std::min({smallest, double(d.speed(0)), double(d.speed(d.h))});
        for (long double m : speedMinima(d, d.h))
            smallest = std::min(smallest, double(d.speed(m)));
    }
    return smallest / (s.lengthMm() / s.period());
}

} // namespace

// Random curves that fit accepts — rings of 3 to 24 landmarks, some 1e4 mm across, some near
// ±1e5 mm, and near-cusps (a landmark inserted close to a neighbour, uniform knots, the
// insertion tuned towards the cusp on planar ones) — against a graded long-double reference:
// the length and the inverse (arc length → parameter) within 1e-9 mm.
TEST(ClosedSplineProperty, ArcLengthAndItsInverseMatchAGradedReferenceTo1e9Mm)
{
    std::mt19937_64 rng(18);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    int curves = 0, nearCusps = 0, exactCusps = 0, far = 0;
    double worstLengthMm = 0.0, worstInverseMm = 0.0;
    for (int trial = 0; trial < 240; ++trial) {
        const int kind = trial % 4; // 0 plain, 1 large coordinates, 2 near-cusp, 3 planar cusp
        const int n = 3 + int(unit(rng) * 22);
        double r = std::exp(std::log(0.5) + unit(rng) * std::log(400.0)); // 0.5 .. 200 mm
        Eigen::Vector3d offset(40 * unit(rng), 40 * unit(rng), 40 * unit(rng));
        if (kind == 1) {
            r = unit(rng) < 0.5 ? r : 1e3 + 1.4e4 * unit(rng); // a length up to ~1e5 mm
            for (int k = 0; k < 3; ++k)
                offset(k) = (unit(rng) < 0.5 ? -1 : 1) * (kMaxLandmarkCoordinateMm - 1.4 * r) * unit(rng);
        }
        auto points = randomRing(rng, std::max(n, kind >= 2 ? 6 : 3), r, offset, kind == 3);
        KnotSpacing spacing = std::array{KnotSpacing::Uniform, KnotSpacing::ChordLength,
                                         KnotSpacing::Centripetal}[std::size_t(trial / 4 % 3)];
        if (kind >= 2) {
            // A landmark a fraction f of the way to the next: with uniform knots the spline
            // slows and turns there, through a cusp at some f near 0.1.
            spacing = KnotSpacing::Uniform;
            const std::size_t i = std::size_t(unit(rng) * double(points.size()));
            const Eigen::Vector3d a = points[i], b = points[(i + 1) % points.size()];
            auto withInsert = [&](double f) {
                auto q = points;
                q.insert(q.begin() + std::ptrdiff_t(i) + 1, a + f * (b - a));
                return q;
            };
            double f = 0.05 + 0.1 * unit(rng);
            if (kind == 3) {
                // Golden section on the smallest speed: planar, it reaches a true cusp.
                double lo = 0.03, hi = 0.3;
                const double g = (std::sqrt(5.0) - 1) / 2;
                auto cost = [&](double x) {
                    const auto fit = ClosedSpline::fit(withInsert(x), spacing);
                    return fit.ok() ? smallestSpeedRatio(fit.value()) : 1e9;
                };
                for (int iter = 0; iter < 40; ++iter) {
                    const double m1 = hi - g * (hi - lo), m2 = lo + g * (hi - lo);
                    if (cost(m1) < cost(m2))
                        hi = m2;
                    else
                        lo = m1;
                }
                f = 0.5 * (lo + hi);
            }
            points = withInsert(f);
        }
        const auto fit = ClosedSpline::fit(points, spacing);
        if (!fit.ok())
            continue;
        const ClosedSpline &s = fit.value();
        ++curves;
        const double ratio = smallestSpeedRatio(s);
        nearCusps += ratio < 1e-2;
        exactCusps += ratio < 1e-5;
        double biggest = 0.0;
        for (const auto &p : points)
            biggest = std::max(biggest, p.cwiseAbs().maxCoeff());
        far += biggest > 5e4;

        const int segments = int(s.knots().size()) - 1;
        std::vector<SegmentDerivative> derivative;
        std::vector<long double> start{0};
        for (int i = 0; i < segments; ++i) {
            derivative.emplace_back(s, i);
            start.push_back(start.back() + referenceArc(derivative.back(), derivative.back().h));
        }
        const double lengthError = std::abs(double(start.back() - s.lengthMm()));
        worstLengthMm = std::max(worstLengthMm, lengthError);
        EXPECT_LT(lengthError, 1e-9) << "trial " << trial << ": " << s.lengthMm() << " mm, smallest speed ratio "
                                     << ratio;
        for (int k = 0; k < 8; ++k) {
            const double target = s.lengthMm() * unit(rng);
            const double t = s.parameterAtLengthMm(target);
            const auto it = std::upper_bound(s.knots().begin(), s.knots().end(), t);
            const int i = std::clamp(int(it - s.knots().begin()) - 1, 0, segments - 1);
            const long double reached = start[std::size_t(i)] + referenceArc(derivative[std::size_t(i)],
                                                                             t - s.knots()[std::size_t(i)]);
            const double inverseError = std::abs(double(reached - target));
            worstInverseMm = std::max(worstInverseMm, inverseError);
            EXPECT_LT(inverseError, 1e-9) << "trial " << trial << ": at " << target << " of " << s.lengthMm()
                                          << " mm, smallest speed ratio " << ratio;
        }
    }
    EXPECT_GE(curves, 200);
    EXPECT_GE(nearCusps, 60);
    EXPECT_GE(exactCusps, 20);
    EXPECT_GE(far, 30);
    RecordProperty("curves", curves);
    RecordProperty("nearCusps", nearCusps);
    RecordProperty("exactCusps", exactCusps);
    RecordProperty("worstLengthErrorMm", ::testing::PrintToString(worstLengthMm));
    RecordProperty("worstInverseErrorMm", ::testing::PrintToString(worstInverseMm));
    std::printf("%d curves (%d near-cusps, %d cusps, %d near 1e5 mm): worst length error %.3g mm, inverse %.3g mm\n",
                curves, nearCusps, exactCusps, far, worstLengthMm, worstInverseMm);
}
