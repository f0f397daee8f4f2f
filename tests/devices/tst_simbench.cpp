// SPDX-License-Identifier: BSD-3-Clause
#include "devices/benchprofile.h"
#include "devices/sim/simbench.h"

#include <gtest/gtest.h>

#include <QFile>

#include <chrono>
#include <cmath>
#include <map>
#include <numbers>
#include <numeric>

using namespace coil;
using namespace coil::devices;
using namespace std::chrono_literals;

namespace {

BenchProfile defaultProfile()
{
    QFile file(QStringLiteral(COILPILOT_SOURCE_DIR "/resources/profiles/sim.json"));
    EXPECT_TRUE(file.open(QIODevice::ReadOnly));
    auto profile = parseBenchProfile(file.readAll(), "sim.json");
    EXPECT_TRUE(profile.ok());
    return profile.value();
}

std::unique_ptr<SimBench> makeBench(std::uint64_t seed = 1, BenchProfile profile = defaultProfile())
{
    auto bench = SimBench::create(profile, seed);
    EXPECT_TRUE(bench.ok());
    return std::move(bench).value();
}

/// Holds set points, feeding the watchdog, until `until`.
void run(SimBench &b, Timestamp until)
{
    for (Timestamp t = b.now(); t < until; t += 10ms) {
        b.heartbeat();
        b.advanceTo(t + 10ms);
    }
}

} // namespace

TEST(SimBench, PlantIsNotTheNominalModel)
{
    const BenchProfile profile = defaultProfile();
    const auto nominal = BalloonModel::create(profile.balloon).value();
    auto b = makeBench();
    for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(b->plantBalloon().params().openEndCorrection[i], 0.41 * 1.04, 1e-12);
        EXPECT_NEAR(b->plantBalloon().minLengthMm(i), 10.0 * 0.97, 1e-12);
        EXPECT_NEAR(b->plantKinematics().geometry().chamberOffsetMm[i], 6.0 * 1.03, 1e-12);
    }
    // At 40 kPa the plant's stack is longer than the model says (c 4 % higher).
    ASSERT_TRUE(b->setSetpoints({40, 40, 40}));
    run(*b, 3s);
    EXPECT_GT(b->trueLengthsMm()(0) - nominal.lengthMmClamped(0, b->truePressuresKPa()(0)), 0.5);
}

TEST(SimBench, StictionFlattensTheCurveBelowFiveKPa)
{
    // Against the model without the band that sim.json's model has (as a calibration fits it).
    BalloonParams bandless = defaultProfile().balloon;
    bandless.stictionBelowKPa.fill(0.0);
    const auto nominal = BalloonModel::create(bandless).value();
    auto b = makeBench();
    // A slow ramp 0 → 5 → 0 kPa that the pump follows closely.
    double upMm = 0.0, downMm = 0.0, modelMm = 0.0;
    for (int ms = 0; ms <= 20000; ++ms) {
        const double t = ms / 1000.0;
        const double sp = t < 10.0 ? 0.5 * t : 0.5 * (20.0 - t);
        ASSERT_TRUE(b->setSetpoints({sp, sp, sp}));
        if (ms % 10 == 0)
            b->heartbeat();
        b->advanceTo(Timestamp(std::chrono::milliseconds(ms)));
        if (ms == 5000) {
            upMm = b->trueLengthsMm()(0);
            modelMm = nominal.lengthMmClamped(0, b->truePressuresKPa()(0));
        }
        if (ms == 15000)
            downMm = b->trueLengthsMm()(0);
    }
    // The model says ~14 mm of stroke at 2.5 kPa; the sticking films give far less,
    EXPECT_GT(modelMm - upMm, 3.0);
    // and the stack lags: at 2.5 kPa on the way down it is longer than on the way up.
    EXPECT_GT(downMm - upMm, 0.5);
}

