// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <opencv2/core.hpp>

#include <vector>

namespace coil::vision {

/// How anchors are paired with targets.
enum class MatchRule {
    /// Each anchor to its nearest target; several anchors may share a target. This is the
    /// paper's measure, "each anchor's distance from its target", where nine anchors went to
    /// three targets. The default.
    NearestTarget,
    /// The optimal assignment: the least summed distance with each target taking at most
    /// `anchorsPerTarget` anchors (1: one-to-one). For a plan that says how many anchors were
    /// aimed at each target, or for one anchor per target, where two anchors near one target
    /// must not both be charged to it.
    OptimalAssignment,
};

/// Pairs anchors with targets (both in the plate frame, mm). Returns, per anchor, the index of
/// its target, or -1 when no target within maxDistanceMm is left for it. anchorsPerTarget
/// (>= 1) is used by OptimalAssignment only.
std::vector<int> matchAnchorsToTargets(const std::vector<cv::Point2d> &anchorsMm,
                                       const std::vector<cv::Point2d> &targetsMm, MatchRule rule,
                                       int anchorsPerTarget, double maxDistanceMm);

} // namespace coil::vision
