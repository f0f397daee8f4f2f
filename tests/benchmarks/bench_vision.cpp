// SPDX-License-Identifier: BSD-3-Clause
// Implant measurement on plate photos (resources/guide/performance.md). Not run by ctest:
//   build/release/tests/benchmarks/bench_vision --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include "core/vision/anchormatching.h"
#include "core/vision/platephoto.h"
#include "core/vision/syntheticplatephoto.h"
#include "vision/scenes.h"

#include <benchmark/benchmark.h>

#include <map>
#include <random>

using namespace coil::vision;

namespace {

// The paper's layout (three targets 12 mm from a centre, three anchors each, the dots found
// in the photo, one partly covered) from the accuracy test's scenes, photographed at the
// given size: tilt, blur, noise, uneven light and glare as that seed has them.
struct BenchScene {
    testing::TruthScene truth;
    cv::Mat photo;
};

const BenchScene &sceneOf(cv::Size size)
{
    static std::map<std::pair<int, int>, BenchScene> cache;
    BenchScene &scene = cache[{size.width, size.height}];
    if (scene.photo.empty()) {
        scene.truth = testing::makeTruthScene(6, size);
        // The blur scales with the resolution, as the same lens would give.
        scene.truth.scene.blurSigmaPx *= size.width / 1600.0;
        scene.photo = testing::renderTruthScene(scene.truth).image;
    }
    return scene;
}

void measure(benchmark::State &state, cv::Size size)
{
    const BenchScene &scene = sceneOf(size);
    const MeasureOptions options;
    for (auto _ : state) {
        auto m = measureImplants(scene.photo, options);
        if (!m || m.value().errors.size() != scene.truth.scene.anchorsMm.size()) {
            state.SkipWithError(m ? "not every anchor was measured" : m.error().c_str());
            break;
        }
        benchmark::DoNotOptimize(m.value().meanErrorMm);
    }
    state.counters["megapixels"] = size.area() / 1e6;
}

void BM_MeasureImplants12MP(benchmark::State &state)
{
    measure(state, {4000, 3000});
}
BENCHMARK(BM_MeasureImplants12MP)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_MeasureImplants2MP(benchmark::State &state)
{
    measure(state, {1600, 1200});
}
BENCHMARK(BM_MeasureImplants2MP)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_RenderSyntheticPhoto2MP(benchmark::State &state)
{
    const SyntheticPlateScene scene = sceneOf({1600, 1200}).truth.scene;
    for (auto _ : state) {
        auto photo = renderSyntheticPlatePhoto(scene);
        benchmark::DoNotOptimize(photo.ok());
    }
}
BENCHMARK(BM_RenderSyntheticPhoto2MP)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_OptimalAssignment(benchmark::State &state)
{
    const int n = static_cast<int>(state.range(0));
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<double> coordinate(0, 100);
    std::vector<cv::Point2d> anchors(n), targets(n);
    for (auto &p : anchors)
        p = {coordinate(rng), coordinate(rng)};
    for (auto &p : targets)
        p = {coordinate(rng), coordinate(rng)};
    for (auto _ : state)
        benchmark::DoNotOptimize(matchAnchorsToTargets(anchors, targets, MatchRule::OptimalAssignment, 1, 20.0));
}
BENCHMARK(BM_OptimalAssignment)->Arg(9)->Arg(50)->Unit(benchmark::kMicrosecond);

} // namespace

BENCHMARK_MAIN();
