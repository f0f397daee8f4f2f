// SPDX-License-Identifier: BSD-3-Clause
#include "devices/sim/simhandle.h"

#include "core/procedure/deploymentmonitor.h"
#include "core/procedure/loadingcheck.h"
#include "core/procedure/torquecalibration.h"
#include "core/procedure/torquepairs.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <vector>

using namespace coil;
using namespace coil::devices;
using namespace std::chrono_literals;

namespace {

/// What the handle sent, with the true torque at each sample.
struct Trace {
    std::vector<TorqueSample> samples;
    std::vector<double> trueNmm;
    std::optional<Timestamp> trueRelease;
    double truePeakNmm = 0.0;
};

/// Advances the handle in 10 ms steps (one sample each) until `until`, or until a second
/// after the release when `stopAfterRelease`.
void record(SimHandle &handle, Trace &trace, Timestamp from, Timestamp until,
            bool stopAfterRelease = true)
{
    for (Timestamp t = from; t <= until; t += 10ms) {
        handle.advanceTo(t);
        for (const TorqueSample &s : handle.takeSamples()) {
            trace.samples.push_back(s);
            trace.trueNmm.push_back(handle.trueTorqueNmm());
        }
        if (stopAfterRelease && handle.released() && t > *handle.trueReleaseTime() + 1s)
            break;
    }
    trace.trueRelease = handle.trueReleaseTime();
    trace.truePeakNmm = handle.truePeakNmm();
}

/// One anchor deployed: pressed on with `forceN`, the operator turning from time zero.
Trace deploy(std::uint64_t seed, AnchorMedium medium, double forceN = 0.5,
             const SimHandleParams &params = {})
{
    SimHandle handle(seed, params);
    handle.beginDeployment(medium);
    handle.setContactForceN(forceN);
    handle.startTurning();
    Trace trace;
    record(handle, trace, 0s, 12s);
    return trace;
}

DeploymentMonitor monitorOf(AnchorMedium medium, const Trace &trace)
{
    auto monitor = DeploymentMonitor::create(mediumPreset(medium).expectedPeakNmm);
    EXPECT_TRUE(monitor.ok());
    for (const TorqueSample &s : trace.samples)
        monitor.value().addSample(s.time, s.torqueNmm);
    return monitor.value();
}

double median(std::vector<double> values)
{
    std::sort(values.begin(), values.end());
    return values.empty() ? 0.0 : values[values.size() / 2];
}

/// The handle's estimates with sample times in [from, to].
std::vector<double> estimatesBetween(const Trace &trace, Timestamp from, Timestamp to)
{
    std::vector<double> out;
    for (const TorqueSample &s : trace.samples) {
        if (s.time >= from && s.time <= to)
            out.push_back(s.torqueNmm);
    }
    return out;
}

constexpr AnchorMedium media[] = {AnchorMedium::EF30, AnchorMedium::Tissue};

} // namespace

TEST(SimHandle, SameSeedSameSamples)
{
    const Trace a = deploy(42, AnchorMedium::EF30);
    const Trace b = deploy(42, AnchorMedium::EF30);
    const Trace c = deploy(43, AnchorMedium::EF30);
    ASSERT_EQ(a.samples.size(), b.samples.size());
    for (std::size_t i = 0; i < a.samples.size(); ++i) {
        EXPECT_EQ(a.samples[i].hallCounts, b.samples[i].hallCounts) << i;
        EXPECT_EQ(a.samples[i].torqueNmm, b.samples[i].torqueNmm) << i;
    }
    EXPECT_NE(a.trueRelease, c.trueRelease);
}

