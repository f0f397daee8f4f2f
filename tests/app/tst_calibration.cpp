// SPDX-License-Identifier: BSD-3-Clause
// The bench calibrations on the simulator: the runs (plans, holds, the tissue, E-stop and
// tracker outages) and the figures the issue asks for, on benches whose plant and tracker
// mounting are off in ways the profile does not know.
#include "app/benchcalibration.h"
#include "app/calibrationrun.h"
#include "app/controlengine.h"
#include "app/landmarkfile.h"

#include "core/closedspline.h"
#include "core/workspace.h"
#include "devices/benchprofile.h"
#include "devices/deviceregistry.h"
#include "devices/sim/simbench.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <numbers>
#include <random>

using namespace coil;
using namespace coil::app;
using namespace std::chrono_literals;
using devices::Timestamp;

namespace {

constexpr double kBiasKPa = 8.0;

devices::BenchProfile defaultProfile()
{
    auto profile = devices::loadBenchProfile(QStringLiteral(COILPILOT_SOURCE_DIR "/resources/profiles/sim.json"));
    EXPECT_TRUE(profile.ok()) << (profile ? "" : profile.error());
    return profile.value();
}

Eigen::Isometry3d offBy(const Eigen::Isometry3d &t, const Eigen::Vector3d &mm, const Eigen::Vector3d &axis, double deg)
{
    Eigen::Isometry3d out = t;
    out.pretranslate(mm);
    out.rotate(Eigen::AngleAxisd(deg * std::numbers::pi / 180.0, axis.normalized()));
    return out;
}

/// A bench its profile does not describe: each chamber's plant off in its own way, and the
/// tracker mounted 3 mm and 2° from where the profile says.
devices::BenchProfile miscalibratedBench()
{
    devices::BenchProfile p = defaultProfile();
    p.sim.plant.openEndCorrectionScale = {1.03, 1.06, 0.98};
    p.sim.plant.deflatedLengthScale = {0.97, 1.02, 0.99};
    p.sim.plant.chamberOffsetScale = 1.03;
    p.sim.trackerToBase = offBy(p.trackerToBase, {2.0, -2.0, 1.0}, {1.0, 2.0, 0.5}, 2.0);
    if (qEnvironmentVariableIsSet("XNOMOUNT")) p.sim.trackerToBase.reset();
    if (qEnvironmentVariableIsSet("XFARPLATE")) p.sim.plate.centreMm.z() = 90.0;
    return p;
}

struct PlantTruth {
    std::array<double, 3> c{}, l0{};
    double d = 0.0;
};

PlantTruth plantOf(const devices::BenchProfile &p)
{
    PlantTruth t;
    for (int i = 0; i < 3; ++i) {
        t.c[i] = p.balloon.openEndCorrection[i] * p.sim.plant.openEndCorrectionScale[i];
        t.l0[i] = p.balloon.deflatedLengthMm[i] * p.sim.plant.deflatedLengthScale[i];
    }
    t.d = p.geometry.chamberOffsetMm[0] * p.sim.plant.chamberOffsetScale;
    return t;
}

/// A bench, its engine and the virtual clock, ticked 1 ms at a time as the commands do.
struct Rig {
    devices::BenchProfile profile;
    devices::SimBench *sim = nullptr;
    std::unique_ptr<ControlEngine> engine;
    Timestamp now{};
    std::vector<LoopMessage> messages;

