// SPDX-License-Identifier: BSD-3-Clause
#include "scenes.h"

#include "core/vision/overlay.h"
#include "core/json.h"
#include "core/vision/platephoto.h"
#include "core/vision/targetsfile.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>

using namespace coil::vision;
using namespace coil::vision::testing;

namespace {

struct SceneScore {
    std::vector<double> errorDeltasMm; ///< |measured - true| per anchor aimed at a target
    std::vector<double> positionErrorsMm;
    std::string problems;
};

MeasureOptions optionsFor(const TruthScene &t)
{
    MeasureOptions options;
    if (t.targetsFromPlan)
        options.planTargetsMm = t.scene.targetsMm;
    return options;
}

// Compares a measurement with the scene's truth: every anchor found, paired with the target
// it was aimed at, its error close to the true one; stray anchors unmatched.
SceneScore score(const TruthScene &t, const ImplantMeasurement &m)
{
    SceneScore out;
    auto problem = [&](const std::string &what) { out.problems += what + "; "; };
    if (m.anchors.size() != t.scene.anchorsMm.size())
        problem("found " + std::to_string(m.anchors.size()) + " anchors of " + std::to_string(t.scene.anchorsMm.size()));
    if (m.targets.size() != t.scene.targetsMm.size())
        problem("found " + std::to_string(m.targets.size()) + " targets of " + std::to_string(t.scene.targetsMm.size()));
    for (std::size_t i = 0; i < t.scene.anchorsMm.size(); ++i) {
        const cv::Point2d truth = t.scene.anchorsMm[i];
        int found = -1;
        for (std::size_t a = 0; a < m.anchors.size(); ++a) {
            if (cv::norm(m.anchors[a].centreMm - truth) < 0.75)
                found = static_cast<int>(a);
        }
        if (found < 0) {
            problem("anchor " + std::to_string(i) + " not found");
            continue;
        }
        out.positionErrorsMm.push_back(cv::norm(m.anchors[found].centreMm - truth));
        const auto e = std::find_if(m.errors.begin(), m.errors.end(),
                                    [&](const AnchorError &x) { return x.anchorIndex == found; });
        const int intended = t.intendedTarget[i];
        if (intended < 0) {
            if (e != m.errors.end())
                problem("stray anchor " + std::to_string(i) + " was matched");
            continue;
        }
        if (e == m.errors.end()) {
            problem("anchor " + std::to_string(i) + " unmatched");
            continue;
        }
        const cv::Point2d target = t.scene.targetsMm[intended];
        if (cv::norm(e->targetMm - target) > 0.75)
            problem("anchor " + std::to_string(i) + " paired with the wrong target");
        out.errorDeltasMm.push_back(std::abs(e->errorMm - cv::norm(truth - target)));
    }
    return out;
}

double median(std::vector<double> v)
{
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : (v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]));
}

std::string tempPath(const std::string &name)
{
    return (std::filesystem::path(::testing::TempDir()) / ("coilpilot_vision_" + name)).string();
}

void writeFile(const std::string &path, const std::string &bytes)
{
    std::ofstream(path, std::ios::binary) << bytes;
}

} // namespace

// GIVEN 24 generated photos (three layouts, tilt to 25 degrees, blur, noise, uneven light,
// glare, an occluded target) with known anchors and targets
// WHEN each is measured
// THEN every anchor is found and paired with its own target, and its error is within
//      0.1 mm of the truth in the median and 0.25 mm at worst.
TEST(PlatePhoto, ErrorsMatchTheTruthAcrossScenes)
{
    std::vector<double> deltas, positions;
    int anchors = 0;
    for (int seed = 1; seed <= 24; ++seed) {
        TruthScene truth = makeTruthScene(seed);
        const SyntheticPlatePhoto photo = renderTruthScene(truth);
        const auto m = measureImplants(photo.image, optionsFor(truth));
        ASSERT_TRUE(m.ok()) << "scene " << seed << " (" << truth.layout << "): " << m.error();
        const SceneScore s = score(truth, m.value());
        EXPECT_TRUE(s.problems.empty()) << "scene " << seed << " (" << truth.layout << "): " << s.problems;
        deltas.insert(deltas.end(), s.errorDeltasMm.begin(), s.errorDeltasMm.end());
        positions.insert(positions.end(), s.positionErrorsMm.begin(), s.positionErrorsMm.end());
        anchors += static_cast<int>(truth.scene.anchorsMm.size());
        const double worst = s.errorDeltasMm.empty() ? 0 : *std::max_element(s.errorDeltasMm.begin(), s.errorDeltasMm.end());
        std::printf("scene %2d %-38s %s tilt %4.1f blur %.1f noise %.1f glare %.1f: worst |delta| %.3f mm\n", seed,
                    truth.layout.c_str(), truth.targetsFromPlan ? "plan " : "photo", truth.scene.tiltDeg,
                    truth.scene.blurSigmaPx, truth.scene.noiseSigma, truth.scene.glare, worst);
    }
    ASSERT_FALSE(deltas.empty());
    const double worst = *std::max_element(deltas.begin(), deltas.end());
    std::printf("%zu errors over 24 scenes (%d anchors): median |delta| %.4f mm, worst %.4f mm; "
                "anchor position median %.4f mm, worst %.4f mm\n",
                deltas.size(), anchors, median(deltas), worst, median(positions),
                *std::max_element(positions.begin(), positions.end()));
    EXPECT_LE(median(deltas), 0.1);
    EXPECT_LE(worst, 0.25);
}

