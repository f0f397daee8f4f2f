// SPDX-License-Identifier: BSD-3-Clause
// The bench calibrations on the simulator: the runs (plans, holds, the tissue, E-stop and
// tracker outages) and the figures the issue asks for, on benches whose plant and tracker
// mounting are off in ways the profile does not know.
#include "app/calibration/benchcalibration.h"
#include "app/calibration/calibrationrun.h"
#include "app/runtime/controlengine.h"
#include "app/runtime/landmarkfile.h"
#include "app/commands/simcalibration.h"
#include "clirun.h"

#include "core/format.h"
#include "core/path/closedspline.h"
#include "core/model/workspace.h"
#include "devices/benchprofile.h"
#include "devices/deviceregistry.h"
#include "devices/sim/simbench.h"

#include <gtest/gtest.h>

#include <QCommandLineParser>
#include <QFile>
#include <QImage>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QTemporaryDir>
#include <QTextStream>
#include <QXmlStreamReader>

#include <csignal>
#include <cstdio>
#include <cstdlib>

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
    /// The time to the next tick: 1 ms, or what a busy machine gives (starved()).
    std::function<Timestamp()> period = [] { return Timestamp(1ms); };
    void tick()
    {
        now += period();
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
    CalibrationRun run([maxKPa](const SweptSurface &) { return actuatorSweepPlan(maxKPa, kBiasKPa); }, profile, HoldTiming::actuator());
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
    const double clearMm = profile.limits.minTissueClearanceMm + CalibrationRun::kPoseAllowanceMm;
    CalibrationRun run(
        [&](const SweptSurface &tissue) {
            return trackerPosePlan(count + count / 2, 60.0, kBiasKPa, profile, tissue, clearMm);
        },
        profile, HoldTiming::tracker(), std::size_t(count));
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
    // All together: from deflated, 1–4 kPa in the stiction band, up to 60 at most 3 kPa
    // apart, and down to deflated again.
    ASSERT_GT(plan.size(), 20u);
    for (int k = 0; k < 5; ++k)
        EXPECT_EQ(plan[k].pressuresKPa, Eigen::Vector3d::Constant(k));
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
    EXPECT_EQ(plan[together - 1].pressuresKPa(0), 0.0);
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

namespace {

/// What a busy machine gives the loop: ticks 1–3 ms apart, and 3 % of them after a stall
/// of 5–55 ms (another program had the core).
std::function<Timestamp()> starved(std::uint64_t seed)
{
    return [rng = std::mt19937_64(seed)]() mutable {
        std::uniform_real_distribution<double> u(0.0, 1.0);
        const double ms = u(rng) < 0.03 ? 5.0 + 50.0 * u(rng) : 1.0 + 2.0 * u(rng);
        return Timestamp(std::chrono::nanoseconds(std::int64_t(ms * 1e6)));
    };
}

ActuatorCalibration sweepAndFit(const devices::BenchProfile &bench, std::uint64_t seed, double maxKPa, bool starve)
{
    Rig rig(bench, seed);
    if (starve)
        rig.period = starved(seed);
    CalibrationRun run([maxKPa](const SweptSurface &) { return actuatorSweepPlan(maxKPa, kBiasKPa); }, bench,
                       HoldTiming::actuator());
    rig.run(run);
    EXPECT_TRUE(run.done()) << run.failure();
    auto c = calibrateActuator(bench, run.observations());
    EXPECT_TRUE(c.ok()) << (c ? "" : c.error());
    return c ? c.value() : ActuatorCalibration{};
}

} // namespace

TEST(Calibration, OnAStarvedLoopTheSweepMeetsItsFiguresAsOnAnIdleOne)
{
    // The bench's physics run on its own clock: a loop that ticks late sees fewer frames
    // and ticks, never a different bench (issue 31).
    for (std::uint64_t seed : {1u, 2u, 3u}) {
        const devices::BenchProfile bench = miscalibratedBench();
        const PlantTruth truth = plantOf(bench);
        const ActuatorCalibration c = sweepAndFit(bench, seed, 60.0, true);
        EXPECT_TRUE(c.undetermined.empty()) << c.undetermined;
        for (int i = 0; i < 3; ++i) {
            EXPECT_NEAR(c.fit.constants.openEndCorrection[i] / truth.c[i], 1.0, 0.01) << seed;
            EXPECT_NEAR(c.fit.constants.deflatedLengthMm[i], truth.l0[i], 0.1) << seed;
        }
    }
}

TEST(Calibration, ASweepTooLowToDetermineL0IsNotOfferedAndNoFalseMountingWarning)
{
    // A sweep to 20 kPa pins c but not ℓ0 (±0.3–0.5 mm), nor the mounting: said, not saved.
    for (std::uint64_t seed : {1u, 2u, 3u}) {
        const ActuatorCalibration c = sweepAndFit(defaultProfile(), seed, 20.0, seed == 2);
        EXPECT_NE(c.undetermined.find("ℓ0 to ±"), std::string::npos) << c.undetermined;
        EXPECT_EQ(c.undetermined.find("c to ±"), std::string::npos) << c.undetermined;
        EXPECT_NE(c.undetermined.find("sweep higher"), std::string::npos) << c.undetermined;
        EXPECT_FALSE(c.mountingLooksOff) << seed << ": " << c.mountingOffset.translationMm << " mm, "
                                         << c.mountingOffset.rotationDeg << " deg";
    }
    // The default sweep determines all three, and sees a mounting that is off.
    const ActuatorCalibration full = sweepAndFit(miscalibratedBench(), 1, 60.0, false);
    EXPECT_TRUE(full.undetermined.empty()) << full.undetermined;
    EXPECT_TRUE(full.mountingLooksOff);
}

TEST(Calibration, AHoldIsJudgedByItsFrames)
{
    std::mt19937_64 rng(5);
    std::normal_distribution<double> noise(0.0, 0.3);
    auto frames = [&](int n, const Eigen::Vector3d &driftMm, double sigmaScale) {
        std::vector<Eigen::Vector3d> tips;
        for (int k = 0; k < n; ++k)
            tips.push_back(driftMm * double(k) / double(n - 1)
                           + sigmaScale * Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
        return tips;
    };
    EXPECT_EQ(unsteadyHold(frames(21, Eigen::Vector3d::Zero(), 1.0)), "");
    EXPECT_EQ(unsteadyHold(frames(320, Eigen::Vector3d::Zero(), 1.0)), "");
    const std::string moving = unsteadyHold(frames(21, {0.0, 0.0, 2.0}, 1.0));
    EXPECT_NE(moving.find("the tip moved"), std::string::npos) << moving;
    const std::string creeping = unsteadyHold(frames(320, {0.0, 0.6, 0.0}, 1.0)); // 8 s vented, creeping
    EXPECT_NE(creeping.find("the tip moved"), std::string::npos) << creeping;
    const std::string noisy = unsteadyHold(frames(21, Eigen::Vector3d::Zero(), 10.0));
    EXPECT_NE(noisy.find("spread"), std::string::npos) << noisy;
}

TEST(Calibration, ARunWhoseHoldsWillNotSteadyEndsSayingWhy)
{
    devices::BenchProfile bench = defaultProfile();
    bench.sim.tracker.noiseMm = 2.5; // a tracker next to a motor
    Rig rig(bench, 1);
    CalibrationRun run([](const SweptSurface &) { return actuatorSweepPlan(20.0, kBiasKPa); }, bench,
                       HoldTiming::actuator());
    rig.run(run);
    ASSERT_TRUE(run.failed());
    EXPECT_NE(run.failure().find("would not hold steady: its"), std::string::npos) << run.failure();
    EXPECT_TRUE(run.observations().empty());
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
        // The mounting, fitted as a nuisance, is seen to be off (the run says to calibrate the
        // tracker): the tracker is mounted 3 mm and 2° from where the profile says.
        EXPECT_GT(calibrated.value().mountingOffset.translationMm, 1.0) << seed;
        EXPECT_TRUE(calibrated.value().mountingLooksOff) << seed;
        EXPECT_TRUE(calibrated.value().undetermined.empty()) << calibrated.value().undetermined;
        double worstC = 0.0, worstL0 = 0.0;
        for (int i = 0; i < 3; ++i) {
            worstC = std::max(worstC, std::abs(c.openEndCorrection[i] / truth.c[i] - 1.0) * 100.0);
            worstL0 = std::max(worstL0, std::abs(c.deflatedLengthMm[i] - truth.l0[i]));
        }
        RecordProperty("seed" + std::to_string(seed) + "Errors",
                       "c " + std::to_string(worstC) + " %, l0 " + std::to_string(worstL0) + " mm, d "
                           + std::to_string((c.chamberOffsetMm / truth.d - 1.0) * 100.0) + " %, bench "
                           + std::to_string(benchTimeS) + " s, holds " + std::to_string(holds.size()));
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
        // Poses the tissue leaves out are made up from the spares.
        ASSERT_EQ(observed.size(), 20u);
        const auto registration = registerTracker(bench.balloon, bench.geometry, bench.trackerToBase, observed);
        ASSERT_TRUE(registration.ok()) << registration.error();
        // At the workspace, where a tracked tip is off by it (the tracker's origin is far away).
        const PoseDifference left = poseDifference(registration.value().trackerToBase, *bench.sim.trackerToBase,
                                                   Eigen::Vector3d(0.0, 0.0, 32.0));
        EXPECT_LT(left.translationMm, 0.3) << seed;
        EXPECT_LT(left.rotationDeg, 0.3) << seed;
        RecordProperty("seed" + std::to_string(seed) + "MountingError",
                       std::to_string(left.translationMm) + " mm, " + std::to_string(left.rotationDeg) + " deg, FRE "
                           + std::to_string(registration.value().freMm) + ", TRE " + std::to_string(registration.value().treMm)
                           + ", bench " + std::to_string(benchTimeS) + " s");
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

namespace {

/// A bench no other test has: each chamber's plant and the tracker's mounting drawn from
/// `seed` — c ±8 %, ℓ0 ±5 %, d ±5 %, and a mounting off by 1–5 mm and 0.5–3° about any axis.
/// (The tracker is the profile's 40 Hz Aurora: at 20 Hz the same frames take twice as long,
/// and the actuator's sweep about 3 minutes.)
struct RandomBench {
    devices::BenchProfile bench;
    std::string text;
};

RandomBench randomBench(std::uint64_t seed)
{
    std::mt19937_64 rng(seed);
    const auto u = [&rng](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
    const auto direction = [&] {
        Eigen::Vector3d v;
        do
            v = {std::normal_distribution<double>()(rng), std::normal_distribution<double>()(rng),
                 std::normal_distribution<double>()(rng)};
        while (v.norm() < 1e-3);
        return v.normalized();
    };
    RandomBench out{defaultProfile(), {}};
    devices::SimParams &sim = out.bench.sim;
    for (int i = 0; i < 3; ++i) {
        sim.plant.openEndCorrectionScale[std::size_t(i)] = u(0.92, 1.08);
        sim.plant.deflatedLengthScale[std::size_t(i)] = u(0.95, 1.05);
    }
    sim.plant.chamberOffsetScale = u(0.95, 1.05);
    const double mm = u(1.0, 5.0), deg = u(0.5, 3.0);
    sim.trackerToBase = offBy(out.bench.trackerToBase, direction() * mm, direction(), deg);
    char text[320];
    std::snprintf(text, sizeof text,
                  "bench %llu: c x%.3f/%.3f/%.3f, l0 x%.3f/%.3f/%.3f, d x%.3f, mounting %.2f mm %.2f deg",
                  static_cast<unsigned long long>(seed), sim.plant.openEndCorrectionScale[0],
                  sim.plant.openEndCorrectionScale[1], sim.plant.openEndCorrectionScale[2],
                  sim.plant.deflatedLengthScale[0], sim.plant.deflatedLengthScale[1], sim.plant.deflatedLengthScale[2],
                  sim.plant.chamberOffsetScale, mm, deg);
    out.text = text;
    return out;
}

} // namespace

TEST(Calibration, BothCalibrationsMeetTheirFiguresOnBenchesDrawnAtRandom)
{
    // COILPILOT_BENCHES=60 for a longer sweep (README's figures).
    const int benches = std::getenv("COILPILOT_BENCHES") ? std::max(1, std::atoi(std::getenv("COILPILOT_BENCHES"))) : 8;
    for (int n = 1; n <= benches; ++n) {
        const RandomBench variant = randomBench(std::uint64_t(1000 + n));
        const devices::BenchProfile &bench = variant.bench;
        SCOPED_TRACE(variant.text);
        double actuatorS = 0.0, trackerS = 0.0;
        const auto actuator = calibrateActuator(bench, sweep(bench, std::uint64_t(n), 60.0, &actuatorS));
        ASSERT_TRUE(actuator.ok()) << actuator.error();
        const ActuatorConstants &c = actuator.value().fit.constants;
        const PlantTruth truth = plantOf(bench);
        double worstC = 0.0, worstL0 = 0.0;
        for (int i = 0; i < 3; ++i) {
            worstC = std::max(worstC, std::abs(c.openEndCorrection[i] / truth.c[i] - 1.0) * 100.0);
            worstL0 = std::max(worstL0, std::abs(c.deflatedLengthMm[i] - truth.l0[i]));
        }
        EXPECT_LT(worstC, 1.0);
        EXPECT_LT(worstL0, 0.1);
        EXPECT_LT(actuatorS, 120.0);

        // The tracker calibration on its own, with the actuator's model error still in the profile.
        const auto observed = poses(bench, std::uint64_t(n), 20, &trackerS);
        const auto tracker = registerTracker(bench.balloon, bench.geometry, bench.trackerToBase, observed);
        ASSERT_TRUE(tracker.ok()) << tracker.error();
        const PoseDifference left = poseDifference(tracker.value().trackerToBase, *bench.sim.trackerToBase,
                                                   Eigen::Vector3d(0.0, 0.0, 32.0));
        EXPECT_LT(left.translationMm, 0.3);
        EXPECT_LT(left.rotationDeg, 0.3);
        EXPECT_LT(trackerS, 120.0);
        char figures[200];
        std::snprintf(figures, sizeof figures, "c %.3f %%, l0 %.3f mm, d %.3f %%, mounting %.3f mm %.3f deg, bench %.0f + %.0f s",
                      worstC, worstL0, (c.chamberOffsetMm / truth.d - 1.0) * 100.0, left.translationMm, left.rotationDeg,
                      actuatorS, trackerS);
        RecordProperty("bench" + std::to_string(n), variant.text + ": " + figures);
        std::printf("%s\n  %s\n", variant.text.c_str(), figures);
    }
}

TEST(Calibration, TheStictionBandIsFittedPerChamberAndWrittenIntoTheProfile)
{
    // Benches whose films stick below 3–7 kPa, with exponents 1.5–3.5 and 0.5–2.5 mm of play
    // in the band (sim.plant): the sweep of all chambers together through the band gives each
    // chamber's band within ±15 % of the plant's pressure and ±0.4 of its exponent, as
    // issue 35's randomised benches give it to the model.
    for (std::uint64_t n = 1; n <= 4; ++n) {
        std::mt19937_64 rng(3500 + n);
        const auto u = [&rng](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
        devices::BenchProfile bench = defaultProfile();
        bench.sim.plant.stictionBelowKPa = u(3.0, 7.0);
        bench.sim.plant.stictionExponent = u(1.5, 3.5);
        bench.sim.plant.hysteresisMm = u(0.5, 2.5);
        for (int i = 0; i < 3; ++i)
            bench.sim.plant.openEndCorrectionScale[std::size_t(i)] = u(0.95, 1.05);
        SCOPED_TRACE(format("bench {}: band {} kPa, exponent {}, play {} mm", n, bench.sim.plant.stictionBelowKPa,
                            bench.sim.plant.stictionExponent, bench.sim.plant.hysteresisMm));
        const auto actuator = calibrateActuator(bench, sweep(bench, n));
        ASSERT_TRUE(actuator.ok()) << actuator.error();
        const StictionBandFit &band = actuator.value().band;
        EXPECT_GE(band.holds, 8);
        for (std::size_t i = 0; i < 3; ++i) {
            EXPECT_NEAR(band.belowKPa[i], bench.sim.plant.stictionBelowKPa, 0.15 * bench.sim.plant.stictionBelowKPa) << i;
            EXPECT_NEAR(band.exponent[i], bench.sim.plant.stictionExponent, 0.4) << i;
            EXPECT_GT(band.bandPlayMm[i], band.playMm[i]) << i;
            EXPECT_LT(band.rmsMm[i], 0.5 * band.rmsWithoutMm[i]) << i;
            EXPECT_EQ(actuator.value().balloon.stictionBelowKPa[i], band.belowKPa[i]);
        }
        std::printf("bench %llu: plant %.2f kPa ^%.2f play %.2f; fitted %.2f/%.2f/%.2f kPa ^%.2f/%.2f/%.2f play %.2f/%.2f/%.2f, rms %.3f (without %.3f) mm\n",
                    static_cast<unsigned long long>(n), bench.sim.plant.stictionBelowKPa, bench.sim.plant.stictionExponent,
                    bench.sim.plant.hysteresisMm, band.belowKPa[0], band.belowKPa[1], band.belowKPa[2], band.exponent[0],
                    band.exponent[1], band.exponent[2], band.bandPlayMm[0], band.bandPlayMm[1], band.bandPlayMm[2],
                    band.rmsMm[0], band.rmsWithoutMm[0]);
        // Written into the profile, which loads with the band in its model.
        const auto written = withActuatorCalibration(bench.sourceJson, actuator.value(), "calibrated.json");
        ASSERT_TRUE(written.ok()) << written.error();
        const auto loaded = devices::parseBenchProfile(written.value(), "calibrated.json");
        ASSERT_TRUE(loaded.ok()) << loaded.error();
        for (std::size_t i = 0; i < 3; ++i) {
            EXPECT_DOUBLE_EQ(loaded.value().balloon.stictionBelowKPa[i], band.belowKPa[i]);
            EXPECT_DOUBLE_EQ(loaded.value().balloon.stictionExponent[i], band.exponent[i]);
            EXPECT_DOUBLE_EQ(loaded.value().balloon.stictionPlayMm[i], band.bandPlayMm[i]);
        }
    }
}

TEST(Calibration, TheSweepIsPlannedAgainstThePlateWhereItIsRelativeToTheTip)
{
    // The tracker mounted off: the plate and the tip, as the loop sees them in {B}, are both
    // moved. Planned against the plate as seen, a sweep would stop at once when it looks
    // nearer, and run on into it when it looks farther, until the tracked tip stopped it.
    for (const double mmFarther : {-6.0, 6.0}) {
        devices::BenchProfile bench = defaultProfile();
        // Seen = believed · true⁻¹ · p: a true mounting moved by v shows every point moved by −v.
        bench.sim.trackerToBase = offBy(bench.trackerToBase, {0.0, 0.0, -mmFarther}, {0.0, 0.0, 1.0}, 0.0);
        Rig rig(bench, 21);
        const SweptSurface truth = defaultTissue(bench);
        double closest = 1e9;
        CalibrationRun run([](const SweptSurface &) { return actuatorSweepPlan(60.0, kBiasKPa); }, bench,
                           HoldTiming::actuator());
        rig.run(run, [&] { closest = std::min(closest, clearanceMm(truth, rig.sim->trueToolTipBaseMm())); });
        ASSERT_TRUE(run.done()) << run.failure();
        std::string notes;
        for (const std::string &n : run.notes())
            notes += n + "\n";
        EXPECT_NE(notes.find("mm from the model's at the start: the plan is cleared against the plate as placed relative to"), std::string::npos) << notes;
        // Only the sweep of all chambers together comes near the plate, as on a bench mounted
        // right; the tracked tip never had to stop a sweep; the true tip stayed clear. (A hold
        // at the stiction band's edge that crept is averaged again: a note, not of the plate.)
        EXPECT_EQ(std::count_if(run.notes().begin(), run.notes().end(),
                                [](const std::string &n) { return n.find("averaged again") == std::string::npos; }),
                  2)
            << notes;
        EXPECT_EQ(notes.find("tracked tip came within"), std::string::npos) << notes;
        EXPECT_GE(closest, bench.limits.minTissueClearanceMm) << mmFarther;
        EXPECT_GT(run.observations().size(), 110u) << notes;
    }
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
        return n.find("tracked tip") != std::string::npos;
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
    // The calibration's own effect, on the offset filter: the model's adaptation (on by
    // default) learns the miscalibrated constants while it traces, and reaches the first
    // goal as soon without the calibration (3.9 s, against 4.1 s with it).
    devices::BenchProfile bench = miscalibratedBench();
    bench.planner.adaptation.enabled = false;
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

namespace {

using clitest::runCoilpilot;

QString q(const char *text)
{
    return QString::fromUtf8(text);
}

QString writeProfile(const QTemporaryDir &dir, const QString &name, const std::function<void(QJsonObject &)> &edit)
{
    QFile in(QStringLiteral(COILPILOT_SOURCE_DIR "/resources/profiles/sim.json"));
    EXPECT_TRUE(in.open(QIODevice::ReadOnly));
    QJsonObject root = QJsonDocument::fromJson(in.readAll()).object();
    edit(root);
    const QString path = dir.filePath(name);
    QFile out(path);
    EXPECT_TRUE(out.open(QIODevice::WriteOnly));
    out.write(QJsonDocument(root).toJson());
    return path;
}

QJsonObject readJson(const QString &path)
{
    QFile f(path);
    EXPECT_TRUE(f.open(QIODevice::ReadOnly)) << path.toStdString();
    return QJsonDocument::fromJson(f.readAll()).object();
}

} // namespace

TEST(CalibrateCli, ActuatorWritesANewProfileAReportThePlotAndTheSession)
{
    QTemporaryDir dir;
    const auto run = runCoilpilot({q("calibrate"), q("actuator"), q("--plot"), dir.filePath(q("fig.svg")),
                                   q("--report"), dir.filePath(q("r.json")), q("--session"), dir.filePath(q("s.coilsession")),
                                   q("--out"), dir.filePath(q("new.json"))});
    ASSERT_EQ(run.exitCode, 0) << run.err.toStdString();
    EXPECT_TRUE(run.out.contains(QLatin1String("calibrate actuator: "))) << run.out.toStdString();
    // The default bench's tracker is mounted where its profile says: no warning that it is not.
    EXPECT_FALSE(run.err.contains(QLatin1String("mounting looks"))) << run.err.toStdString();
    // The new profile loads, with each chamber's constants; the input is untouched.
    const auto fitted = devices::loadBenchProfile(dir.filePath(q("new.json")));
    ASSERT_TRUE(fitted.ok()) << fitted.error();
    const auto truth = plantOf(defaultProfile());
    for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(fitted.value().balloon.openEndCorrection[i] / truth.c[i], 1.0, 0.01);
        EXPECT_NEAR(fitted.value().balloon.deflatedLengthMm[i], truth.l0[i], 0.1);
    }
    EXPECT_TRUE(readJson(dir.filePath(q("new.json"))).value(QLatin1String("balloon")).toObject().value(QLatin1String("openEndCorrection")).isArray());
    // The report: before and after per chamber, every hold.
    const QJsonObject report = readJson(dir.filePath(q("r.json")));
    EXPECT_EQ(report.value(QLatin1String("after")).toObject().value(QLatin1String("chambers")).toArray().size(), 3);
    EXPECT_GT(report.value(QLatin1String("holds")).toArray().size(), 60);
    EXPECT_LT(report.value(QLatin1String("after")).toObject().value(QLatin1String("chambers")).toArray()[0].toObject().value(QLatin1String("maxAboveMm")).toDouble(),
              report.value(QLatin1String("before")).toObject().value(QLatin1String("chambers")).toArray()[0].toObject().value(QLatin1String("maxAboveMm")).toDouble());
    // The figure is SVG that parses, with the three panels.
    QFile svg(dir.filePath(q("fig.svg")));
    ASSERT_TRUE(svg.open(QIODevice::ReadOnly));
    const QByteArray svgBytes = svg.readAll();
    QXmlStreamReader xml(svgBytes);
    int elements = 0;
    while (!xml.atEnd())
        if (xml.readNext() == QXmlStreamReader::StartElement)
            ++elements;
    EXPECT_FALSE(xml.hasError()) << xml.errorString().toStdString();
    EXPECT_GT(elements, 50);
    for (const char *panel : {"Chamber 1", "Chamber 2", "Chamber 3", "pressure (kPa)", "displacement (mm)"})
        EXPECT_TRUE(svgBytes.contains(panel)) << panel;
    // The session replays.
    const auto replay = runCoilpilot({q("replay"), dir.filePath(q("s.coilsession")), q("--report"), dir.filePath(q("replay.json"))});
    EXPECT_EQ(replay.exitCode, 0) << replay.err.toStdString();
}

TEST(CalibrateCli, ASweepThatCannotDetermineTheConstantsWritesNoProfile)
{
    QTemporaryDir dir;
    const auto run = runCoilpilot({q("calibrate"), q("actuator"), q("--max-kpa"), q("20"), q("--out"),
                                   dir.filePath(q("new.json"))});
    EXPECT_EQ(run.exitCode, 1) << run.err.toStdString();
    EXPECT_TRUE(run.err.contains(QStringLiteral("the holds determine ℓ0 to ±"))) << run.err.toStdString();
    EXPECT_TRUE(run.err.contains(QLatin1String("no profile written"))) << run.err.toStdString();
    EXPECT_FALSE(run.err.contains(QLatin1String("mounting looks"))) << run.err.toStdString();
    EXPECT_FALSE(QFile::exists(dir.filePath(q("new.json"))));
}

TEST(CalibrateCli, ThePlotIsAPngWhenAskedFor)
{
    QTemporaryDir dir;
    const auto run = runCoilpilot({q("calibrate"), q("actuator"), q("--plot"), dir.filePath(q("fig.png")), q("--out"), dir.filePath(q("new.json"))});
    ASSERT_EQ(run.exitCode, 0) << run.err.toStdString();
    const QImage image(dir.filePath(q("fig.png")));
    ASSERT_FALSE(image.isNull());
    EXPECT_GE(image.width(), 1200);
    // The model after the fit is drawn in vermilion (#D55E00) somewhere in each panel.
    int vermilion = 0;
    for (int y = 0; y < image.height(); ++y)
        for (int x = 0; x < image.width(); ++x)
            if (image.pixel(x, y) == qRgb(0xD5, 0x5E, 0x00))
                ++vermilion;
    EXPECT_GT(vermilion, 300);
}

TEST(CalibrateCli, TrackerWritesTheMounting)
{
    QTemporaryDir dir;
    // The tracker mounted 3 mm along the base's x from where the profile says.
    const Eigen::Isometry3d believed = defaultProfile().trackerToBase;
    const Eigen::Isometry3d truth = offBy(believed, {3.0, 0.0, 0.0}, {0.0, 0.0, 1.0}, 0.0);
    const QString profile = writeProfile(dir, q("bench.json"), [&](QJsonObject &root) {
        QJsonObject sim = root.value(QLatin1String("sim")).toObject();
        sim.insert(QLatin1String("trackerToBase"), devices::rigidTransformJson(truth));
        root.insert(QLatin1String("sim"), sim);
    });
    const auto run = runCoilpilot({q("calibrate"), q("tracker"), q("--profile"), profile, q("--report"), dir.filePath(q("r.json")),
                                   q("--out"), dir.filePath(q("new.json"))});
    ASSERT_EQ(run.exitCode, 0) << run.err.toStdString();
    const auto fitted = devices::loadBenchProfile(dir.filePath(q("new.json")));
    ASSERT_TRUE(fitted.ok()) << fitted.error();
    const PoseDifference left = poseDifference(fitted.value().trackerToBase, truth, Eigen::Vector3d(0.0, 0.0, 32.0));
    EXPECT_LT(left.translationMm, 0.3);
    EXPECT_LT(left.rotationDeg, 0.3);
    const QJsonObject report = readJson(dir.filePath(q("r.json")));
    EXPECT_EQ(report.value(QLatin1String("poses")).toArray().size(), 20);
    EXPECT_GT(report.value(QLatin1String("treMm")).toDouble(), 0.0);
    EXPECT_LT(report.value(QLatin1String("treMm")).toDouble(), 0.5);
    // The input profile is as it was.
    EXPECT_EQ(readJson(profile).value(QLatin1String("trackerToBase")), QJsonValue(devices::rigidTransformJson(believed)));
}

TEST(CalibrateCli, BadInputIsRefusedNamingItAndNothingIsWritten)
{
    QTemporaryDir dir;
    const QString shortArray = writeProfile(dir, q("short.json"), [](QJsonObject &root) {
        QJsonObject balloon = root.value(QLatin1String("balloon")).toObject();
        balloon.insert(QLatin1String("openEndCorrection"), QJsonArray{0.40, 0.41});
        root.insert(QLatin1String("balloon"), balloon);
    });
    const QString input = writeProfile(dir, q("input.json"), [](QJsonObject &) {});
    const QString out = dir.filePath(q("new.json"));
    const struct {
        QStringList arguments;
        QString message;
    } rows[] = {
        {{q("calibrate")}, q("actuator, tracker or torque")},
        {{q("calibrate"), q("wobble")}, q("'wobble'")},
        {{q("calibrate"), q("actuator"), q("--max-kpa"), q("120"), q("--out"), out}, q("--max-kpa 120 is above the ceiling, limits.maxPressureKPa 100 kPa")},
        {{q("calibrate"), q("actuator"), q("--max-kpa"), q("nan"), q("--out"), out}, q("--max-kpa 'nan' is not a pressure")},
        {{q("calibrate"), q("actuator"), q("--max-kpa"), q("sixty"), q("--out"), out}, q("--max-kpa 'sixty' is not a pressure")},
        {{q("calibrate"), q("actuator"), q("--max-kpa"), q("1e308"), q("--out"), out}, q("is above the ceiling")},
        {{q("calibrate"), q("actuator"), q("--max-kpa"), q("10"), q("--out"), out}, q("too little of the curve")},
        {{q("calibrate"), q("actuator")}, q("--out NEW.json is required")},
        {{q("calibrate"), q("actuator"), q("--profile"), input, q("--out"), input}, q("is the input profile")},
        {{q("calibrate"), q("actuator"), q("--profile"), input, q("--out"), dir.path() + q("/./input.json")}, q("is the input profile")},
        {{q("calibrate"), q("actuator"), q("--profile"), shortArray, q("--out"), out},
         q("balloon.openEndCorrection must be an array of 3 numbers, got an array of 2")},
        {{q("calibrate"), q("actuator"), q("--plot"), dir.filePath(q("fig.gif")), q("--out"), out}, q("a plot is .png or .svg")},
        {{q("calibrate"), q("actuator"), q("--out"), dir.filePath(q("missing/new.json"))}, q("cannot write")},
        {{q("calibrate"), q("tracker"), q("--poses"), q("5"), q("--out"), out}, q("--poses '5' is not a whole number from 6 to 200")},
        {{q("calibrate"), q("tracker"), q("--poses"), q("lots"), q("--out"), out}, q("--poses 'lots'")},
    };
    for (const auto &row : rows) {
        const auto run = runCoilpilot(row.arguments);
        EXPECT_EQ(run.exitCode, 2) << row.arguments.join(QLatin1Char(' ')).toStdString() << "\n" << run.err.toStdString();
        EXPECT_TRUE(run.err.contains(row.message)) << run.err.toStdString() << "\nwanted: " << row.message.toStdString();
        EXPECT_EQ(run.err.count(QLatin1Char('\n')), 1) << run.err.toStdString();
        EXPECT_FALSE(QFile::exists(out)) << row.arguments.join(QLatin1Char(' ')).toStdString();
    }
    EXPECT_EQ(readJson(input), readJson(writeProfile(dir, q("again.json"), [](QJsonObject &) {})));
}

TEST(CalibrateCli, CtrlCIsTheEStopAndTheSessionKeepsWhatWasDone)
{
    const auto profile = defaultProfile();
    QTemporaryDir dir;
    QCommandLineParser parser;
    const SimRunOptions options;
    parser.addOptions(options.all());
    ASSERT_TRUE(parser.parse({q("calibrate"), q("--session"), dir.filePath(q("s.coilsession"))}));
    auto input = readSimRun(parser, options, "calibrate actuator");
    ASSERT_TRUE(input.ok()) << input.error();
    QString errText;
    QTextStream err(&errText);
    bool raised = false;
    const auto run = runCalibrationOnSim(
        input.value(), parser, options, "calibrate actuator",
        actuatorCalibrationSetup(60.0), err,
        [&](const CalibrationRun &r) {
            if (!raised && r.holdIndex() == 12) {
                raised = true;
                std::raise(SIGINT); // the operator's Ctrl-C
            }
        });
    ASSERT_FALSE(run.ok());
    EXPECT_NE(run.error().find("stopped by the E-stop"), std::string::npos) << run.error();
    EXPECT_NE(run.error().find("hold 13 of"), std::string::npos) << run.error();
    EXPECT_NE(run.error().find("keeps what was done"), std::string::npos) << run.error();
    // The handler is gone with the run: Ctrl-C is Qt's default again.
    EXPECT_EQ(std::signal(SIGINT, SIG_DFL), SIG_DFL);
    const auto replay = runCoilpilot({q("replay"), dir.filePath(q("s.coilsession")), q("--report"), dir.filePath(q("replay.json"))});
    EXPECT_EQ(replay.exitCode, 0) << replay.err.toStdString();
}

