// SPDX-License-Identifier: BSD-3-Clause
#include "core/procedure/anchormedium.h"
#include "core/procedure/loadingcheck.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <random>

using namespace coil;
using namespace std::chrono_literals;

namespace {

constexpr Timestamp samplePeriod = 10ms; // the handle's 100 Hz

Timestamp sampleTime(int k)
{
    return k * samplePeriod;
}

LoadingCheck makeCheck(AnchorMedium medium)
{
    auto check = LoadingCheck::create(mediumPreset(medium).preloadNmm);
    EXPECT_TRUE(check.ok());
    return check.value();
}

/// Feeds `torque(t)` plus Gaussian noise from time zero for `durationS`, at 100 Hz.
void feed(LoadingCheck &check, const std::function<double(double)> &torque, double durationS,
          double noiseNmm, std::uint64_t seed)
{
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> noise(0.0, noiseNmm);
    for (int k = 0; k * 0.01 <= durationS; ++k)
        check.addSample(sampleTime(k), torque(k * 0.01) + noise(rng));
}

// The loading ramp: threading friction, then the seated anchor at `rateNmmPerS`.
std::function<double(double)> ramp(double rateNmmPerS, double topNmm)
{
    return
        [=](double t) { return t < 1.0 ? 0.15 : std::min(topNmm, 0.15 + rateNmmPerS * (t - 1.0)); };
}

} // namespace

TEST(LoadingCheck, ReachesThePreloadOnANoisyRampWithoutCallingItEarly)
{
    for (AnchorMedium medium : {AnchorMedium::EF30, AnchorMedium::Tissue}) {
        const double preload = mediumPreset(medium).preloadNmm;
        const double rate = 3.0; // N·mm/s, a careful operator
        const double trueCrossingS = 1.0 + (preload - 0.15) / rate;
        for (std::uint64_t seed = 1; seed <= 30; ++seed) {
            LoadingCheck check = makeCheck(medium);
            feed(check, ramp(rate, 10.0), trueCrossingS + 0.5, 0.03, seed);
            ASSERT_TRUE(check.preloadReached()) << toString(medium) << " seed " << seed;
            const double lateS = seconds(check.reachedTime()) - trueCrossingS;
            // The median of five lags about 20–30 ms on a ramp.
            EXPECT_GE(lateS, -0.01) << toString(medium) << " seed " << seed;
            EXPECT_LE(lateS, 0.05) << toString(medium) << " seed " << seed;
        }
    }
}

TEST(LoadingCheck, SpikesDoNotReachThePreload)
{
    LoadingCheck check = makeCheck(AnchorMedium::EF30);
    for (int k = 0; k < 300; ++k) {
        double torque = 1.0;
        if (k == 50 || (k >= 120 && k <= 121) || k == 200)
            torque = 4.0; // an ADC glitch, one or two samples long
        check.addSample(sampleTime(k), torque);
    }
    EXPECT_FALSE(check.preloadReached());
    EXPECT_NEAR(check.peakNmm(), 1.0, 1e-12);
}

TEST(LoadingCheck, StoppingShortIsNotReached)
{
    LoadingCheck check = makeCheck(AnchorMedium::EF30);
    feed(check, ramp(3.0, 2.4), 3.0, 0.03, 5);
    EXPECT_FALSE(check.preloadReached());
    EXPECT_NEAR(check.peakNmm(), 2.4, 0.08);
    EXPECT_DOUBLE_EQ(check.overshootNmm(), 0.0);
    EXPECT_FALSE(check.overshootWarning());
}

TEST(LoadingCheck, ReportsTheOvershootAndWarnsWhenItIsLarge)
{
    // EF30: 2.5 N·mm, warning above 0.25 N·mm.
    LoadingCheck small = makeCheck(AnchorMedium::EF30);
    feed(small, ramp(3.0, 2.6), 3.0, 0.03, 2);
    ASSERT_TRUE(small.preloadReached());
    EXPECT_NEAR(small.overshootNmm(), 0.1, 0.06);
    EXPECT_NEAR(small.overshootPercent(), 4.0, 2.4);
    EXPECT_FALSE(small.overshootWarning());

    LoadingCheck large = makeCheck(AnchorMedium::EF30);
    feed(large, ramp(3.0, 2.9), 3.0, 0.03, 2);
    ASSERT_TRUE(large.preloadReached());
    EXPECT_NEAR(large.overshootNmm(), 0.4, 0.06);
    EXPECT_TRUE(large.overshootWarning());
}

TEST(LoadingCheck, RefusesBadInputAndCountsRefusedSamples)
{
    EXPECT_FALSE(LoadingCheck::create(0.0).ok());
    EXPECT_FALSE(LoadingCheck::create(std::numeric_limits<double>::quiet_NaN()).ok());
    LoadingSettings zeroWindow;
    zeroWindow.filterWindow = 0ms;
    const auto refused = LoadingCheck::create(2.5, zeroWindow);
    ASSERT_FALSE(refused.ok());
    EXPECT_NE(refused.error().find("filterWindow"), std::string::npos) << refused.error();

    LoadingCheck check = makeCheck(AnchorMedium::EF30);
    EXPECT_TRUE(check.addSample(20ms, 1.0));
    EXPECT_FALSE(check.addSample(10ms, 1.0)); // out of order
    EXPECT_FALSE(check.addSample(30ms, std::numeric_limits<double>::quiet_NaN()));
    EXPECT_EQ(check.rejectedSamples(), 2u);
}
