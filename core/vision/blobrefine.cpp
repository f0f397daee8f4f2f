// SPDX-License-Identifier: BSD-3-Clause
#include "blobrefine.h"

#include "bilinear.h"

#include "circlefit.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <optional>

namespace coil::vision {

namespace {

constexpr int kRays = 72;
// Profiles are sampled every half photo pixel and differentiated with a derivative-of-
// Gaussian of one photo pixel's sigma: smooth enough for sensor noise, and symmetric, so a
// blurred edge's peak stays where the edge is.
constexpr double kSamplesPerPx = 2.0;
constexpr int kKernelHalf = 6;

std::array<double, 2 * kKernelHalf + 1> derivativeKernel()
{
    const double sigma = kSamplesPerPx;
    std::array<double, 2 * kKernelHalf + 1> w{};
    double norm = 0;
    for (int j = -kKernelHalf; j <= kKernelHalf; ++j) {
        w[j + kKernelHalf] = j * std::exp(-j * j / (2 * sigma * sigma));
        norm += j * w[j + kKernelHalf];
    }
    // Normalised so that a ramp of slope g per sample gives g.
    for (auto &v : w)
        v /= norm;
    return w;
}

// The centre of the peak of `slope` at `best` within [from, to): the centroid of its part
// above half the maximum. It uses the whole width of a blurred edge's response, so the noise
// averages out however wide the blur, and it is unbiased for a symmetric peak. nullopt when
// the peak runs into the ends of the search.
std::optional<double> peakCentre(const std::vector<double> &slope, int from, int to, int best)
{
    if (best < 0)
        return std::nullopt;
    const double half = 0.5 * slope[best];
    int lo = best, hi = best;
    while (lo > from && slope[lo - 1] > half)
        --lo;
    while (hi < to - 1 && slope[hi + 1] > half)
        ++hi;
    if (lo == from || hi == to - 1)
        return std::nullopt;
    double sum = 0, moment = 0;
    for (int i = lo; i <= hi; ++i) {
        sum += slope[i] - half;
        moment += (slope[i] - half) * i;
    }
    return moment / sum;
}

double median(std::vector<double> v)
{
    if (v.empty())
        return 0;
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
}

// Grey values on rings between rMin and rMax around the centre (plate mm).
std::vector<double> ringValues(const cv::Mat &gray, const MarkerFrame &frame, cv::Point2d centreMm,
                               double rMinMm, double rMaxMm)
{
    std::vector<double> values;
    for (int ring = 0; ring < 4; ++ring) {
        const double r = rMinMm + (rMaxMm - rMinMm) * (ring + 0.5) / 4;
        for (int a = 0; a < 32; ++a) {
            const double t = 2 * std::numbers::pi * (a + 0.5 * ring) / 32;
            double v = 0;
            if (sampleBilinear(gray, frame.toPhotoPx(centreMm + r * cv::Point2d(std::cos(t), std::sin(t))), v))
                values.push_back(v);
        }
    }
    return values;
}

bool insideAny(const std::vector<PlateDisc> &masks, cv::Point2d p)
{
    return std::any_of(masks.begin(), masks.end(), [&](const PlateDisc &m) {
        return cv::norm(p - m.centreMm) < m.radiusMm + 0.1;
    });
}

} // namespace

std::optional<RefinedBlob> refineBlob(const cv::Mat &grayFull, const MarkerFrame &frame,
                                      cv::Point2d roughMm, BlobKind kind, double diameterMm,
                                      double boreDiameterMm, const std::vector<PlateDisc> &masks,
                                      std::optional<double> knownRadiusMm)
{
    static const auto kernel = derivativeKernel();
    const bool dark = kind == BlobKind::DarkDot;
    const double nominal = diameterMm / 2;
    // Outward, a dot's edge gets brighter, a head's rim darker. The head's search starts
    // beyond its bore, whose edge rises the other way.
    const int polarity = dark ? 1 : -1;
    const double rhoMin = (dark ? 0.2 : 0.65) * nominal;
    const double rhoMax = 1.6 * nominal;

    cv::Point2d centre = roughMm;
    std::optional<CircleFit> fit;
    int covered = 0;
    for (int pass = 0; pass < 3; ++pass) {
        const double pxPerMm = frame.pxPerMmAt(centre);
        if (!(pxPerMm > 0) || !frame.inFront(centre))
            return std::nullopt;
        const double stepMm = 1.0 / (kSamplesPerPx * pxPerMm);
        const int inner = static_cast<int>(std::ceil((rhoMax - rhoMin) / stepMm)) + 1;
        const int samples = inner + 2 * kKernelHalf;
        // An edge must rise by a couple of grey levels per pixel: below that it is noise.
        const double minSlope = 2.0 / kSamplesPerPx;

        std::vector<cv::Point2d> edges;
        covered = 0;
        std::vector<double> profile(samples), slope(samples);
        for (int a = 0; a < kRays; ++a) {
            const double t = 2 * std::numbers::pi * a / kRays;
            const cv::Point2d dir(std::cos(t), std::sin(t));
            bool inside = true;
            for (int k = 0; k < samples && inside; ++k) {
                const double rho = rhoMin + (k - kKernelHalf) * stepMm;
                inside = sampleBilinear(grayFull, frame.toPhotoPx(centre + rho * dir), profile[k]);
            }
            if (!inside)
                continue;
            int best = -1;
            double bestSlope = minSlope;
            for (int k = kKernelHalf; k < samples - kKernelHalf; ++k) {
                double s = 0;
                for (int j = -kKernelHalf; j <= kKernelHalf; ++j)
                    s += kernel[j + kKernelHalf] * profile[k + j];
                slope[k] = polarity * s;
                if (slope[k] > bestSlope) {
                    bestSlope = slope[k];
                    best = k;
                }
            }
            const auto peak = peakCentre(slope, kKernelHalf, samples - kKernelHalf, best);
            if (!peak)
                continue;
            const double rho = rhoMin + (*peak - kKernelHalf) * stepMm;
            const cv::Point2d edge = centre + rho * dir;
            if (insideAny(masks, edge))
                ++covered;
            else
                edges.push_back(edge);
        }
        // Tight: a rim's edges scatter by a fraction of a pixel, while the edge of an occluder
        // across the blob strays from any circle of the blob's size by more.
        const double toleranceMm = std::max(0.6 / pxPerMm, 0.04);
        fit = knownRadiusMm ? fitCircleOfRadius(edges, *knownRadiusMm, toleranceMm)
                            : fitCircleRobust(edges, 0.6 * nominal, 1.4 * nominal, toleranceMm);
        if (!fit)
            return std::nullopt;
        centre = fit->centre;
    }

    // Of the rim not under a masked disc, this much must lie on the circle.
    const double inlierFraction = static_cast<double>(fit->inliers) / std::max(1, kRays - covered);
    if (inlierFraction < (dark ? 0.4 : 0.5))
        return std::nullopt;

    const double r = fit->radius;
    const double outside = median(ringValues(grayFull, frame, centre, 1.3 * r, 1.7 * r));
    if (dark) {
        const double inside = median(ringValues(grayFull, frame, centre, 0.0, 0.5 * r));
        if (!(inside < 0.75 * outside))
            return std::nullopt;
    } else {
        const double bore = boreDiameterMm / 2;
        const double rimFrom = bore > 0 ? bore + 0.25 * (r - bore) : 0.2 * r;
        const double rim = median(ringValues(grayFull, frame, centre, rimFrom, 0.85 * r));
        if (!(rim > 1.15 * outside))
            return std::nullopt;
        if (bore > 0) {
            const double hole = median(ringValues(grayFull, frame, centre, 0.0, 0.6 * bore));
            if (!(hole < 0.8 * rim))
                return std::nullopt;
        }
    }
    return RefinedBlob{centre, r, inlierFraction};
}

} // namespace coil::vision