// The same at 12 megapixels (4000 x 3000), where the blur spans more pixels.
TEST(PlatePhoto, ErrorsMatchTheTruthAtTwelveMegapixels)
{
    std::vector<double> deltas;
    for (const int seed : {6, 9}) {
        TruthScene truth = makeTruthScene(seed, {4000, 3000});
        truth.scene.blurSigmaPx *= 2.5;
        const SyntheticPlatePhoto photo = renderTruthScene(truth);
        const auto m = measureImplants(photo.image, optionsFor(truth));
        ASSERT_TRUE(m.ok()) << "scene " << seed << ": " << m.error();
        const SceneScore s = score(truth, m.value());
        EXPECT_TRUE(s.problems.empty()) << "scene " << seed << ": " << s.problems;
        deltas.insert(deltas.end(), s.errorDeltasMm.begin(), s.errorDeltasMm.end());
    }
    ASSERT_FALSE(deltas.empty());
    std::printf("12 MP: %zu errors, median |delta| %.4f mm, worst %.4f mm\n", deltas.size(), median(deltas),
                *std::max_element(deltas.begin(), deltas.end()));
    EXPECT_LE(median(deltas), 0.1);
    EXPECT_LE(*std::max_element(deltas.begin(), deltas.end()), 0.25);
}

TEST(PlatePhoto, PhotoFileReadsAndMeasures)
{
    TruthScene truth = makeTruthScene(3);
    const SyntheticPlatePhoto photo = renderTruthScene(truth);
    const std::string path = tempPath("scene3.png");
    ASSERT_TRUE(cv::imwrite(path, photo.image));
    const auto m = measureImplantPhoto(path, optionsFor(truth));
    ASSERT_TRUE(m.ok()) << m.error();
    EXPECT_TRUE(score(truth, m.value()).problems.empty());

    const auto overlay = drawImplantOverlay(photo.image, m.value());
    ASSERT_TRUE(overlay.ok()) << overlay.error();
    EXPECT_EQ(overlay.value().size(), photo.image.size());
    EXPECT_EQ(overlay.value().type(), CV_8UC3);
    // Something was drawn, and only on top of the photo.
    EXPECT_GT(cv::norm(overlay.value(), photo.image, cv::NORM_L1), 0.0);
}

TEST(PlatePhoto, MatchingRules)
{
    // The paper's layout: three anchors at each target.
    TruthScene truth = makeTruthScene(3);
    ASSERT_EQ(truth.layout.rfind("paper", 0), 0u);
    const SyntheticPlatePhoto photo = renderTruthScene(truth);
    MeasureOptions options = optionsFor(truth);

    const auto nearest = measureImplants(photo.image, options);
    ASSERT_TRUE(nearest.ok()) << nearest.error();
    EXPECT_EQ(nearest.value().errors.size(), 9u);

    // One anchor per target: three are paired, six reported unmatched.
    options.matching = MatchRule::OptimalAssignment;
    options.anchorsPerTarget = 1;
    const auto oneToOne = measureImplants(photo.image, options);
    ASSERT_TRUE(oneToOne.ok()) << oneToOne.error();
    EXPECT_EQ(oneToOne.value().errors.size(), 3u);
    EXPECT_EQ(oneToOne.value().unmatchedAnchors.size(), 6u);

    // The plan's three per target: the same pairs as the nearest rule.
    options.anchorsPerTarget = 3;
    const auto planned = measureImplants(photo.image, options);
    ASSERT_TRUE(planned.ok()) << planned.error();
    ASSERT_EQ(planned.value().errors.size(), 9u);
    for (std::size_t i = 0; i < 9; ++i)
        EXPECT_EQ(planned.value().errors[i].targetIndex, nearest.value().errors[i].targetIndex);
    EXPECT_NEAR(planned.value().meanErrorMm, nearest.value().meanErrorMm, 1e-12);

    // A match distance below every error leaves nothing to report: an error, not a number.
    options.matching = MatchRule::NearestTarget;
    options.maxMatchDistanceMm = 0.01;
    const auto none = measureImplants(photo.image, options);
    ASSERT_FALSE(none.ok());
    EXPECT_NE(none.error().find("within 0.01 mm"), std::string::npos) << none.error();
}

