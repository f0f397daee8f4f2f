// SPDX-License-Identifier: BSD-3-Clause
// A sweep over seeded random plate photos (randomPlateScene): every kind of plate, light and
// camera tone curve the conventions name, measured without tuning. Re-render one scene with
//   COILPILOT_SWEEP_SEEDS=137 COILPILOT_SWEEP_WRITE=/tmp tst_vision --gtest_filter='PhotoSweep.*'
// (SEEDS: "N" or "FIRST-LAST"; WRITE: a directory for the photos, sweep-N.png).
#include "core/vision/platephoto.h"
#include "core/vision/syntheticplatephoto.h"
#include "tests/support/seedrange.h"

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
    return coil::testing::seedRange("COILPILOT_SWEEP_SEEDS", 1, 200);
}

// One scene rendered and measured: with the dots it shows (when its targets are dots in the
// photo) and with the targets from the plan.
struct SweepResult {
    RandomPlateScene scene;
    std::string renderError;
    std::optional<coil::Result<ImplantMeasurement>> withDots, withPlan;
};

// A quarter of the scenes at 2 MP (1920 x 1080), the others at 1.2 MP.
cv::Size sweepImageSize(std::uint64_t seed)
{
    return seed % 4 == 0 ? cv::Size(1920, 1080) : cv::Size(1280, 960);
}

SweepResult renderAndMeasure(std::uint64_t seed, const char *writeTo)
{
    SweepResult out{randomPlateScene(seed, sweepImageSize(seed)), {}, std::nullopt, std::nullopt};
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
    if (!r.targetsFromPlan)
        out.withDots = measureImplants(photo.value().image, options);
    options.planTargetsMm = r.scene.targetsMm;
    out.withPlan = measureImplants(photo.value().image, options);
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

// An uncorrected wide lens (k1 -0.05 to -0.15) moves the marks by up to millimetres from
// where the marker's frame puts them: such photos must be refused or their figures flagged,
// never reported as certain.
bool strongLens(const RandomPlateScene &r)
{
    return std::abs(lensK1(r.scene)) >= 0.05;
}

// What the sweep found in one mode (targets from the photo's dots, or from the plan).
struct ModeScore {
    std::vector<double> deltas;
    std::map<std::string, std::vector<double>> byKind;
    int scenes = 0, failed = 0, missedAnchors = 0, falseAnchors = 0, missedTargets = 0, falseTargets = 0;
    int uncertain = 0, certainButWrong = 0, lensSaid = 0, lensScenes = 0, lensFalseAlarms = 0;
    double worstDelta = -1, worstUncertainDelta = 0;
    std::string worstScene;
};

bool mentionsLens(const ImplantMeasurement &m)
{
    return std::any_of(m.warnings.begin(), m.warnings.end(),
                       [](const std::string &w) { return w.find("lens") != std::string::npos; });
}

void scoreScene(const RandomPlateScene &r, const coil::Result<ImplantMeasurement> &m, bool fromPlan, ModeScore &score)
{
    ++score.scenes;
    const bool lens = strongLens(r);
    score.lensScenes += lens;
    if (!m.ok()) {
        if (lens && m.error().find("lens") != std::string::npos) {
            ++score.lensSaid;
            return;
        }
        ++score.failed;
        ADD_FAILURE() << r.description << (fromPlan ? " (plan)" : " (dots)") << ": " << m.error();
        return;
    }
    const ImplantMeasurement &measured = m.value();
    if (lens && mentionsLens(measured))
        ++score.lensSaid;
    if (lensK1(r.scene) == 0 && mentionsLens(measured)) {
        ++score.lensFalseAlarms;
        ADD_FAILURE() << r.description << ": a lens warning on a photo without a bending lens";
    }
    score.uncertain += measured.uncertainCount;
    std::string problems;
    // Whatever the lens: no anchor reported certain whose error is off by more than 0.1 mm.
    for (std::size_t i = 0; i < r.scene.anchorsMm.size(); ++i) {
        const cv::Point2d truth = r.scene.anchorsMm[i];
        for (const AnchorError &e : measured.errors) {
            if (e.uncertain || cv::norm(e.anchorMm - truth) > 0.75 + (lens ? 4.0 : 0.0))
                continue;
            const auto target = std::min_element(r.scene.targetsMm.begin(), r.scene.targetsMm.end(),
                                                 [&](cv::Point2d a, cv::Point2d b) {
                                                     return cv::norm(a - e.targetMm) < cv::norm(b - e.targetMm);
                                                 });
            const bool right = cv::norm(*target - e.targetMm) < 0.75 + (lens ? 4.0 : 0.0)
                               && std::abs(e.errorMm - cv::norm(truth - *target)) <= 0.1;
            if (!right && cv::norm(e.anchorMm - truth) < 1.5) {
                ++score.certainButWrong;
                problems += "anchor " + std::to_string(i) + " reported certain and off by more than 0.1 mm; ";
            }
        }
    }
    if (lens) {
        if (!problems.empty())
            ADD_FAILURE() << r.description << (fromPlan ? " (plan)" : " (dots)") << ": " << problems;
        return; // its figures are flagged or refused, not scored
    }
    for (const auto &a : measured.anchors) {
        const bool real = std::any_of(r.scene.anchorsMm.begin(), r.scene.anchorsMm.end(),
                                      [&](cv::Point2d t) { return cv::norm(t - a.centreMm) < 0.75; });
        if (!real) {
            ++score.falseAnchors;
            problems += "a false anchor; ";
        }
    }
    if (!fromPlan) {
        for (const auto &t : r.scene.targetsMm) {
            const bool seen = std::any_of(measured.targets.begin(), measured.targets.end(),
                                          [&](const MeasuredPoint &p) { return cv::norm(p.centreMm - t) < 0.75; });
            if (!seen) {
                ++score.missedTargets;
                problems += "a missed target; ";
            }
        }
        for (const auto &p : measured.targets) {
            const bool real = std::any_of(r.scene.targetsMm.begin(), r.scene.targetsMm.end(),
                                          [&](cv::Point2d t) { return cv::norm(p.centreMm - t) < 0.75; });
            if (!real) {
                ++score.falseTargets;
                problems += "a false target (a speck?); ";
            }
        }
    }
    for (std::size_t i = 0; i < r.scene.anchorsMm.size(); ++i) {
        const cv::Point2d truth = r.scene.anchorsMm[i];
        const cv::Point2d target = r.scene.targetsMm[r.intendedTarget[i]];
        const auto e = std::find_if(measured.errors.begin(), measured.errors.end(), [&](const AnchorError &x) {
            return cv::norm(x.anchorMm - truth) < 0.75 && cv::norm(x.targetMm - target) < 0.75;
        });
        if (e == measured.errors.end()) {
            ++score.missedAnchors;
            problems += "anchor " + std::to_string(i) + " missed or mispaired; ";
            continue;
        }
        const double delta = std::abs(e->errorMm - cv::norm(truth - target));
        // The figures are over the certain anchors; the uncertain ones said why.
        if (e->uncertain) {
            score.worstUncertainDelta = std::max(score.worstUncertainDelta, delta);
            continue;
        }
        score.deltas.push_back(delta);
        score.byKind[r.plateKind].push_back(delta);
        score.byKind[std::string(toneName(r.scene.tone)) + " tone"].push_back(delta);
        score.byKind[r.scene.imageSize.width > 1600 ? "2 MP" : "1.2 MP"].push_back(delta);
        if (!r.scene.specks.empty())
            score.byKind["specks"].push_back(delta);
        if (lensK1(r.scene) != 0)
            score.byKind["phone lens"].push_back(delta);
        if (delta > score.worstDelta) {
            score.worstDelta = delta;
            score.worstScene = r.description;
        }
    }
    if (!problems.empty())
        ADD_FAILURE() << r.description << (fromPlan ? " (plan)" : " (dots)") << ": " << problems;
}

void report(const char *mode, const ModeScore &s)
{
    for (const auto &[kind, d] : s.byKind)
        std::printf("%-6s %-11s %3zu errors: median |delta| %.4f mm, worst %.4f mm\n", mode, kind.c_str(), d.size(),
                    median(d), *std::max_element(d.begin(), d.end()));
    std::printf("%-6s %d scenes, %zu errors: median |delta| %.4f mm, worst %.4f mm (%s); %d failed photos, "
                "%d missed anchors, %d false anchors, %d missed targets, %d false targets; %d anchors flagged uncertain "
                "(worst |delta| %.4f mm); %d certain but off by > 0.1 mm; bending lens said on %d of %d, %d false "
                "alarms\n",
                mode, s.scenes, s.deltas.size(), median(s.deltas), s.worstDelta, s.worstScene.c_str(), s.failed,
                s.missedAnchors, s.falseAnchors, s.missedTargets, s.falseTargets, s.uncertain, s.worstUncertainDelta,
                s.certainButWrong, s.lensSaid, s.lensScenes, s.lensFalseAlarms);
}

} // namespace

