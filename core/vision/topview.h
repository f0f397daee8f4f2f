// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "markerframe.h"

#include <opencv2/core.hpp>

namespace coil::vision {

/// A rectified, metric top view of the plate for finding blobs: pixel (i, j) shows plate
/// point originMm + (j, i) * mmPerPx. Perspective and lens distortion are removed, so a dot
/// of d mm is d / mmPerPx px across everywhere.
struct TopView {
    cv::Mat image; ///< 8-bit grey
    cv::Point2d originMm;
    double mmPerPx = 0.0;

    cv::Point2d toPlateMm(cv::Point2d px) const { return originMm + px * mmPerPx; }
};

/// Resamples the plate's part of grayLevel (the photo downscaled by levelScale with
/// cv::INTER_AREA) into a top view at about the level's own resolution, within maxExtentMm of
/// the marker.
TopView makeTopView(const cv::Mat &grayLevel, double levelScale, const MarkerFrame &frame,
                    double maxExtentMm = 250.0);

} // namespace coil::vision