    Rig(devices::BenchProfile p, std::uint64_t seed)
        : profile(std::move(p))
    {
        auto bench = devices::DeviceRegistry::instance().create(profile, seed);
        EXPECT_TRUE(bench.ok()) << (bench ? "" : bench.error());
        sim = bench.value().sim.get();
        auto created = ControlEngine::create(
            std::move(bench).value(), profile, [this](const LoopMessage &m) { messages.push_back(m); },
            [](const LoopSample &) {});
        EXPECT_TRUE(created.ok()) << (created ? "" : created.error());
        engine = std::move(created).value();
        EXPECT_TRUE(engine->connect(now).ok());
    }
    void tick()
    {
        now += 1ms;
        engine->tick(now);
    }
    /// Runs `run` to its end; `during` is called after every tick.
    void run(CalibrationRun &run, const std::function<void()> &during = {})
    {
        while (!run.finished() && now < 1h) {
            tick();
            run.tick(*engine, now);
            if (during)
                during();
        }
    }
};

std::vector<BenchObservation> sweep(const devices::BenchProfile &profile, std::uint64_t seed, double maxKPa = 60.0,
                                    double *benchTimeS = nullptr)
{
    Rig rig(profile, seed);
    CalibrationRun run([maxKPa](const SweptSurface &) { return actuatorSweepPlan(maxKPa, kBiasKPa); }, profile);
    rig.run(run);
    EXPECT_TRUE(run.done()) << run.failure();
    if (benchTimeS)
        *benchTimeS = run.benchTimeS();
    return run.observations();
}

std::vector<BenchObservation> poses(const devices::BenchProfile &profile, std::uint64_t seed, int count = 20,
                                    double *benchTimeS = nullptr)
{
    Rig rig(profile, seed);
    const auto model = devices::nominalModel(profile).value();
    const double clearMm = profile.limits.minTissueClearanceMm + CalibrationRun::kModelAllowanceMm;
    CalibrationRun run(
        [&](const SweptSurface &tissue) { return trackerPosePlan(count, 60.0, kBiasKPa, seed, model, tissue, clearMm); },
        profile);
    rig.run(run);
    EXPECT_TRUE(run.done()) << run.failure();
    if (benchTimeS)
        *benchTimeS = run.benchTimeS();
    return run.observations();
}

devices::BenchProfile withCalibration(devices::BenchProfile p, const ActuatorConstants &c)
{
    applyActuatorConstants(c, p.balloon, p.geometry);
    return p;
}

/// The plate's swept volume as the loop would know it: the default plate's sinusoid.
SweptSurface defaultTissue(const devices::BenchProfile &p)
{
    std::vector<PlateObservation> observations;
    for (int k = 0; k < 80; ++k) {
        const double t = k * 0.025;
        const double z = p.sim.plate.centreMm.z()
                         - 0.5 * p.sim.plate.strokeMm * std::sin(2.0 * std::numbers::pi * t * p.sim.plate.beatsPerMinute / 60.0);
        observations.push_back({t, {0.0, 0.0, z}, {0.0, 0.0, -1.0}});
    }
    return sweptSurface(observations);
}

} // namespace

TEST(Calibration, TheActuatorSweepFollowsThePapersProtocol)
{
    const auto plan = actuatorSweepPlan(60.0, kBiasKPa);
    // All together: 1–4 kPa in the stiction band, up to 60 at most 3 kPa apart, and down.
    ASSERT_GT(plan.size(), 20u);
    for (int k = 0; k < 4; ++k)
        EXPECT_EQ(plan[k].pressuresKPa, Eigen::Vector3d::Constant(k + 1.0));
    double top = 0.0;
    std::size_t together = 0;
    for (std::size_t k = 0; k < plan.size() && plan[k].group == 0; ++k, ++together) {
        EXPECT_EQ(plan[k].pressuresKPa(0), plan[k].pressuresKPa(1));
        EXPECT_EQ(plan[k].pressuresKPa(1), plan[k].pressuresKPa(2));
        top = std::max(top, plan[k].pressuresKPa(0));
        if (k > 0 && plan[k - 1].pressuresKPa(0) >= 5.0 && plan[k].pressuresKPa(0) >= 5.0)
            EXPECT_LE(std::abs(plan[k].pressuresKPa(0) - plan[k - 1].pressuresKPa(0)), 3.0 + 1e-9);
    }
    EXPECT_DOUBLE_EQ(top, 60.0);
    EXPECT_EQ(plan[together - 1].pressuresKPa(0), 1.0);
    EXPECT_FALSE(plan[together - 1].rising);
    // Then each alone, the others at the bias, bias → 60 → bias.
    for (int chamber = 1; chamber <= 3; ++chamber) {
        double most = 0.0;
        for (const PlannedHold &h : plan) {
            if (h.group != chamber)
                continue;
            for (int i = 0; i < 3; ++i)
                if (i != chamber - 1)
                    EXPECT_EQ(h.pressuresKPa(i), kBiasKPa);
            EXPECT_GE(h.pressuresKPa(chamber - 1), kBiasKPa);
            most = std::max(most, h.pressuresKPa(chamber - 1));
        }
        EXPECT_DOUBLE_EQ(most, 60.0) << chamber;
    }
}