TEST(SimBench, PumpPidHoldsTheSetpointWithinItsFlowLimit)
{
    auto b = makeBench();
    ASSERT_TRUE(b->setSetpoints({60, 30, 45}));
    double lastVolume = 0.0;
    double fastestUlPerS = 0.0;
    for (Timestamp t = 0ms; t < 3s; t += 1ms) {
        if (t.count() % 10'000'000 == 0)
            b->heartbeat();
        b->advanceTo(t + 1ms);
        const double v = b->telemetry().chambers[0].volumeUl;
        fastestUlPerS = std::max(fastestUlPerS, (v - lastVolume) / 0.001);
        lastVolume = v;
    }
    EXPECT_LE(fastestUlPerS, defaultProfile().sim.pump.maxFlowUlPerS * 10.0 + 1e-6); // telemetry at 100 Hz
    const Eigen::Vector3d p = b->truePressuresKPa();
    EXPECT_NEAR(p(0), 60.0, 0.5);
    EXPECT_NEAR(p(1), 30.0, 0.5);
    EXPECT_NEAR(p(2), 45.0, 0.5);
    EXPECT_EQ(b->telemetry().state, PumpState::Run);
    // The measured values carry sensor noise; the truth does not.
    EXPECT_NE(b->telemetry().chambers[0].measuredKPa, p(0));
}

TEST(SimBench, FlowLimitSetsHowFastAChamberFills)
{
    BenchProfile profile = defaultProfile();
    profile.sim.pump.maxFlowUlPerS = 200.0;
    auto b = makeBench(1, profile);
    ASSERT_TRUE(b->setSetpoints({80, 0, 0}));
    run(*b, 500ms);
    EXPECT_NEAR(b->telemetry().chambers[0].volumeUl, 200.0 * 0.5, 5.0);
}

TEST(SimBench, FirmwareRefusesOverPressureAndTripsItsWatchdog)
{
    auto b = makeBench();
    EXPECT_FALSE(b->setSetpoints({101, 0, 0}));
    EXPECT_FALSE(b->setSetpoints({10, std::nan(""), 0}));
    EXPECT_EQ(b->telemetry().state, PumpState::Idle);
    ASSERT_TRUE(b->setSetpoints({20, 20, 20}));
    b->advanceTo(400ms);
    EXPECT_EQ(b->telemetry().state, PumpState::Run);
    b->advanceTo(600ms); // no heartbeat for 600 ms
    EXPECT_EQ(b->telemetry().state, PumpState::Fault);
    EXPECT_EQ(b->faultEvent(), "WATCHDOG");
    EXPECT_FALSE(b->setSetpoints({30, 30, 30})); // FAULT refuses until CLEAR
    const Eigen::Vector3d held = b->truePressuresKPa();
    b->advanceTo(1500ms);
    EXPECT_LT((b->truePressuresKPa() - held).norm(), 0.2); // motors halt and hold
    b->clearFault();
    b->advanceTo(1600ms);
    EXPECT_EQ(b->telemetry().state, PumpState::Idle);
    EXPECT_LT((b->truePressuresKPa() - held).norm(), 0.5); // clearing moves nothing
}

TEST(SimBench, TrackerAt40HzWithNoiseLatencyAndDropouts)
{
    auto b = makeBench(3);
    ASSERT_TRUE(b->setSetpoints({30, 30, 30}));
    run(*b, 2s); // settle: the tip is still
    const Eigen::Isometry3d baseToTracker = defaultProfile().trackerToBase.inverse();
    std::map<Timestamp::rep, Eigen::Vector3d> truthAt; // the true tip at each ms, in {T}
    std::uint32_t lastFrame = b->trackerPose("Tip").frame;
    int frames = 0, missing = 0;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sumSq = Eigen::Vector3d::Zero();
    int valid = 0;
    for (Timestamp t = 2s; t < 102s; t += 1ms) {
        if (t.count() % 10'000'000 == 0)
            b->heartbeat();
        b->advanceTo(t);
        truthAt[t.count()] = baseToTracker * b->trueToolTipBaseMm();
        const ToolPose pose = b->trackerPose("Tip");
        if (pose.frame == lastFrame)
            continue;
        lastFrame = pose.frame;
        ++frames;
        // One frame of latency: the pose was measured a frame before it is seen.
        EXPECT_EQ((t - pose.time).count(), 25'000'000) << frames;
        if (!pose.valid()) {
            ++missing;
            continue;
        }
        ASSERT_TRUE(truthAt.contains(pose.time.count()));
        const Eigen::Vector3d d = pose.positionMm - truthAt[pose.time.count()];
        sum += d;
        sumSq += d.cwiseProduct(d);
        ++valid;
    }
    EXPECT_NEAR(frames, 4000, 2);
    EXPECT_GT(missing, 15);  // ~1 % of 4000
    EXPECT_LT(missing, 80);
    const Eigen::Vector3d mean = sum / valid;
    const Eigen::Vector3d sd = (sumSq / valid - mean.cwiseProduct(mean)).cwiseSqrt();
    for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(sd(i), 0.3, 0.03) << i;
        EXPECT_NEAR(mean(i), 0.0, 0.03) << i;
    }
}