// GIVEN a wide-angle photo with strong barrel distortion and the marks far off-centre
// WHEN it is measured with and without the camera's calibration
// THEN with it the errors are as accurate as in an ideal photo, without it clearly worse.
TEST(PlatePhoto, CalibrationUndoesLensDistortion)
{
    std::vector<double> with, without;
    for (int seed = 101; seed <= 104; ++seed) {
        TruthScene truth = makeTruthScene(seed);
        truth.scene.distanceMm = 110;
        truth.scene.distCoeffs = {-0.28, 0.09, 0.0005, -0.0004, 0.0};
        truth.scene.tiltDeg = std::min(truth.scene.tiltDeg, 15.0);
        const SyntheticPlatePhoto photo = renderTruthScene(truth);

        MeasureOptions options = optionsFor(truth);
        options.calibration = photo.camera;
        const auto calibrated = measureImplants(photo.image, options);
        ASSERT_TRUE(calibrated.ok()) << calibrated.error();
        const SceneScore good = score(truth, calibrated.value());
        EXPECT_TRUE(good.problems.empty()) << "seed " << seed << ": " << good.problems;
        with.insert(with.end(), good.errorDeltasMm.begin(), good.errorDeltasMm.end());

        options.calibration.reset();
        const auto raw = measureImplants(photo.image, options);
        ASSERT_TRUE(raw.ok()) << raw.error();
        const SceneScore bad = score(truth, raw.value());
        without.insert(without.end(), bad.errorDeltasMm.begin(), bad.errorDeltasMm.end());
    }
    ASSERT_FALSE(with.empty());
    ASSERT_FALSE(without.empty());
    const double worstWith = *std::max_element(with.begin(), with.end());
    const double worstWithout = *std::max_element(without.begin(), without.end());
    std::printf("lens distortion: worst |delta| %.4f mm calibrated, %.4f mm without; median %.4f / %.4f mm\n",
                worstWith, worstWithout, median(with), median(without));
    EXPECT_LE(median(with), 0.1);
    EXPECT_LE(worstWith, 0.25);
    EXPECT_GT(worstWithout, 3 * worstWith);
    EXPECT_GT(median(without), 2 * median(with));
}

TEST(PlatePhoto, CalibrationForAnotherImageSizeIsAnError)
{
    TruthScene truth = makeTruthScene(1);
    const SyntheticPlatePhoto photo = renderTruthScene(truth);
    MeasureOptions options = optionsFor(truth);
    options.calibration = photo.camera;
    options.calibration->imageSize = {4000, 3000};
    const auto m = measureImplants(photo.image, options);
    ASSERT_FALSE(m.ok());
    EXPECT_NE(m.error().find("4000x3000"), std::string::npos) << m.error();
}

TEST(PlatePhoto, MissingMarkerIsAnError)
{
    TruthScene truth = makeTruthScene(2);
    SyntheticPlatePhoto photo = renderTruthScene(truth);
    // Paint the marker and its paper over with the plate's grey.
    const cv::Point2d c = (photo.markerCornersPx[0] + photo.markerCornersPx[2]) / 2;
    std::vector<cv::Point> cover;
    for (const auto &p : photo.markerCornersPx)
        cover.emplace_back(c + 1.6 * (p - c));
    cv::fillConvexPoly(photo.image, cover, cv::Scalar(110, 115, 120));
    const std::string path = tempPath("nomarker.png");
    ASSERT_TRUE(cv::imwrite(path, photo.image));
    const auto m = measureImplantPhoto(path, MeasureOptions{});
    ASSERT_FALSE(m.ok());
    EXPECT_NE(m.error().find(path), std::string::npos) << m.error();
    EXPECT_NE(m.error().find("no ArUco marker id 0"), std::string::npos) << m.error();

    MeasureOptions otherId;
    otherId.markerId = 7;
    const auto wrongId = measureImplants(renderTruthScene(truth).image, otherId);
    ASSERT_FALSE(wrongId.ok());
    EXPECT_NE(wrongId.error().find("no ArUco marker id 7 (DICT_4X4_50) found in the photo (found ids 0)"),
              std::string::npos) << wrongId.error();
}

TEST(PlatePhoto, NoAnchorsIsAnError)
{
    TruthScene truth = makeTruthScene(4);
    truth.scene.anchorsMm.clear();
    truth.intendedTarget.clear();
    const auto photo = renderSyntheticPlatePhoto(truth.scene);
    ASSERT_TRUE(photo.ok()) << photo.error();
    const std::string path = tempPath("noanchors.png");
    ASSERT_TRUE(cv::imwrite(path, photo.value().image));
    const auto m = measureImplantPhoto(path, MeasureOptions{});
    ASSERT_FALSE(m.ok());
    EXPECT_NE(m.error().find(path + ": no anchor heads found"), std::string::npos) << m.error();
}

TEST(PlatePhoto, NoTargetDotsIsAnError)
{
    TruthScene truth = makeTruthScene(4);
    truth.scene.targetsMm.clear();
    truth.scene.occludedTarget = -1;
    const auto photo = renderSyntheticPlatePhoto(truth.scene);
    ASSERT_TRUE(photo.ok()) << photo.error();
    const auto m = measureImplants(photo.value().image, MeasureOptions{});
    ASSERT_FALSE(m.ok());
    EXPECT_NE(m.error().find("no target dots found"), std::string::npos) << m.error();

    TruthScene counted = makeTruthScene(4);
    const SyntheticPlatePhoto full = renderTruthScene(counted);
    MeasureOptions options;
    options.expectedTargetCount = 7;
    const auto wrongCount = measureImplants(full.image, options);
    ASSERT_FALSE(wrongCount.ok());
    EXPECT_NE(wrongCount.error().find("found 6 target dots, expected 7"), std::string::npos) << wrongCount.error();
}

