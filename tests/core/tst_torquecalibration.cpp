// SPDX-License-Identifier: BSD-3-Clause
#include "core/procedure/torquecalibration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

using namespace coil;

namespace {

// A handle-like response: torque as a gently curved function of counts around 512.
double knownTorqueNmm(double counts)
{
    const double x = counts - 512.0;
    return 0.07 * x - 0.0002 * x * x;
}

std::vector<CalibrationPair> noisyPairs(double noiseNmm, std::uint64_t seed, int count = 40)
{
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> noise(0.0, noiseNmm);
    std::vector<CalibrationPair> pairs;
    for (int i = 0; i < count; ++i) {
        const double counts = 505.0 + 85.0 * i / (count - 1); // −0.5 to about 4.5 N·mm
        pairs.push_back({counts, knownTorqueNmm(counts) + noise(rng)});
    }
    return pairs;
}

} // namespace

TEST(TorqueCalibration, RecoversAKnownPolynomialFromNoisyPairs)
{
    const double noiseNmm = 0.03;
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
        // A calibration run: four seconds of samples at 100 Hz along a slow ramp.
        const auto fit = TorqueCalibration::fit(noisyPairs(noiseNmm, seed, 400), 2);
        ASSERT_TRUE(fit.ok()) << fit.error();
        // The fit of 400 pairs is far better than any one pair: within half of σ even at
        // the ends of the range, where it is least certain (about 0.15 σ rms there).
        for (double counts = 505.0; counts <= 590.0; counts += 1.0)
            EXPECT_NEAR(fit.value().torqueNmm(counts), knownTorqueNmm(counts), noiseNmm / 2.0)
                << "seed " << seed << ", counts " << counts;
        // The residual of a right model is the noise (3 of 400 degrees of freedom used).
        EXPECT_NEAR(fit.value().rmsErrorNmm(), noiseNmm, 0.1 * noiseNmm) << "seed " << seed;
        // A straight line cannot follow the curvature.
        const auto line = TorqueCalibration::fit(noisyPairs(noiseNmm, seed, 400), 1);
        ASSERT_TRUE(line.ok()) << line.error();
        EXPECT_GT(line.value().rmsErrorNmm(), 1.5 * noiseNmm) << "seed " << seed;
    }
}

TEST(TorqueCalibration, ReportedErrorsAreTheFitsOwnResiduals)
{
    const auto pairs = noisyPairs(0.05, 7);
    const auto fit = TorqueCalibration::fit(pairs, 2, 0.2);
    ASSERT_TRUE(fit.ok()) << fit.error();
    double sumSquares = 0.0, maxError = 0.0, sumPercent = 0.0;
    std::size_t percentPairs = 0;
    for (const CalibrationPair &p : pairs) {
        const double error = std::abs(fit.value().torqueNmm(p.hallCounts) - p.torqueNmm);
        sumSquares += error * error;
        maxError = std::max(maxError, error);
        if (std::abs(p.torqueNmm) >= 0.2) {
            sumPercent += 100.0 * error / std::abs(p.torqueNmm);
            ++percentPairs;
        }
    }
    ASSERT_GT(percentPairs, 30u);
    ASSERT_LT(percentPairs, pairs.size()); // the floor left some out
    EXPECT_EQ(fit.value().pairCount(), pairs.size());
    EXPECT_EQ(fit.value().percentErrorPairCount(), percentPairs);
    EXPECT_NEAR(fit.value().rmsErrorNmm(), std::sqrt(sumSquares / pairs.size()), 1e-12);
    EXPECT_NEAR(fit.value().maxErrorNmm(), maxError, 1e-12);
    EXPECT_NEAR(fit.value().meanAbsPercentError(), sumPercent / percentPairs, 1e-9);
    EXPECT_GT(fit.value().meanAbsPercentError(), 0.5);
}