TEST(Calibration, HoldsTooCloseToTheTissueGoWithTheRestOfTheirWayUp)
{
    const auto profile = defaultProfile();
    const auto model = devices::nominalModel(profile).value();
    const SweptSurface tissue = defaultTissue(profile);
    ASSERT_TRUE(tissue.valid);
    const auto plan = actuatorSweepPlan(60.0, kBiasKPa);
    const double clearMm = 5.0;
    const ClearedPlan cleared = clearOfTissue(plan, model, tissue, clearMm);
    // On the default bench the plate stops the sweep of all chambers together near 20 kPa;
    // the single-chamber bends lean away from it and are kept whole.
    ASSERT_EQ(cleared.notes.size(), 1u);
    EXPECT_NE(cleared.notes[0].find("all chambers together"), std::string::npos) << cleared.notes[0];
    double highest = 0.0;
    bool sawFalling = false;
    for (const PlannedHold &h : cleared.holds) {
        const Eigen::Vector3d tip = model.kinematics.toolTip(model.balloon.lengthsMmClamped(h.pressuresKPa)).positionMm;
        EXPECT_GE(clearanceMm(tissue, tip), clearMm);
        if (h.group == 0) {
            highest = std::max(highest, h.pressuresKPa(0));
            sawFalling = sawFalling || !h.rising;
        }
    }
    EXPECT_GT(highest, 12.0);
    EXPECT_LT(highest, 30.0);
    EXPECT_TRUE(sawFalling);
    EXPECT_EQ(std::count_if(cleared.holds.begin(), cleared.holds.end(), [](const PlannedHold &h) { return h.group > 0; }),
              std::count_if(plan.begin(), plan.end(), [](const PlannedHold &h) { return h.group > 0; }));
    // Without a known tissue nothing is dropped.
    EXPECT_EQ(clearOfTissue(plan, model, SweptSurface{}, clearMm).holds.size(), plan.size());
}

TEST(Calibration, ActuatorCalibrationRecoversEachChambersConstantsDespiteAMountingError)
{
    for (std::uint64_t seed : {1u, 2u, 3u}) {
        const devices::BenchProfile bench = miscalibratedBench();
        double benchTimeS = 0.0;
        const auto holds = sweep(bench, seed, 60.0, &benchTimeS);
        EXPECT_LT(benchTimeS, 120.0);
        const auto calibrated = calibrateActuator(bench, holds);
        ASSERT_TRUE(calibrated.ok()) << calibrated.error();
        const ActuatorConstants &c = calibrated.value().fit.constants;
        const PlantTruth truth = plantOf(bench);
        for (int i = 0; i < 3; ++i) {
            EXPECT_NEAR(c.openEndCorrection[i] / truth.c[i], 1.0, 0.01) << "seed " << seed << " chamber " << i + 1;
            EXPECT_NEAR(c.deflatedLengthMm[i], truth.l0[i], 0.1) << "seed " << seed << " chamber " << i + 1;
        }
        EXPECT_NEAR(c.chamberOffsetMm / truth.d, 1.0, 0.02) << seed;
        const double before = worstOf(calibrated.value().beforeFigures, &ChamberErrorFigures::maxAboveMm);
        const double after = worstOf(calibrated.value().afterFigures, &ChamberErrorFigures::maxAboveMm);
        EXPECT_LT(after, before / 3.0) << "seed " << seed << ": " << before << " -> " << after;
        RecordProperty("seed" + std::to_string(seed) + "MaxErrorAbove5kPaMm",
                       std::to_string(before) + " -> " + std::to_string(after));
    }
}

TEST(Calibration, TrackerCalibrationFindsTheMountingDespiteModelError)
{
    for (std::uint64_t seed : {1u, 2u, 3u}) {
        const devices::BenchProfile bench = miscalibratedBench();
        double benchTimeS = 0.0;
        const auto observed = poses(bench, seed, 20, &benchTimeS);
        EXPECT_LT(benchTimeS, 120.0);
        ASSERT_EQ(observed.size(), 20u);
        const auto registration = registerTracker(bench.balloon, bench.geometry, bench.trackerToBase, observed);
        ASSERT_TRUE(registration.ok()) << registration.error();
        const PoseDifference left = poseDifference(registration.value().trackerToBase, *bench.sim.trackerToBase);
        EXPECT_LT(left.translationMm, 0.3) << seed;
        EXPECT_LT(left.rotationDeg, 0.3) << seed;
    }
}