TEST(PlatePhoto, BadFilesAreErrorsNamingTheFile)
{
    const auto missing = measureImplantPhoto(tempPath("does-not-exist.png"), MeasureOptions{});
    ASSERT_FALSE(missing.ok());
    EXPECT_NE(missing.error().find("does-not-exist.png: no such file"), std::string::npos) << missing.error();

    const std::string text = tempPath("notes.png");
    writeFile(text, "these are lab notes, not a photo\n");
    const auto notImage = measureImplantPhoto(text, MeasureOptions{});
    ASSERT_FALSE(notImage.ok());
    EXPECT_NE(notImage.error().find(text + ": not an image file"), std::string::npos) << notImage.error();

    const std::string empty = tempPath("empty.png");
    writeFile(empty, "");
    const auto emptyFile = measureImplantPhoto(empty, MeasureOptions{});
    ASSERT_FALSE(emptyFile.ok());
    EXPECT_NE(emptyFile.error().find(empty + ": the file is empty"), std::string::npos) << emptyFile.error();

    TruthScene truth = makeTruthScene(1);
    std::vector<uchar> png;
    ASSERT_TRUE(cv::imencode(".png", renderTruthScene(truth).image, png));
    const std::string truncated = tempPath("truncated.png");
    writeFile(truncated, std::string(png.begin(), png.begin() + png.size() / 2));
    const auto cut = measureImplantPhoto(truncated, MeasureOptions{});
    ASSERT_FALSE(cut.ok());
    EXPECT_NE(cut.error().find(truncated + ": is a PNG cut short inside its 'IDAT' chunk"), std::string::npos)
        << cut.error();
}

TEST(PlatePhoto, BadImagesAndOptionsAreErrors)
{
    const auto empty = measureImplants(cv::Mat(), MeasureOptions{});
    ASSERT_FALSE(empty.ok());
    EXPECT_NE(empty.error().find("the photo is empty"), std::string::npos) << empty.error();

    const auto floats = measureImplants(cv::Mat(100, 100, CV_32FC1, cv::Scalar(0.5)), MeasureOptions{});
    ASSERT_FALSE(floats.ok());
    EXPECT_NE(floats.error().find("8- or 16-bit"), std::string::npos) << floats.error();

    const auto blank = measureImplants(cv::Mat(600, 800, CV_8UC1, cv::Scalar(128)), MeasureOptions{});
    ASSERT_FALSE(blank.ok());
    EXPECT_NE(blank.error().find("no ArUco marker"), std::string::npos) << blank.error();

    MeasureOptions bad;
    bad.markerSideMm = -1;
    const auto side = measureImplants(cv::Mat(600, 800, CV_8UC1, cv::Scalar(128)), bad);
    ASSERT_FALSE(side.ok());
    EXPECT_NE(side.error().find("marker side"), std::string::npos) << side.error();

    const auto overlay = drawImplantOverlay(cv::Mat(), ImplantMeasurement{});
    EXPECT_FALSE(overlay.ok());
}

TEST(PlatePhoto, GreySixteenBitAndColourPhotosMeasureAlike)
{
    TruthScene truth = makeTruthScene(5);
    const SyntheticPlatePhoto photo = renderTruthScene(truth);
    cv::Mat grey, grey16;
    cv::cvtColor(photo.image, grey, cv::COLOR_BGR2GRAY);
    grey.convertTo(grey16, CV_16U, 257.0);
    const auto colour = measureImplants(photo.image, optionsFor(truth));
    const auto g8 = measureImplants(grey, optionsFor(truth));
    const auto g16 = measureImplants(grey16, optionsFor(truth));
    ASSERT_TRUE(colour.ok() && g8.ok() && g16.ok());
    EXPECT_NEAR(colour.value().meanErrorMm, g8.value().meanErrorMm, 1e-9);
    EXPECT_NEAR(g16.value().meanErrorMm, g8.value().meanErrorMm, 1e-9);
}

