// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <opencv2/core.hpp>

#include <cmath>

namespace coil::vision {

/// The 8-bit grey image at a sub-pixel point (pixel centres at integers), bilinearly
/// interpolated; false when the point's 2×2 neighbourhood leaves the image.
inline bool sampleBilinear(const cv::Mat &gray, cv::Point2d p, double &value)
{
    const double fx = std::floor(p.x), fy = std::floor(p.y);
    const int x = static_cast<int>(fx), y = static_cast<int>(fy);
    if (x < 0 || y < 0 || x + 1 >= gray.cols || y + 1 >= gray.rows)
        return false;
    const double ax = p.x - fx, ay = p.y - fy;
    const uchar *r0 = gray.ptr<uchar>(y) + x;
    const uchar *r1 = gray.ptr<uchar>(y + 1) + x;
    value = (1 - ay) * ((1 - ax) * r0[0] + ax * r0[1]) + ay * ((1 - ax) * r1[0] + ax * r1[1]);
    return true;
}

} // namespace coil::vision
