// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "blobcandidates.h"
#include "markerframe.h"

#include <opencv2/core.hpp>

#include <optional>
#include <vector>

namespace coil::vision {

/// A disc on the plate (mm), e.g. an anchor head that covers part of a target dot.
struct PlateDisc {
    cv::Point2d centreMm;
    double radiusMm = 0.0;
};

/// A blob located to sub-pixel accuracy, in the plate frame.
struct RefinedBlob {
    cv::Point2d centreMm;
    double radiusMm = 0.0;
    /// Of the rays cast from the centre whose edge is not under a mask, the fraction whose
    /// edge lies on the fitted circle.
    double inlierFraction = 0.0;
};

/// Locates a round blob near roughMm on the full-resolution grey photo. Rays are cast in the
/// plate frame and sampled through the frame (so perspective and lens distortion are undone
/// exactly); each ray's edge is the sub-sample peak of a smoothed derivative of the profile,
/// and a robust circle fit through the edges gives the centre. Edges inside `masks` (with a
/// 0.1 mm margin) are ignored. nullopt unless the blob is a disc of about diameterMm with the
/// expected contrast: a dark dot darker inside than outside; a bright disc brighter than the
/// plate and, with boreDiameterMm > 0, darker in its bore than on its rim.
std::optional<RefinedBlob> refineBlob(const cv::Mat &grayFull, const MarkerFrame &frame,
                                      cv::Point2d roughMm, BlobKind kind, double diameterMm,
                                      double boreDiameterMm, const std::vector<PlateDisc> &masks,
                                      std::optional<double> knownRadiusMm = std::nullopt);

} // namespace coil::vision