// GIVEN a scene of dots in the photo with one dot more than its anchors were aimed at (a
//       speck, debris, a bubble: round and dark enough to pass for a dot)
// WHEN it is measured
// THEN the anchors are measured as before, and two warnings say what is odd: more dots than
//      heads, and which dot has no anchor
TEST(PlatePhoto, MoreDotsThanHeadsIsSaid)
{
    TruthScene truth = makeTruthScene(4); // scattered: 6 targets x 1 anchor, dots in the photo
    ASSERT_FALSE(truth.targetsFromPlan);
    ASSERT_EQ(truth.scene.targetsMm.size(), 6u);
    const SyntheticPlatePhoto plain = renderTruthScene(truth);
    const auto before = measureImplants(plain.image, optionsFor(truth));
    ASSERT_TRUE(before.ok()) << before.error();
    EXPECT_TRUE(before.value().warnings.empty()) << before.value().warnings.front();
    // The extra dot where nothing else is (7 mm from every mark), inside the marks' extent.
    cv::Point2d extra(0, 0);
    double best = 0.0;
    for (double x = 24; x <= 48; x += 0.5)
        for (double y = -16; y <= 16; y += 0.5) {
            double nearest = 1e9;
            for (const auto &p : truth.scene.targetsMm)
                nearest = std::min(nearest, cv::norm(cv::Point2d(x, y) - p));
            for (const auto &p : truth.scene.anchorsMm)
                nearest = std::min(nearest, cv::norm(cv::Point2d(x, y) - p));
            if (nearest > best) {
                best = nearest;
                extra = {x, y};
            }
        }
    ASSERT_GT(best, 7.0);
    truth.scene.targetsMm.push_back(extra);
    const auto photo = renderSyntheticPlatePhoto(truth.scene);
    ASSERT_TRUE(photo.ok()) << photo.error();
    const auto m = measureImplants(photo.value().image, optionsFor(truth));
    ASSERT_TRUE(m.ok()) << m.error();
    EXPECT_EQ(m.value().targets.size(), 7u);
    EXPECT_EQ(m.value().errors.size(), 6u);
    EXPECT_NEAR(m.value().meanErrorMm, before.value().meanErrorMm, 1e-3); // the same heads, another render
    std::string all;
    for (const auto &w : m.value().warnings)
        all += w + "\n";
    EXPECT_NE(all.find("the photo shows 7 target dots for 6 anchor heads: a speck, debris or a bubble may have been "
                       "taken for a dot"),
              std::string::npos)
        << all;
    EXPECT_NE(all.find("no anchor at dot "), std::string::npos) << all;
    EXPECT_NE(all.find(" (of 7): the figures are over the anchors matched"), std::string::npos) << all;
}

// GIVEN measurements with no, some and only uncertain anchors
// THEN the summary's note says what the figures are over, as the warning does: all of them
//      when none is certain (it said "not in the figures" beside a warning saying the opposite)
TEST(PlatePhoto, TheSummarySaysWhatTheFiguresAreOver)
{
    ImplantMeasurement m;
    m.certainCount = 9;
    EXPECT_EQ(uncertaintyNote(m), "");
    m.certainCount = 7;
    m.uncertainCount = 2;
    EXPECT_EQ(uncertaintyNote(m), "2 uncertain, not in the figures");
    m.certainCount = 0;
    m.uncertainCount = 9;
    EXPECT_EQ(uncertaintyNote(m), "all 9 uncertain, the figures are over them");
}

// GIVEN one scene written as 8-bit PNG and as 10-, 12- and 14-bit data in 16-bit PNGs (grey
//       and colour), as raw converters and machine-vision cameras write them
// WHEN each file is measured
// THEN each gives the 8-bit photo's figures: the range the data uses is read, not 16 bits
//      (12-bit data read as 16 was nearly black: "no ArUco marker found")
TEST(PlatePhoto, TenTwelveAndFourteenBitDataInSixteenBitFilesMeasureAsTheEightBitPhoto)
{
    TruthScene truth = makeTruthScene(6);
    const SyntheticPlatePhoto photo = renderTruthScene(truth);
    const std::string eight = tempPath("eight.png");
    ASSERT_TRUE(cv::imwrite(eight, photo.image));
    const auto reference = measureImplantPhoto(eight, optionsFor(truth));
    ASSERT_TRUE(reference.ok()) << reference.error();
    cv::Mat grey;
    cv::cvtColor(photo.image, grey, cv::COLOR_BGR2GRAY);
    for (const int bits : {10, 12, 14}) {
        for (const cv::Mat &source : {photo.image, grey}) {
            cv::Mat deep;
            source.convertTo(deep, CV_16U, double((1 << bits) - 1) / 255.0);
            const std::string path = tempPath("deep" + std::to_string(bits) + "-" + std::to_string(source.channels()) + ".png");
            ASSERT_TRUE(cv::imwrite(path, deep));
            const auto m = measureImplantPhoto(path, optionsFor(truth));
            ASSERT_TRUE(m.ok()) << bits << " bits, " << source.channels() << " channels: " << m.error();
            EXPECT_EQ(m.value().anchors.size(), reference.value().anchors.size()) << bits;
            EXPECT_NEAR(m.value().meanErrorMm, reference.value().meanErrorMm, source.channels() == 3 ? 1e-9 : 0.01)
                << bits << " bits, " << source.channels() << " channels";
        }
    }
    // AND a photo that uses the whole 16 bits still reads as before (divided by 257)
    cv::Mat full;
    photo.image.convertTo(full, CV_16U, 257.0);
    const cv::Mat back = eightBitOf(full);
    EXPECT_EQ(cv::norm(back, photo.image, cv::NORM_INF), 0.0);
}

