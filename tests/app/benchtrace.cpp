// SPDX-License-Identifier: BSD-3-Clause
#include "benchtrace.h"

#include "app/runtime/controlengine.h"
#include "core/format.h"
#include "core/model/workspace.h"
#include "core/path/closedspline.h"
#include "devices/deviceregistry.h"
#include "devices/sim/simbench.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <sstream>

namespace coil::testing {

using namespace std::chrono_literals;
using devices::Timestamp;

devices::BenchProfile defaultProfile()
{
    auto profile = devices::loadBenchProfile(QStringLiteral(COILPILOT_SOURCE_DIR "/resources/profiles/sim.json"));
    if (!profile)
        throw std::runtime_error(profile.error());
    return profile.value();
}

std::string BenchDraw::describe() const
{
    std::ostringstream s;
    s.precision(3);
    s << "c x[" << openEndCorrectionScale[0] << ", " << openEndCorrectionScale[1] << ", "
      << openEndCorrectionScale[2] << "], l0 x[" << deflatedLengthScale[0] << ", " << deflatedLengthScale[1] << ", "
      << deflatedLengthScale[2] << "], d x" << chamberOffsetScale << ", band " << stictionBelowKPa << " kPa ^"
      << stictionExponent << ", play " << bandPlayMm << "/" << playMm << " mm, lag " << lagS * 1000.0
      << " ms, tracker " << rateHz << " Hz +" << latencyMs << " ms, noise " << noiseMm << " mm, drops "
      << dropProbability * 100.0 << " %, seed " << seed << "; model band [" << modelStictionBelowKPa[0] << ", "
      << modelStictionBelowKPa[1] << ", " << modelStictionBelowKPa[2] << "] kPa ^[" << modelStictionExponent[0]
      << ", " << modelStictionExponent[1] << ", " << modelStictionExponent[2] << "]";
    return s.str();
}

devices::BenchProfile BenchDraw::applyTo(devices::BenchProfile p) const
{
    devices::SimPlantParams &plant = p.sim.plant;
    plant.openEndCorrectionScale = openEndCorrectionScale;
    plant.deflatedLengthScale = deflatedLengthScale;
    plant.chamberOffsetScale = chamberOffsetScale;
    plant.stictionBelowKPa = stictionBelowKPa;
    plant.stictionExponent = stictionExponent;
    plant.hysteresisMm = bandPlayMm;
    plant.hysteresisAboveMm = playMm;
    plant.lengthTimeConstantS = lagS;
    p.planner.adaptation.enabled = adaptation;
    p.balloon.stictionBelowKPa = modelStictionBelowKPa;
    p.balloon.playMm = modelPlayMm;
    p.balloon.stictionPlayMm = modelStictionPlayMm;
    p.balloon.stictionExponent = modelStictionExponent;
    p.sim.tracker.rateHz = rateHz;
    p.sim.tracker.latencyMs = latencyMs;
    p.sim.tracker.noiseMm = noiseMm;
    p.sim.tracker.missingProbability = dropProbability;
    p.limits.trackerTimeoutMs = std::max(p.limits.trackerTimeoutMs, std::ceil(latencyMs + 2000.0 / rateHz + 25.0));
    return p;
}

BenchDraw profileBench(const devices::BenchProfile &p)
{
    BenchDraw b;
    b.openEndCorrectionScale = p.sim.plant.openEndCorrectionScale;
    b.deflatedLengthScale = p.sim.plant.deflatedLengthScale;
    b.chamberOffsetScale = p.sim.plant.chamberOffsetScale;
    b.stictionBelowKPa = p.sim.plant.stictionBelowKPa;
    b.stictionExponent = p.sim.plant.stictionExponent;
    b.bandPlayMm = p.sim.plant.hysteresisMm;
    b.playMm = p.sim.plant.hysteresisAboveMm;
    b.lagS = p.sim.plant.lengthTimeConstantS;
    b.rateHz = p.sim.tracker.rateHz;
    b.latencyMs = p.sim.tracker.latencyMs;
    b.noiseMm = p.sim.tracker.noiseMm;
    b.dropProbability = p.sim.tracker.missingProbability;
    b.modelStictionBelowKPa = p.balloon.stictionBelowKPa;
    b.modelStictionExponent = p.balloon.stictionExponent;
    b.modelPlayMm = p.balloon.playMm;
    b.modelStictionPlayMm = p.balloon.stictionPlayMm;
    b.adaptation = p.planner.adaptation.enabled;
    return b;
}

BenchDraw randomBench(std::mt19937_64 &rng)
{
    std::uniform_real_distribution<double> u(0.0, 1.0);
    auto in = [&](double lo, double hi) { return lo + (hi - lo) * u(rng); };
    BenchDraw b;
    for (int i = 0; i < 3; ++i) {
        b.openEndCorrectionScale[i] = in(0.75, 1.25);
        b.deflatedLengthScale[i] = in(0.85, 1.15);
    }
    b.chamberOffsetScale = in(0.85, 1.15);
    b.stictionBelowKPa = in(3.0, 10.0);
    b.stictionExponent = in(1.5, 3.5);
    b.bandPlayMm = in(0.5, 2.5);
    b.playMm = in(0.05, 0.3);
    b.lagS = in(0.015, 0.05);
    b.rateHz = in(20.0, 60.0);
    b.latencyMs = in(0.0, 75.0);
    b.noiseMm = in(0.05, 0.6);
    b.dropProbability = in(0.0, 0.1);
    b.seed = rng();
    for (int i = 0; i < 3; ++i) {
        b.modelStictionBelowKPa[i] = b.stictionBelowKPa * in(0.85, 1.15);
        b.modelStictionExponent[i] = std::max(1.0, b.stictionExponent + in(-0.4, 0.4));
        b.modelPlayMm[i] = b.playMm * in(0.7, 1.3);
        b.modelStictionPlayMm[i] = b.bandPlayMm * in(0.7, 1.3);
    }
    return b;
}

std::string Annulus::describe() const
{
    std::ostringstream s;
    s.precision(4);
    s << "landmarks x,y,z:";
    for (const Eigen::Vector3d &p : landmarksMm)
        s << " " << p.x() << "," << p.y() << "," << p.z();
    return s.str();
}

Annulus randomAnnulus(std::mt19937_64 &rng, const devices::BenchProfile &profile, const BenchDraw &plant,
                      double ceilingKPa, int pathPoints)
{
    std::uniform_real_distribution<double> u(0.0, 1.0);
    auto in = [&](double lo, double hi) { return lo + (hi - lo) * u(rng); };
    // The nominal model and the plant, each held below the ceiling.
    BalloonParams nominalBalloon = profile.balloon;
    nominalBalloon.maxPressureKPa = ceilingKPa;
    BalloonParams plantBalloon = nominalBalloon;
    RobotGeometry plantGeometry = profile.geometry;
    for (int i = 0; i < 3; ++i) {
        plantBalloon.openEndCorrection[i] *= plant.openEndCorrectionScale[i];
        plantBalloon.deflatedLengthMm[i] *= plant.deflatedLengthScale[i];
    }
    for (double &d : plantGeometry.chamberOffsetMm)
        d *= plant.chamberOffsetScale;
    const auto nominal = BalloonModel::create(nominalBalloon);
    const auto plantModel = BalloonModel::create(plantBalloon);
    const auto nominalKinematics = Kinematics::create(profile.geometry);
    const auto plantKinematics = Kinematics::create(plantGeometry);
    if (!nominal || !plantModel || !nominalKinematics || !plantKinematics)
        return {};
    for (int attempt = 0; attempt < 400; ++attempt) {
        const double radiusMm = in(8.0, 20.0);
        const double aspect = in(0.7, 1.0);
        const int count = std::clamp(int(std::lround(2.0 * std::numbers::pi * radiusMm / 4.5)), 10, 24);
        const Eigen::Vector3d centre(in(-6.0, 6.0), in(-6.0, 6.0), in(22.0, 50.0));
        const double saddleMm = in(0.0, 3.0); // half the height
        const double phase = in(0.0, 2.0 * std::numbers::pi);
        const double turn = in(0.0, 2.0 * std::numbers::pi);
        const Eigen::Matrix3d tilt =
            Eigen::AngleAxisd(in(0.0, 15.0) * std::numbers::pi / 180.0,
                              Eigen::Vector3d(std::cos(turn), std::sin(turn), 0.0))
                .toRotationMatrix();
        Annulus a;
        for (int i = 0; i < count; ++i) {
            const double t = 2.0 * std::numbers::pi * (i + 0.3 * (u(rng) - 0.5)) / count;
            const double r = radiusMm * (1.0 + 0.04 * (u(rng) - 0.5));
            const Eigen::Vector2d p =
                Eigen::Rotation2Dd(turn) * Eigen::Vector2d(r * std::cos(t), aspect * r * std::sin(t));
            const Eigen::Vector3d local(p.x(), p.y(), saddleMm * std::cos(2.0 * t + phase) + in(-0.1, 0.1));
            a.landmarksMm.push_back(centre + tilt * local);
        }
        auto spline = ClosedSpline::fit(a.landmarksMm);
        if (!spline)
            continue;
        auto path = spline.value().resample(std::size_t(pathPoints));
        if (!path)
            continue;
        a.pathMm = std::move(path).value();
        if (unreachablePoints(nominalKinematics.value(), nominal.value(), a.pathMm).empty()
            && unreachablePoints(plantKinematics.value(), plantModel.value(), a.pathMm).empty())
            return a;
    }
    return {};
}

void plateOutOfTheWay(devices::BenchProfile &profile)
{
    profile.sim.plate.centreMm = Eigen::Vector3d(0.0, 0.0, 120.0);
}

std::string TraceResult::describe() const
{
    std::ostringstream s;
    s.precision(3);
    if (refused)
        return "refused: " + refusal;
    s << reached << " reached, " << skipped << " skipped" << (finished ? "" : ", not finished") << ", median "
      << medianMm << " mm, p95 " << p95Mm << " mm, max " << maxMm << " mm, " << virtualS << " s, off the path "
      << maxOffPathMm << " mm at most, set points up to " << maxSetpointKPa << " kPa";
    return s.str();
}

TraceResult trace(const devices::BenchProfile &profile, const std::vector<Eigen::Vector3d> &path, std::uint64_t seed)
{
    TraceResult result;
    auto bench = devices::DeviceRegistry::instance().create(profile, seed);
    if (!bench) {
        result.refused = true;
        result.refusal = bench.error();
        return result;
    }
    devices::SimBench *sim = bench.value().sim.get();
    std::vector<double> errorsMm;
    auto engine = app::ControlEngine::create(
        std::move(bench).value(), profile,
        [&](const LoopMessage &m) {
            if (m.severity != Severity::Info)
                result.warnings.push_back(m.cause + ": " + m.text);
        },
        [&, ticks = 0](const app::LoopSample &s) mutable {
            if (s.reachedGoal >= 0)
                errorsMm.push_back((sim->trueToolTipBaseMm() - path[std::size_t(s.reachedGoal)]).norm());
            result.maxSetpointKPa = std::max(result.maxSetpointKPa, s.setpointKPa.maxCoeff());
            if (errorsMm.empty() || ++ticks % 10 != 0)
                return;
            const Eigen::Vector3d tip = sim->trueToolTipBaseMm();
            double nearest = std::numeric_limits<double>::infinity();
            for (const Eigen::Vector3d &p : path)
                nearest = std::min(nearest, (tip - p).squaredNorm());
            result.maxOffPathMm = std::max(result.maxOffPathMm, std::sqrt(nearest));
        });
    if (!engine) {
        result.refused = true;
        result.refusal = engine.error();
        return result;
    }
    app::ControlEngine &loop = *engine.value();
    Timestamp now{};
    if (const Status s = loop.connect(now); !s) {
        result.refused = true;
        result.refusal = s.error();
        return result;
    }
    if (const Status s = loop.setPath(path); !s) {
        result.refused = true;
        result.refusal = s.error();
        loop.shutdown();
        return result;
    }
    // The tracker's first frames, and the plate watched long enough for its swept volume.
    while ((!loop.sample().tipValid || !loop.tissue().valid) && now < 4s) {
        now += 1ms;
        loop.tick(now);
    }
    if (const Status s = loop.startTrace(); !s) {
        result.refused = true;
        result.refusal = s.error();
        loop.shutdown();
        return result;
    }
    const Timestamp start = now;
    const Timestamp limit = now + std::chrono::duration_cast<Timestamp>(std::chrono::duration<double>(
                                      profile.limits.goalTimeoutS * double(path.size() + 1) + 30.0));
    while (!loop.traceFinished() && now < limit && (loop.mode() == LoopMode::Auto || loop.awaitingTracker())) {
        now += 1ms;
        loop.tick(now);
    }
    result.reached = loop.goalsReached();
    result.skipped = loop.goalsSkipped();
    result.finished = loop.traceFinished();
    result.virtualS = devices::seconds(now - start);
    if (!errorsMm.empty()) {
        std::sort(errorsMm.begin(), errorsMm.end());
        result.medianMm = errorsMm[errorsMm.size() / 2];
        result.p95Mm = errorsMm[std::size_t(0.95 * double(errorsMm.size() - 1))];
        result.maxMm = errorsMm.back();
    }
    loop.shutdown();
    return result;
}

} // namespace coil::testing
