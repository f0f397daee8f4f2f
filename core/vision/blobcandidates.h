// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "topview.h"

#include <opencv2/core.hpp>

#include <vector>

namespace coil::vision {

/// What kind of round blob to look for.
enum class BlobKind {
    DarkDot,    ///< a target mark (or a head's bore): darker than the plate around it
    BrightDisc, ///< an anchor head: brighter than the plate (its bore is dark)
};

/// How far a blob must stand out from the local plate brightness to be a candidate.
struct CandidateContrast {
    /// A fraction of the local plate's light (0: none; in light, not in encoded levels:
    /// lightlevel.h). Exposure-independent, for marks that are much darker than any plate
    /// (ink, a bore).
    double relative = 0.3;
    /// Multiples of the view's noise: the robust (MAD) spread of the image around its local
    /// plate, which includes sensor noise, JPEG artefacts and the plate's own texture.
    double noiseSigmas = 4.0;
};

/// A connected region of the contrast mask that was considered, and why it was not kept.
struct BlobCandidate {
    cv::Point2d centreMm;
    double areaMm2 = 0.0;
    double contrast = 0.0; ///< its peak difference from the local plate, grey levels
    const char *rejected = nullptr; ///< nullptr: kept as a candidate
};

/// Rough centres (plate mm) of blobs about diameterMm across in a top view. The contrast is
/// measured against the local plate brightness (morphological opening and closing with a
/// square one and a half times the blob's size), so a gradient in the lighting changes
/// nothing; a blob is kept when it differs from the plate by the `contrast` rule and its area
/// and extent fit a disc of that size, partly covered or not. `considered`, when given,
/// receives every region of a plausible size with its verdict (for the diagnostics), and
/// `noiseSigma` the view's noise in grey levels.
std::vector<cv::Point2d> findBlobCandidatesMm(const TopView &view, BlobKind kind, double diameterMm,
                                              CandidateContrast contrast = {},
                                              std::vector<BlobCandidate> *considered = nullptr,
                                              double *noiseSigma = nullptr);

} // namespace coil::vision