TEST(Calibration, AfterCalibrationTheOpenLoopTipErrorDropsThreefold)
{
    const devices::BenchProfile bench = miscalibratedBench();
    const auto actuator = calibrateActuator(bench, sweep(bench, 7));
    ASSERT_TRUE(actuator.ok()) << actuator.error();
    devices::BenchProfile calibrated = withCalibration(bench, actuator.value().fit.constants);
    const auto tracker = registerTracker(calibrated.balloon, calibrated.geometry, calibrated.trackerToBase,
                                         poses(calibrated, 7));
    ASSERT_TRUE(tracker.ok()) << tracker.error();
    calibrated.trackerToBase = tracker.value().trackerToBase;

    // 20 poses, open loop: the model's tip at the measured pressures against the true tip.
    const auto nominal = devices::nominalModel(bench).value();
    const auto fitted = devices::nominalModel(calibrated).value();
    Rig rig(bench, 11);
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> kPa(kBiasKPa, 45.0);
    double before = 0.0, after = 0.0;
    for (int n = 0; n < 20; ++n) {
        const Eigen::Vector3d p(kPa(rng), kPa(rng), kPa(rng));
        ASSERT_TRUE(rig.engine->requestSetpoints(p).ok());
        for (int k = 0; k < 1500; ++k)
            rig.tick();
        const Eigen::Vector3d measured = rig.engine->sample().measuredKPa;
        const Eigen::Vector3d truth = rig.sim->trueToolTipBaseMm();
        before += (nominal.kinematics.toolTip(nominal.balloon.lengthsMmClamped(measured)).positionMm - truth).norm();
        after += (fitted.kinematics.toolTip(fitted.balloon.lengthsMmClamped(measured)).positionMm - truth).norm();
    }
    before /= 20.0;
    after /= 20.0;
    EXPECT_LT(after * 3.0, before) << before << " -> " << after;
    RecordProperty("openLoopMeanErrorMm", std::to_string(before) + " -> " + std::to_string(after));
}

TEST(Calibration, AnEStopEndsTheRunWithNothingKept)
{
    const auto profile = defaultProfile();
    Rig rig(profile, 3);
    CalibrationRun run([](const SweptSurface &) { return actuatorSweepPlan(60.0, kBiasKPa); }, profile);
    rig.run(run, [&] {
        if (run.holdIndex() == 10)
            rig.engine->requestEmergencyStop();
    });
    ASSERT_TRUE(run.failed());
    EXPECT_NE(run.failure().find("E-STOP"), std::string::npos) << run.failure();
    EXPECT_NE(run.failure().find("hold 11 of"), std::string::npos) << run.failure();
    EXPECT_EQ(rig.engine->mode(), LoopMode::EStop);
}

TEST(Calibration, ATrackerThatDropsOutEndsTheRun)
{
    const auto profile = defaultProfile();
    Rig rig(profile, 4);
    CalibrationRun run([](const SweptSurface &) { return actuatorSweepPlan(60.0, kBiasKPa); }, profile);
    rig.run(run, [&] {
        if (run.holdIndex() == 5)
            rig.sim->silenceTracker();
    });
    ASSERT_TRUE(run.failed());
    EXPECT_NE(run.failure().find("the tracker dropped out at hold 6"), std::string::npos) << run.failure();
}

TEST(Calibration, ATrackedTipNearTheTissueEndsThatSweepsWayUp)
{
    // A plant far longer than its model: the plan, cleared by the model, would run the tip
    // into the plate; the tracked tip stops the sweep first.
    devices::BenchProfile profile = defaultProfile();
    profile.sim.plant.openEndCorrectionScale.fill(1.35);
    Rig rig(profile, 5);
    double closest = 1e9;
    CalibrationRun run([](const SweptSurface &) { return actuatorSweepPlan(60.0, kBiasKPa); }, profile);
    rig.run(run, [&] {
        const LoopSample &s = rig.engine->sample();
        if (s.tissue.valid)
            closest = std::min(closest, clearanceMm(s.tissue, rig.sim->trueToolTipBaseMm()));
    });
    ASSERT_TRUE(run.done()) << run.failure();
    const auto stopped = std::find_if(run.notes().begin(), run.notes().end(), [](const std::string &n) {
        return n.find("the tracked tip came within") != std::string::npos;
    });
    ASSERT_NE(stopped, run.notes().end());
    EXPECT_GT(closest, 0.0); // never into the swept volume
}

