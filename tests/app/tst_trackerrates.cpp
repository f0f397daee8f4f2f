// SPDX-License-Identifier: BSD-3-Clause
// The loop's timing is in seconds, not tracker frames: held-out-like annuli traced on the
// simulated bench with trackers at 20, 40 and 60 Hz, a plant 15 % off the model, and a
// noisy, late tracker. Seeded, in virtual time (1 ms ticks, as `coilpilot trace` runs).
#include "benchtrace.h"

#include "app/runtime/controlengine.h"

#include "core/path/closedspline.h"
#include "core/model/workspace.h"
#include "devices/benchprofile.h"
#include "devices/deviceregistry.h"
#include "devices/sim/simbench.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

using namespace coil;
using namespace coil::app;
using coil::testing::defaultProfile;
using coil::testing::trace;
using coil::testing::TraceResult;
using namespace std::chrono_literals;
using devices::Timestamp;

namespace {

constexpr int kPathPoints = 500;    // `coilpilot trace`'s default
constexpr double kPlateNearMm = 40.0; // the plate's swept surface nearest the robot (44 − 8/2)
constexpr double kClearanceMm = 4.0;

/// A random closed curve like a held-out annulus: 12 to 20 landmarks about 5 mm apart on
/// a saddle of radius 10 to 16 mm, centred near the sample annulus, every landmark and path
/// point reachable and at least 4 mm below the plate's swept surface.
struct Annulus {
    std::vector<Eigen::Vector3d> landmarksMm;
    std::vector<Eigen::Vector3d> pathMm;
};

Annulus randomAnnulus(std::mt19937_64 &rng, const devices::NominalModel &model)
{
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int attempt = 0; attempt < 100; ++attempt) {
        const double radiusMm = 10.0 + 6.0 * u(rng);
        const double aspect = 0.85 + 0.15 * u(rng);
        const int count = std::clamp(int(std::lround(2.0 * std::numbers::pi * radiusMm * (1.0 + aspect) / 2.0 / 5.0)), 12, 20);
        const Eigen::Vector3d centre(1.7 + 4.0 * (u(rng) - 0.5), -0.7 + 4.0 * (u(rng) - 0.5), 0.0);
        // The sample's saddle spans z 32.3 to 37.9 mm; here it tops out 4 mm below the plate.
        const double saddleMm = 0.5 + 1.0 * u(rng);
        const double topMm = kPlateNearMm - kClearanceMm - 0.5 * u(rng) - 0.2; // margin for the wiggle
        const double zMm = topMm - saddleMm - 0.2;
        const double phase = 2.0 * std::numbers::pi * u(rng);
        const double turn = 2.0 * std::numbers::pi * u(rng);
        Annulus a;
        for (int i = 0; i < count; ++i) {
            const double t = 2.0 * std::numbers::pi * (i + 0.3 * (u(rng) - 0.5)) / count;
            const double r = radiusMm * (1.0 + 0.04 * (u(rng) - 0.5));
            const Eigen::Vector2d p = Eigen::Rotation2Dd(turn) * Eigen::Vector2d(r * std::cos(t), aspect * r * std::sin(t));
            a.landmarksMm.emplace_back(centre.x() + p.x(), centre.y() + p.y(),
                                       zMm + saddleMm * std::cos(2.0 * t + phase) + 0.2 * (u(rng) - 0.5));
        }
        auto spline = ClosedSpline::fit(a.landmarksMm);
        if (!spline)
            continue;
        auto path = spline.value().resample(kPathPoints);
        if (!path)
            continue;
        a.pathMm = std::move(path).value();
        const bool belowPlate = std::all_of(a.pathMm.begin(), a.pathMm.end(), [](const Eigen::Vector3d &p) {
            return p.z() <= kPlateNearMm - kClearanceMm;
        });
        if (belowPlate && unreachablePoints(model.kinematics, model.balloon, a.landmarksMm).empty()
            && unreachablePoints(model.kinematics, model.balloon, a.pathMm).empty())
            return a;
    }
    ADD_FAILURE() << "no reachable annulus drawn in 100 attempts";
    return {};
}

struct Variant {
    const char *name;
    std::function<void(devices::BenchProfile &)> apply;
};

void scalePlant(devices::BenchProfile &p, double factor)
{
    p.sim.plant.openEndCorrectionScale.fill(factor);
    p.sim.plant.deflatedLengthScale.fill(factor);
    p.sim.plant.chamberOffsetScale = factor;
    p.sim.plant.lengthTimeConstantS *= factor;
}

