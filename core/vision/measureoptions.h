// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "anchormatching.h"
#include "cameracalibration.h"

#include <opencv2/core.hpp>

#include <optional>
#include <vector>

namespace coil::vision {

/// What a measurement of a plate photo assumes (README, "Photo conventions").
struct MeasureOptions {
    /// The ArUco marker that defines the plate frame (DICT_4X4_50) and its printed side, mm.
    int markerId = 0;
    double markerSideMm = 20.0;

    /// The camera's calibration; without one the photo is taken as distortion-free.
    std::optional<CameraCalibration> calibration;

    /// Targets from the plan, plate frame mm. When set, the photo's target dots are not
    /// searched for (a dot under an anchor head cannot be seen).
    std::optional<std::vector<cv::Point2d>> planTargetsMm;

    /// How anchors are paired with targets; the default is each anchor to its nearest target,
    /// as the paper measures. Use OptimalAssignment with anchorsPerTarget = 1 for one anchor per
    /// target, or with the plan's count of anchors aimed at each target.
    MatchRule matching = MatchRule::NearestTarget;
    int anchorsPerTarget = 1;
    /// An anchor farther than this from every (free) target is reported unmatched, mm.
    double maxMatchDistanceMm = 5.0;

    /// The marks, mm: target dot, anchor head and the bore in the head.
    double targetDotDiameterMm = 1.5;
    double anchorHeadDiameterMm = 2.0;
    double anchorBoreDiameterMm = 1.0;

    /// When > 0, a photo showing another number of target dots (or anchor heads) is an error
    /// rather than a measurement of what could be seen.
    int expectedTargetCount = 0;
    int expectedAnchorCount = 0;

    /// The count of anchors the plan implies (its targets x anchorsPerTarget), 0: unknown. A
    /// photo showing another number of heads is measured, with a warning.
    int plannedAnchorCount = 0;
};

} // namespace coil::vision
