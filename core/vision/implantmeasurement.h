// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <opencv2/core.hpp>

#include <array>
#include <vector>

namespace coil::vision {

/// A located mark: where it is in the photo (px, pixel centres at integers, as distorted by
/// the lens) and on the plate (plate frame, mm).
struct MeasuredPoint {
    cv::Point2d centrePx;
    cv::Point2d centreMm;
};

/// One anchor paired with its target.
struct AnchorError {
    int anchorIndex = -1; ///< into ImplantMeasurement::anchors
    int targetIndex = -1; ///< into ImplantMeasurement::targets
    cv::Point2d anchorPx, anchorMm;
    cv::Point2d targetPx, targetMm;
    /// The anchor's distance from its target on the plate, mm.
    double errorMm = 0.0;
};

/// The result of measuring one plate photo.
struct ImplantMeasurement {
    /// The marker's corners in the photo, px, ArUco order (top-left, top-right,
    /// bottom-right, bottom-left of the marker as printed).
    std::array<cv::Point2d, 4> markerCornersPx;
    /// Plate mm -> undistorted (pinhole) photo px.
    cv::Matx33d plateToUndistortedPx = cv::Matx33d::eye();

    /// Anchor heads and targets, ordered by plate x then y (plan targets: in the plan's order).
    std::vector<MeasuredPoint> anchors;
    std::vector<MeasuredPoint> targets;
    bool targetsFromPlan = false;

    /// One entry per matched anchor, in anchor order.
    std::vector<AnchorError> errors;
    std::vector<int> unmatchedAnchors;
    /// Targets no anchor was paired with.
    std::vector<int> unmatchedTargets;

    /// Over errors (there is at least one), mm.
    double meanErrorMm = 0.0;
    double medianErrorMm = 0.0;
    double minErrorMm = 0.0;
    double maxErrorMm = 0.0;
};

} // namespace coil::vision
