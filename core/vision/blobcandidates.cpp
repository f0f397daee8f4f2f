// SPDX-License-Identifier: BSD-3-Clause
#include "blobcandidates.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace coil::vision {

namespace {

// Below this a difference is quantisation and JPEG ringing, whatever the noise estimate says.
constexpr int kMinContrastLevels = 3;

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
    // whose blurred skirts join at the floor). Candidates from every level; the sub-pixel step
    // merges duplicates.
    std::vector<cv::Point2d> out;
    for (int level = 0; level < 3; ++level) {
        const int floor = offset + (noiseFloor - offset) * (level == 0 ? 1 : level == 1 ? 3 : 9);
        if (level > 0 && floor > 255)
            break;
        cv::Mat mask(view.image.size(), CV_8UC1);
        for (int y = 0; y < mask.rows; ++y) {
            const short *d = difference.ptr<short>(y);
            const uchar *background = plate.ptr<uchar>(y);
            uchar *m = mask.ptr<uchar>(y);
            for (int x = 0; x < mask.cols; ++x) {
                const double relative = contrast.relative * std::max<int>(background[x], 1);
                m[x] = d[x] > floor && d[x] > relative ? 255 : 0;
            }
        }
        cv::Mat labels, stats, centroids;
        const int count = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
        const double discAreaPx = std::numbers::pi * diameterPx * diameterPx / 4;
        std::vector<double> peak;
        const bool record = considered && level == 0;
        if (record) {
            peak.assign(count, 0.0);
            for (int y = 0; y < labels.rows; ++y) {
                const int *l = labels.ptr<int>(y);
                const short *d = difference.ptr<short>(y);
                for (int x = 0; x < labels.cols; ++x)
                    peak[l[x]] = std::max<double>(peak[l[x]], d[x] - offset);
            }
        }
        for (int label = 1; label < count; ++label) {
            const double area = stats.at<int>(label, cv::CC_STAT_AREA);
            const double width = stats.at<int>(label, cv::CC_STAT_WIDTH);
            const double height = stats.at<int>(label, cv::CC_STAT_HEIGHT);
            const cv::Point2d centre = view.toPlateMm({centroids.at<double>(label, 0), centroids.at<double>(label, 1)});
            const char *rejected = nullptr;
            // A quarter of a dot still gives a centre to start from; twice a dot is something else.
            if (area < 0.25 * discAreaPx)
                rejected = "smaller than a quarter of the mark";
            else if (area > 1.8 * discAreaPx)
                rejected = "larger than the mark";
            else if (width > 1.6 * diameterPx + 2 || height > 1.6 * diameterPx + 2)
                rejected = "too elongated for the mark";
            if (record && area >= 0.05 * discAreaPx)
                considered->push_back({centre, area * view.mmPerPx * view.mmPerPx, peak[label], rejected});
            if (!rejected)
                out.push_back(centre);
        }
    }
    return out;
}

} // namespace coil::vision