TEST(SimHandle, IdleIsNoiseAroundZeroAtOneHundredHertz)
{
    SimHandle handle(3);
    Trace trace;
    record(handle, trace, 0s, 10s);
    ASSERT_EQ(trace.samples.size(), 1001u);
    double sum = 0.0, sumSquares = 0.0, counts = 0.0;
    int glitches = 0;
    for (std::size_t i = 0; i < trace.samples.size(); ++i) {
        const TorqueSample &s = trace.samples[i];
        EXPECT_EQ(s.time, std::chrono::milliseconds(10 * i));
        EXPECT_EQ(s.sequence, i + 1);
        counts += s.hallCounts;
        if (std::abs(s.torqueNmm) > 0.5) {
            ++glitches;
            continue;
        }
        sum += s.torqueNmm;
        sumSquares += s.torqueNmm * s.torqueNmm;
    }
    const double n = double(trace.samples.size());
    EXPECT_NEAR(counts / n, 512.0, 1.0);
    EXPECT_NEAR(sum / n, 0.0, 0.03);
    // About 0.03 N·mm of noise in 0.07 N·mm steps, and the odd ADC glitch (0.2 %).
    EXPECT_LT(glitches, 10);
    const double rms = std::sqrt(sumSquares / (n - glitches));
    EXPECT_GT(rms, 0.015);
    EXPECT_LT(rms, 0.05);
    EXPECT_FALSE(handle.turning());
    EXPECT_FALSE(handle.released());
}

TEST(SimHandle, HallCountsRiseSlightlyFasterThanLinearly)
{
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
        const SimHandle handle(seed);
        EXPECT_DOUBLE_EQ(handle.trueCounts(0.0), 512.0);
        const double slopeAtZero = handle.trueCounts(0.01) - handle.trueCounts(0.0);
        // One count is the paper's 0.07 N·mm resolution, give or take the handle.
        EXPECT_NEAR(0.01 / slopeAtZero, 0.07, 0.003) << seed;
        const double curvature = (handle.trueCounts(5.0) - 512.0) / (500.0 * slopeAtZero);
        EXPECT_GT(curvature, 1.05) << seed;
        EXPECT_LT(curvature, 1.15) << seed;
    }
}

TEST(SimHandle, DeploymentPeaksAreThePapersAcrossSeeds)
{
    for (AnchorMedium medium : media) {
        const double expected = mediumPreset(medium).expectedPeakNmm;
        double sum = 0.0;
        for (std::uint64_t seed = 1; seed <= 50; ++seed) {
            const Trace trace = deploy(seed, medium);
            ASSERT_TRUE(trace.trueRelease) << toString(medium) << " seed " << seed;
            // ±8 % anchor to anchor, plus the operator's tremor at the top (up to 6 %).
            EXPECT_NEAR(trace.truePeakNmm, expected, 0.15 * expected)
                << toString(medium) << " seed " << seed;
            sum += trace.truePeakNmm;
            // The handle sees it too, within its own 5 % error.
            const Timestamp release = *trace.trueRelease;
            const double seen = median(estimatesBetween(trace, release - 20ms, release + 10ms));
            EXPECT_NEAR(seen, trace.truePeakNmm, 0.15 * trace.truePeakNmm)
                << toString(medium) << " seed " << seed;
        }
        EXPECT_NEAR(sum / 50.0, expected, 0.03 * expected) << toString(medium);
    }
}

TEST(SimHandle, TheReleaseDropsSharplyToALowResidual)
{
    for (AnchorMedium medium : media) {
        for (std::uint64_t seed = 1; seed <= 50; ++seed) {
            const Trace trace = deploy(seed, medium);
            ASSERT_TRUE(trace.trueRelease) << toString(medium) << " seed " << seed;
            const Timestamp release = *trace.trueRelease;
            const double peak = trace.truePeakNmm;
            for (std::size_t i = 0; i < trace.samples.size(); ++i) {
                const Timestamp t = trace.samples[i].time;
                // The release is at the top of the peak; 50 ms later the torque is down.
                if (t == release) {
                    EXPECT_GT(trace.trueNmm[i], 0.93 * peak)
                        << toString(medium) << " seed " << seed;
                }
                if (t >= release + 50ms) {
                    EXPECT_LT(trace.trueNmm[i], 0.3 * peak) << toString(medium) << " seed " << seed;
                }
            }
            EXPECT_LT(median(estimatesBetween(trace, release + 300ms, release + 900ms)),
                      0.3 * peak);
        }
    }
}

