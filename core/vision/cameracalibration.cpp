// SPDX-License-Identifier: BSD-3-Clause
#include "cameracalibration.h"

#include <cmath>

namespace coil::vision {

namespace {

struct Coefficients {
    double k1 = 0, k2 = 0, p1 = 0, p2 = 0, k3 = 0, k4 = 0, k5 = 0, k6 = 0;
};

Coefficients coefficients(const std::vector<double> &d)
{
    Coefficients c;
    double *slots[] = {&c.k1, &c.k2, &c.p1, &c.p2, &c.k3, &c.k4, &c.k5, &c.k6};
    for (std::size_t i = 0; i < d.size() && i < 8; ++i)
        *slots[i] = d[i];
    return c;
}

// OpenCV's model on normalised coordinates (x, y) = ((u - cx) / fx, (v - cy) / fy).
cv::Point2d distortNormalised(const Coefficients &c, cv::Point2d p)
{
    const double r2 = p.x * p.x + p.y * p.y;
    const double radial = (1 + r2 * (c.k1 + r2 * (c.k2 + r2 * c.k3)))
                          / (1 + r2 * (c.k4 + r2 * (c.k5 + r2 * c.k6)));
    return {p.x * radial + 2 * c.p1 * p.x * p.y + c.p2 * (r2 + 2 * p.x * p.x),
            p.y * radial + c.p1 * (r2 + 2 * p.y * p.y) + 2 * c.p2 * p.x * p.y};
}

} // namespace

cv::Point2d distortPixel(const CameraCalibration &camera, cv::Point2d undistortedPx)
{
    if (camera.distCoeffs.empty())
        return undistortedPx;
    const cv::Matx33d &k = camera.cameraMatrix;
    const cv::Point2d n{(undistortedPx.x - k(0, 2)) / k(0, 0), (undistortedPx.y - k(1, 2)) / k(1, 1)};
    const cv::Point2d d = distortNormalised(coefficients(camera.distCoeffs), n);
    return {d.x * k(0, 0) + k(0, 2), d.y * k(1, 1) + k(1, 2)};
}

cv::Point2d undistortPixel(const CameraCalibration &camera, cv::Point2d photoPx)
{
    if (camera.distCoeffs.empty())
        return photoPx;
    const cv::Matx33d &k = camera.cameraMatrix;
    const Coefficients c = coefficients(camera.distCoeffs);
    const cv::Point2d target{(photoPx.x - k(0, 2)) / k(0, 0), (photoPx.y - k(1, 2)) / k(1, 1)};
    // Newton's method on distort(p) = target with a numeric Jacobian: a few steps reach
    // double precision where plain fixed-point iteration needs dozens near the corners.
    cv::Point2d p = target;
    for (int i = 0; i < 20; ++i) {
        const cv::Point2d f = distortNormalised(c, p) - target;
        if (std::abs(f.x) + std::abs(f.y) < 1e-14)
            break;
        const double h = 1e-7;
        const cv::Point2d dx = (distortNormalised(c, {p.x + h, p.y}) - target - f) / h;
        const cv::Point2d dy = (distortNormalised(c, {p.x, p.y + h}) - target - f) / h;
        const double det = dx.x * dy.y - dy.x * dx.y;
        if (std::abs(det) < 1e-12)
            break;
        p.x -= (dy.y * f.x - dy.x * f.y) / det;
        p.y -= (-dx.y * f.x + dx.x * f.y) / det;
    }
    return {p.x * k(0, 0) + k(0, 2), p.y * k(1, 1) + k(1, 2)};
}

} // namespace coil::vision
