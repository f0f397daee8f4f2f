// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <opencv2/core.hpp>

#include <optional>
#include <vector>

namespace coil::vision {

/// A circle fitted to edge points, in the points' frame and unit (here plate mm).
struct CircleFit {
    cv::Point2d centre;
    double radius = 0.0;
    /// The points within the tolerance of the circle.
    int inliers = 0;
};

/// Robust circle fit: MSAC over point triples (deterministic sampling; each point costs its
/// squared distance from the circle, capped at tolerance) for a circle with a radius in
/// [minRadius, maxRadius], then least-squares geometric fits to the points near it, the
/// threshold tightened to their own spread. Points on an occluder's edge, a neighbour's rim or a
/// glare spot are outliers and do not pull the centre. nullopt with fewer than 6 points or
/// when no circle of that size fits.
std::optional<CircleFit> fitCircleRobust(const std::vector<cv::Point2d> &points, double minRadius,
                                         double maxRadius, double tolerance);

/// The same with the radius known: only the centre is fitted (MSAC over point pairs, then
/// least squares), which a straight occluder edge through part of the rim cannot mimic.
std::optional<CircleFit> fitCircleOfRadius(const std::vector<cv::Point2d> &points, double radius,
                                           double tolerance);

} // namespace coil::vision