// GIVEN the user's photo of issue 17: a pale silicone plate (grey about 210), heads with a
//       bright face inside a steel rim darker than the plate, a 12 mm marker, and its truth
// WHEN it is measured with the default options (only the marker's side given)
// THEN all nine anchors are found and each error is within 0.05 mm of the truth.
TEST(PlatePhoto, PalePlateReportMeasuresWithinTheTruth)
{
    const std::string dir = std::string(COILPILOT_TEST_DATA_DIR) + "/reports/";
    std::ifstream in(dir + "pale-plate-truth.json");
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto truth = coil::json::parse(text);
    ASSERT_TRUE(truth.ok()) << truth.error();
    MeasureOptions options;
    options.markerSideMm = truth.value().find("markerMm")->number();
    const auto m = measureImplantPhoto(dir + "pale-plate.jpg", options);
    ASSERT_TRUE(m.ok()) << m.error();
    const auto &anchors = truth.value().find("anchors")->array();
    EXPECT_EQ(m.value().anchors.size(), anchors.size());
    std::vector<double> deltas;
    for (const auto &a : anchors) {
        const auto &p = a.find("anchorMm")->array();
        const cv::Point2d anchor(p[0].number(), p[1].number());
        const auto e = std::find_if(m.value().errors.begin(), m.value().errors.end(),
                                    [&](const AnchorError &x) { return cv::norm(x.anchorMm - anchor) < 0.5; });
        ASSERT_NE(e, m.value().errors.end()) << "anchor at " << anchor << " not measured";
        const double delta = std::abs(e->errorMm - a.find("errorMm")->number());
        std::printf("anchor (%6.2f, %6.2f): error %.4f mm, true %.4f mm, |delta| %.4f mm\n", anchor.x, anchor.y,
                    e->errorMm, a.find("errorMm")->number(), delta);
        deltas.push_back(delta);
    }
    EXPECT_LE(*std::max_element(deltas.begin(), deltas.end()), 0.05);
    EXPECT_LE(median(deltas), 0.02);
}

// GIVEN a photo whose marker is seen but that has no anchor heads, and one that measures
// WHEN each is measured with diagnostics
// THEN the failure's error ends with what was found (the marker's side and edge fit, the
//      heads' counts through the tests, the brightest candidates against the plate's noise),
//      and the diagnostics hold the top view and the candidates with their verdicts; the
//      measured photo's nine heads are accepted candidates, its counts end in nine heads and
//      six dots, and the candidate map shows them in green.
TEST(PlatePhoto, DiagnosticsSayWhatWasFound)
{
    TruthScene empty = makeTruthScene(4);
    empty.scene.anchorsMm.clear();
    empty.intendedTarget.clear();
    const auto blank = renderSyntheticPlatePhoto(empty.scene);
    ASSERT_TRUE(blank.ok()) << blank.error();
    MeasureDiagnostics d;
    const auto failed = measureImplants(blank.value().image, MeasureOptions{}, &d);
    ASSERT_FALSE(failed.ok());
    const std::string &why = failed.error();
    EXPECT_NE(why.find("no anchor heads found"), std::string::npos) << why;
    EXPECT_NE(why.find("; found: marker "), std::string::npos) << why;
    EXPECT_NE(why.find(" px, edge fit "), std::string::npos) << why;
    EXPECT_NE(why.find("heads: "), std::string::npos) << why;
    EXPECT_NE(why.find(" 0 kept"), std::string::npos) << why;
    EXPECT_EQ(why.find('\n'), std::string::npos);
    std::printf("%s\n", why.c_str());
    EXPECT_TRUE(d.markerFound);
    EXPECT_GT(d.markerSidePx, 50);
    EXPECT_LT(d.markerEdgeResidualPx, 0.5);
    EXPECT_FALSE(d.topView.empty());
    EXPECT_EQ(d.heads.found, 0);
    EXPECT_FALSE(d.dotsSearched);
    EXPECT_TRUE(std::none_of(d.candidates.begin(), d.candidates.end(), [](const CandidateDiagnostic &c) { return c.accepted; }));

    TruthScene truth = makeTruthScene(4);
    const SyntheticPlatePhoto photo = renderTruthScene(truth);
    const auto m = measureImplants(photo.image, MeasureOptions{}, &d);
    ASSERT_TRUE(m.ok()) << m.error();
    EXPECT_EQ(d.heads.found, static_cast<int>(truth.scene.anchorsMm.size()));
    EXPECT_GE(d.heads.candidates, d.heads.roundEdge);
    EXPECT_GE(d.heads.roundEdge, d.heads.contrast);
    EXPECT_GE(d.heads.contrast, d.heads.found);
    EXPECT_TRUE(d.dotsSearched);
    EXPECT_EQ(d.dots.found, static_cast<int>(m.value().targets.size()));
    for (const cv::Point2d a : truth.scene.anchorsMm) {
        EXPECT_TRUE(std::any_of(d.candidates.begin(), d.candidates.end(), [&](const CandidateDiagnostic &c) {
            return c.accepted && c.search != CandidateDiagnostic::Search::Dot && cv::norm(c.centreMm - a) < 0.5;
        })) << "no accepted candidate at " << a;
    }
    for (const auto &c : d.candidates)
        EXPECT_EQ(c.accepted, c.reason.empty()) << c.reason;
    const cv::Mat map = drawCandidateMap(d, 2.0, 1.5);
    ASSERT_EQ(map.size(), d.topView.size());
    ASSERT_EQ(map.type(), CV_8UC3);
    const cv::Point2d head = (truth.scene.anchorsMm[0] - d.topViewOriginMm) / d.topViewMmPerPx;
    const int r = static_cast<int>(std::lround(1.0 / d.topViewMmPerPx));
    bool green = false;
    for (int a = 0; a < 360 && !green; a += 5) {
        const cv::Point p(static_cast<int>(head.x + r * std::cos(a * CV_PI / 180)), static_cast<int>(head.y + r * std::sin(a * CV_PI / 180)));
        const cv::Vec3b v = map.at<cv::Vec3b>(p);
        green = v[1] > 150 && v[2] < 100 && v[0] < 100;
    }
    EXPECT_TRUE(green) << "no green circle around the first head";
}

