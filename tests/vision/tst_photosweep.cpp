// SPDX-License-Identifier: BSD-3-Clause
// A sweep over seeded random plate photos (randomPlateScene): every kind of plate, light and
// camera tone curve the conventions name, measured without tuning. Re-render one scene with
//   COILPILOT_SWEEP_SEEDS=137 COILPILOT_SWEEP_WRITE=/tmp tst_vision --gtest_filter='PhotoSweep.*'
// (SEEDS: "N" or "FIRST-LAST"; WRITE: a directory for the photos, sweep-N.png).
#include "core/vision/platephoto.h"
#include "core/vision/syntheticplatephoto.h"

#include <opencv2/imgcodecs.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <atomic>
#include <map>
#include <optional>
#include <string>
#include <thread>

using namespace coil::vision;

namespace {

std::pair<std::uint64_t, std::uint64_t> sweepSeeds()
{
    const char *text = std::getenv("COILPILOT_SWEEP_SEEDS");
    if (!text || !*text)
        return {1, 200};
    const std::string s(text);
    const auto dash = s.find('-');
    const std::uint64_t first = std::stoull(s.substr(0, dash));
    return {first, dash == std::string::npos ? first : std::stoull(s.substr(dash + 1))};
}

// One scene rendered and measured.
struct SweepResult {
    RandomPlateScene scene;
    std::string renderError;
    std::optional<coil::Result<ImplantMeasurement>> measured;
};

SweepResult renderAndMeasure(std::uint64_t seed, const char *writeTo)
{
    SweepResult out{randomPlateScene(seed), {}, std::nullopt};
    const RandomPlateScene &r = out.scene;
    const auto photo = renderSyntheticPlatePhoto(r.scene);
    if (!photo.ok()) {
        out.renderError = photo.error();
        return out;
    }
    if (writeTo)
        cv::imwrite(std::string(writeTo) + "/sweep-" + std::to_string(seed) + ".png", photo.value().image);
    MeasureOptions options;
    options.markerSideMm = r.scene.markerSideMm;
    if (r.targetsFromPlan)
        options.planTargetsMm = r.scene.targetsMm;
    out.measured = measureImplants(photo.value().image, options);
    return out;
}

// The scenes are independent: rendered and measured on every core (the checks that follow
// run on the test's thread, in seed order).
std::vector<SweepResult> sweep(std::uint64_t first, std::uint64_t last, const char *writeTo)
{
    std::vector<SweepResult> results(last - first + 1);
    std::atomic<std::uint64_t> next{first};
    std::vector<std::thread> workers;
    const unsigned n = std::max(1u, std::thread::hardware_concurrency());
    for (unsigned w = 0; w < n; ++w) {
        workers.emplace_back([&] {
            for (std::uint64_t seed = next++; seed <= last; seed = next++)
                results[seed - first] = renderAndMeasure(seed, writeTo);
        });
    }
    for (auto &t : workers)
        t.join();
    return results;
}

double median(std::vector<double> v)
{
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : (v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]));
}

} // namespace

// GIVEN 200 random photos: pale, grey, dark and tissue plates; heads 20 levels above a pale
//       plate, steel rims, glare; dim exposure with sensor noise; JPEG of quality 80-100;
//       black and coloured ink; tilt, gradient, vignette, blur, marker sizes
// WHEN each is measured with the default options
// THEN every anchor is found, no false one, no target missed, and |measured - true error| is
//      at most 0.02 mm in the median and 0.1 mm at worst; a failure names the seed and its
//      parameters so that the scene can be rendered again.
TEST(PhotoSweep, RandomPlatesLightsAndCameras)
{
    const auto [first, last] = sweepSeeds();
    const char *writeTo = std::getenv("COILPILOT_SWEEP_WRITE");
    std::vector<double> deltas;
    int missedAnchors = 0, falseAnchors = 0, missedTargets = 0, failed = 0, uncertain = 0;
    double worstDelta = -1;
    std::string worstScene;
    std::map<std::string, std::vector<double>> byKind;
    for (const SweepResult &result : sweep(first, last, writeTo)) {
        const RandomPlateScene &r = result.scene;
        ASSERT_TRUE(result.renderError.empty()) << r.description << ": " << result.renderError;
        const auto &m = *result.measured;
        if (!m.ok()) {
            ++failed;
            ADD_FAILURE() << r.description << ": " << m.error();
            continue;
        }
        uncertain += m.value().uncertainCount;
        std::string problems;
        for (const auto &a : m.value().anchors) {
            const bool real = std::any_of(r.scene.anchorsMm.begin(), r.scene.anchorsMm.end(),
                                          [&](cv::Point2d t) { return cv::norm(t - a.centreMm) < 0.75; });
            if (!real) {
                ++falseAnchors;
                problems += "a false anchor; ";
            }
        }
        if (!r.targetsFromPlan) {
            for (const auto &t : r.scene.targetsMm) {
                const bool seen = std::any_of(m.value().targets.begin(), m.value().targets.end(),
                                              [&](const MeasuredPoint &p) { return cv::norm(p.centreMm - t) < 0.75; });
                if (!seen) {
                    ++missedTargets;
                    problems += "a missed target; ";
                }
            }
        }
        for (std::size_t i = 0; i < r.scene.anchorsMm.size(); ++i) {
            const cv::Point2d truth = r.scene.anchorsMm[i];
            const cv::Point2d target = r.scene.targetsMm[r.intendedTarget[i]];
            const auto e = std::find_if(m.value().errors.begin(), m.value().errors.end(), [&](const AnchorError &x) {
                return cv::norm(x.anchorMm - truth) < 0.75 && cv::norm(x.targetMm - target) < 0.75;
            });
            if (e == m.value().errors.end()) {
                ++missedAnchors;
                problems += "anchor " + std::to_string(i) + " missed or mispaired; ";
                continue;
            }
            const double delta = std::abs(e->errorMm - cv::norm(truth - target));
            deltas.push_back(delta);
            byKind[r.plateKind].push_back(delta);
            byKind[std::string(toneName(r.scene.tone)) + " tone"].push_back(delta);
            if (delta > worstDelta) {
                worstDelta = delta;
                worstScene = r.description;
            }
        }
        if (!problems.empty())
            ADD_FAILURE() << r.description << ": " << problems;
    }
    ASSERT_FALSE(deltas.empty());
    for (const auto &[kind, d] : byKind)
        std::printf("%-11s %3zu errors: median |delta| %.4f mm, worst %.4f mm\n", kind.c_str(), d.size(), median(d),
                    *std::max_element(d.begin(), d.end()));
    std::printf("seeds %llu-%llu: %zu errors, median |delta| %.4f mm, worst %.4f mm (%s); %d failed photos, "
                "%d missed anchors, %d false anchors, %d missed targets; %d anchors flagged uncertain\n",
                static_cast<unsigned long long>(first), static_cast<unsigned long long>(last), deltas.size(),
                median(deltas), worstDelta, worstScene.c_str(), failed, missedAnchors, falseAnchors, missedTargets, uncertain);
    EXPECT_EQ(failed + missedAnchors + falseAnchors + missedTargets, 0);
    EXPECT_LE(median(deltas), 0.02);
    EXPECT_LE(worstDelta, 0.1) << "worst scene: " << worstScene;
}
