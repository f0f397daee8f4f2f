// SPDX-License-Identifier: BSD-3-Clause
#include "core/vision/cameracalibration.h"
#include "core/vision/markerframe.h"

#include <opencv2/calib3d.hpp>

#include <gtest/gtest.h>

using namespace coil::vision;

namespace {

CameraCalibration wideLens(std::vector<double> d)
{
    CameraCalibration c;
    c.cameraMatrix = cv::Matx33d(1800, 0, 799.5, 0, 1810, 600.2, 0, 0, 1);
    c.distCoeffs = std::move(d);
    c.imageSize = {1600, 1200};
    return c;
}

} // namespace

TEST(CameraCalibration, UndistortInvertsDistortAndAgreesWithOpenCV)
{
    for (const auto &d : {std::vector<double>{-0.28, 0.09, 0.0005, -0.0004}, std::vector<double>{-0.28, 0.09, 0.0005, -0.0004, 0.01},
                          std::vector<double>{0.1, -0.05, 0.001, 0.002, 0.01, 0.02, -0.01, 0.005}}) {
        const CameraCalibration lens = wideLens(d);
        for (double x = 0; x <= 1600; x += 200) {
            for (double y = 0; y <= 1200; y += 150) {
                const cv::Point2d ideal(x, y);
                const cv::Point2d seen = distortPixel(lens, ideal);
                EXPECT_LT(cv::norm(undistortPixel(lens, seen) - ideal), 1e-6) << x << "," << y;

                std::vector<cv::Point2d> in{seen}, out;
                cv::undistortPoints(in, out, cv::Mat(lens.cameraMatrix), lens.distCoeffs, cv::noArray(),
                                    cv::Mat(lens.cameraMatrix),
                                    cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 200, 1e-12));
                EXPECT_LT(cv::norm(out[0] - ideal), 1e-3) << x << "," << y;
            }
        }
    }
    const CameraCalibration none = wideLens({});
    EXPECT_EQ(distortPixel(none, {12.5, 7}), cv::Point2d(12.5, 7));
}

TEST(MarkerFrame, MapsCornersAndRoundTrips)
{
    const std::array<cv::Point2d, 4> corners{cv::Point2d(100, 110), cv::Point2d(310, 95), cv::Point2d(330, 300),
                                             cv::Point2d(90, 320)};
    const MarkerFrame frame(corners, 20.0, std::nullopt);
    const auto mm = markerCornersMm(20.0);
    for (int i = 0; i < 4; ++i) {
        EXPECT_LT(cv::norm(frame.toPhotoPx(mm[i]) - corners[i]), 1e-9);
        EXPECT_LT(cv::norm(frame.toPlateMm(corners[i]) - mm[i]), 1e-9);
    }
    EXPECT_LT(cv::norm(frame.toPlateMm(frame.toPhotoPx({37.5, -12})) - cv::Point2d(37.5, -12)), 1e-9);
    EXPECT_NEAR(frame.pxPerMmAt({0, 0}), 10.5, 1.0);

    const MarkerFrame distorted(corners, 20.0, wideLens({-0.2, 0.05, 0, 0}));
    EXPECT_LT(cv::norm(distorted.toPhotoPx(mm[2]) - corners[2]), 1e-6);
    EXPECT_LT(cv::norm(distorted.toPlateMm(distorted.toPhotoPx({-30, 25})) - cv::Point2d(-30, 25)), 1e-6);
}
