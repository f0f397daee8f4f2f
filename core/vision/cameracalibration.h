// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <opencv2/core.hpp>

#include <vector>

namespace coil::vision {

/// A pinhole camera with OpenCV's lens distortion model, as cv::calibrateCamera reports it.
/// Pixel coordinates follow OpenCV: the centre of the top-left pixel is (0, 0), x to the right,
/// y down.
struct CameraCalibration {
    /// [fx 0 cx; 0 fy cy; 0 0 1], in px.
    cv::Matx33d cameraMatrix = cv::Matx33d::eye();
    /// k1 k2 p1 p2 [k3 [k4 k5 k6]]: 4, 5 or 8 values; empty means no distortion.
    std::vector<double> distCoeffs;
    /// The photo size (px) the calibration belongs to.
    cv::Size imageSize;
};

/// Where an ideal (undistorted, pinhole) pixel appears in the photo, px.
cv::Point2d distortPixel(const CameraCalibration &camera, cv::Point2d undistortedPx);

/// The ideal pixel seen at a photo pixel, px: the inverse of distortPixel, by Newton
/// iteration (converges for the lenses a calibration of a top view produces).
cv::Point2d undistortPixel(const CameraCalibration &camera, cv::Point2d photoPx);

} // namespace coil::vision