// GIVEN 200 random photos: pale, grey, dark and tissue plates; heads 20 levels above a pale
//       plate, steel rims, glare; dim exposure with sensor noise; JPEG of quality 80-100;
//       black and coloured ink; tilt, gradient, vignette, blur, marker sizes; linear, sRGB
//       and phone tone curves; specks; dots partly under heads; 1.2 and 2 MP; phone lenses,
//       corrected or not
// WHEN each is measured with the default options, with the dots it shows and with the
//      targets from the plan
// THEN in each mode every anchor is found, no false one, no target missed or invented, and
//      over the certain anchors (the figures) |measured - true error| is at most 0.02 mm in
//      the median and 0.1 mm at worst; no anchor is reported certain whose error is off by
//      more than 0.1 mm; the bend of an uncorrected wide lens is said on at least three in
//      four of its photos (on the others the marker's edges are too noisy to show it and the
//      frame's uncertainty flags the far anchors), and never on a straight lens. A failure
//      names the seed and its parameters so that the scene can be rendered again.
TEST(PhotoSweep, RandomPlatesLightsAndCameras)
{
    const auto [first, last] = sweepSeeds();
    const char *writeTo = std::getenv("COILPILOT_SWEEP_WRITE");
    ModeScore dots, plan;
    for (const SweepResult &result : sweep(first, last, writeTo)) {
        const RandomPlateScene &r = result.scene;
        ASSERT_TRUE(result.renderError.empty()) << r.description << ": " << result.renderError;
        if (result.withDots)
            scoreScene(r, *result.withDots, false, dots);
        scoreScene(r, *result.withPlan, true, plan);
    }
    report("dots", dots);
    report("plan", plan);
    for (const ModeScore *s : {&dots, &plan}) {
        ASSERT_FALSE(s->deltas.empty());
        EXPECT_EQ(s->failed + s->missedAnchors + s->falseAnchors + s->missedTargets + s->falseTargets, 0);
        EXPECT_EQ(s->certainButWrong, 0);
        EXPECT_EQ(s->lensFalseAlarms, 0);
        EXPECT_GE(4 * s->lensSaid, 3 * s->lensScenes);
        EXPECT_LE(median(s->deltas), 0.02);
        EXPECT_LE(s->worstDelta, 0.1) << "worst scene: " << s->worstScene;
    }
}
