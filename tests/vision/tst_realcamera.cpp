// SPDX-License-Identifier: BSD-3-Clause
// What real cameras and real plates add to a photo (issue 29, items 2, 3 and 6): a phone's
// wide lens that bends straight lines, a frame extrapolated far from a small marker in a
// noisy photo, specks that are not dots, and labels that crowd one another.
#include "scenes.h"

#include "core/vision/overlay.h"
#include "core/vision/platephoto.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

using namespace coil::vision;
using namespace coil::vision::testing;

namespace {

bool mentions(const std::vector<std::string> &lines, const std::string &what)
{
    return std::any_of(lines.begin(), lines.end(), [&](const std::string &l) { return l.find(what) != std::string::npos; });
}

bool anyReasonMentions(const AnchorConfidence &c, const std::string &what)
{
    return mentions(c.reasons, what);
}

// The true error of a measured pair: the true anchor nearest the measured one, to the true
// target nearest the measured one (a dot's position is measured too).
double trueErrorOf(const TruthScene &t, const AnchorError &e)
{
    auto nearest = [](const std::vector<cv::Point2d> &points, cv::Point2d p) {
        return *std::min_element(points.begin(), points.end(),
                                 [&](cv::Point2d a, cv::Point2d b) { return cv::norm(a - p) < cv::norm(b - p); });
    };
    return cv::norm(nearest(t.scene.anchorsMm, e.anchorMm) - nearest(t.scene.targetsMm, e.targetMm));
}

// A phone held close over the plate: a wide lens (focal length about the image's width).
TruthScene phoneScene(int seed, double k1)
{
    TruthScene t = makeTruthScene(seed);
    t.scene.distanceMm = 1.0 * t.scene.imageSize.width / t.scene.pxPerMm;
    t.scene.tiltDeg = std::min(t.scene.tiltDeg, 10.0);
    if (k1 != 0)
        t.scene.distCoeffs = {k1, 0.0, 0.0, 0.0};
    return t;
}

} // namespace

// GIVEN photos through a phone's wide lens whose barrel distortion nobody corrected (k1 -0.08
//       and -0.12), with the targets from the plan and from the dots
// WHEN they are measured without a calibration
// THEN on at least half the measurement says the lens bends straight lines (a
//      warning naming --calibration, the bend in lensBend; on the others the edges are too
//      noisy to show it), every anchor it would move by more than 0.05 mm is uncertain with
//      that reason, and none reported certain is off by more than 0.1 mm; with the
//      calibration the same photos say nothing of a lens and every anchor is within 0.1 mm.
TEST(RealCamera, AnUncorrectedWideLensIsSaidAndWhatItMovesIsFlagged)
{
    int said = 0, photos = 0;
    for (const double k1 : {-0.08, -0.12}) {
        for (int seed = 1; seed <= 4; ++seed) {
            TruthScene truth = phoneScene(seed, k1);
            const SyntheticPlatePhoto photo = renderTruthScene(truth);
            MeasureOptions options;
            if (truth.targetsFromPlan)
                options.planTargetsMm = truth.scene.targetsMm;
            const auto m = measureImplants(photo.image, options);
            ++photos;
            if (!m.ok()) {
                // Refused: then it must say why.
                EXPECT_NE(m.error().find("the lens bends straight lines"), std::string::npos) << m.error();
                said += m.error().find("the lens bends") != std::string::npos;
                continue;
            }
            const bool warned = mentions(m.value().warnings, "the lens bends straight lines");
            said += warned;
            if (warned) {
                EXPECT_TRUE(mentions(m.value().warnings, "--calibration"));
            }
            for (const AnchorError &e : m.value().errors) {
                const AnchorConfidence &c = m.value().anchorConfidence[static_cast<std::size_t>(e.anchorIndex)];
                if (c.lensShiftMm > 0.05) {
                    EXPECT_TRUE(e.uncertain && anyReasonMentions(c, "lens")) << "scene " << seed << " k1 " << k1;
                }
                if (!e.uncertain) {
                    EXPECT_LE(std::abs(e.errorMm - trueErrorOf(truth, e)), 0.1) << "scene " << seed << " k1 " << k1;
                }
            }
            std::printf("k1 %.2f scene %d: bend %.4f, %d of %zu anchors uncertain\n", k1, seed,
                        m.value().lensBend.value_or(0.0), m.value().uncertainCount, m.value().errors.size());

            options.calibration = photo.camera;
            const auto calibrated = measureImplants(photo.image, options);
            ASSERT_TRUE(calibrated.ok()) << calibrated.error();
            EXPECT_FALSE(calibrated.value().lensBend.has_value());
            EXPECT_FALSE(mentions(calibrated.value().warnings, "lens"));
            for (const AnchorError &e : calibrated.value().errors)
                EXPECT_LE(std::abs(e.errorMm - trueErrorOf(truth, e)), 0.1) << "calibrated scene " << seed;
        }
    }
    // Where the edges are too noisy to show the bend, the frame's uncertainty (which allows
    // for a bend within their noise) flags the far anchors instead.
    std::printf("the lens said on %d of %d photos\n", said, photos);
    EXPECT_GE(2 * said, photos);
}