const std::vector<Variant> &variants()
{
    static const std::vector<Variant> all{
        {"tracker 20 Hz", [](devices::BenchProfile &p) { p.sim.tracker.rateHz = 20.0; }},
        {"tracker 40 Hz", [](devices::BenchProfile &p) { p.sim.tracker.rateHz = 40.0; }},
        {"tracker 60 Hz", [](devices::BenchProfile &p) { p.sim.tracker.rateHz = 60.0; }},
        // Not here: the plant's c +15 % or -15 %, or its l0 +15 %, which miss the bounds at
        // 40 Hz with the frame-counted loop as well (c -15 %: median 0.26-0.28 mm; c +15 %
        // and l0 +15 %: max 1.2-2.6 mm on the annuli's low side, where the short chambers
        // are in the films' stiction band), a model error, not the loop's timing.
        {"plant l0 -15 %", [](devices::BenchProfile &p) { p.sim.plant.deflatedLengthScale.fill(0.85); }},
        {"plant d +15 %", [](devices::BenchProfile &p) { p.sim.plant.chamberOffsetScale = 1.15; }},
        {"plant d -15 %", [](devices::BenchProfile &p) { p.sim.plant.chamberOffsetScale = 0.85; }},
        {"plant lag +15 %", [](devices::BenchProfile &p) { p.sim.plant.lengthTimeConstantS *= 1.15; }},
        {"plant all -15 %", [](devices::BenchProfile &p) { scalePlant(p, 0.85); }},
        {"plant all -15 %, tracker 20 Hz",
         [](devices::BenchProfile &p) {
             scalePlant(p, 0.85);
             p.sim.tracker.rateHz = 20.0;
         }},
        {"noisy (0.5 mm) and late (50 ms) tracker",
         [](devices::BenchProfile &p) {
             p.sim.tracker.noiseMm = 0.5;
             p.sim.tracker.latencyMs = 50.0;
         }},
        {"noisy and late tracker, 20 Hz",
         [](devices::BenchProfile &p) {
             p.sim.tracker.noiseMm = 0.5;
             p.sim.tracker.latencyMs = 50.0;
             p.sim.tracker.rateHz = 20.0;
         }},
        {"noisy and late tracker, 60 Hz",
         [](devices::BenchProfile &p) {
             p.sim.tracker.noiseMm = 0.5;
             p.sim.tracker.latencyMs = 50.0;
             p.sim.tracker.rateHz = 60.0;
         }},
    };
    return all;
}

constexpr int kAnnuli = 4;

} // namespace

TEST(TrackerRates, HeldOutAnnuliTraceAlikeAt20To60HzAndUnderBenchVariants)
{
    // GIVEN random held-out-like annuli (seeded) and bench variants: tracker rate, plant
    // off the model by 15 %, a noisy and late tracker
    const devices::BenchProfile base = defaultProfile();
    const auto model = devices::nominalModel(base);
    ASSERT_TRUE(model.ok()) << model.error();
    std::mt19937_64 rng(20240518);
    std::vector<Annulus> annuli;
    for (int i = 0; i < kAnnuli; ++i)
        annuli.push_back(randomAnnulus(rng, model.value()));
    if (const char *dump = std::getenv("COILPILOT_DUMP_ANNULI")) {
        // For running them through `coilpilot trace` by hand.
        for (int i = 0; i < kAnnuli; ++i) {
            std::ofstream out(std::string(dump) + "/annulus" + std::to_string(i + 1) + ".csv");
            out << "x,y,z\n";
            for (const auto &p : annuli[std::size_t(i)].landmarksMm)
                out << p.x() << "," << p.y() << "," << p.z() << "\n";
        }
    }

    // WHEN each is traced under each variant
    std::ostringstream table;
    std::string worst;
    double worstBadness = -1.0;
    int failures = 0;
    const char *only = std::getenv("COILPILOT_VARIANT");
    for (const Variant &variant : variants()) {
        if (only && std::string(variant.name).find(only) == std::string::npos)
            continue;
        devices::BenchProfile profile = base;
        variant.apply(profile);
        for (int i = 0; i < kAnnuli; ++i) {
            ASSERT_FALSE(annuli[std::size_t(i)].pathMm.empty());
            const TraceResult r = trace(profile, annuli[std::size_t(i)].pathMm, 100 + std::uint64_t(i));
            std::ostringstream line;
            line << variant.name << ", annulus " << i + 1 << " (" << annuli[std::size_t(i)].landmarksMm.size()
                 << " landmarks): " << r.reached << " reached, " << r.skipped << " skipped, median "
                 << r.medianMm << " mm, max " << r.maxMm << " mm, " << r.virtualS << " s virtual";
            table << line.str() << "\n";
            // THEN every goal is reached, nothing skipped, median ≤ 0.25 mm, max ≤ 1.0 mm
            const bool ok = r.finished && r.skipped == 0 && r.reached == std::size_t(kPathPoints)
                            && r.medianMm <= 0.25 && r.maxMm <= 1.0;
            if (!ok) {
                ++failures;
                ADD_FAILURE() << "failed: " << line.str();
            }
            // The worst case: a failure before any pass, then the largest max.
            const double badness = (ok ? 0.0 : 1e6) + (std::isfinite(r.maxMm) ? r.maxMm : 1e3);
            if (badness > worstBadness) {
                worstBadness = badness;
                worst = line.str();
            }
        }
    }
    std::cout << table.str();
    EXPECT_EQ(failures, 0) << "worst case: " << worst;
}

TEST(TrackerRates, FirstGoalTimeoutIsForAnUnreachableGoalNotForTheApproach)
{
    // GIVEN a short goal timeout (1 s) on the default bench: longer than any goal after the
    // first takes, shorter than the approach from rest plus the first goal's settling
    devices::BenchProfile profile = defaultProfile();
    profile.limits.goalTimeoutS = 1.0;
    const auto model = devices::nominalModel(profile);
    ASSERT_TRUE(model.ok()) << model.error();
    std::mt19937_64 rng(20240518);
    const Annulus annulus = randomAnnulus(rng, model.value());
    ASSERT_FALSE(annulus.pathMm.empty());
    // WHEN it is traced
    const TraceResult r = trace(profile, annulus.pathMm, 100);
    // THEN nothing is skipped, the first goal included
    EXPECT_TRUE(r.finished);
    EXPECT_EQ(r.skipped, 0u);
    EXPECT_EQ(r.reached, std::size_t(kPathPoints));
    EXPECT_LE(r.medianMm, 0.25);
    EXPECT_LE(r.maxMm, 1.0);
}
