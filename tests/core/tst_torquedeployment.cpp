// SPDX-License-Identifier: BSD-3-Clause
#include "core/procedure/anchormedium.h"
#include "core/procedure/deploymentmonitor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <utility>
#include <vector>

using namespace coil;
using namespace std::chrono_literals;

namespace {

/// A torque curve: straight lines between (time s, torque N·mm) knots, sampled at 100 Hz
/// with Gaussian noise; `overrides` replace single samples (spikes) by index.
struct Curve {
    Curve(std::vector<std::pair<double, double>> knots_) : knots(std::move(knots_)) {}

    std::vector<std::pair<double, double>> knots;
    double noiseNmm = 0.03;
    std::map<int, double> overrides;

    double at(double t) const
    {
        if (t <= knots.front().first)
            return knots.front().second;
        for (std::size_t i = 1; i < knots.size(); ++i) {
            const auto [t0, y0] = knots[i - 1];
            const auto [t1, y1] = knots[i];
            if (t <= t1)
                return y0 + (y1 - y0) * (t - t0) / (t1 - t0);
        }
        return knots.back().second;
    }
    int sampleCount() const { return int(std::lround(knots.back().first * 100.0)) + 1; }
};

constexpr double releaseS = 3.65; // when the synthetic threads slip

/// The shape of a real deployment: friction, the rise as the coil embeds, the steeper
/// rise when the head meets the surface, the peak, and the self-release drop in 30 ms
/// to a residual of 15 % of the peak.
Curve deployment(double peakNmm)
{
    return {{{0.0, 0.08}, {0.5, 0.08}, {3.5, 0.6 * peakNmm}, {releaseS, peakNmm},
             {releaseS + 0.03, 0.15 * peakNmm}, {5.0, 0.15 * peakNmm}}};
}

DeploymentMonitor makeMonitor(AnchorMedium medium, const DeploymentSettings &settings = {})
{
    auto monitor = DeploymentMonitor::create(mediumPreset(medium).expectedPeakNmm, settings);
    EXPECT_TRUE(monitor.ok()) << monitor.error();
    return monitor.value();
}

/// Feeds the curve; returns the sample time at which the monitor first said Released,
/// or −1 s when it never did.
Timestamp feed(DeploymentMonitor &monitor, const Curve &curve, std::uint64_t seed)
{
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> noise(0.0, curve.noiseNmm);
    Timestamp declared = -1s;
    for (int k = 0; k < curve.sampleCount(); ++k) {
        const auto found = curve.overrides.find(k);
        const double torque = found != curve.overrides.end() ? found->second
                                                             : curve.at(k * 0.01) + noise(rng);
        monitor.addSample(k * 10ms, torque);
        if (monitor.released() && declared < 0s)
            declared = k * 10ms;
    }
    return declared;
}

} // namespace

TEST(DeploymentMonitor, DetectsTheSelfReleaseSoonAfterItHappens)
{
    for (AnchorMedium medium : {AnchorMedium::EF30, AnchorMedium::Tissue}) {
        for (double peakFactor : {0.9, 1.0, 1.1}) {
            const double peak = peakFactor * mediumPreset(medium).expectedPeakNmm;
            double peakRatioSum = 0.0;
            for (std::uint64_t seed = 1; seed <= 10; ++seed) {
                DeploymentMonitor monitor = makeMonitor(medium);
                const Timestamp declared = feed(monitor, deployment(peak), seed);
                const DeploymentSummary s = monitor.summary();
                ASSERT_EQ(s.state, DeploymentState::Released)
                    << toString(medium) << " peak " << peak << " seed " << seed;
                EXPECT_EQ(s.declaredTime, declared);
                // The 35 % level is crossed about 20 ms into the drop, plus the filter's lag.
                const double releaseLateS = seconds(s.releaseTime) - releaseS;
                EXPECT_GE(releaseLateS, 0.0) << toString(medium) << " seed " << seed;
                EXPECT_LE(releaseLateS, 0.06) << toString(medium) << " seed " << seed;
                EXPECT_EQ(s.declaredTime - s.releaseTime, 150ms);
                EXPECT_NEAR(seconds(s.peakTime), releaseS, 0.04);
                // A sharp, noisy corner: the short median reads it a sample's rise low,
                // give or take the noise (2–3 % of the peak here).
                EXPECT_NEAR(s.peakNmm, peak, 0.1 * peak) << toString(medium) << " seed " << seed;
                peakRatioSum += s.peakNmm / peak;
                EXPECT_NEAR(s.residualNmm, 0.15 * peak, 0.05);
                EXPECT_EQ(s.transientDrops, 0u);
                EXPECT_FALSE(s.noEngagement);
            }
            EXPECT_NEAR(peakRatioSum / 10.0, 0.97, 0.03) << toString(medium) << " peak " << peak;
        }
    }
}

