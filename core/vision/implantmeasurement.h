// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <opencv2/core.hpp>

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace coil::vision {

/// A located mark: where it is in the photo (px, pixel centres at integers, as distorted by
/// the lens) and on the plate (plate frame, mm).
struct MeasuredPoint {
    cv::Point2d centrePx;
    cv::Point2d centreMm;
};

/// How sure the measurement is of one anchor head.
struct AnchorConfidence {
    /// RMS distance of the bore's (or outer) edge points from the fitted circle.
    double fitResidualPx = 0.0;
    double fitResidualMm = 0.0;
    /// The face above the plate around the head, grey levels and in units of the plate's
    /// noise there (robust sigma); a head told apart by a darker steel rim has rimBelowPlate > 0.
    double contrastLevels = 0.0;
    double contrastSigmas = 0.0;
    double rimBelowPlateLevels = 0.0;
    /// Of the edge rays, the fraction on the fitted circle.
    double edgeInlierFraction = 0.0;
    bool boreFound = false;
    /// How uncertain the plate frame makes this anchor's error, mm RMS: the marker's fit
    /// carried to where the anchor (and its target dot) are; far from a small marker in a
    /// noisy photo it grows. 0: not known (unmatched, or no fit).
    double frameSigmaMm = 0.0;
    /// What the lens's bend fitted on the marker would change this anchor's error by, mm (0:
    /// the marker's edges show no bend).
    double lensShiftMm = 0.0;
    /// Set when a reading is doubtful; `reasons` says why (one short phrase each). An
    /// uncertain anchor is not in the summary figures.
    bool uncertain = false;
    std::vector<std::string> reasons;
};

/// One anchor paired with its target.
struct AnchorError {
    int anchorIndex = -1; ///< into ImplantMeasurement::anchors
    int targetIndex = -1; ///< into ImplantMeasurement::targets
    cv::Point2d anchorPx, anchorMm;
    cv::Point2d targetPx, targetMm;
    /// The anchor's distance from its target on the plate, mm.
    double errorMm = 0.0;
    /// A copy of the anchor's confidence flag: an uncertain anchor's error is reported but not
    /// counted in the summary.
    bool uncertain = false;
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
    /// Per anchor (same order), how sure the measurement is of it.
    std::vector<AnchorConfidence> anchorConfidence;
    std::vector<MeasuredPoint> targets;
    bool targetsFromPlan = false;

    /// One entry per matched anchor, in anchor order.
    std::vector<AnchorError> errors;
    std::vector<int> unmatchedAnchors;
    /// Targets no anchor was paired with.
    std::vector<int> unmatchedTargets;

    /// When the plan says how many anchors were aimed at each target: the count it implies
    /// (targets x anchorsPerTarget), else 0; a photo with another number of heads says so in
    /// `warnings` rather than being accepted silently.
    int plannedAnchorCount = 0;
    std::vector<std::string> warnings;
    /// The lens's bend the marker's edges show (FrameCheck::bend): the fraction a point at the
    /// photo's half diagonal is moved outward (negative: barrel); set only when it is beyond
    /// their noise. Without a calibration such a photo's far anchors are flagged.
    std::optional<double> lensBend;

    /// Over the errors of the certain anchors (all of them when none is), mm.
    double meanErrorMm = 0.0;
    double medianErrorMm = 0.0;
    double minErrorMm = 0.0;
    double maxErrorMm = 0.0;
    /// How many matched anchors are certain (in the figures above) and uncertain (not).
    int certainCount = 0;
    int uncertainCount = 0;
};

/// What the figures are over, for a summary line: empty when every matched anchor is
/// certain; "N uncertain, not in the figures"; or, when none is certain, "all N uncertain,
/// the figures are over them" (as the measurement's warning says: never the one beside the
/// other).
inline std::string uncertaintyNote(const ImplantMeasurement &m)
{
    if (m.uncertainCount <= 0)
        return {};
    if (m.certainCount == 0)
        return "all " + std::to_string(m.uncertainCount) + " uncertain, the figures are over them";
    return std::to_string(m.uncertainCount) + " uncertain, not in the figures";
}

} // namespace coil::vision
