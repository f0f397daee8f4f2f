// SPDX-License-Identifier: BSD-3-Clause
// Core hot paths (resources/guide/performance.md). Built by the dev and release presets, not run by ctest:
//   build/release/tests/benchmarks/bench_core --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include "core/model/benchfit.h"
#include "core/path/closedspline.h"
#include "core/model/dls.h"
#include "core/model/kinematics.h"
#include "core/path/landmarkcsv.h"
#include "core/model/planner.h"
#include "core/model/workspace.h"

#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

using namespace coil;

namespace {

std::vector<Eigen::Vector3d> randomLengths(int n)
{
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<double> length(12.0, 48.0);
    std::vector<Eigen::Vector3d> out(n);
    for (auto &l : out)
        l = {length(rng), length(rng), length(rng)};
    return out;
}

// The sample annulus (resources/landmarks/sample-annulus.csv), inline so the benchmark
// needs no file.
std::vector<Eigen::Vector3d> sampleAnnulus()
{
    const char *csv = "14.5455,-1.3327,37.5650\n13.1595,3.4243,37.9179\n9.7500,7.0504,37.3838\n"
                      "5.2352,9.1532,36.7906\n0.2411,9.5849,36.6446\n-4.5903,8.3021,37.0545\n"
                      "-8.6384,5.4169,37.7041\n-11.1798,1.1274,37.9071\n-11.1798,-3.7192,36.8769\n"
                      "-8.6384,-7.5552,34.9468\n-4.5903,-9.9268,33.1798\n0.2411,-10.9320,32.2836\n"
                      "5.2352,-10.5969,32.5926\n9.7500,-8.9173,33.9898\n13.1595,-5.8219,35.9526\n";
    return parseLandmarkCsv(csv).value();
}

void BM_ForwardKinematics(benchmark::State &state)
{
    const auto k = Kinematics::create(RobotGeometry{}).value();
    const auto configs = randomLengths(1024);
    std::size_t i = 0;
    for (auto _ : state) {
        benchmark::DoNotOptimize(k.toolTip(configs[i++ & 1023]));
    }
}
BENCHMARK(BM_ForwardKinematics);

void BM_KinematicsAndJacobian(benchmark::State &state)
{
    const auto k = Kinematics::create(RobotGeometry{}).value();
    const auto configs = randomLengths(1024);
    Eigen::Vector3d tip;
    Eigen::Matrix3d j;
    std::size_t i = 0;
    for (auto _ : state) {
        k.toolTipWithJacobian(configs[i++ & 1023], tip, j);
        benchmark::DoNotOptimize(tip);
        benchmark::DoNotOptimize(j);
    }
}
BENCHMARK(BM_KinematicsAndJacobian);

void BM_DlsStep(benchmark::State &state)
{
    const auto k = Kinematics::create(RobotGeometry{}).value();
    const auto configs = randomLengths(1024);
    std::vector<Eigen::Matrix3d> jacobians(1024);
    for (int i = 0; i < 1024; ++i) {
        Eigen::Vector3d tip;
        k.toolTipWithJacobian(configs[i], tip, jacobians[i]);
    }
    const Eigen::Vector3d e(0.2, -0.1, 0.05);
    const Eigen::Vector3d lo = Eigen::Vector3d::Constant(10.0), hi = Eigen::Vector3d::Constant(50.0);
    std::size_t i = 0;
    for (auto _ : state) {
        const std::size_t n = i++ & 1023;
        benchmark::DoNotOptimize(dampedLeastSquaresStep(jacobians[n], e, configs[n], lo, hi, DlsConfig{}));
    }
}
BENCHMARK(BM_DlsStep);

/// One step of Algorithm 1; range(0) 1: with the model's adaptation (a 9-parameter
/// Kalman update per reading), 0: the offset filter.
void BM_PlannerStep(benchmark::State &state)
{
    const auto balloon = BalloonModel::create(BalloonParams{}).value();
    const auto kinematics = Kinematics::create(RobotGeometry{}).value();
    PlannerConfig config;
    config.adaptation.enabled = state.range(0) != 0;
    const auto planner = PathPlanner::create(balloon, kinematics, config).value();
    const auto path = ClosedSpline::fit(sampleAnnulus()).value().resample(500).value();
    std::mt19937_64 rng(3);
    std::normal_distribution<double> noise(0.0, 0.3);
    std::vector<Eigen::Vector3d> readings(1024);
    for (int i = 0; i < 1024; ++i)
        readings[i] = path[i % 500] + Eigen::Vector3d(2.0 + noise(rng), noise(rng), noise(rng));
    PlannerState plannerState = planner.initialState();
    const Eigen::Vector3d pressures(35.0, 30.0, 28.0);
    std::size_t i = 0;
    for (auto _ : state) {
        plannerState.goalIndex = i % 500;
        PlannerInput input{path, readings[i & 1023], pressures, plannerState, false, 0.025};
        // As the engine steps: the reading 25 ms old, and with the adaptation the pressures
        // measured at its capture.
        input.readingAgeS = 0.025;
        if (config.adaptation.enabled)
            input.capturePressuresKPa = pressures + Eigen::Vector3d(0.1, -0.1, 0.05);
        auto step = planner.step(input);
        benchmark::DoNotOptimize(step);
        if (step)
            plannerState.model = step.value().state.model; // the estimate carries on, as in the loop
        ++i;
    }
}
BENCHMARK(BM_PlannerStep)->Arg(0)->Arg(1);

/// The loop's check of a skipped goal against the adapted model's reach (ControlEngine,
/// "goal-beyond-model"): the goal and the 20 after it, each solved from the one before, as
/// it runs within one 1 ms tick. range(0) 1: goals the model reaches, 0: the path widened 3 times, beyond it.
void BM_AdaptedReachCheck(benchmark::State &state)
{
    const auto balloon = BalloonModel::create(BalloonParams{}).value();
    const auto kinematics = Kinematics::create(RobotGeometry{}).value();
    const AdaptedModel model(balloon, kinematics, AdaptationConfig{});
    const ModelEstimate estimate(AdaptationConfig{});
    auto path = ClosedSpline::fit(sampleAnnulus()).value().resample(500).value();
    if (state.range(0) == 0) {
        for (auto &p : path)
            p.head<2>() *= 3.0;
    }
    const Eigen::Vector3d lo = model.minLengthsMm(estimate), hi = model.maxLengthsMm(estimate);
    std::size_t i = 0, beyond = 0;
    for (auto _ : state) {
        const std::size_t first = (i++ * 37) % 479;
        const auto out = unreachablePoints(kinematics, lo, hi, std::span(path).subspan(first, 21), 0.25);
        beyond += out.size();
        benchmark::DoNotOptimize(out);
    }
    state.counters["beyond"] = double(beyond) / double(state.iterations());
}
BENCHMARK(BM_AdaptedReachCheck)->Arg(1)->Arg(0)->Unit(benchmark::kMicrosecond);

void BM_FitAndResample(benchmark::State &state)
{
    const auto landmarks = sampleAnnulus();
    for (auto _ : state) {
        auto path = ClosedSpline::fit(landmarks).value().resample(int(state.range(0)));
        benchmark::DoNotOptimize(path);
    }
}
BENCHMARK(BM_FitAndResample)->Arg(500);

// The near-cusp case of the spline tests (tests/data/spline/cusp16.csv): the sample annulus
// with a 16th landmark a tenth of the way from the 8th to the next, where the adaptive arc
// length halves its intervals down towards |S'| ≈ 0.007.
void BM_FitAndResampleNearCusp(benchmark::State &state)
{
    auto landmarks = sampleAnnulus();
    landmarks.insert(landmarks.begin() + 8, landmarks[7] + 0.1 * (landmarks[8] - landmarks[7]));
    for (auto _ : state) {
        auto path = ClosedSpline::fit(landmarks).value().resample(int(state.range(0)));
        benchmark::DoNotOptimize(path);
    }
}
BENCHMARK(BM_FitAndResampleNearCusp)->Arg(500);

// A bench calibration's holds, from a plant whose constants are off nominal (per chamber) and
// a tracker mounted 3 mm and 2° from where the profile says, with 0.3 mm tracker noise over
// 40 frames (tests/core/tst_benchfit.cpp has the full plant, play and stiction included).
struct BenchData {
    Eigen::Isometry3d believed = Eigen::Isometry3d::Identity();
    std::vector<BenchObservation> sweep, poses;
};

BenchData benchData()
{
    BalloonParams plant;
    plant.openEndCorrection = {0.41 * 1.04, 0.41 * 1.07, 0.41 * 1.01};
    plant.deflatedLengthMm = {9.7, 9.5, 10.2};
    RobotGeometry geometry;
    geometry.chamberOffsetMm = {6.18, 6.18, 6.18};
    const BalloonModel balloon = BalloonModel::create(plant).value();
    const Kinematics kinematics = Kinematics::create(geometry).value();
    BenchData d;
    d.believed.linear() = Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitX()).toRotationMatrix();
    d.believed.translation() = Eigen::Vector3d(0.0, 0.0, 200.0);
    Eigen::Isometry3d error = Eigen::Isometry3d::Identity();
    error.linear() = Eigen::AngleAxisd(2.0 * std::numbers::pi / 180.0, Eigen::Vector3d(0.3, -0.8, 0.5).normalized())
                         .toRotationMatrix();
    error.translation() = Eigen::Vector3d(1.8, 1.4, -1.9);
    const Eigen::Isometry3d baseToTracker = (error * d.believed).inverse();
    std::mt19937_64 rng(3);
    std::normal_distribution<double> noise(0.0, 0.3 / std::sqrt(40.0));
    auto hold = [&](const Eigen::Vector3d &p, int group) {
        BenchObservation o;
        o.pressuresKPa = p;
        o.tipTrackerMm = baseToTracker * kinematics.toolTip(balloon.lengthsMmClamped(p)).positionMm
                         + Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
        o.frames = 40;
        o.group = group;
        return o;
    };
    for (int pass = 0; pass < 2; ++pass) // 150 holds: together and each chamber alone, up and down, twice
        for (int g = 0; g < 4; ++g)
            for (int j = 0; j < 19; ++j) {
                const double p = 8.0 + 52.0 * (j < 10 ? j : 18 - j) / 9.0;
                Eigen::Vector3d pressures = Eigen::Vector3d::Constant(g == 0 ? p : 8.0);
                if (g > 0)
                    pressures(g - 1) = p;
                if (d.sweep.size() < 150)
                    d.sweep.push_back(hold(pressures, g));
            }
    for (const Eigen::Vector3d &p : trackerPosePressures(BalloonParams{}, RobotGeometry{}, 20, 9.0, 60.0, 38.0))
        d.poses.push_back(hold(p, int(d.poses.size())));
    return d;
}

void BM_FitBench(benchmark::State &state)
{
    const BenchData d = benchData();
    int iterations = 0;
    for (auto _ : state) {
        auto fit = fitBench(BalloonParams{}, RobotGeometry{}, d.believed, d.sweep);
        iterations = fit.value().iterations;
        benchmark::DoNotOptimize(fit);
    }
    state.counters["holds"] = double(d.sweep.size());
    state.counters["iterations"] = iterations;
}
BENCHMARK(BM_FitBench)->Unit(benchmark::kMillisecond);

void BM_RegisterTrackerWithLeaveOneOut(benchmark::State &state)
{
    const BenchData d = benchData();
    for (auto _ : state)
        benchmark::DoNotOptimize(registerTracker(BalloonParams{}, RobotGeometry{}, d.believed, d.poses));
    state.counters["poses"] = double(d.poses.size());
}
BENCHMARK(BM_RegisterTrackerWithLeaveOneOut)->Unit(benchmark::kMillisecond);

} // namespace

BENCHMARK_MAIN();
