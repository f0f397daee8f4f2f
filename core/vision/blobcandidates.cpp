// SPDX-License-Identifier: BSD-3-Clause
#include "blobcandidates.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace coil::vision {

std::vector<cv::Point2d> findBlobCandidatesMm(const TopView &view, BlobKind kind, double diameterMm,
                                              double minContrast)
{
    const double diameterPx = diameterMm / view.mmPerPx;
    const int k = 2 * static_cast<int>(std::ceil(0.75 * diameterPx)) + 1;
    const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(k, k));

    // The plate without the blobs. A closing removes dark blobs narrower than the kernel, an
    // opening bright ones; doing the other one first keeps a cluster of heads, bores and dots
    // from dragging the estimate toward the wrong side (a bore between two heads would make
    // the plate between them look bright).
    cv::Mat plate;
    if (kind == BlobKind::DarkDot) {
        cv::morphologyEx(view.image, plate, cv::MORPH_OPEN, kernel);
        cv::morphologyEx(plate, plate, cv::MORPH_CLOSE, kernel);
    } else {
        cv::morphologyEx(view.image, plate, cv::MORPH_CLOSE, kernel);
        cv::morphologyEx(plate, plate, cv::MORPH_OPEN, kernel);
    }
    // One pass in 8 bits: float temporaries of the whole view would cost more than the rest.
    cv::Mat mask(view.image.size(), CV_8UC1);
    const int sign = kind == BlobKind::DarkDot ? -1 : 1;
    for (int y = 0; y < mask.rows; ++y) {
        const uchar *image = view.image.ptr<uchar>(y);
        const uchar *background = plate.ptr<uchar>(y);
        uchar *out = mask.ptr<uchar>(y);
        for (int x = 0; x < mask.cols; ++x) {
            const float difference = static_cast<float>(sign * (image[x] - background[x]));
            out[x] = difference > minContrast * std::max<float>(background[x], 1.0f) ? 255 : 0;
        }
    }

    cv::Mat labels, stats, centroids;
    const int count = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
    const double discAreaPx = std::numbers::pi * diameterPx * diameterPx / 4;
    std::vector<cv::Point2d> out;
    for (int label = 1; label < count; ++label) {
        const double area = stats.at<int>(label, cv::CC_STAT_AREA);
        const double width = stats.at<int>(label, cv::CC_STAT_WIDTH);
        const double height = stats.at<int>(label, cv::CC_STAT_HEIGHT);
        // A quarter of a dot still gives a centre to start from; twice a dot is something else.
        if (area < 0.25 * discAreaPx || area > 1.8 * discAreaPx)
            continue;
        if (width > 1.6 * diameterPx + 2 || height > 1.6 * diameterPx + 2)
            continue;
        out.push_back(view.toPlateMm({centroids.at<double>(label, 0), centroids.at<double>(label, 1)}));
    }
    return out;
}

} // namespace coil::vision
