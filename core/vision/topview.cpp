// SPDX-License-Identifier: BSD-3-Clause
#include "topview.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace coil::vision {

TopView makeTopView(const cv::Mat &grayLevel, double levelScale, const MarkerFrame &frame,
                    double maxExtentMm)
{
    // The plate area the photo shows: its border mapped onto the plate, clamped.
    const cv::Size full(static_cast<int>(std::lround(grayLevel.cols / levelScale)),
                        static_cast<int>(std::lround(grayLevel.rows / levelScale)));
    double minX = maxExtentMm, minY = maxExtentMm, maxX = -maxExtentMm, maxY = -maxExtentMm;
    for (int i = 0; i <= 16; ++i) {
        const double t = i / 16.0;
        for (const cv::Point2d px : {cv::Point2d(t * full.width, 0), cv::Point2d(t * full.width, full.height),
                                     cv::Point2d(0, t * full.height), cv::Point2d(full.width, t * full.height)}) {
            const cv::Point2d mm = frame.toPlateMm(px);
            if (!std::isfinite(mm.x) || !std::isfinite(mm.y) || !frame.inFront(mm))
                continue;
            minX = std::min(minX, mm.x);
            maxX = std::max(maxX, mm.x);
            minY = std::min(minY, mm.y);
            maxY = std::max(maxY, mm.y);
        }
    }
    minX = std::max(minX, -maxExtentMm);
    minY = std::max(minY, -maxExtentMm);
    maxX = std::min(maxX, maxExtentMm);
    maxY = std::min(maxY, maxExtentMm);

    TopView view;
    // About the level's resolution at the marker: finer only invents pixels, coarser loses
    // the small dots. Bounded so the view stays small.
    const double levelPxPerMm = frame.pxPerMmAt({0, 0}) * levelScale;
    view.mmPerPx = std::clamp(1.0 / levelPxPerMm, 0.06, 0.25);
    const double areaMm2 = std::max(maxX - minX, 1.0) * std::max(maxY - minY, 1.0);
    view.mmPerPx = std::max(view.mmPerPx, std::sqrt(areaMm2 / 4.0e6));
    view.originMm = {minX, minY};
    const cv::Size size(std::max(1, static_cast<int>((maxX - minX) / view.mmPerPx)),
                        std::max(1, static_cast<int>((maxY - minY) / view.mmPerPx)));

    // Top view px -> plate mm -> undistorted full px -> level px.
    const cv::Matx33d viewToPlate(view.mmPerPx, 0, minX, 0, view.mmPerPx, minY, 0, 0, 1);
    const double s = levelScale;
    const cv::Matx33d fullToLevel(s, 0, 0.5 * s - 0.5, 0, s, 0.5 * s - 0.5, 0, 0, 1);
    if (!frame.lens()) {
        const cv::Matx33d viewToLevel = fullToLevel * frame.plateToUndistortedPx() * viewToPlate;
        cv::warpPerspective(grayLevel, view.image, cv::Mat(viewToLevel), size,
                            cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_REPLICATE);
        return view;
    }
    cv::Mat mapX(size, CV_32FC1), mapY(size, CV_32FC1);
    cv::parallel_for_(cv::Range(0, size.height), [&](const cv::Range &rows) {
        for (int i = rows.start; i < rows.end; ++i) {
            float *mx = mapX.ptr<float>(i);
            float *my = mapY.ptr<float>(i);
            for (int j = 0; j < size.width; ++j) {
                const cv::Point2d fullPx = frame.toPhotoPx(view.toPlateMm(cv::Point2d(j, i)));
                mx[j] = static_cast<float>((fullPx.x + 0.5) * s - 0.5);
                my[j] = static_cast<float>((fullPx.y + 0.5) * s - 0.5);
            }
        }
    });
    cv::remap(grayLevel, view.image, mapX, mapY, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    return view;
}

} // namespace coil::vision