TEST(SimBench, PlateMovesEightMillimetresAtSixtyBeatsPerMinute)
{
    auto b = makeBench();
    const BenchProfile profile = defaultProfile();
    double lo = 1e9, hi = -1e9;
    int crossings = 0;
    double previous = 0.0;
    for (Timestamp t = 0ms; t <= 5500ms; t += 5ms) {
        b->advanceTo(t);
        const StagePose pose = b->platePose();
        ASSERT_TRUE(pose.valid);
        const Eigen::Vector3d inBase = profile.trackerToBase * pose.plateToTracker.translation();
        const double along = (inBase - profile.sim.plate.centreMm).dot(profile.sim.plate.normal);
        lo = std::min(lo, along);
        hi = std::max(hi, along);
        if (t > 0ms && previous < 0.0 && along >= 0.0)
            ++crossings;
        previous = along;
        // It moves along its normal only.
        EXPECT_LT(((inBase - profile.sim.plate.centreMm) - along * profile.sim.plate.normal).norm(), 1e-9);
    }
    EXPECT_NEAR(hi - lo, 8.0, 0.05);
    EXPECT_EQ(crossings, 5); // 1 Hz over 5.5 s
}

TEST(SimBench, SameSeedSameRunOtherSeedOtherNoise)
{
    auto a = makeBench(42), b = makeBench(42), c = makeBench(43);
    for (auto *bench : {a.get(), b.get(), c.get()}) {
        ASSERT_TRUE(bench->setSetpoints({25, 35, 30}));
        run(*bench, 1500ms);
    }
    EXPECT_EQ(a->trackerPose("Tip").positionMm, b->trackerPose("Tip").positionMm);
    EXPECT_EQ(a->telemetry().chambers[1].measuredKPa, b->telemetry().chambers[1].measuredKPa);
    EXPECT_NE(a->trackerPose("Tip").positionMm, c->trackerPose("Tip").positionMm);
}

TEST(SimBench, EmergencyStopHaltsThePumps)
{
    auto b = makeBench();
    ASSERT_TRUE(b->setSetpoints({50, 50, 50}));
    run(*b, 300ms); // still filling
    b->emergencyStop();
    run(*b, 310ms);
    EXPECT_EQ(b->telemetry().state, PumpState::Fault);
    EXPECT_EQ(b->faultEvent(), "ESTOP");
    const double volume = b->telemetry().chambers[0].volumeUl;
    run(*b, 2s);
    EXPECT_EQ(b->telemetry().chambers[0].volumeUl, volume);
}

namespace {

/// Pushes the tool tip `pastFarMm` beyond the plate's farthest point, the robot straight
/// (equal chambers) or bent (chamber 1 longer), and records the contact force over 3 beats.
struct ContactRun {
    double meanN = 0.0;
    double peakN = 0.0;
    double minGapFreeFraction = 0.0; ///< the fraction of samples with no contact
};

ContactRun pushIntoThePlate(const Eigen::Vector3d &pressuresKPa, std::uint64_t seed = 1)
{
    auto b = makeBench(seed);
    EXPECT_TRUE(b->setSetpoints(pressuresKPa));
    run(*b, 4s); // settle
    ContactRun out;
    int samples = 0, apart = 0;
    for (Timestamp t = b->now(); t < 7s; t += 1ms) {
        b->heartbeat();
        b->advanceTo(t + 1ms);
        const double f = b->contactForceN();
        out.meanN += f;
        out.peakN = std::max(out.peakN, f);
        apart += f == 0.0;
        ++samples;
    }
    out.meanN /= samples;
    out.minGapFreeFraction = double(apart) / samples;
    return out;
}

} // namespace

