// SPDX-License-Identifier: BSD-3-Clause
// Core hot paths (README, Performance). Built by the dev and release presets, not run by ctest:
//   build/release/tests/benchmarks/bench_core --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include "core/closedspline.h"
#include "core/dls.h"
#include "core/kinematics.h"
#include "core/landmarkcsv.h"
#include "core/planner.h"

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

void BM_PlannerStep(benchmark::State &state)
{
    const auto balloon = BalloonModel::create(BalloonParams{}).value();
    const auto kinematics = Kinematics::create(RobotGeometry{}).value();
    const auto planner = PathPlanner::create(balloon, kinematics, PlannerConfig{}).value();
    const auto path = ClosedSpline::fit(sampleAnnulus()).value().resample(500).value();
    std::mt19937_64 rng(3);
    std::normal_distribution<double> noise(0.0, 0.3);
    std::vector<Eigen::Vector3d> readings(1024);
    for (int i = 0; i < 1024; ++i)
        readings[i] = path[i % 500] + Eigen::Vector3d(2.0 + noise(rng), noise(rng), noise(rng));
    PlannerState plannerState;
    const Eigen::Vector3d pressures(35.0, 30.0, 28.0);
    std::size_t i = 0;
    for (auto _ : state) {
        plannerState.goalIndex = i % 500;
        auto step = planner.step({path, readings[i & 1023], pressures, plannerState, false, 0.025});
        benchmark::DoNotOptimize(step);
        ++i;
    }
}
BENCHMARK(BM_PlannerStep);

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

} // namespace

BENCHMARK_MAIN();