TEST(SimHandle, NoReleaseWithoutContact)
{
    for (AnchorMedium medium : media) {
        for (double forceN : {0.0, 0.2, 0.29}) {
            const Trace trace = deploy(7, medium, forceN);
            EXPECT_FALSE(trace.trueRelease) << toString(medium) << " " << forceN << " N";
            EXPECT_LT(trace.truePeakNmm, 0.25) << toString(medium) << " " << forceN << " N";
            const DeploymentMonitor monitor = monitorOf(medium, trace);
            EXPECT_FALSE(monitor.released());
            EXPECT_TRUE(monitor.noEngagement()) << toString(medium) << " " << forceN << " N";
        }
    }
}

TEST(SimHandle, ContactLostBeforeTheBiteStopsTheEmbed)
{
    SimHandle handle(11);
    handle.beginDeployment(AnchorMedium::EF30);
    handle.setContactForceN(0.5);
    handle.startTurning();
    Trace trace;
    record(handle, trace, 0s, 100ms);
    const double turnsAtLoss = handle.turns();
    EXPECT_GT(turnsAtLoss, 0.0);
    EXPECT_LT(turnsAtLoss, 0.25);
    handle.setContactForceN(0.1);
    record(handle, trace, 110ms, 8s);
    EXPECT_DOUBLE_EQ(handle.turns(), turnsAtLoss);
    EXPECT_FALSE(handle.released());
    EXPECT_TRUE(handle.turning());
}

TEST(SimHandle, TheMonitorFindsEveryReleaseAndNoFalseOne)
{
    // Every anchor re-grips once here, the worst case; the defaults give 15 %.
    for (double regripProbability : {0.15, 1.0}) {
        SimHandleParams params;
        params.regripProbability = regripProbability;
        for (AnchorMedium medium : media) {
            for (std::uint64_t seed = 1; seed <= 50; ++seed) {
                const Trace trace = deploy(seed, medium, 0.5, params);
                ASSERT_TRUE(trace.trueRelease);
                const Timestamp truth = *trace.trueRelease;
                auto monitor
                    = DeploymentMonitor::create(mediumPreset(medium).expectedPeakNmm).value();
                for (const TorqueSample &s : trace.samples) {
                    monitor.addSample(s.time, s.torqueNmm);
                    // Never declared before the threads actually slipped.
                    ASSERT_FALSE(monitor.released() && s.time < truth)
                        << toString(medium) << " seed " << seed << " at " << seconds(s.time);
                }
                const DeploymentSummary summary = monitor.summary();
                ASSERT_TRUE(monitor.released()) << toString(medium) << " seed " << seed;
                EXPECT_LE(std::chrono::abs(summary.releaseTime - truth), 100ms)
                    << toString(medium) << " seed " << seed;
                EXPECT_LE(summary.declaredTime - truth, 300ms)
                    << toString(medium) << " seed " << seed;
                EXPECT_NEAR(summary.peakNmm, trace.truePeakNmm, 0.15 * trace.truePeakNmm);
            }
        }
    }
}

TEST(SimHandle, NoFalseReleaseWhenTheOperatorStopsShortOfThePeak)
{
    // The operator turns 2.5 turns (short of a full embed), then re-grips over and over.
    for (AnchorMedium medium : media) {
        for (std::uint64_t seed = 1; seed <= 20; ++seed) {
            SimHandle handle(seed);
            handle.beginDeployment(medium);
            handle.setContactForceN(0.5);
            handle.startTurning();
            Trace trace;
            Timestamp t = 0s;
            for (; handle.turns() < 2.5; t += 10ms)
                record(handle, trace, t, t);
            for (int regrip = 0; regrip < 5; ++regrip) {
                handle.stopTurning();
                record(handle, trace, t, t + 90ms);
                handle.startTurning();
                record(handle, trace, t + 100ms, t + 300ms);
                t += 310ms;
                if (handle.turns() > 2.9)
                    break;
            }
            ASSERT_FALSE(handle.released());
            const DeploymentMonitor monitor = monitorOf(medium, trace);
            EXPECT_FALSE(monitor.released()) << toString(medium) << " seed " << seed;
        }
    }
}