TEST(DeploymentMonitor, ReGripDipsThatRecoverAreNotReleases)
{
    // GIVEN a deployment in which the operator re-grips the handle at 3.3 s, where the
    // torque (0.56 of the peak) already makes a plausible peak
    for (AnchorMedium medium : {AnchorMedium::EF30, AnchorMedium::Tissue}) {
        const double peak = mediumPreset(medium).expectedPeakNmm;
        for (double remaining : {0.5, 0.2, 0.0}) {
            for (double dipS : {0.05, 0.1}) {
                Curve curve = deployment(peak);
                const double before = curve.at(3.3);
                // WHEN the torque falls within 20 ms to `remaining` of itself, stays for
                // `dipS`, and comes back within 20 ms
                curve.knots.insert(curve.knots.begin() + 2,
                                   { { 3.3, before },
                                     { 3.32, remaining * before },
                                     { 3.32 + dipS, remaining * before },
                                     { 3.34 + dipS, curve.at(3.34 + dipS) } });
                for (std::uint64_t seed = 1; seed <= 5; ++seed) {
                    DeploymentMonitor monitor = makeMonitor(medium);
                    const Timestamp declared = feed(monitor, curve, seed);
                    // THEN the only release is the real one
                    ASSERT_TRUE(monitor.released()) << toString(medium) << " " << remaining;
                    EXPECT_GE(seconds(declared), releaseS)
                        << toString(medium) << " remaining " << remaining << " dip " << dipS;
                    EXPECT_GE(seconds(monitor.summary().releaseTime), releaseS);
                    // and a dip deep enough to be a candidate is counted as a transient
                    EXPECT_EQ(monitor.summary().transientDrops, remaining < 0.35 ? 1u : 0u)
                        << toString(medium) << " remaining " << remaining << " dip " << dipS;
                }
            }
        }
    }
}

TEST(DeploymentMonitor, SpikesMakeNeitherAPeakNorARelease)
{
    const double peak = mediumPreset(AnchorMedium::EF30).expectedPeakNmm;
    // The coil embeds to 40 % of the expected peak (not plausible yet), with glitches far
    // above it; then the operator lets go for a second.
    Curve curve{{{0.0, 0.08}, {0.5, 0.08}, {2.5, 0.4 * peak}, {2.52, 0.0}, {3.5, 0.0}}};
    curve.overrides = {{100, 3.0 * peak}, {150, 4.0 * peak}, {230, -5.0 * peak}};
    DeploymentMonitor monitor = makeMonitor(AnchorMedium::EF30);
    feed(monitor, curve, 3);
    EXPECT_FALSE(monitor.released());
    // One-sample glitches do not even reach the reported peak.
    EXPECT_LT(monitor.summary().peakNmm, 0.45 * peak);

    // Two-sample glitches reach the reported peak (a median of three), but no decision.
    curve.overrides = {{100, 3.0 * peak}, {101, 3.0 * peak}, {150, 4.0 * peak}, {151, 4.0 * peak}};
    DeploymentMonitor doubled = makeMonitor(AnchorMedium::EF30);
    feed(doubled, curve, 3);
    EXPECT_FALSE(doubled.released());
    EXPECT_EQ(doubled.state(), DeploymentState::Embedding);
    EXPECT_EQ(doubled.summary().transientDrops, 0u);

    // Holding just below the peak, the sensor drops out to zero for one or two samples.
    Curve holding{{{0.0, 0.08}, {0.5, 0.08}, {3.0, 0.9 * peak}, {4.0, 0.9 * peak}}};
    holding.overrides = {{320, 0.0}, {350, 0.0}, {351, 0.0}, {380, -2.0}};
    DeploymentMonitor held = makeMonitor(AnchorMedium::EF30);
    feed(held, holding, 4);
    EXPECT_FALSE(held.released());
    EXPECT_EQ(held.state(), DeploymentState::Embedding);
    EXPECT_EQ(held.summary().transientDrops, 0u);
}

TEST(DeploymentMonitor, NoContactIsReportedAsNoEngagement)
{
    // The coil does not bite: the driver turns against friction only, for six seconds.
    Curve curve{{{0.0, 0.1}, {6.0, 0.1}}};
    curve.overrides = {{200, 2.0}, {400, 3.0}};
    DeploymentMonitor monitor = makeMonitor(AnchorMedium::EF30);
    std::mt19937_64 rng(9);
    std::normal_distribution<double> noise(0.0, 0.03);
    for (int k = 0; k < curve.sampleCount(); ++k) {
        const auto found = curve.overrides.find(k);
        monitor.addSample(k * 10ms,
                          found != curve.overrides.end() ? found->second : 0.1 + noise(rng));
        EXPECT_EQ(monitor.state(), DeploymentState::Waiting) << k;
        EXPECT_EQ(monitor.noEngagement(), k * 10ms >= 5s) << k;
    }
    EXPECT_FALSE(monitor.released());
    EXPECT_TRUE(monitor.summary().noEngagement);
}

TEST(DeploymentMonitor, EngagesWhenTheTorqueRises)
{
    DeploymentMonitor monitor = makeMonitor(AnchorMedium::Tissue);
    feed(monitor, {{{0.0, 0.08}, {0.5, 0.08}, {2.0, 0.3 * 2.55}, {6.0, 0.3 * 2.55}}}, 2);
    EXPECT_EQ(monitor.state(), DeploymentState::Embedding);
    EXPECT_FALSE(monitor.noEngagement());
    EXPECT_FALSE(monitor.released());
}