// GIVEN random plate scene 13 (tissue, blotchy and grainy), one of whose heads the fit doubts
// WHEN it is measured
// THEN that head is flagged uncertain with its reasons, counted apart (uncertainCount), its
//      error marked uncertain and kept out of the figures (which are over the certain ones),
//      and the overlay draws it amber while the certain heads are not.
TEST(PlatePhoto, UncertainAnchorIsFlaggedAndKeptOutOfTheFigures)
{
    const RandomPlateScene r = randomPlateScene(13);
    const auto photo = renderSyntheticPlatePhoto(r.scene);
    ASSERT_TRUE(photo.ok()) << photo.error();
    MeasureOptions options;
    options.markerSideMm = r.scene.markerSideMm;
    if (r.targetsFromPlan)
        options.planTargetsMm = r.scene.targetsMm;
    const auto m = measureImplants(photo.value().image, options);
    ASSERT_TRUE(m.ok()) << m.error();
    const ImplantMeasurement &v = m.value();
    ASSERT_EQ(v.anchorConfidence.size(), v.anchors.size());
    const auto uncertain = static_cast<int>(std::count_if(v.anchorConfidence.begin(), v.anchorConfidence.end(),
                                                          [](const AnchorConfidence &c) { return c.uncertain; }));
    ASSERT_GE(uncertain, 1);
    EXPECT_EQ(v.uncertainCount, uncertain);
    EXPECT_EQ(v.certainCount + v.uncertainCount, static_cast<int>(v.errors.size()));
    std::vector<double> certain;
    for (const auto &e : v.errors) {
        EXPECT_EQ(e.uncertain, v.anchorConfidence[e.anchorIndex].uncertain);
        if (!e.uncertain)
            certain.push_back(e.errorMm);
    }
    ASSERT_FALSE(certain.empty());
    EXPECT_DOUBLE_EQ(v.maxErrorMm, *std::max_element(certain.begin(), certain.end()));
    EXPECT_DOUBLE_EQ(v.minErrorMm, *std::min_element(certain.begin(), certain.end()));
    EXPECT_NEAR(v.medianErrorMm, median(certain), 1e-12);

    const auto overlay = drawImplantOverlay(photo.value().image, v);
    ASSERT_TRUE(overlay.ok()) << overlay.error();
    // Amber (BGR 0, 128, 255) on the ring around an anchor, within a few px of its centre.
    auto amberNear = [&](cv::Point2d centre) {
        const int reach = 40;
        for (int y = std::max(0, int(centre.y) - reach); y < std::min(overlay.value().rows, int(centre.y) + reach); ++y)
            for (int x = std::max(0, int(centre.x) - reach); x < std::min(overlay.value().cols, int(centre.x) + reach); ++x) {
                const cv::Vec3b p = overlay.value().at<cv::Vec3b>(y, x);
                if (p[0] < 60 && std::abs(p[1] - 128) < 40 && p[2] > 215)
                    return true;
            }
        return false;
    };
    for (std::size_t a = 0; a < v.anchors.size(); ++a) {
        std::string why;
        for (const auto &reason : v.anchorConfidence[a].reasons)
            why += reason + "; ";
        if (v.anchorConfidence[a].uncertain) {
            EXPECT_FALSE(why.empty());
            EXPECT_TRUE(amberNear(v.anchors[a].centrePx)) << "uncertain anchor " << a + 1 << " (" << why << ") not amber";
        }
    }
}

// GIVEN a plan of 3 targets x 3 anchors (anchorsPerTarget) and a photo of its 9 heads
// WHEN the plan is said to want 4 per target, then 3
// THEN the first measurement warns that the photo shows 9 heads and the plan 12 (3 targets
//      x 4) and records the planned count; the second warns of nothing.
TEST(PlatePhoto, HeadCountOtherThanThePlansIsAWarning)
{
    TruthScene truth = makeTruthScene(6);
    const SyntheticPlatePhoto photo = renderTruthScene(truth);
    MeasureOptions options;
    options.planTargetsMm = truth.scene.targetsMm;
    options.matching = MatchRule::OptimalAssignment;
    const int targets = static_cast<int>(truth.scene.targetsMm.size());
    const int heads = static_cast<int>(truth.scene.anchorsMm.size());
    ASSERT_EQ(heads % targets, 0);
    options.anchorsPerTarget = heads / targets + 1;
    options.plannedAnchorCount = targets * options.anchorsPerTarget;
    const auto more = measureImplants(photo.image, options);
    ASSERT_TRUE(more.ok()) << more.error();
    EXPECT_EQ(more.value().plannedAnchorCount, targets * options.anchorsPerTarget);
    ASSERT_EQ(more.value().warnings.size(), 1u);
    EXPECT_EQ(more.value().warnings[0], "the photo shows " + std::to_string(heads) + " anchor heads, the plan " +
                                            std::to_string(options.plannedAnchorCount) + " (" + std::to_string(targets) +
                                            " targets x " + std::to_string(options.anchorsPerTarget) + ")");
    options.anchorsPerTarget = heads / targets;
    options.plannedAnchorCount = heads;
    const auto same = measureImplants(photo.image, options);
    ASSERT_TRUE(same.ok()) << same.error();
    EXPECT_TRUE(same.value().warnings.empty());
}