TEST(SimHandle, LoadingReachesThePreloadAndKeepsRisingIfNotStopped)
{
    for (AnchorMedium medium : media) {
        const double preload = mediumPreset(medium).preloadNmm;
        for (std::uint64_t seed = 1; seed <= 20; ++seed) {
            SimHandle handle(seed);
            handle.beginLoading(medium);
            handle.startTurning();
            auto check = LoadingCheck::create(preload).value();
            for (Timestamp t = 0s; t < 10s && handle.turning(); t += 10ms) {
                handle.advanceTo(t);
                for (const TorqueSample &s : handle.takeSamples())
                    check.addSample(s.time, s.torqueNmm);
                if (check.preloadReached())
                    handle.stopTurning(); // an attentive operator
            }
            ASSERT_TRUE(check.preloadReached()) << toString(medium) << " seed " << seed;
            // The handle's estimate is off by up to 7 %; the filter lags a little.
            EXPECT_NEAR(handle.trueLoadedPreloadNmm(), preload, 0.12 * preload)
                << toString(medium) << " seed " << seed;
            EXPECT_FALSE(check.overshootWarning()) << toString(medium) << " seed " << seed;
        }

        // Left turning, the anchor is screwed in ever tighter.
        SimHandle handle(5);
        handle.beginLoading(medium);
        handle.startTurning();
        handle.advanceTo(8s);
        EXPECT_GT(handle.trueTorqueNmm(), 1.5 * preload) << toString(medium);
        handle.stopTurning();
        handle.advanceTo(9s);
        EXPECT_LT(std::abs(handle.trueTorqueNmm()), 0.05) << toString(medium);
        EXPECT_GT(handle.trueLoadedPreloadNmm(), 1.5 * preload);
    }
}

TEST(SimHandle, TheFirmwareEstimateHasThePapersError)
{
    std::vector<double> errorsPercent;
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
        SimHandle handle(seed);
        handle.beginLoading(AnchorMedium::Tissue);
        handle.startTurning();
        Trace trace;
        record(handle, trace, 0s, 6s, false);
        double sum = 0.0;
        int n = 0;
        for (std::size_t i = 0; i < trace.samples.size(); ++i) {
            if (trace.trueNmm[i] >= 0.5) {
                sum += 100.0 * std::abs(trace.samples[i].torqueNmm - trace.trueNmm[i])
                    / trace.trueNmm[i];
                ++n;
            }
        }
        ASSERT_GT(n, 100);
        errorsPercent.push_back(sum / n);
    }
    const double mean
        = std::accumulate(errorsPercent.begin(), errorsPercent.end(), 0.0) / errorsPercent.size();
    EXPECT_GT(mean, 2.0);
    EXPECT_LT(mean, 7.0);
    EXPECT_LT(*std::max_element(errorsPercent.begin(), errorsPercent.end()), 10.0);
}

TEST(SimHandle, ACalibrationFittedOnTheHallCountsIsWithinFivePercent)
{
    // The bench's calibration run: the handle against a reference torque (the truth).
    SimHandle handle(21);
    handle.beginLoading(AnchorMedium::Tissue);
    handle.startTurning();
    Trace trace;
    record(handle, trace, 0s, 5s, false);
    std::vector<CalibrationPair> pairs;
    for (std::size_t i = 0; i < trace.samples.size(); ++i)
        pairs.push_back({double(trace.samples[i].hallCounts), trace.trueNmm[i]});
    const auto fit = TorqueCalibration::fit(pairs, 2);
    ASSERT_TRUE(fit.ok()) << fit.error();
    EXPECT_LT(fit.value().meanAbsPercentError(), 5.0);
    EXPECT_LT(fit.value().rmsErrorNmm(), 0.1);
    // The fit sees the sensor's curvature: 7 N·mm is not 7 times 1 N·mm in counts.
    EXPECT_NEAR(fit.value().torqueNmm(handle.trueCounts(1.0)), 1.0, 0.1);
    EXPECT_NEAR(fit.value().torqueNmm(handle.trueCounts(7.0)), 7.0, 0.3);
}

