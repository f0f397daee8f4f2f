// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "implantmeasurement.h"

#include "core/result.h"

#include <opencv2/core.hpp>

#include <vector>

namespace coil::vision {

/// The photo (8-bit BGR copy) with the measurement drawn on it: the marker outline and its
/// plate axes, each target (ringed, "T1"...), each anchor (ringed, numbered from 1), a line from
/// each anchor to its target with the error in mm, unmatched anchors in red, uncertain ones
/// in amber ("(uncertain)"), and the
/// mean / min / max in the top-left corner. Line widths and text scale with the photo.
Result<cv::Mat> drawImplantOverlay(const cv::Mat &photo, const ImplantMeasurement &measurement);

/// A label to place beside a mark: its text's size, the mark's centre and ring radius (px),
/// and the side it would rather be on (a unit vector).
struct LabelRequest {
    cv::Size extent;
    cv::Point2d centre;
    double ringPx = 0.0;
    cv::Point2d preferred{1, 0};
};

/// Boxes for the labels, in order: each just outside its ring, on the side nearest its
/// preferred one (then farther out) where it covers no label placed before it, no ring, none
/// of `keepClear` and leaves no part outside the image; where nothing is free, the place it
/// overlaps least.
std::vector<cv::Rect> placeLabels(const std::vector<LabelRequest> &labels, cv::Size image, double gapPx,
                                  const std::vector<cv::Rect> &keepClear = {});

} // namespace coil::vision
