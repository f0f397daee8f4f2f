// SPDX-License-Identifier: BSD-3-Clause
#include "blobcandidates.h"

#include "lightlevel.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <numbers>

namespace coil::vision {

namespace {

// Below this a difference is quantisation and JPEG ringing, whatever the noise estimate says.
constexpr int kMinContrastLevels = 3;

// The floor's regions are labelled on cells of about this fraction of the mark's diameter.
constexpr double kLabelDiameterCells = 6.0;

constexpr const char *kSmaller = "smaller than a quarter of the mark";
constexpr const char *kLarger = "larger than the mark";
constexpr const char *kElongated = "too elongated for the mark";

// The median and the robust sigma (1.4826 MAD) of a signed 16-bit image, from a histogram of
// every second pixel of every second row.
std::pair<int, double> medianAndSigma(const cv::Mat &difference)
{
    std::array<int, 511> histogram{};
    int n = 0;
    for (int y = 0; y < difference.rows; y += 2) {
        const short *d = difference.ptr<short>(y);
        for (int x = 0; x < difference.cols; x += 2) {
            ++histogram[std::clamp(d[x] + 255, 0, 510)];
            ++n;
        }
    }
    auto quantile = [](const std::array<int, 511> &h, int count) {
        int seen = 0;
        for (int i = 0; i < 511; ++i) {
            seen += h[i];
            if (2 * seen >= count)
                return i;
        }
        return 510;
    };
    const int median = quantile(histogram, n);
    std::array<int, 511> deviations{};
    for (int i = 0; i < 511; ++i)
        deviations[std::abs(i - median)] += histogram[i];
    return {median - 255, 1.4826 * std::max(quantile(deviations, n), 1)};
}

} // namespace

std::vector<cv::Point2d> findBlobCandidatesMm(const TopView &view, BlobKind kind, double diameterMm,
                                              CandidateContrast contrast,
                                              std::vector<BlobCandidate> *considered, double *noiseSigma)
{
    const double diameterPx = diameterMm / view.mmPerPx;
    const int k = 2 * static_cast<int>(std::ceil(0.75 * diameterPx)) + 1;
    const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(k, k));

    // A light smoothing (well below a blob's size) so that the noise threshold can be low.
    cv::Mat image;
    cv::GaussianBlur(view.image, image, cv::Size(5, 5), 1.0);
    // The plate without the blobs. A closing removes dark blobs narrower than the kernel, an
    // opening bright ones; doing the other one first keeps a cluster of heads, bores and dots
    // from dragging the estimate toward the wrong side (a bore between two heads would make
    // the plate between them look bright).
    cv::Mat plate;
    if (kind == BlobKind::DarkDot) {
        cv::morphologyEx(image, plate, cv::MORPH_OPEN, kernel);
        cv::morphologyEx(plate, plate, cv::MORPH_CLOSE, kernel);
    } else {
        cv::morphologyEx(image, plate, cv::MORPH_CLOSE, kernel);
        cv::morphologyEx(plate, plate, cv::MORPH_OPEN, kernel);
    }
    cv::Mat difference;
    if (kind == BlobKind::DarkDot)
        cv::subtract(plate, image, difference, cv::noArray(), CV_16S);
    else
        cv::subtract(image, plate, difference, cv::noArray(), CV_16S);
    const auto [offset, sigma] = medianAndSigma(difference);
    if (noiseSigma)
        *noiseSigma = sigma;
    const int noiseFloor = offset + std::max(kMinContrastLevels, static_cast<int>(std::ceil(contrast.noiseSigmas * sigma)));