TEST(DeploymentMonitor, ADropBeforeAPlausiblePeakIsNotARelease)
{
    // The coil slips out at 45 % of the expected peak: a sharp, deep, lasting drop.
    for (AnchorMedium medium : {AnchorMedium::EF30, AnchorMedium::Tissue}) {
        const double peak = mediumPreset(medium).expectedPeakNmm;
        DeploymentMonitor monitor = makeMonitor(medium);
        feed(monitor,
             { { { 0.0, 0.08 },
                 { 0.5, 0.08 },
                 { 2.5, 0.45 * peak },
                 { 2.53, 0.05 },
                 { 4.0, 0.05 } } },
             6);
        EXPECT_FALSE(monitor.released()) << toString(medium);
        EXPECT_EQ(monitor.state(), DeploymentState::Embedding);
    }
}

TEST(DeploymentMonitor, ASlowDeclineIsNotARelease)
{
    // The operator eases off over two seconds after a full peak.
    const double peak = mediumPreset(AnchorMedium::EF30).expectedPeakNmm;
    DeploymentMonitor monitor = makeMonitor(AnchorMedium::EF30);
    feed(monitor,
         { { { 0.0, 0.08 },
             { 0.5, 0.08 },
             { 3.5, peak },
             { 5.5, 0.1 * peak },
             { 7.0, 0.1 * peak } } },
         7);
    EXPECT_FALSE(monitor.released());
    EXPECT_NEAR(monitor.summary().peakNmm, peak, 0.05);
}

TEST(DeploymentMonitor, ADropThatIsNotDeepEnoughIsNotARelease)
{
    // After the peak the torque falls sharply to half and stays: no self-release.
    const double peak = mediumPreset(AnchorMedium::Tissue).expectedPeakNmm;
    DeploymentMonitor monitor = makeMonitor(AnchorMedium::Tissue);
    feed(monitor,
         { { { 0.0, 0.08 },
             { 0.5, 0.08 },
             { 3.5, peak },
             { 3.53, 0.45 * peak },
             { 5.0, 0.45 * peak } } },
         8);
    EXPECT_FALSE(monitor.released());
}

TEST(DeploymentMonitor, StaysReleasedWhateverFollows)
{
    const double peak = mediumPreset(AnchorMedium::EF30).expectedPeakNmm;
    Curve curve = deployment(peak);
    curve.knots.push_back({5.1, 2.0 * peak});
    curve.knots.push_back({6.0, 2.0 * peak});
    DeploymentMonitor monitor = makeMonitor(AnchorMedium::EF30);
    feed(monitor, curve, 1);
    EXPECT_TRUE(monitor.released());
    EXPECT_NEAR(monitor.summary().peakNmm, peak, 0.06 * peak);
}

TEST(DeploymentMonitor, RefusesBadSettingsNamingTheField)
{
    EXPECT_FALSE(DeploymentMonitor::create(0.0).ok());
    EXPECT_FALSE(DeploymentMonitor::create(std::numeric_limits<double>::infinity()).ok());

    DeploymentSettings s;
    s.releaseFraction = 1.5;
    auto monitor = DeploymentMonitor::create(1.23, s);
    ASSERT_FALSE(monitor.ok());
    EXPECT_NE(monitor.error().find("releaseFraction"), std::string::npos) << monitor.error();

    s = {};
    s.releaseFraction = 0.8; // above dropStartFraction 0.7
    monitor = DeploymentMonitor::create(1.23, s);
    ASSERT_FALSE(monitor.ok());
    EXPECT_NE(monitor.error().find("dropStartFraction"), std::string::npos) << monitor.error();

    s = {};
    s.sustain = 0ms;
    monitor = DeploymentMonitor::create(1.23, s);
    ASSERT_FALSE(monitor.ok());
    EXPECT_NE(monitor.error().find("sustain"), std::string::npos) << monitor.error();
}

TEST(DeploymentMonitor, IgnoresNonFiniteAndOutOfOrderSamples)
{
    const double peak = mediumPreset(AnchorMedium::EF30).expectedPeakNmm;
    DeploymentMonitor monitor = makeMonitor(AnchorMedium::EF30);
    const Curve curve = deployment(peak);
    for (int k = 0; k < curve.sampleCount(); ++k) {
        EXPECT_TRUE(monitor.addSample(k * 10ms, curve.at(k * 0.01)));
        if (k % 50 == 0) {
            EXPECT_FALSE(monitor.addSample(k * 10ms, std::numeric_limits<double>::quiet_NaN()));
            EXPECT_FALSE(monitor.addSample((k - 1) * 10ms, 0.0));
        }
    }
    EXPECT_TRUE(monitor.released());
    EXPECT_EQ(monitor.rejectedSamples(), 2u * (curve.sampleCount() + 49) / 50);
}
