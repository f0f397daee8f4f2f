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
    /// RMS distance of the inlying edges from the fitted circle, mm.
    double residualMm = 0.0;
    /// How far the blob stands out: a head's face above the plate around it, a dot's inside
    /// below it, grey levels (medians of rings), and the plate's robust spread there.
    double contrastLevels = 0.0;
    double plateSigma = 0.0;
    /// A head: how much darker than the plate its steel rim is, grey levels (0: no dark rim).
    double rimBelowPlate = 0.0;
    /// A head: whether its dark bore was seen (always, when the head has one).
    bool boreFound = false;
};

/// Locates a round blob near roughMm on the full-resolution grey photo. Rays are cast in the
/// plate frame and sampled through the frame (so perspective and lens distortion are undone
/// exactly); each ray's edge is the sub-sample peak of a smoothed derivative of the profile,
/// and a robust circle fit through the edges gives the centre. Edges inside `masks` (with a
/// 0.1 mm margin) are ignored. A head with a bore (boreDiameterMm > 0) is fitted on its
/// bore's edge, which is concentric with the head and has the strongest contrast on any
/// plate (a dark hole in bright metal), whatever the shade of the plate or of a steel rim
/// around the face; a head without one on its outer edge. nullopt unless the blob is a disc
/// of about its size with the expected contrast: a dark dot darker inside than outside by
/// a quarter and by the plate's noise; a head's face brighter than the plate around it by
/// 1.5× the plate's noise (at least 3 grey levels), or ringed by a rim that much darker, and,
/// with a bore, its bore much darker than the face. `whyNot`, when given, receives the reason for a nullopt.
/// knownRadiusMm, when given, is the radius of the circle fitted (the bore's for a head with one).
std::optional<RefinedBlob> refineBlob(const cv::Mat &grayFull, const MarkerFrame &frame,
                                      cv::Point2d roughMm, BlobKind kind, double diameterMm,
                                      double boreDiameterMm, const std::vector<PlateDisc> &masks,
                                      std::optional<double> knownRadiusMm = std::nullopt,
                                      const char **whyNot = nullptr);

} // namespace coil::vision
