// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "implantmeasurement.h"

#include "core/result.h"

#include <opencv2/core.hpp>

namespace coil::vision {

/// The photo (8-bit BGR copy) with the measurement drawn on it: the marker outline and its
/// plate axes, each target (ringed, "T1"...), each anchor (ringed, numbered from 1), a line from
/// each anchor to its target with the error in mm, unmatched anchors in red, uncertain ones
/// in amber ("(uncertain)"), and the
/// mean / min / max in the top-left corner. Line widths and text scale with the photo.
Result<cv::Mat> drawImplantOverlay(const cv::Mat &photo, const ImplantMeasurement &measurement);

} // namespace coil::vision
