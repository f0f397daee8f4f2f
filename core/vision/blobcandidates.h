// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "topview.h"

#include <opencv2/core.hpp>

#include <vector>

namespace coil::vision {

/// What kind of round blob to look for.
enum class BlobKind {
    DarkDot,    ///< a target mark: darker than the plate around it
    BrightDisc, ///< an anchor head: brighter than the plate (its bore is dark)
};

/// Rough centres (plate mm) of blobs about diameterMm across in a top view. The contrast is
/// measured against the local plate brightness (morphological opening and closing with a
/// square one and a half times the blob's size), so a gradient in the lighting changes nothing; a blob is kept when
/// it differs from the plate by minContrast (a fraction of the plate's brightness) and its
/// area and extent fit a disc of that size, partly covered or not.
std::vector<cv::Point2d> findBlobCandidatesMm(const TopView &view, BlobKind kind, double diameterMm,
                                              double minContrast = 0.3);

} // namespace coil::vision