    // The mask at the noise floor, then at 3 and 9 times it: a low threshold finds faint
    // blobs, a higher one separates bright blobs that nearly touch (two heads 0.4 mm apart,
    // whose blurred skirts join at the floor). Labelling the regions is the costly step, so
    // the floor's regions are labelled on a coarse copy of its mask (a cell is set when any
    // of its pixels is), their sizes and centres counted on the full mask; a region too
    // large or too elongated for the mark (possibly blobs that only the coarse cells join) is
    // labelled again, at the full resolution and within its own pixels, at every threshold.
    // The sub-pixel step merges duplicate candidates.
    const double discAreaPx = std::numbers::pi * diameterPx * diameterPx / 4;
    auto verdict = [&](double area, double width, double height) -> const char * {
        // A quarter of a dot still gives a centre to start from; twice a dot is something else.
        if (area < 0.25 * discAreaPx)
            return kSmaller;
        if (area > 1.8 * discAreaPx)
            return kLarger;
        if (width > 1.6 * diameterPx + 2 || height > 1.6 * diameterPx + 2)
            return kElongated;
        return nullptr;
    };
    const int cell = std::max(1, static_cast<int>(diameterPx / kLabelDiameterCells));
    // The pixels of `window` above `floor` (and the relative rule); with coarse labels, only
    // those of the coarse region `label`.
    const std::array<double, 256> &light = lightOfLevels();
    auto maskOf = [&](int floor, const cv::Rect &window, const cv::Mat &coarseLabels, int label) {
        cv::Mat mask(window.size(), CV_8UC1);
        for (int y = 0; y < window.height; ++y) {
            const short *d = difference.ptr<short>(window.y + y) + window.x;
            const uchar *background = plate.ptr<uchar>(window.y + y) + window.x;
            const int *l = coarseLabels.empty() ? nullptr : coarseLabels.ptr<int>((window.y + y) / cell);
            uchar *m = mask.ptr<uchar>(y);
            for (int x = 0; x < window.width; ++x) {
                // The relative rule in light, not in encoded levels (lightlevel.h).
                const int level = std::clamp(background[x] - d[x], 0, 255);
                const bool darker = light[static_cast<std::size_t>(level)]
                                    < (1 - contrast.relative) * light[std::max<int>(background[x], 1)];
                m[x] = d[x] > floor && darker && (!l || l[(window.x + x) / cell] == label) ? 255 : 0;
            }
        }
        return mask;
    };

    const cv::Mat mask = maskOf(noiseFloor, cv::Rect(0, 0, image.cols, image.rows), {}, 0);
    cv::Mat coarse = mask;
    if (cell > 1) {
        coarse = cv::Mat::zeros((mask.rows + cell - 1) / cell, (mask.cols + cell - 1) / cell, CV_8UC1);
        for (int y = 0; y < mask.rows; ++y) {
            const uchar *m = mask.ptr<uchar>(y);
            uchar *c = coarse.ptr<uchar>(y / cell);
            for (int x = 0; x < mask.cols; ++x)
                c[x / cell] |= m[x];
        }
    }
    cv::Mat coarseLabels;
    const int count = cv::connectedComponents(coarse, coarseLabels, 8, CV_32S);
    struct Region {
        double area = 0, sumX = 0, sumY = 0, peak = 0;
        int minX = INT_MAX, minY = INT_MAX, maxX = -1, maxY = -1;
    };
    std::vector<Region> regions(count);
    for (int y = 0; y < mask.rows; ++y) {
        const uchar *m = mask.ptr<uchar>(y);
        const short *d = difference.ptr<short>(y);
        const int *l = coarseLabels.ptr<int>(y / cell);
        for (int x = 0; x < mask.cols; ++x) {
            if (!m[x])
                continue;
            Region &r = regions[l[x / cell]];
            r.area += 1;
            r.sumX += x;
            r.sumY += y;
            r.peak = std::max<double>(r.peak, d[x] - offset);
            r.minX = std::min(r.minX, x);
            r.maxX = std::max(r.maxX, x);
            r.minY = std::min(r.minY, y);
            r.maxY = std::max(r.maxY, y);
        }
    }
    std::vector<cv::Point2d> out;
    for (int label = 1; label < count; ++label) {
        const Region &r = regions[label];
        if (r.area == 0)
            continue;
        const cv::Point2d centre = view.toPlateMm({r.sumX / r.area, r.sumY / r.area});
        const cv::Rect window(r.minX, r.minY, r.maxX - r.minX + 1, r.maxY - r.minY + 1);
        const char *rejected = verdict(r.area, window.width, window.height);
        if (considered && r.area >= 0.05 * discAreaPx)
            considered->push_back({centre, r.area * view.mmPerPx * view.mmPerPx, r.peak, rejected});
        if (!rejected) {
            out.push_back(centre);
            continue;
        }
        if (rejected == kSmaller)
            continue;
        for (const int factor : {1, 3, 9}) {
            const int floor = offset + (noiseFloor - offset) * factor;
            if ((factor == 1 && cell == 1) || floor > 255)
                continue;
            cv::Mat labels, stats, centroids;
            const int n = cv::connectedComponentsWithStats(maskOf(floor, window, coarseLabels, label), labels, stats,
                                                           centroids, 8, CV_32S);
            for (int sub = 1; sub < n; ++sub) {
                if (!verdict(stats.at<int>(sub, cv::CC_STAT_AREA), stats.at<int>(sub, cv::CC_STAT_WIDTH),
                             stats.at<int>(sub, cv::CC_STAT_HEIGHT)))
                    out.push_back(view.toPlateMm({window.x + centroids.at<double>(sub, 0),
                                                  window.y + centroids.at<double>(sub, 1)}));
            }
        }
    }
    return out;
}

} // namespace coil::vision
