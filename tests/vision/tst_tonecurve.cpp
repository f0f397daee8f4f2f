// SPDX-License-Identifier: BSD-3-Clause
// The camera's tone curve (issue 29, item 1): every ordinary JPEG and PNG is gamma encoded,
// and a phone adds its own contrast curve on top. The plate frame's scale, and the errors
// measured against the plan's targets, must not depend on it.
#include "scenes.h"

#include "core/vision/markerframe.h"
#include "core/vision/platephoto.h"

#include <opencv2/imgproc.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

using namespace coil::vision;
using namespace coil::vision::testing;
using Tone = SyntheticPlateScene::ToneCurve;

namespace {

cv::Point2d apply(const cv::Matx33d &h, cv::Point2d p)
{
    const cv::Vec3d q = h * cv::Vec3d(p.x, p.y, 1.0);
    return {q[0] / q[2], q[1] / q[2]};
}

// The frame's scale on the plate, as the least-squares factor s in measured ≈ s · true over
// points 25 mm from the marker's centre, where an anchor's error is measured.
double frameScale(const MarkerFrame &frame, const SyntheticPlatePhoto &photo)
{
    double num = 0, den = 0;
    for (int k = 0; k < 16; ++k) {
        const double a = 2 * M_PI * k / 16;
        const cv::Point2d truth(25 * std::cos(a), 25 * std::sin(a));
        const cv::Point2d measured = frame.toPlateMm(apply(photo.plateToUndistortedPx, truth));
        num += measured.dot(truth);
        den += truth.dot(truth);
    }
    return num / den;
}

} // namespace

// GIVEN photos of one plate as a linear camera, an sRGB camera and a phone encode them, at
//       blurs from sharp to soft, at 12 and 2 megapixels' scale, tilted and not, lit
//       unevenly (the light's level moves a phone curve's edges by different amounts)
// WHEN the marker's frame is located
// THEN its scale is the true one within 0.05 % whatever the tone curve (the outer edges
//      alone are moved inward by about half a pixel on a gamma-encoded photo: 0.14–0.72 % too
//      large a frame, issue 29)
TEST(ToneCurve, ThePlateFramesScaleIsUnbiasedWhateverTheCurve)
{
    double worst = 0;
    for (const Tone tone : {Tone::Linear, Tone::Srgb, Tone::Phone}) {
        for (const double blur : {0.6, 1.2, 2.0}) {
            for (const double pxPerMm : {15.0, 7.0}) {
                for (const double tilt : {0.0, 20.0}) {
                    SyntheticPlateScene scene;
                    scene.imageSize = pxPerMm > 10 ? cv::Size(1600, 1200) : cv::Size(1632, 1224);
                    scene.markerSideMm = 16;
                    scene.pxPerMm = pxPerMm;
                    scene.tiltDeg = tilt;
                    scene.tiltAzimuthDeg = 35;
                    scene.rollDeg = 12;
                    scene.blurSigmaPx = blur;
                    scene.noiseSigma = 1.5;
                    scene.lightingGradient = 0.25;
                    scene.lightingAzimuthDeg = 60;
                    scene.vignetting = 0.1;
                    scene.tone = tone;
                    scene.seed = static_cast<std::uint64_t>(blur * 10 + pxPerMm + tilt);
                    const auto photo = renderSyntheticPlatePhoto(scene);
                    ASSERT_TRUE(photo.ok()) << photo.error();
                    cv::Mat grey;
                    cv::cvtColor(photo.value().image, grey, cv::COLOR_BGR2GRAY);
                    MarkerFit fit;
                    const auto frame = locateMarker(grey, grey, 1.0, 0, scene.markerSideMm, std::nullopt, &fit);
                    ASSERT_TRUE(frame.ok()) << frame.error();
                    EXPECT_TRUE(fit.toneCorrected);
                    const double bias = frameScale(frame.value(), photo.value()) - 1;
                    worst = std::max(worst, std::abs(bias));
                    std::printf("%-6s blur %.1f px, %4.1f px/mm, tilt %2.0f deg: scale %+.4f %%, tone shift %+.3f px\n",
                                toneName(tone), blur, pxPerMm, tilt, 100 * bias, fit.toneShiftPx);
                    EXPECT_LE(std::abs(bias), 5e-4)
                        << toneName(tone) << " blur " << blur << " px/mm " << pxPerMm << " tilt " << tilt;
                }
            }
        }
    }
    std::printf("worst scale error %.4f %%\n", 100 * worst);
}

// GIVEN scenes whose targets come from the plan (the workflow where the frame's scale is not
//       cancelled by dots measured in the same photo), each encoded three ways
// WHEN measured with the plan's targets
// THEN under every curve the anchors' errors are within 0.015 mm of the truth in the median
//      and 0.1 mm at worst (the outline alone gave medians of 0.10–0.11 mm and up to 0.43 mm
//      on the gamma-encoded photos; the worst now are anchors 45 mm, 2.3 marker sides, from
//      the marker under uneven light, which moves a phone curve's edges unevenly)
TEST(ToneCurve, ErrorsAgainstThePlansTargetsAreRightOnGammaEncodedPhotos)
{
    for (const Tone tone : {Tone::Linear, Tone::Srgb, Tone::Phone}) {
        std::vector<double> deltas;
        for (int seed = 1; seed <= 11; seed += 2) { // odd scenes take the targets from the plan
            TruthScene truth = makeTruthScene(seed);
            ASSERT_TRUE(truth.targetsFromPlan);
            truth.scene.tone = tone;
            const SyntheticPlatePhoto photo = renderTruthScene(truth);
            MeasureOptions options;
            options.planTargetsMm = truth.scene.targetsMm;
            const auto m = measureImplants(photo.image, options);
            ASSERT_TRUE(m.ok()) << "scene " << seed << " " << toneName(tone) << ": " << m.error();
            EXPECT_EQ(m.value().anchors.size(), truth.scene.anchorsMm.size()) << "scene " << seed << " " << toneName(tone);
            for (const AnchorError &e : m.value().errors) {
                // The true anchor nearest the one measured, and its true error to its target.
                double best = 1e9, trueError = 0;
                for (const auto &a : truth.scene.anchorsMm) {
                    if (cv::norm(a - e.anchorMm) < best) {
                        best = cv::norm(a - e.anchorMm);
                        trueError = cv::norm(a - e.targetMm);
                    }
                }
                deltas.push_back(std::abs(e.errorMm - trueError));
                EXPECT_LE(deltas.back(), 0.1) << "scene " << seed << " " << toneName(tone) << " anchor " << e.anchorIndex;
            }
        }
        ASSERT_GT(deltas.size(), 30U);
        std::sort(deltas.begin(), deltas.end());
        const double median = deltas[deltas.size() / 2];
        std::printf("%-6s %zu errors against the plan: median |measured - true| %.4f mm, worst %.4f mm\n", toneName(tone),
                    deltas.size(), median, deltas.back());
        EXPECT_LE(median, 0.015) << toneName(tone);
    }
}