// GIVEN the same scenes through a long lens (no distortion) and a phone's corrected one
// WHEN they are measured
// THEN no lens is reported: the bend fit does not see curvature that is not there.
TEST(RealCamera, AStraightLensIsNotReportedAsBending)
{
    for (int seed = 1; seed <= 8; ++seed) {
        for (const bool phone : {false, true}) {
            TruthScene truth = phone ? phoneScene(seed, 0.0) : makeTruthScene(seed);
            const SyntheticPlatePhoto photo = renderTruthScene(truth);
            MeasureOptions options;
            if (truth.targetsFromPlan)
                options.planTargetsMm = truth.scene.targetsMm;
            const auto m = measureImplants(photo.image, options);
            ASSERT_TRUE(m.ok()) << m.error();
            EXPECT_FALSE(m.value().lensBend.has_value()) << "scene " << seed << (phone ? " (phone)" : "");
            EXPECT_FALSE(mentions(m.value().warnings, "lens")) << "scene " << seed;
        }
    }
}

// GIVEN a plan's targets 45-60 mm from a 12 mm marker in a dim, noisy photo, and the same
//       layout beside a 25 mm marker in a clean one
// WHEN each is measured with the plan's targets
// THEN far from the small marker the frame's own uncertainty is reported per anchor, the
//      anchors where it exceeds 0.03 mm are uncertain for it (and none reported certain is
//      off by more than 0.1 mm); by the large marker in the clean photo none is.
TEST(RealCamera, AFrameExtrapolatedFarFromASmallMarkerIsFlaggedWhereItIsUnsure)
{
    TruthScene truth = makeTruthScene(3);
    ASSERT_TRUE(truth.targetsFromPlan);
    for (auto &p : truth.scene.targetsMm)
        p += cv::Point2d(15, 0);
    for (auto &p : truth.scene.anchorsMm)
        p += cv::Point2d(15, 0);
    truth.scene.viewCentreMm += cv::Point2d(15, 0);
    truth.scene.markerSideMm = 12;
    truth.scene.noiseSigma = 6;
    truth.scene.blurSigmaPx = 1.6;
    const SyntheticPlatePhoto noisy = renderTruthScene(truth);
    MeasureOptions options;
    options.markerSideMm = 12;
    options.planTargetsMm = truth.scene.targetsMm;
    const auto far = measureImplants(noisy.image, options);
    ASSERT_TRUE(far.ok()) << far.error();
    int flagged = 0;
    double worstSigma = 0;
    for (const AnchorError &e : far.value().errors) {
        const AnchorConfidence &c = far.value().anchorConfidence[static_cast<std::size_t>(e.anchorIndex)];
        EXPECT_GT(c.frameSigmaMm, 0.0);
        worstSigma = std::max(worstSigma, c.frameSigmaMm);
        if (c.frameSigmaMm > 0.03) {
            EXPECT_TRUE(e.uncertain);
            EXPECT_TRUE(anyReasonMentions(c, "the plate frame is uncertain"));
            ++flagged;
        }
        if (!e.uncertain) {
            EXPECT_LE(std::abs(e.errorMm - trueErrorOf(truth, e)), 0.1);
        }
    }
    std::printf("12 mm marker, noise 6: frame sigma up to %.3f mm, %d of %zu anchors flagged\n", worstSigma, flagged,
                far.value().errors.size());
    EXPECT_GT(flagged, 0);

    truth.scene.markerSideMm = 25;
    truth.scene.noiseSigma = 1;
    truth.scene.blurSigmaPx = 1.0;
    const SyntheticPlatePhoto clean = renderTruthScene(truth);
    options.markerSideMm = 25;
    const auto near = measureImplants(clean.image, options);
    ASSERT_TRUE(near.ok()) << near.error();
    for (const AnchorError &e : near.value().errors) {
        const AnchorConfidence &c = near.value().anchorConfidence[static_cast<std::size_t>(e.anchorIndex)];
        EXPECT_LT(c.frameSigmaMm, 0.03);
        EXPECT_FALSE(anyReasonMentions(c, "plate frame"));
    }
}