TEST(TorqueCalibration, ExactPairsFitWithoutError)
{
    // A cubic, with degree 3: exact; the same pairs with degree 1: a clear residual.
    std::vector<CalibrationPair> pairs;
    for (int i = 0; i <= 12; ++i) {
        const double x = 500.0 + 8.0 * i;
        const double u = (x - 548.0) / 48.0;
        pairs.push_back({x, 2.0 + 2.0 * u + 0.3 * u * u + 0.2 * u * u * u});
    }
    const auto cubic = TorqueCalibration::fit(pairs, 3);
    ASSERT_TRUE(cubic.ok()) << cubic.error();
    EXPECT_LT(cubic.value().maxErrorNmm(), 1e-12);
    EXPECT_LT(cubic.value().meanAbsPercentError(), 1e-10);
    EXPECT_EQ(cubic.value().degree(), 3);
    EXPECT_NEAR(cubic.value().torqueNmm(530.0), 2.0 + 2.0 * (-0.375) + 0.3 * 0.140625
                                                    + 0.2 * (-0.052734375), 1e-12);
    const auto line = TorqueCalibration::fit(pairs, 1);
    ASSERT_TRUE(line.ok()) << line.error();
    EXPECT_GT(line.value().maxErrorNmm(), 0.1);
}

TEST(TorqueCalibration, PercentErrorLeavesOutPairsBelowTheFloor)
{
    // A linear sensor, one pair near zero torque off by 0.1 N·mm: 67 % of its 0.15 N·mm.
    std::vector<CalibrationPair> pairs;
    for (int i = 0; i <= 10; ++i)
        pairs.push_back({512.0 + 14.0 * i, 1.0 * i});
    pairs.push_back({512.7, 0.15});
    const auto floored = TorqueCalibration::fit(pairs, 1, 0.2);
    const auto unfloored = TorqueCalibration::fit(pairs, 1, 0.0);
    ASSERT_TRUE(floored.ok() && unfloored.ok());
    EXPECT_EQ(floored.value().percentErrorPairCount(), 10u); // neither 0 nor 0.15
    EXPECT_EQ(unfloored.value().percentErrorPairCount(), 11u); // all but the zero
    EXPECT_LT(floored.value().meanAbsPercentError(), 1.0);
    EXPECT_GT(unfloored.value().meanAbsPercentError(), 3.0);
}

TEST(TorqueCalibration, FlagsAndExtrapolatesOutsideTheCalibratedRange)
{
    const auto fit = TorqueCalibration::fit(noisyPairs(0.0, 1), 2);
    ASSERT_TRUE(fit.ok()) << fit.error();
    const TorqueCalibration &c = fit.value();
    EXPECT_DOUBLE_EQ(c.minCounts(), 505.0);
    EXPECT_DOUBLE_EQ(c.maxCounts(), 590.0);
    EXPECT_FALSE(c.read(505.0).outsideCalibratedRange);
    EXPECT_FALSE(c.read(590.0).outsideCalibratedRange);
    EXPECT_TRUE(c.read(504.0).outsideCalibratedRange);
    EXPECT_TRUE(c.read(591.0).outsideCalibratedRange);
    EXPECT_TRUE(c.read(std::numeric_limits<double>::quiet_NaN()).outsideCalibratedRange);
    // Beyond the range: the straight continuation of the edge, so still monotonic.
    const double edgeSlope = c.torqueNmm(590.0) - c.torqueNmm(589.999);
    EXPECT_NEAR(c.torqueNmm(690.0), c.torqueNmm(590.0) + 100.0 / 0.001 * edgeSlope, 1e-3);
    EXPECT_GT(c.torqueNmm(900.0), c.torqueNmm(690.0));
    EXPECT_LT(c.torqueNmm(300.0), c.torqueNmm(505.0));
}

TEST(TorqueCalibration, RefusesABadDegree)
{
    for (int degree : {0, 4, -1}) {
        const auto fit = TorqueCalibration::fit(noisyPairs(0.01, 1), degree);
        ASSERT_FALSE(fit.ok()) << degree;
        EXPECT_NE(fit.error().find("degree"), std::string::npos) << fit.error();
    }
}

