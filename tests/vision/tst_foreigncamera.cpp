// SPDX-License-Identifier: BSD-3-Clause
// Plate photos made by a camera model that is not ours. The renderer the other vision tests
// use (syntheticplatephoto.cpp) shares the measurement's ideas of coverage, tone and lens by
// construction. These photos are drawn with OpenCV's own primitives (anti-aliased circles
// and ellipses, cv::aruco::drawMarker) on a fine plate canvas, imaged through OpenCV's camera
// model (cv::undistortPoints for the lens, cv::remap, cv::resize with INTER_AREA for the
// pixels' area), encoded with tone curves the measurement was not written against (a pure
// 2.2 power law, Rec. 709, a filmic shoulder) and stored through OpenCV's JPEG writer.
// Re-run scenes with COILPILOT_FOREIGN_SEEDS=N or FIRST-LAST (and COILPILOT_FOREIGN_WRITE=DIR for
// their photos, foreign-N.png).
#include "core/vision/platephoto.h"
#include "tests/support/seedrange.h"

#include <opencv2/aruco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <optional>
#include <random>
#include <string>
#include <thread>

using namespace coil::vision;

namespace {

enum class Curve { Linear, Gamma22, Rec709, Filmic };

const char *curveName(Curve c)
{
    switch (c) {
    case Curve::Linear: return "linear";
    case Curve::Gamma22: return "gamma 2.2";
    case Curve::Rec709: return "Rec. 709";
    case Curve::Filmic: return "filmic";
    }
    return "?";
}

double encode(Curve c, double v)
{
    v = std::clamp(v, 0.0, 1.0);
    switch (c) {
    case Curve::Linear: return v;
    case Curve::Gamma22: return std::pow(v, 1 / 2.2);
    case Curve::Rec709: return v < 0.018 ? 4.5 * v : 1.099 * std::pow(v, 0.45) - 0.099;
    case Curve::Filmic: {
        // A soft toe and a shoulder (x(a x + b) / (x(a x + c) + d), as game engines tone map),
        // normalised to 1 at full scale, then the display gamma.
        auto f = [](double x) { return x * (2.51 * x + 0.03) / (x * (2.43 * x + 0.59) + 0.14); };
        return std::pow(f(0.6 * v) / f(0.6), 1 / 2.2);
    }
    }
    return v;
}

struct ForeignScene {
    std::uint64_t seed = 1;
    cv::Size imageSize{1280, 960};
    std::vector<cv::Point2d> targetsMm, anchorsMm;
    std::vector<int> targetOf; // per anchor
    struct Speck {
        cv::Point2d centreMm;
        double lengthMm, widthMm, angleDeg;
    };
    std::vector<Speck> specks;
    double plate = 0.5, ink = 0.08, face = 0.9, bore = 0.1, paper = 0.92, markInk = 0.04;
    double pxPerMm = 12.0, distanceMm = 300.0, tiltDeg = 0.0, tiltAzimuthDeg = 0.0, rollDeg = 0.0;
    cv::Point2d viewCentreMm;
    double k1 = 0.0, k2 = 0.0;
    double blurPx = 1.0, noise = 1.5, gradient = 0.0, gradientAzimuthDeg = 0.0;
    Curve curve = Curve::Gamma22;
    int jpegQuality = 90;
    bool withCalibration = false;

    cv::Matx33d cameraMatrix() const
    {
        const double f = pxPerMm * distanceMm;
        return {f, 0, (imageSize.width - 1) / 2.0, 0, f, (imageSize.height - 1) / 2.0, 0, 0, 1};
    }
    std::vector<double> distCoeffs() const { return {k1, k2, 0, 0}; }

