// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "cameracalibration.h"

#include "core/result.h"

#include <string>
#include <string_view>

namespace coil::vision {

/// Parses a camera calibration file, schema "coilpilot.camera/1":
///   {"schema": "coilpilot.camera/1", "imageSize": [width, height],
///    "cameraMatrix": [[fx, 0, cx], [0, fy, cy], [0, 0, 1]],
///    "distCoeffs": [k1, k2, p1, p2, k3]}
/// (px; distCoeffs has 4, 5 or 8 values in OpenCV's order). Every field is required and no
/// other is allowed; a message names the field, e.g. "cameraMatrix[1][1]: fy must be > 0".
Result<CameraCalibration> parseCalibrationJson(std::string_view text);

/// Reads and parses a calibration file; every error starts with the path.
Result<CameraCalibration> readCalibrationFile(const std::string &path);

} // namespace coil::vision