TEST(TorqueCalibration, RefusesTooFewPairs)
{
    const auto pairs = noisyPairs(0.01, 1, 3);
    const auto fit = TorqueCalibration::fit(pairs, 2); // needs 4
    ASSERT_FALSE(fit.ok());
    EXPECT_NE(fit.error().find("at least 4"), std::string::npos) << fit.error();
    EXPECT_NE(fit.error().find("got 3"), std::string::npos) << fit.error();
    EXPECT_TRUE(TorqueCalibration::fit(pairs, 1).ok());
}

TEST(TorqueCalibration, RefusesNonFiniteValuesNamingThePair)
{
    auto pairs = noisyPairs(0.01, 1, 10);
    pairs[3].torqueNmm = std::numeric_limits<double>::quiet_NaN();
    auto fit = TorqueCalibration::fit(pairs, 2);
    ASSERT_FALSE(fit.ok());
    EXPECT_NE(fit.error().find("pair 4 of 10"), std::string::npos) << fit.error();
    EXPECT_NE(fit.error().find("torque"), std::string::npos) << fit.error();

    pairs = noisyPairs(0.01, 1, 10);
    pairs[9].hallCounts = std::numeric_limits<double>::infinity();
    fit = TorqueCalibration::fit(pairs, 2);
    ASSERT_FALSE(fit.ok());
    EXPECT_NE(fit.error().find("pair 10 of 10"), std::string::npos) << fit.error();
    EXPECT_NE(fit.error().find("Hall counts"), std::string::npos) << fit.error();
}

TEST(TorqueCalibration, RefusesTooFewDistinctCounts)
{
    std::vector<CalibrationPair> pairs;
    for (int i = 0; i < 8; ++i)
        pairs.push_back({i % 2 == 0 ? 520.0 : 560.0, i % 2 == 0 ? 0.5 : 3.0});
    const auto fit = TorqueCalibration::fit(pairs, 2);
    ASSERT_FALSE(fit.ok());
    EXPECT_NE(fit.error().find("only 2 distinct"), std::string::npos) << fit.error();
    EXPECT_TRUE(TorqueCalibration::fit(pairs, 1).ok());
}

TEST(TorqueCalibration, RefusesAFitThatIsNotMonotonic)
{
    // Torque that rises and falls back over the range: the vertex is at 550 counts.
    std::vector<CalibrationPair> pairs;
    for (int i = 0; i <= 10; ++i) {
        const double x = 520.0 + 6.0 * i;
        pairs.push_back({x, 3.0 - 0.004 * (x - 550.0) * (x - 550.0)});
    }
    const auto fit = TorqueCalibration::fit(pairs, 2);
    ASSERT_FALSE(fit.ok());
    EXPECT_NE(fit.error().find("not monotonic"), std::string::npos) << fit.error();
    EXPECT_NE(fit.error().find("near 550"), std::string::npos) << fit.error();

    // The same shape entirely on one side of the vertex is monotonic, and accepted.
    std::vector<CalibrationPair> oneSide;
    for (const CalibrationPair &p : pairs) {
        if (p.hallCounts <= 550.0)
            oneSide.push_back(p);
    }
    EXPECT_TRUE(TorqueCalibration::fit(oneSide, 2).ok());
}

TEST(TorqueCalibration, RefusesAFlatFit)
{
    std::vector<CalibrationPair> pairs;
    for (int i = 0; i <= 6; ++i)
        pairs.push_back({510.0 + i, 1.0});
    for (int degree : {1, 2, 3}) {
        const auto fit = TorqueCalibration::fit(pairs, degree);
        ASSERT_FALSE(fit.ok()) << degree;
        EXPECT_NE(fit.error().find("flat"), std::string::npos) << fit.error();
    }
}