TEST(SimHandle, BatteryDrainsSlowly)
{
    SimHandle handle(1);
    handle.advanceTo(0s);
    const double start = handle.batteryPercent();
    EXPECT_GE(start, 85.0);
    EXPECT_LE(start, 100.0);
    handle.advanceTo(std::chrono::minutes(30));
    EXPECT_NEAR(handle.batteryPercent(), start - 5.0, 1e-9);
    (void)handle.takeSamples();
}

// The calibration fixture: the handle clamped in series with the reference sensor (the
// paper's ATI Nano17) holds a steady torque; both read it.
TEST(SimHandle, FixtureHoldsASteadyTorqueThatTheHandleAndTheReferenceBothRead)
{
    SimHandle handle(5);
    EXPECT_FALSE(handle.inFixture());
    handle.advanceTo(Timestamp(1s));
    handle.takeSamples();
    EXPECT_TRUE(handle.takeReferenceSamples().empty()) << "the reference reads only in the fixture";

    Timestamp now(1s);
    for (double torqueNmm : {0.0, 1.5, 4.2, 7.0}) {
        handle.applyFixtureTorque(torqueNmm);
        EXPECT_TRUE(handle.inFixture());
        // Settle, then a 0.5 s hold.
        now += 500ms;
        handle.advanceTo(now);
        handle.takeSamples();
        handle.takeReferenceSamples();
        now += 500ms;
        handle.advanceTo(now);
        const auto samples = handle.takeSamples();
        const auto reference = handle.takeReferenceSamples();
        ASSERT_EQ(samples.size(), 50u);
        ASSERT_NEAR(double(reference.size()), 250.0, 1.0) << "500 Hz, its own clock";
        EXPECT_NEAR(handle.trueTorqueNmm(), torqueNmm, 1e-6) << "no hand on the handle: steady";

        std::vector<double> counts;
        for (const TorqueSample &s : samples)
            counts.push_back(double(s.hallCounts));
        const auto hold = steadyHold(counts, 3.0, 3.0);
        ASSERT_TRUE(hold.ok()) << hold.error();
        EXPECT_NEAR(hold.value().mean, handle.trueCounts(torqueNmm), 0.25);

        double sum = 0.0;
        for (const ReferenceTorqueSample &r : reference) {
            const double steps = r.torqueNmm / 0.03;
            EXPECT_NEAR(steps, std::round(steps), 1e-9) << "the Nano17 reads in 0.03 N·mm steps";
            sum += r.torqueNmm;
        }
        EXPECT_NEAR(sum / double(reference.size()), torqueNmm, 0.005);
        EXPECT_DOUBLE_EQ(handle.referenceTorqueNmm(), reference.back().torqueNmm);
        // The two clocks tick apart: the reference's samples fall between the handle's.
        EXPECT_NE(reference.front().time, samples.front().time);
    }
    handle.releaseFixture();
    EXPECT_FALSE(handle.inFixture());
    handle.advanceTo(Timestamp(20s));
    EXPECT_TRUE(handle.takeReferenceSamples().empty());
}

// The reference draws from a generator of its own: a deployment's samples are the same
// whether or not the handle was in the fixture before (the sequence of the handle's own
// noise is untouched by the reference's).
TEST(SimHandle, FixtureReferenceLeavesTheHandlesOwnNoiseAlone)
{
    SimHandleParams quiet;
    quiet.glitchProbability = 0.0;
    SimHandle plain(8, quiet), fixtured(8, quiet);
    fixtured.applyFixtureTorque(0.0);
    plain.advanceTo(Timestamp(1s));
    fixtured.advanceTo(Timestamp(1s));
    const auto a = plain.takeSamples();
    const auto b = fixtured.takeSamples();
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i)
        ASSERT_EQ(a[i].hallCounts, b[i].hallCounts) << "sample " << i;
    EXPECT_FALSE(fixtured.takeReferenceSamples().empty());
}