// The example photos in resources/photos/ (core/vision/README.md, "Example photos"): random
// plate scenes at fixed seeds, stored as JPEG of quality 90, each with its plan's targets
// (NAME.targets.json) and its marker's side as a lab measures it with calipers, to 0.01 mm
// (with targets from the plan, 0.1 mm of side is 0.06 mm of error 35 mm from the marker). The README's
// command for each is `coilpilot measure resources/photos/NAME.jpg --marker-mm SIDE
// --targets resources/photos/NAME.targets.json`. COILPILOT_WRITE_EXAMPLES=DIR renders the
// photos and writes the targets files into DIR again.
// GIVEN each example photo, its targets file and its marker's side as README gives them
// WHEN it is measured as that command measures it
// THEN every anchor is found and each error is within 0.02 mm of its truth.
TEST(PlatePhoto, ExamplePhotosMeasureWithinTheirTruth)
{
    struct Example {
        const char *name;
        std::uint64_t seed;
        double markerMm; ///< as README gives it
    };
    const char *writeTo = std::getenv("COILPILOT_WRITE_EXAMPLES");
    for (const Example &x : {Example{"pale-silicone", 20, 22.33}, Example{"tissue", 24, 20.04}, Example{"dim", 29, 23.00},
                             Example{"dark", 27, 24.82}}) {
        const RandomPlateScene r = randomPlateScene(x.seed);
        const std::string dir = std::string(COILPILOT_SOURCE_DIR "/resources/photos/");
        if (writeTo) {
            // The examples were made before the random scenes drew specks and phone lenses:
            // made again, they stay clean photos through a straight lens.
            SyntheticPlateScene scene = r.scene;
            scene.specks.clear();
            scene.distCoeffs.clear();
            const auto photo = renderSyntheticPlatePhoto(scene);
            ASSERT_TRUE(photo.ok()) << photo.error();
            ASSERT_TRUE(cv::imwrite(std::string(writeTo) + "/" + x.name + ".jpg", photo.value().image,
                                    {cv::IMWRITE_JPEG_QUALITY, 90}));
            std::ofstream targets(std::string(writeTo) + "/" + x.name + ".targets.json");
            targets << "{\"schema\": \"coilpilot.targets/1\", \"anchorsPerTarget\": "
                    << r.scene.anchorsMm.size() / r.scene.targetsMm.size() << ", \"targetsMm\": [";
            targets.precision(4);
            targets << std::fixed;
            for (std::size_t i = 0; i < r.scene.targetsMm.size(); ++i)
                targets << (i ? ", " : "") << "[" << r.scene.targetsMm[i].x << ", " << r.scene.targetsMm[i].y << "]";
            targets << "]}\n";
            std::printf("%s: marker %.3f mm\n", x.name, r.scene.markerSideMm);
            continue;
        }
        ASSERT_TRUE(r.targetsFromPlan) << x.name;
        EXPECT_NEAR(x.markerMm, r.scene.markerSideMm, 0.005) << x.name << ": README's marker side";
        const auto plan = readTargetsFile(dir + x.name + ".targets.json");
        ASSERT_TRUE(plan.ok()) << plan.error();
        MeasureOptions options;
        options.markerSideMm = x.markerMm;
        options.planTargetsMm = plan.value().targetsMm;
        options.anchorsPerTarget = plan.value().anchorsPerTarget.value_or(1);
        options.plannedAnchorCount = int(plan.value().targetsMm.size()) * options.anchorsPerTarget;
        const auto m = measureImplantPhoto(dir + x.name + ".jpg", options);
        ASSERT_TRUE(m.ok()) << x.name << ": " << m.error();
        EXPECT_EQ(m.value().anchors.size(), r.scene.anchorsMm.size()) << x.name;
        EXPECT_TRUE(m.value().warnings.empty()) << x.name << ": " << m.value().warnings.front();
        for (std::size_t i = 0; i < r.scene.anchorsMm.size(); ++i) {
            const cv::Point2d truth = r.scene.anchorsMm[i];
            const cv::Point2d target = r.scene.targetsMm[r.intendedTarget[i]];
            const auto e = std::find_if(m.value().errors.begin(), m.value().errors.end(), [&](const AnchorError &a) {
                return cv::norm(a.anchorMm - truth) < 0.75 && cv::norm(a.targetMm - target) < 0.75;
            });
            ASSERT_NE(e, m.value().errors.end()) << x.name << ": anchor " << i + 1 << " not measured";
            EXPECT_LE(std::abs(e->errorMm - cv::norm(truth - target)), 0.02) << x.name << ": anchor " << i + 1;
        }
        std::printf("%s (seed %llu): mean %.3f mm, median %.3f, max %.3f; %s\n", x.name,
                    static_cast<unsigned long long>(x.seed), m.value().meanErrorMm, m.value().medianErrorMm,
                    m.value().maxErrorMm, r.description.c_str());
    }
}