TEST(SimBench, ContactForceIsAResultOfPlateStiffnessAndTheSbasCompliance)
{
    // GIVEN the straight robot extended to touch the plate at its farthest point (z = 50 on
    // the default bench: centre 46 mm, 8 mm stroke)
    const BenchProfile profile = defaultProfile();
    auto probe = makeBench();
    const double guideMm = profile.geometry.toolGuideMm;
    const double farthestMm = profile.sim.plate.centreMm.z() + 0.5 * profile.sim.plate.strokeMm;
    const double lengthMm = farthestMm - guideMm;
    const double kPa = probe->plantBalloon().pressureKPa(0, lengthMm).value();
    // WHEN the plate beats against it
    const ContactRun straight = pushIntoThePlate({kPa, kPa, kPa});
    // THEN the force follows the plate's 8 mm stroke through the springs in series
    // (paper, straight: mean 0.63 N, peak 1.32 N)
    const double k = 1.0 / (1.0 / profile.sim.contact.sbaAxialStiffnessNPerMm
                            + 1.0 / profile.sim.contact.plateStiffnessNPerMm);
    EXPECT_NEAR(straight.peakN, k * 8.0, 0.15);
    EXPECT_NEAR(straight.meanN, k * 4.0, 0.15);
    EXPECT_GT(straight.meanN, 0.45);
    EXPECT_LT(straight.peakN, 1.6);

    // A bent robot is softer across its axis: less force for the same stroke (paper, 45°:
    // mean 0.44 N, peak 1.0 N).
    const ContactRun bent = pushIntoThePlate({kPa + 25.0, std::max(0.0, kPa - 12.0), std::max(0.0, kPa - 12.0)});
    EXPECT_GT(bent.peakN, 0.0);
    EXPECT_LT(bent.peakN, straight.peakN);
}

TEST(SimBench, ContactPushesTheTipBackAndTheTrackerSeesIt)
{
    const BenchProfile profile = defaultProfile();
    auto b = makeBench();
    const double kPa = b->plantBalloon().pressureKPa(0, 50.0 - profile.geometry.toolGuideMm).value();
    ASSERT_TRUE(b->setSetpoints({kPa, kPa, kPa}));
    run(*b, 4s);
    // The tip never goes through the plate: at most the plate's own indentation beyond it.
    for (Timestamp t = b->now(); t < 6s; t += 5ms) {
        b->heartbeat();
        b->advanceTo(t + 5ms);
        const Eigen::Isometry3d plate = b->truePlateToBase();
        const double gap = (b->trueToolTipBaseMm() - plate.translation()).dot(plate.linear().col(2));
        const double indentation = b->contactForceN() / profile.sim.contact.plateStiffnessNPerMm;
        EXPECT_NEAR(gap, -indentation, 1e-9);
        EXPECT_NEAR(b->contactPointPlateMm().z(), gap, 1e-9);
    }
}

TEST(SimBench, PerChamberPlantScalesAndATrueTrackerMountingTheLoopDoesNotKnow)
{
    BenchProfile profile = defaultProfile();
    profile.sim.plant.openEndCorrectionScale = {1.02, 1.05, 0.97};
    profile.sim.plant.deflatedLengthScale = {0.98, 1.01, 0.96};
    Eigen::Isometry3d truth = profile.trackerToBase;
    truth.translate(Eigen::Vector3d(3.0, -1.0, 0.5));
    truth.rotate(Eigen::AngleAxisd(2.0 * std::numbers::pi / 180.0, Eigen::Vector3d::UnitX()));
    profile.sim.trackerToBase = truth;
    profile.sim.tracker.noiseMm = 0.0;
    profile.sim.tracker.orientationNoiseDeg = 0.0;
    profile.sim.tracker.missingProbability = 0.0;
    auto b = makeBench(2, profile);
    for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(b->plantBalloon().params().openEndCorrection[i],
                    profile.balloon.openEndCorrection[i] * profile.sim.plant.openEndCorrectionScale[i], 1e-12);
        EXPECT_NEAR(b->plantBalloon().minLengthMm(i),
                    profile.balloon.deflatedLengthMm[i] * profile.sim.plant.deflatedLengthScale[i], 1e-12);
    }
    // Equal pressures bend a plant whose chambers differ.
    ASSERT_TRUE(b->setSetpoints({30, 30, 30}));
    run(*b, 3s);
    EXPECT_GT(std::hypot(b->trueToolTipBaseMm().x(), b->trueToolTipBaseMm().y()), 0.5);
    // The tracker reports the tip through the true mounting: read through the profile's
    // (the loop's belief), it is off by the mounting error.
    const ToolPose pose = b->trackerPose("Tip");
    ASSERT_TRUE(pose.valid());
    const Eigen::Vector3d truthTip = b->trueToolTipBaseMm();
    EXPECT_LT((truth * pose.positionMm - truthTip).norm(), 0.05); // the tip moves less than this in a frame at rest
    EXPECT_GT((profile.trackerToBase * pose.positionMm - truthTip).norm(), 2.5);
}