    std::string describe() const
    {
        char text[400];
        std::snprintf(text, sizeof text,
                      "foreign scene %llu: %dx%d, %.1f px/mm at %.0f mm, tilt %.1f deg, k1 %.3f%s, blur %.2f px, "
                      "noise %.1f, %s, JPEG q%d, plate %.2f ink %.2f, %zu anchors, %zu specks",
                      static_cast<unsigned long long>(seed), imageSize.width, imageSize.height, pxPerMm, distanceMm,
                      tiltDeg, k1, withCalibration ? " (calibrated)" : "", blurPx, noise, curveName(curve),
                      jpegQuality, plate, ink, anchorsMm.size(), specks.size());
        return text;
    }
};

ForeignScene drawScene(std::uint64_t seed)
{
    std::mt19937_64 rng(seed * 7919 + 13);
    auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
    auto chance = [&](double p) { return uniform(0, 1) < p; };
    ForeignScene s;
    s.seed = seed;
    s.imageSize = chance(0.3) ? cv::Size(1920, 1080) : cv::Size(1280, 960);
    // The short side covers 80-107 mm: the marker and the ring beside it, whatever the tilt.
    s.pxPerMm = uniform(0.75, 1.0) * s.imageSize.height / 80.0;
    s.tiltDeg = uniform(0, 18);
    s.tiltAzimuthDeg = uniform(0, 360);
    s.rollDeg = uniform(-180, 180);
    s.plate = chance(0.3) ? uniform(0.7, 0.85) : uniform(0.3, 0.6);
    s.ink = uniform(0.03, 0.12);
    // The heads' faces brighter than the plate (README's conventions: by a few grey levels).
    s.face = std::min(0.98, s.plate + uniform(0.12, 0.4));
    s.bore = uniform(0.05, 0.15);
    s.blurPx = uniform(0.6, 1.6);
    s.noise = uniform(0.5, 2.5);
    s.gradient = uniform(0, 0.15);
    s.gradientAzimuthDeg = uniform(0, 360);
    const Curve curves[] = {Curve::Linear, Curve::Gamma22, Curve::Rec709, Curve::Filmic};
    s.curve = curves[std::uniform_int_distribution<int>(0, 3)(rng)];
    s.jpegQuality = chance(0.2) ? 0 : std::uniform_int_distribution<int>(75, 97)(rng);
    // A third are a phone close over the plate with a wide lens nobody corrected; half of
    // those are measured with the lens's calibration.
    if (chance(0.33)) {
        s.distanceMm = s.imageSize.width / s.pxPerMm;
        s.k1 = uniform(-0.14, -0.06);
        s.k2 = uniform(0.0, 0.03);
        s.withCalibration = chance(0.5);
        s.tiltDeg = std::min(s.tiltDeg, 8.0);
    } else {
        s.distanceMm = uniform(250, 600);
    }

    // Nine targets on a ring beside the marker, an anchor 1.9-3 mm from each (its dot in
    // view); a few only 1.35-1.6 mm away, their heads over part of the dot.
    const double ringAngle = uniform(0, 2 * CV_PI);
    const double ringRadius = uniform(10, 13);
    // The targets at least 22 mm from the marker's centre: 3 mm past its paper's corner (its
    // half side is 13.3 mm), 8.7 mm past its edges.
    const cv::Point2d ringCentre = (22.0 + ringRadius) * cv::Point2d(std::cos(ringAngle), std::sin(ringAngle));
    s.viewCentreMm = 0.45 * ringCentre;
    const double phase = uniform(0, 2 * CV_PI);
    for (int i = 0; i < 9; ++i) {
        const double a = phase + 2 * CV_PI * i / 9;
        const cv::Point2d t = ringCentre + ringRadius * cv::Point2d(std::cos(a), std::sin(a));
        const double d = chance(0.15) ? uniform(1.35, 1.6) : uniform(1.9, 3.0);
        const double b = uniform(0, 2 * CV_PI);
        s.targetsMm.push_back(t);
        s.anchorsMm.push_back(t + d * cv::Point2d(std::cos(b), std::sin(b)));
        s.targetOf.push_back(i);
    }
    // Specks: 2:1 or 3:1 dark smears about a dot's size, clear of every mark.
    const int specks = std::uniform_int_distribution<int>(0, 3)(rng);
    for (int tries = 0; static_cast<int>(s.specks.size()) < specks && tries < 200; ++tries) {
        const cv::Point2d c = ringCentre + uniform(0, ringRadius + 6) * cv::Point2d(std::cos(uniform(0, 7)), std::sin(uniform(0, 7)));
        bool clear = std::abs(c.x) > 16.5 || std::abs(c.y) > 16.5;
        for (const auto &p : s.targetsMm)
            clear = clear && cv::norm(p - c) > 3.5;
        for (const auto &p : s.anchorsMm)
            clear = clear && cv::norm(p - c) > 3.5;
        if (clear) {
            const double length = uniform(1.6, 2.4);
            s.specks.push_back({c, length, length / uniform(2.0, 3.0), uniform(0, 180)});
        }
    }
    return s;
}

// The plate drawn with OpenCV's primitives on a canvas of kCanvasPxPerMm, linear reflectance.
constexpr double kCanvasPxPerMm = 30.0;
constexpr double kCanvasHalfMm = 60.0;
constexpr int kShift = 4; // sub-pixel bits of the drawing calls

cv::Mat1f drawCanvas(const ForeignScene &s)
{
    const int side = static_cast<int>(2 * kCanvasHalfMm * kCanvasPxPerMm);
    cv::Mat1f canvas(side, side, static_cast<float>(s.plate));
    auto px = [](cv::Point2d mm) {
        const double k = kCanvasPxPerMm * (1 << kShift);
        return cv::Point(static_cast<int>(std::lround((mm.x + kCanvasHalfMm) * k - 0.5 * (1 << kShift))),
                         static_cast<int>(std::lround((mm.y + kCanvasHalfMm) * k - 0.5 * (1 << kShift))));
    };
    auto len = [](double mm) { return static_cast<int>(std::lround(mm * kCanvasPxPerMm * (1 << kShift))); };
    // The marker (20 mm, cells of 100 canvas px) on its paper (one cell of margin).
    const int cellPx = static_cast<int>(20.0 / 6 * kCanvasPxPerMm);
    cv::Mat bits;
    cv::aruco::drawMarker(cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50), 0, 6 * cellPx, bits, 1);
    const int origin = side / 2 - 4 * cellPx;
    canvas(cv::Rect(origin, origin, 8 * cellPx, 8 * cellPx)).setTo(s.paper);
    cv::Mat1f marker;
    bits.convertTo(marker, CV_32F, (s.paper - s.markInk) / 255.0, s.markInk);
    marker.copyTo(canvas(cv::Rect(origin + cellPx, origin + cellPx, 6 * cellPx, 6 * cellPx)));
    for (const auto &t : s.targetsMm)
        cv::circle(canvas, px(t), len(0.75), s.ink, cv::FILLED, cv::LINE_AA, kShift);
    for (const auto &k : s.specks)
        cv::ellipse(canvas, cv::RotatedRect(cv::Point2f(px(k.centreMm)) / float(1 << kShift),
                                            cv::Size2f(float(k.lengthMm * kCanvasPxPerMm), float(k.widthMm * kCanvasPxPerMm)),
                                            float(k.angleDeg)),
                    s.ink, cv::FILLED, cv::LINE_AA);
    for (const auto &a : s.anchorsMm) {
        cv::circle(canvas, px(a), len(1.0), s.face, cv::FILLED, cv::LINE_AA, kShift);
        cv::circle(canvas, px(a), len(0.5), s.bore, cv::FILLED, cv::LINE_AA, kShift);
    }
    return canvas;
}