namespace {

struct TraceOutcome {
    double firstGoalS = -1.0;    ///< from the start to the first goal reached
    double medianTrueErrorMm = 0.0;
    std::size_t reached = 0;
};

/// The sample annulus traced on `bench` with what `profile` believes of it.
TraceOutcome traceSample(const devices::BenchProfile &profile, std::uint64_t seed)
{
    auto path = fitLandmarkFile(QStringLiteral(COILPILOT_SOURCE_DIR "/resources/landmarks/sample-annulus.csv"), 500);
    EXPECT_TRUE(path.ok()) << (path ? "" : path.error());
    Rig rig(profile, seed);
    TraceOutcome out;
    std::vector<double> errors;
    double startS = 0.0;
    EXPECT_TRUE(rig.engine->setPath(path.value().pathMm, path.value().landmarksMm).ok());
    while ((!rig.engine->sample().tipValid || !rig.engine->tissue().valid) && rig.now < 4s)
        rig.tick();
    // With the mounting off, the plate is seen where it is not: the clearance check is the
    // loop's (and may refuse); here only the accuracy is compared, so contact is allowed.
    EXPECT_TRUE(rig.engine->startTrace(ContactPolicy::AllowContact).ok());
    startS = devices::seconds(rig.now);
    while (!rig.engine->traceFinished() && rig.now < 200s && rig.engine->mode() == LoopMode::Auto) {
        rig.tick();
        const LoopSample &s = rig.engine->sample();
        if (s.reachedGoal >= 0) {
            errors.push_back((rig.sim->trueToolTipBaseMm() - path.value().pathMm[std::size_t(s.reachedGoal)]).norm());
            if (out.firstGoalS < 0.0)
                out.firstGoalS = devices::seconds(rig.now) - startS;
        }
    }
    out.reached = rig.engine->goalsReached();
    std::sort(errors.begin(), errors.end());
    if (!errors.empty())
        out.medianTrueErrorMm = errors[errors.size() / 2];
    return out;
}

} // namespace

TEST(Calibration, AfterCalibrationATraceReachesItsFirstGoalSoonerAndTracesTrue)
{
    const devices::BenchProfile bench = miscalibratedBench();
    const auto actuator = calibrateActuator(bench, sweep(bench, 8));
    ASSERT_TRUE(actuator.ok()) << actuator.error();
    devices::BenchProfile calibrated = withCalibration(bench, actuator.value().fit.constants);
    const auto tracker = registerTracker(calibrated.balloon, calibrated.geometry, calibrated.trackerToBase,
                                         poses(calibrated, 8));
    ASSERT_TRUE(tracker.ok()) << tracker.error();
    calibrated.trackerToBase = tracker.value().trackerToBase;

    const TraceOutcome before = traceSample(bench, 9);
    const TraceOutcome after = traceSample(calibrated, 9);
    EXPECT_EQ(after.reached, 500u);
    EXPECT_LT(after.firstGoalS, before.firstGoalS);
    // The loop closes on the tracked tip: with the mounting 3 mm off, so is every goal.
    EXPECT_GT(before.medianTrueErrorMm, 2.0);
    EXPECT_LT(after.medianTrueErrorMm, 0.3);
    RecordProperty("firstGoalS", std::to_string(before.firstGoalS) + " -> " + std::to_string(after.firstGoalS));
    RecordProperty("medianTrueErrorMm",
                   std::to_string(before.medianTrueErrorMm) + " -> " + std::to_string(after.medianTrueErrorMm));
}

TEST(CalibrationExperiment, DISABLED_Variants)
{
    for (std::uint64_t seed : {1u, 2u}) {
        devices::BenchProfile bench = miscalibratedBench();
        const auto holds = sweep(bench, seed, 60.0);
        const PlantTruth truth = plantOf(bench);
        for (int variant = 0; variant < 4; ++variant) {
            BenchFitOptions o;
            o.fitMounting = variant & 1;
            o.fitPlay = variant & 2;
            const auto fit = fitBench(bench.balloon, bench.geometry, bench.trackerToBase, holds, o);
            if (!fit) { printf("seed %d variant %d: %s\n", int(seed), variant, fit.error().c_str()); continue; }
            const auto &c = fit.value().constants;
            printf("seed %d mount %d play %d: c %.4f %.4f %.4f  l0 %+.3f %+.3f %+.3f  d %.4f rms %.3f cond %.1f play %.3f\n", int(seed), variant & 1, (variant & 2) / 2,
                   c.openEndCorrection[0] / truth.c[0], c.openEndCorrection[1] / truth.c[1], c.openEndCorrection[2] / truth.c[2],
                   c.deflatedLengthMm[0] - truth.l0[0], c.deflatedLengthMm[1] - truth.l0[1], c.deflatedLengthMm[2] - truth.l0[2],
                   c.chamberOffsetMm / truth.d, fit.value().rmsMm, fit.value().conditionNumber, fit.value().playMm);
        }
    }
}
