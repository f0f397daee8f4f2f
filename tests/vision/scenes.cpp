// SPDX-License-Identifier: BSD-3-Clause
#include "scenes.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

namespace coil::vision::testing {

namespace {

constexpr double kPi = std::numbers::pi;

cv::Point2d polar(double radius, double angle)
{
    return {radius * std::cos(angle), radius * std::sin(angle)};
}

// Anchors around their targets at the given error range, no two heads touching.
bool placeAnchors(TruthScene &t, std::mt19937_64 &rng, double minErrorMm, double maxErrorMm)
{
    std::uniform_real_distribution<double> error(minErrorMm, maxErrorMm), angle(0, 2 * kPi);
    const double minGap = t.scene.anchorHeadDiameterMm + 0.4;
    t.scene.anchorsMm.clear();
    for (const int target : t.intendedTarget) {
        bool placed = false;
        for (int attempt = 0; attempt < 200 && !placed; ++attempt) {
            cv::Point2d a;
            if (target >= 0) {
                a = t.scene.targetsMm[target] + polar(error(rng), angle(rng));
            } else {
                // A stray anchor: well away from every target and from the marker.
                a = t.scene.targetsMm[0] + polar(std::uniform_real_distribution<double>(9, 12)(rng), angle(rng));
                const bool nearTarget = std::any_of(t.scene.targetsMm.begin(), t.scene.targetsMm.end(),
                                                    [&](cv::Point2d p) { return cv::norm(p - a) < 8.0; });
                if (nearTarget || (std::abs(a.x) < 17 && std::abs(a.y) < 17))
                    continue;
            }
            placed = std::all_of(t.scene.anchorsMm.begin(), t.scene.anchorsMm.end(),
                                 [&](cv::Point2d b) { return cv::norm(a - b) >= minGap; });
            if (placed)
                t.scene.anchorsMm.push_back(a);
        }
        if (!placed)
            return false;
    }
    return true;
}

} // namespace

TruthScene makeTruthScene(int seed, cv::Size imageSize)
{
    std::mt19937_64 rng(static_cast<std::uint64_t>(seed) * 7919u);
    auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };

    TruthScene t;
    SyntheticPlateScene &s = t.scene;
    s.imageSize = imageSize;
    s.seed = static_cast<std::uint64_t>(seed);
    t.targetsFromPlan = seed % 2 == 1;

    switch (seed % 3) {
    case 0: {
        // The paper's protocol: three targets on a circle, three anchors aimed at each.
        t.layout = "paper: 3 targets x 3 anchors";
        const cv::Point2d centre(uniform(30, 36), uniform(-4, 4));
        const double turn = uniform(0, 2 * kPi);
        for (int i = 0; i < 3; ++i)
            s.targetsMm.push_back(centre + polar(12.0, turn + 2 * kPi * i / 3));
        t.intendedTarget = {0, 0, 0, 1, 1, 1, 2, 2, 2};
        break;
    }
    case 1: {
        t.layout = "scattered: 6 targets x 1 anchor";
        while (s.targetsMm.size() < 6) {
            const cv::Point2d p(uniform(20, 52), uniform(-20, 20));
            if (std::all_of(s.targetsMm.begin(), s.targetsMm.end(), [&](cv::Point2d q) { return cv::norm(p - q) > 10; }))
                s.targetsMm.push_back(p);
        }
        t.intendedTarget = {0, 1, 2, 3, 4, 5};
        break;
    }
    default: {
        t.layout = "ring: 5 targets x 1 anchor + 1 stray";
        const cv::Point2d centre(uniform(36, 40), uniform(-3, 3));
        const double turn = uniform(0, 2 * kPi);
        for (int i = 0; i < 5; ++i)
            s.targetsMm.push_back(centre + polar(16.0, turn + 2 * kPi * i / 5));
        t.intendedTarget = {0, 1, 2, 3, 4, -1};
        break;
    }
    }

    // The camera sees the marker's paper and every mark with room to spare.
    std::vector<cv::Point2d> extent = s.targetsMm;
    for (const double x : {-14.0, 14.0}) {
        for (const double y : {-14.0, 14.0})
            extent.emplace_back(x, y);
    }
    cv::Point2d lo(1e9, 1e9), hi(-1e9, -1e9);
    for (const auto &p : extent) {
        lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)};
        hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
    }
    s.viewCentreMm = (lo + hi) / 2;
    double radiusMm = 0;
    for (const auto &p : extent)
        radiusMm = std::max(radiusMm, cv::norm(p - s.viewCentreMm) + 4.0);
    s.pxPerMm = 0.75 * std::min(imageSize.width, imageSize.height) / 2 / radiusMm;

    s.distanceMm = uniform(220, 400);
    s.tiltDeg = uniform(0, 25);
    s.tiltAzimuthDeg = uniform(0, 360);
    s.rollDeg = uniform(0, 360);
    s.blurSigmaPx = uniform(0.6, 1.8);
    s.noiseSigma = uniform(1, 6);
    s.lightingGradient = uniform(0, 0.4);
    s.lightingAzimuthDeg = uniform(0, 360);
    s.vignetting = uniform(0, 0.3);
    s.glare = seed % 4 == 3 ? 0.0 : uniform(0.5, 2.5);
    if (!t.targetsFromPlan) {
        s.occludedTarget = 0;
        s.occludedFraction = uniform(0.2, 0.35);
    }
    if (!placeAnchors(t, rng, t.targetsFromPlan ? 0.3 : 1.2, 3.0))
        throw std::runtime_error("scene " + std::to_string(seed) + ": no room for the anchors");
    return t;
}

SyntheticPlatePhoto renderTruthScene(TruthScene &truth)
{
    std::mt19937_64 rng(truth.scene.seed + 1000);
    for (int attempt = 0; attempt < 50; ++attempt) {
        auto photo = renderSyntheticPlatePhoto(truth.scene);
        if (!photo)
            throw std::runtime_error(photo.error());
        const auto &strip = photo.value().occluderMm;
        bool clear = true;
        if (!strip.empty()) {
            std::vector<cv::Point2f> polygon(strip.begin(), strip.end());
            for (const auto &a : truth.scene.anchorsMm) {
                const double inside = cv::pointPolygonTest(polygon, cv::Point2f(a), true);
                clear = clear && -inside > truth.scene.anchorHeadDiameterMm / 2 + 0.3;
            }
        }
        if (clear)
            return std::move(photo).value();
        const bool plan = truth.targetsFromPlan;
        if (!placeAnchors(truth, rng, plan ? 0.3 : 1.2, 3.0))
            break;
    }
    throw std::runtime_error("scene " + std::to_string(truth.scene.seed) + ": the strip covers an anchor");
}

} // namespace coil::vision::testing