// The photo: each photo pixel (3 x 3 samples) looks through the lens (undistorted by
// OpenCV) along its ray to the plate, blurred, lit, noisy, tone-encoded, 8-bit, maybe JPEG.
cv::Mat imagePhoto(const ForeignScene &s)
{
    const cv::Mat1f canvas = drawCanvas(s);
    // The camera: above viewCentre at distanceMm, tilted toward the azimuth, rolled about its axis.
    const double tilt = s.tiltDeg * CV_PI / 180, az = s.tiltAzimuthDeg * CV_PI / 180, roll = s.rollDeg * CV_PI / 180;
    cv::Matx33d rollM, tiltM;
    cv::Rodrigues(cv::Vec3d(0, 0, roll), rollM);
    cv::Rodrigues(cv::Vec3d(-std::sin(az), std::cos(az), 0) * tilt, tiltM);
    const cv::Matx33d camToWorld = tiltM * rollM; // the camera's axes in the plate frame
    const cv::Vec3d axis = camToWorld * cv::Vec3d(0, 0, 1);
    const cv::Vec3d centre = cv::Vec3d(s.viewCentreMm.x, s.viewCentreMm.y, 0) - s.distanceMm * axis;
    // A strip of kStripRows photo rows at a time (3 x 3 samples each), to keep the memory small.
    constexpr int kSuper = 3, kStripRows = 60;
    const int bigWidth = s.imageSize.width * kSuper;
    cv::Mat1f radiance(s.imageSize);
    for (int top = 0; top < s.imageSize.height; top += kStripRows) {
        const int rows = std::min(kStripRows, s.imageSize.height - top);
        std::vector<cv::Point2f> pixels;
        pixels.reserve(static_cast<std::size_t>(rows * kSuper * bigWidth));
        for (int y = top * kSuper; y < (top + rows) * kSuper; ++y)
            for (int x = 0; x < bigWidth; ++x)
                pixels.emplace_back((x + 0.5f) / kSuper - 0.5f, (y + 0.5f) / kSuper - 0.5f);
        std::vector<cv::Point2f> rays;
        cv::undistortPoints(pixels, rays, s.cameraMatrix(), s.distCoeffs(), cv::noArray(), cv::noArray(),
                            cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 40, 1e-9));
        cv::Mat2f map(rows * kSuper, bigWidth);
        for (std::size_t i = 0; i < rays.size(); ++i) {
            const cv::Vec3d d = camToWorld * cv::Vec3d(rays[i].x, rays[i].y, 1);
            const double t = -centre[2] / d[2];
            const double xMm = centre[0] + t * d[0], yMm = centre[1] + t * d[1];
            map(int(i) / bigWidth, int(i) % bigWidth) =
                cv::Vec2f(static_cast<float>((xMm + kCanvasHalfMm) * kCanvasPxPerMm - 0.5),
                          static_cast<float>((yMm + kCanvasHalfMm) * kCanvasPxPerMm - 0.5));
        }
        cv::Mat1f fine;
        cv::remap(canvas, fine, map, cv::noArray(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
        cv::Mat1f strip = radiance.rowRange(top, top + rows);
        cv::resize(fine, strip, strip.size(), 0, 0, cv::INTER_AREA);
    }
    cv::GaussianBlur(radiance, radiance, cv::Size(0, 0), s.blurPx);
    std::mt19937_64 rng(s.seed);
    std::normal_distribution<double> noise(0.0, s.noise / 255.0);
    const cv::Point2d g(std::cos(s.gradientAzimuthDeg * CV_PI / 180), std::sin(s.gradientAzimuthDeg * CV_PI / 180));
    const cv::Point2d mid((s.imageSize.width - 1) / 2.0, (s.imageSize.height - 1) / 2.0);
    const double halfDiagonal = cv::norm(mid);
    cv::Mat1b encoded(s.imageSize);
    for (int y = 0; y < s.imageSize.height; ++y) {
        for (int x = 0; x < s.imageSize.width; ++x) {
            const double light = 0.85 * (1 + s.gradient * (cv::Point2d(x, y) - mid).dot(g) / halfDiagonal);
            encoded(y, x) = cv::saturate_cast<uchar>(255 * encode(s.curve, radiance(y, x) * light + noise(rng)));
        }
    }
    cv::Mat bgr;
    cv::cvtColor(encoded, bgr, cv::COLOR_GRAY2BGR);
    if (s.jpegQuality > 0) {
        std::vector<uchar> bytes;
        cv::imencode(".jpg", bgr, bytes, {cv::IMWRITE_JPEG_QUALITY, s.jpegQuality});
        bgr = cv::imdecode(bytes, cv::IMREAD_COLOR);
    }
    return bgr;
}

struct Score {
    std::vector<double> deltas;
    int photos = 0, refused = 0, lensScenes = 0, lensSaid = 0, missed = 0, falseMarks = 0, uncertain = 0;
    double worst = 0;
    std::string worstScene;
    std::map<std::string, int> reasons; // why anchors were uncertain, without their figures
};

double median(std::vector<double> v)
{
    if (v.empty())
        return 0;
    std::sort(v.begin(), v.end());
    return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

bool saysLens(const ImplantMeasurement &m)
{
    return std::any_of(m.warnings.begin(), m.warnings.end(),
                       [](const std::string &w) { return w.find("lens bends") != std::string::npos; });
}

void check(const ForeignScene &s, const coil::Result<ImplantMeasurement> &result, bool fromPlan, Score &score)
{
    ++score.photos;
    const bool bendingLens = s.k1 != 0 && !s.withCalibration;
    score.lensScenes += bendingLens;
    const std::string where = s.describe() + (fromPlan ? " (plan)" : " (dots)");
    if (!result.ok()) {
        ++score.refused;
        if (bendingLens && result.error().find("lens bends") != std::string::npos) {
            ++score.lensSaid;
            return;
        }
        ADD_FAILURE() << where << ": " << result.error();
        return;
    }
    const ImplantMeasurement &m = result.value();
    if (bendingLens) {
        score.lensSaid += saysLens(m);
    } else {
        EXPECT_FALSE(saysLens(m)) << where << ": a lens warning where no bend is left";
    }
    auto nearest = [](const std::vector<cv::Point2d> &points, cv::Point2d p) {
        std::size_t best = 0;
        for (std::size_t i = 1; i < points.size(); ++i)
            if (cv::norm(points[i] - p) < cv::norm(points[best] - p))
                best = i;
        return best;
    };
    // Every mark found where it is (a lens nobody corrected may move or lose them: it is said).
    const double placeTolerance = bendingLens ? 5.0 : 0.15;
    for (const auto &a : m.anchors)
        score.falseMarks += cv::norm(s.anchorsMm[nearest(s.anchorsMm, a.centreMm)] - a.centreMm) > placeTolerance;
    if (!fromPlan)
        for (const auto &t : m.targets)
            score.falseMarks += cv::norm(s.targetsMm[nearest(s.targetsMm, t.centreMm)] - t.centreMm) > placeTolerance;
    if (!bendingLens) {
        score.missed += static_cast<int>(s.anchorsMm.size() - m.errors.size());
        EXPECT_EQ(m.errors.size(), s.anchorsMm.size()) << where << ": anchors measured";
        EXPECT_EQ(m.targets.size(), s.targetsMm.size()) << where << ": targets";
    }
    for (const auto &e : m.errors) {
        const std::size_t a = nearest(s.anchorsMm, e.anchorMm);
        const double truth = cv::norm(s.anchorsMm[a] - s.targetsMm[static_cast<std::size_t>(s.targetOf[a])]);
        const double delta = std::abs(e.errorMm - truth);
        if (e.uncertain) {
            ++score.uncertain;
            for (const auto &r : m.anchorConfidence[static_cast<std::size_t>(e.anchorIndex)].reasons)
                ++score.reasons[r.substr(0, r.find_first_of("0123456789"))];
            continue;
        }
        score.deltas.push_back(delta);
        EXPECT_LE(delta, 0.1) << where << ": anchor at (" << e.anchorMm.x << ", " << e.anchorMm.y
                              << ") reported certain at " << e.errorMm << " mm, truly " << truth;
        if (delta > score.worst) {
            score.worst = delta;
            score.worstScene = where;
        }
    }
}

} // namespace

// GIVEN 52 plate photos made by OpenCV's drawing, camera and JPEG code (not our renderer),
//       through tone curves the measurement was not written for, some through a wide lens,
//       some with specks, some with dots partly under their heads
// WHEN each is measured with the dots it shows and with the targets from the plan
// THEN every mark is found where it is, no speck is a target, the certain anchors' errors
//      are within 0.1 mm of the truth (median within 0.02 mm), no lens is reported where the
//      bend is calibrated away or absent, and an uncorrected lens is said on most photos
//      through it (on the rest its bend is within the edges' noise and moves nothing past
//      the bound: the anchors it may move are uncertain).
TEST(ForeignCamera, PhotosFromAnotherCameraModelMeasureRight)
{
    // Scene 52 is a phone's lens (k1 -0.115) whose bend the marker shows at only 4.4 standard
    // errors; it once left an anchor 40 mm away certain and 0.11 mm off.
    const auto seeds = coil::testing::seedRange("COILPILOT_FOREIGN_SEEDS", 1, 52);
    const std::uint64_t first = seeds.first, last = seeds.second;
    const char *writeTo = std::getenv("COILPILOT_FOREIGN_WRITE");
    // Rendered and measured on every core; checked on the test's thread, in seed order.
    struct Measured {
        ForeignScene scene;
        std::optional<coil::Result<ImplantMeasurement>> withDots, withPlan;
    };
    std::vector<Measured> results(last - first + 1);
    std::atomic<std::uint64_t> next{first};
    std::vector<std::thread> workers;
    for (unsigned w = 0; w < std::max(1u, std::thread::hardware_concurrency()); ++w) {
        workers.emplace_back([&] {
            for (std::uint64_t seed = next++; seed <= last; seed = next++) {
                Measured &r = results[seed - first];
                r.scene = drawScene(seed);
                const cv::Mat photo = imagePhoto(r.scene);
                if (writeTo && *writeTo)
                    cv::imwrite(std::string(writeTo) + "/foreign-" + std::to_string(seed) + ".png", photo);
                MeasureOptions options;
                if (r.scene.withCalibration)
                    options.calibration = CameraCalibration{r.scene.cameraMatrix(), r.scene.distCoeffs(), r.scene.imageSize};
                r.withDots = measureImplants(photo, options);
                options.planTargetsMm = r.scene.targetsMm;
                r.withPlan = measureImplants(photo, options);
            }
        });
    }
    for (auto &t : workers)
        t.join();
    Score dots, plan;
    for (const Measured &r : results) {
        check(r.scene, *r.withDots, false, dots);
        check(r.scene, *r.withPlan, true, plan);
    }
    for (const auto *score : {&dots, &plan}) {
        std::printf("%s: %d photos, %d refused, median %.4f mm, worst %.4f mm (%s), %d uncertain, %d missed, "
                    "%d false, lens said on %d of %d\n",
                    score == &dots ? "dots" : "plan", score->photos, score->refused, median(score->deltas),
                    score->worst, score->worstScene.c_str(), score->uncertain, score->missed, score->falseMarks,
                    score->lensSaid, score->lensScenes);
        for (const auto &[why, n] : score->reasons)
            std::printf("  %d uncertain: %s...\n", n, why.c_str());
        if (score->photos >= 20) { // a median over the sweep, not over one re-run photo
            EXPECT_LE(median(score->deltas), 0.02);
        }
        EXPECT_EQ(score->falseMarks, 0);
        // Over 250 seeds the bend was said on 33 of 46 photos through an uncorrected lens.
        if (score->lensScenes >= 4) {
            EXPECT_GE(3 * score->lensSaid, score->lensScenes);
        }
    }
}
