// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "implantmeasurement.h"
#include "measurediagnostics.h"
#include "measureoptions.h"

#include "core/result.h"

#include <opencv2/core.hpp>

#include <string>

namespace coil::vision {

/// Measures each implanted anchor's distance from its target in a top-view photo of the
/// plate (README, "Photo conventions"). photo: 8- or 16-bit, grey, BGR or BGRA. The marker
/// gives the plate frame; anchor heads and (unless the options give the plan's) target dots
/// are found, located to sub-pixel accuracy on the full-resolution photo and paired by the
/// options' rule. An error, never a guess, when the photo is empty, the marker or every
/// anchor is missing, no target is found, no anchor lies near a target, or the counts differ
/// from the expected ones; such an error ends with what was found ("; found: ",
/// MeasureDiagnostics::summary). `diagnostics`, when given, receives what the measurement
/// found on its way, whether it succeeded or not. Does not throw.
Result<ImplantMeasurement> measureImplants(const cv::Mat &photo, const MeasureOptions &options,
                                           MeasureDiagnostics *diagnostics = nullptr);

/// Reads a photo file (any format imgcodecs reads) as 8-bit BGR, 16-bit files through
/// eightBitOf (so that 10-, 12- and 14-bit data in them reads whole). Errors name the file
/// and say whether it is missing, not an image, or corrupt.
Result<cv::Mat> readPlatePhoto(const std::string &path);

/// 8-bit pixels of an 8- or 16-bit photo (any channels). 16-bit data is scaled by the range
/// it uses: the smallest 2^k − 1 (k from 8 to 16) at or above its largest value, so that a
/// camera's 10-, 12- or 14-bit data stored in 16 bits (0–4095 for 12) reads as 0–255 and
/// not as a nearly black photo; a photo that uses the whole 16 bits is divided by 257.
/// Other depths are returned as they are (the callers refuse them).
cv::Mat eightBitOf(const cv::Mat &photo);

/// readPlatePhoto, then measureImplants; every error starts with the path.
Result<ImplantMeasurement> measureImplantPhoto(const std::string &path, const MeasureOptions &options);

} // namespace coil::vision
