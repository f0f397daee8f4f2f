// SPDX-License-Identifier: BSD-3-Clause
#include "blobrefine.h"

#include "bilinear.h"

#include "circlefit.h"
#include "lightlevel.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <optional>

namespace coil::vision {

namespace {

constexpr int kRays = 72;
// A dot's circle with more than this of the ring just outside it as dark as the dot is not a dot.
constexpr double kMaxDarkBeyondFraction = 0.08;
// Profiles are sampled every half photo pixel and differentiated with a derivative-of-
// Gaussian of one photo pixel's sigma: smooth enough for sensor noise, and symmetric, so a
// blurred edge's peak stays where the edge is.
constexpr double kSamplesPerPx = 2.0;

// A derivative-of-Gaussian of sigma `sigmaSamples`, over three sigmas either side, normalised
// so that a ramp of slope g per sample gives g.
std::vector<double> derivativeKernel(double sigmaSamples)
{
    const int half = static_cast<int>(std::ceil(3 * sigmaSamples));
    std::vector<double> w(static_cast<std::size_t>(2 * half + 1));
    double norm = 0;
    for (int j = -half; j <= half; ++j) {
        w[static_cast<std::size_t>(j + half)] = j * std::exp(-j * j / (2 * sigmaSamples * sigmaSamples));
        norm += j * w[static_cast<std::size_t>(j + half)];
    }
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

double quantile(std::vector<double> v, double q)
{
    if (v.empty())
        return 0;
    const auto k = static_cast<std::ptrdiff_t>(q * (v.size() - 1));
    std::nth_element(v.begin(), v.begin() + k, v.end());
    return v[k];
}

double median(std::vector<double> v)
{
    return quantile(std::move(v), 0.5);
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
                                      std::optional<double> knownRadiusMm, const char **whyNot)
{
    static const std::vector<double> sharp = derivativeKernel(kSamplesPerPx);
    static const std::vector<double> smooth = derivativeKernel(2 * kSamplesPerPx);
    auto reject = [&](const char *why) -> std::optional<RefinedBlob> {
        if (whyNot)
            *whyNot = why;
        return std::nullopt;
    };
    const bool dark = kind == BlobKind::DarkDot;
    const double headRadius = diameterMm / 2;
    const double boreRadius = dark ? 0.0 : boreDiameterMm / 2;
    const bool onBore = boreRadius > 0;
    // The edge fitted: a dot's rim, a head's bore, or the outer edge of a head without one.
    const double nominal = onBore ? boreRadius : headRadius;
    // Outward, a dot's and a bore's edge get brighter, a head's outer edge darker. The search
    // for a bore's edge stops halfway to the head's outer edge (a steel rim, the plate); the
    // search for a head's outer edge starts beyond where a bore would be.
    const int polarity = dark || onBore ? 1 : -1;
    const double rhoMin = (dark || onBore ? 0.2 : 0.65) * nominal;
    const double rhoMax = onBore ? std::min(1.6 * nominal, 0.5 * (boreRadius + headRadius)) : 1.6 * nominal;

    cv::Point2d centre = roughMm;
    std::optional<CircleFit> fit;
    std::vector<cv::Point2d> edges;
    int covered = 0;
    double toleranceMm = 0;
    double inlierFraction = 0;
    // The edge on each ray, and a circle through them, three times from the new centre.
    // Profiles are sampled every half photo pixel and differentiated with a derivative-of-
    // Gaussian (symmetric, so a blurred edge's peak stays where the edge is).
    auto locate = [&](const std::vector<double> &kernel) -> const char * {
        const int kernelHalf = static_cast<int>(kernel.size() / 2);
        centre = roughMm;
        for (int pass = 0; pass < 3; ++pass) {
            const double pxPerMm = frame.pxPerMmAt(centre);
            if (!(pxPerMm > 0) || !frame.inFront(centre))
                return "outside the photo";
            const double stepMm = 1.0 / (kSamplesPerPx * pxPerMm);
            const int inner = static_cast<int>(std::ceil((rhoMax - rhoMin) / stepMm)) + 1;
            const int samples = inner + 2 * kernelHalf;
            // An edge must rise by a grey level per pixel: below that it is noise.
            const double minSlope = 1.0 / kSamplesPerPx;

            edges.clear();
            covered = 0;
            std::vector<double> profile(samples), slope(samples);
            for (int a = 0; a < kRays; ++a) {
                const double t = 2 * std::numbers::pi * a / kRays;
                const cv::Point2d dir(std::cos(t), std::sin(t));
                bool inside = true;
                for (int k = 0; k < samples && inside; ++k) {
                    const double rho = rhoMin + (k - kernelHalf) * stepMm;
                    inside = sampleBilinear(grayFull, frame.toPhotoPx(centre + rho * dir), profile[k]);
                }
                if (!inside)
                    continue;
                int best = -1;
                double bestSlope = minSlope;
                for (int k = kernelHalf; k < samples - kernelHalf; ++k) {
                    double s = 0;
                    for (int j = -kernelHalf; j <= kernelHalf; ++j)
                        s += kernel[static_cast<std::size_t>(j + kernelHalf)] * profile[k + j];
                    slope[k] = polarity * s;
                    if (slope[k] > bestSlope) {
                        bestSlope = slope[k];
                        best = k;
                    }
                }
                const auto peak = peakCentre(slope, kernelHalf, samples - kernelHalf, best);
                if (!peak)
                    continue;
                const double rho = rhoMin + (*peak - kernelHalf) * stepMm;
                const cv::Point2d edge = centre + rho * dir;
                if (insideAny(masks, edge))
                    ++covered;
                else
                    edges.push_back(edge);
            }
            // Tight: a rim's edges scatter by a fraction of a pixel, while the edge of an occluder
            // across the blob strays from any circle of the blob's size by more.
            toleranceMm = std::max(0.6 / pxPerMm, 0.04);
            fit = knownRadiusMm ? fitCircleOfRadius(edges, *knownRadiusMm, toleranceMm)
                                : fitCircleRobust(edges, 0.6 * nominal, 1.4 * nominal, toleranceMm);
            if (!fit)
                return onBore ? "no round bore edge" : "no round edge";
            centre = fit->centre;
        }
        // Of the rim not under a masked disc, this much must lie on the circle.
        inlierFraction = static_cast<double>(fit->inliers) / std::max(1, kRays - covered);
        return inlierFraction < (dark ? 0.4 : 0.5) ? "too little of the edge on the circle" : nullptr;
    };
    const char *why = locate(sharp);
    // A faint dot in a noisy photo (dim, dark ink on a dark plate): the noise's own slopes
    // outdo the edge's on many rays. Twice the smoothing doubles what the edge stands out by
    // and leaves where it is.
    if (why && dark)
        why = locate(smooth);
    if (why)
        return reject(why);
    double squares = 0;
    int inliers = 0;
    for (const auto &e : edges) {
        const double d = cv::norm(e - centre) - fit->radius;
        if (std::abs(d) <= toleranceMm) {
            squares += d * d;
            ++inliers;
        }
    }

    RefinedBlob blob{centre, fit->radius, inlierFraction};
    blob.residualMm = inliers > 0 ? std::sqrt(squares / inliers) : 0.0;
    const double r = dark ? fit->radius : (onBore ? headRadius : fit->radius);
    const std::vector<double> around = ringValues(grayFull, frame, centre, 1.3 * r, 1.7 * r);
    const double outside = median(around);
    std::vector<double> deviations;
    for (const double v : around)
        deviations.push_back(std::abs(v - outside));
    blob.plateSigma = 1.4826 * median(deviations);
    // Below 3 grey levels a difference is quantisation and JPEG ringing.
    const double minLevels = std::max(3.0, blob.plateSigma);
    if (dark) {
        const double inside = median(ringValues(grayFull, frame, centre, 0.0, 0.5 * r));
        blob.contrastLevels = outside - inside;
        // Darker by a quarter of the light (lightlevel.h), and by the plate's noise.
        if (!(lightOfLevel(inside) < 0.75 * lightOfLevel(outside)) || blob.contrastLevels < minLevels)
            return reject("not darker than the plate around it");
        // Solid and round: nothing as dark as the dot just beyond its circle. A speck, a smear
        // or debris longer than a dot, fitted on part of its edge, runs on past it; a dot half
        // under a head or a strip does not (what hides it is bright, and a head is masked).
        // "As dark": darker than halfway (in light) from the blob's own inside to the plate
        // there: the ring's lower third clear of the heads (a strip over the dot may cover
        // most of the ring, and it is brighter than the plate).
        const double pxPerMm = frame.pxPerMmAt(centre);
        const double from = r + 2.0 / pxPerMm + 0.1 * r, to = from + 0.4 * r;
        std::vector<double> beyond;
        for (int ring = 0; ring < 3; ++ring) {
            const double rho = from + (to - from) * ring / 2;
            for (int a = 0; a < 48; ++a) {
                const double t = 2 * std::numbers::pi * (a + 0.5 * ring) / 48;
                const cv::Point2d p = centre + rho * cv::Point2d(std::cos(t), std::sin(t));
                double v = 0;
                if (!insideAny(masks, p) && sampleBilinear(grayFull, frame.toPhotoPx(p), v))
                    beyond.push_back(lightOfLevel(v));
            }
        }
        if (!beyond.empty()) {
            const double middle = 0.5 * (lightOfLevel(inside) + quantile(beyond, 0.3));
            const auto dark = std::count_if(beyond.begin(), beyond.end(), [&](double l) { return l < middle; });
            if (static_cast<double>(dark) > kMaxDarkBeyondFraction * static_cast<double>(beyond.size()))
                return reject("not a round dot: as dark beyond its circle (a speck, a smear or debris)");
        }
        return blob;
    }
    // The face's brightness: on each of 32 rays the brightest point between the bore and the
    // outer edge (the least blurred part of the face, wherever a steel rim begins), smoothed
    // across three neighbouring angles against noise; then the median over the rays, which a
    // glare spot does not move; the lower quartile, so that the face must be bright nearly all
    // round, which a dot between heads, seen in their gaps, is not.
    const double faceFrom = onBore ? fit->radius + 0.15 * (headRadius - fit->radius) : 0.2 * r;
    const double facePxPerMm = frame.pxPerMmAt(centre);
    // Beyond the brightest point, out to a little past the head's edge, the darkest: a steel
    // rim, when the head has one.
    std::vector<double> rayPeaks, rayRims;
    for (int a = 0; a < 32; ++a) {
        const double t = 2 * std::numbers::pi * a / 32;
        double best = -1, darkest = 1e9;
        for (double rho = faceFrom; rho <= 1.15 * headRadius; rho += 0.7 / facePxPerMm) {
            const double dt = 0.7 / (facePxPerMm * rho);
            double sum = 0;
            int n = 0;
            for (const double u : {t - dt, t, t + dt}) {
                double v = 0;
                if (sampleBilinear(grayFull, frame.toPhotoPx(centre + rho * cv::Point2d(std::cos(u), std::sin(u))), v)) {
                    sum += v;
                    ++n;
                }
            }
            if (n < 3)
                continue;
            if (rho <= 0.95 * headRadius && sum / 3 > best) {
                best = sum / 3;
                darkest = 1e9;
            } else if (best >= 0) {
                darkest = std::min(darkest, sum / 3);
            }
        }
        if (best >= 0) {
            rayPeaks.push_back(best);
            if (darkest < 1e9)
                rayRims.push_back(darkest);
        }
    }
    const double face = quantile(rayPeaks, 0.25);
    blob.contrastLevels = face - outside;
    // The brightest of a few noisy samples is biased upward (the darkest downward) by about
    // the noise of their mean. On a pale plate a blurred face between a dark bore and a steel
    // rim darker than the plate may look no brighter than the plate: the dark rim around it
    // then tells the head from the plate.
    const double minHeadLevels = std::max(3.0, 1.5 * blob.plateSigma);
    blob.rimBelowPlate = rayRims.size() > rayPeaks.size() / 2 ? outside - quantile(rayRims, 0.75) : 0.0;
    if (blob.contrastLevels < minHeadLevels && blob.rimBelowPlate < minHeadLevels)
        return reject("the face is not brighter than the plate around it, nor ringed by a darker rim");
    if (onBore) {
        const double hole = median(ringValues(grayFull, frame, centre, 0.0, 0.6 * fit->radius));
        blob.boreFound = hole < 0.8 * face && face - hole > minLevels;
        if (!blob.boreFound)
            return reject("no dark bore in the face");
    }
    return blob;
}

} // namespace coil::vision