// GIVEN photos with the dots in view and 2:1 specks (dirt, dried blood) about a dot's size
//       lying near the anchors, on a pale, a grey and a tissue plate
// WHEN they are measured
// THEN no speck is taken for a target: exactly the scene's dots are found, and each speck's
//      candidate says why it is not a dot
TEST(RealCamera, ASpeckIsNotATargetDot)
{
    int specks = 0, saidSo = 0;
    for (int seed = 2; seed <= 12; seed += 2) {
        TruthScene truth = makeTruthScene(seed);
        ASSERT_FALSE(truth.targetsFromPlan);
        truth.scene.occludedTarget = -1;
        // A speck beside each of the first two anchors, away from every mark.
        for (std::size_t i = 0; i < 2 && i < truth.scene.anchorsMm.size(); ++i) {
            const cv::Point2d anchor = truth.scene.anchorsMm[i];
            for (int k = 0; k < 24; ++k) {
                const double a = 2 * M_PI * k / 24;
                SyntheticPlateScene::Speck sp{anchor + 2.6 * cv::Point2d(std::cos(a), std::sin(a)), 2.0, 0.95,
                                              30.0 * static_cast<double>(seed + i)};
                bool clear = true;
                for (const auto &p : truth.scene.targetsMm)
                    clear = clear && cv::norm(p - sp.centreMm) > 2.0;
                for (const auto &p : truth.scene.anchorsMm)
                    clear = clear && cv::norm(p - sp.centreMm) > 2.1;
                if (clear) {
                    truth.scene.specks.push_back(sp);
                    break;
                }
            }
        }
        specks += static_cast<int>(truth.scene.specks.size());
        const SyntheticPlatePhoto photo = renderTruthScene(truth);
        MeasureDiagnostics d;
        const auto m = measureImplants(photo.image, MeasureOptions{}, &d);
        ASSERT_TRUE(m.ok()) << m.error();
        EXPECT_EQ(m.value().targets.size(), truth.scene.targetsMm.size()) << "scene " << seed;
        for (const auto &t : m.value().targets) {
            const bool real = std::any_of(truth.scene.targetsMm.begin(), truth.scene.targetsMm.end(),
                                          [&](cv::Point2d p) { return cv::norm(p - t.centreMm) < 0.5; });
            EXPECT_TRUE(real) << "scene " << seed << ": a target at " << t.centreMm;
        }
        for (const auto &sp : truth.scene.specks) {
            saidSo += std::any_of(d.candidates.begin(), d.candidates.end(), [&](const CandidateDiagnostic &c) {
                return cv::norm(c.centreMm - sp.centreMm) < 1.0 && !c.accepted && !c.reason.empty();
            });
        }
    }
    ASSERT_GT(specks, 6);
    std::printf("%d specks, %d of them rejected with a reason\n", specks, saidSo);
    EXPECT_EQ(saidSo, specks);
}

// GIVEN labels asked for at the same few marks, crowded, some at the photo's edge
// WHEN they are placed
// THEN no two overlap, none leaves the photo, none covers another mark's ring or the box
//      kept clear
TEST(RealCamera, OverlayLabelsNeverCoverOneAnother)
{
    std::vector<LabelRequest> requests;
    const cv::Size image(640, 480);
    for (int i = 0; i < 12; ++i) {
        const cv::Point2d centre = i < 10 ? cv::Point2d(300 + 30 * (i % 3), 200 + 25 * (i / 3)) : cv::Point2d(5, 470);
        requests.push_back({cv::Size(60 + 5 * i, 14), centre, 10.0, cv::Point2d(1, 1) / std::sqrt(2.0)});
    }
    const cv::Rect keepClear(0, 0, 200, 30);
    const std::vector<cv::Rect> boxes = placeLabels(requests, image, 3.0, {keepClear});
    ASSERT_EQ(boxes.size(), requests.size());
    for (std::size_t i = 0; i < boxes.size(); ++i) {
        EXPECT_EQ((boxes[i] & cv::Rect(cv::Point(0, 0), image)).area(), boxes[i].area()) << "label " << i;
        EXPECT_EQ((boxes[i] & keepClear).area(), 0) << "label " << i;
        for (std::size_t j = 0; j < i; ++j)
            EXPECT_EQ((boxes[i] & boxes[j]).area(), 0) << "labels " << j << " and " << i;
        for (std::size_t j = 0; j < requests.size(); ++j) {
            if (j == i)
                continue;
            const cv::Rect ring(cv::Point(int(requests[j].centre.x - 10), int(requests[j].centre.y - 10)), cv::Size(21, 21));
            EXPECT_EQ((boxes[i] & ring).area(), 0) << "label " << i << " over ring " << j;
        }
    }
}
