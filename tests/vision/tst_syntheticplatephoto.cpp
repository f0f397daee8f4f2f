// SPDX-License-Identifier: BSD-3-Clause
#include "core/vision/markerframe.h"
#include "core/vision/syntheticplatephoto.h"

#include <opencv2/aruco.hpp>
#include <opencv2/imgproc.hpp>

#include <gtest/gtest.h>

using namespace coil::vision;

namespace {

SyntheticPlateScene cleanScene()
{
    SyntheticPlateScene s;
    s.targetsMm = {{30, 5}};
    s.anchorsMm = {{-25, -10}};
    s.viewCentreMm = {2, 0};
    s.blurSigmaPx = 0;
    s.noiseSigma = 0;
    s.tiltDeg = 20;
    s.tiltAzimuthDeg = 30;
    s.rollDeg = 15;
    return s;
}

// The darkness-weighted centroid of a window: the centre of an (undistorted) dot's image
// up to the tiny perspective shift of a projected circle's centre.
cv::Point2d darkCentroid(const cv::Mat &grey, cv::Point2d at, int half, double background)
{
    double sum = 0, sx = 0, sy = 0;
    for (int y = static_cast<int>(at.y) - half; y <= static_cast<int>(at.y) + half; ++y) {
        for (int x = static_cast<int>(at.x) - half; x <= static_cast<int>(at.x) + half; ++x) {
            const double w = std::max(0.0, background - grey.at<uchar>(y, x));
            sum += w;
            sx += w * x;
            sy += w * y;
        }
    }
    return {sx / sum, sy / sum};
}

} // namespace

TEST(SyntheticPlatePhoto, DrawsWhereTheTruthSays)
{
    const auto photo = renderSyntheticPlatePhoto(cleanScene());
    ASSERT_TRUE(photo.ok()) << photo.error();
    const auto &p = photo.value();
    EXPECT_EQ(p.image.size(), cv::Size(1600, 1200));
    EXPECT_EQ(p.image.type(), CV_8UC3);
    cv::Mat grey;
    cv::cvtColor(p.image, grey, cv::COLOR_BGR2GRAY);

    // The dot's centroid is where the truth puts it, to a small fraction of a pixel.
    const double background = grey.at<uchar>(cv::Point(p.targetsPx[0] + cv::Point2d(30, 0)));
    EXPECT_LT(cv::norm(darkCentroid(grey, p.targetsPx[0], 20, background) - p.targetsPx[0]), 0.05);

    // OpenCV's own detector finds the marker at the true corners, in the same order.
    std::vector<std::vector<cv::Point2f>> corners;
    std::vector<int> ids;
    cv::aruco::detectMarkers(grey, cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50), corners, ids);
    ASSERT_EQ(ids, std::vector<int>{0});
    for (int i = 0; i < 4; ++i)
        EXPECT_LT(cv::norm(cv::Point2d(corners[0][i]) - p.markerCornersPx[i]), 1.5) << i;

    // The truth's homography is the plate-to-photo mapping of the marker corners.
    const MarkerFrame frame(p.markerCornersPx, 20.0, std::nullopt);
    EXPECT_LT(cv::norm(frame.toPhotoPx({30, 5}) - p.targetsPx[0]), 1e-6);
}

TEST(SyntheticPlatePhoto, SeededAndDeterministic)
{
    SyntheticPlateScene s = cleanScene();
    s.noiseSigma = 4;
    s.glare = 1.5;
    const auto a = renderSyntheticPlatePhoto(s), b = renderSyntheticPlatePhoto(s);
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_EQ(cv::norm(a.value().image, b.value().image, cv::NORM_INF), 0.0);
    s.seed = 2;
    const auto c = renderSyntheticPlatePhoto(s);
    ASSERT_TRUE(c.ok());
    EXPECT_GT(cv::norm(a.value().image, c.value().image, cv::NORM_INF), 0.0);
}

TEST(SyntheticPlatePhoto, ImpossibleScenesAreErrors)
{
    SyntheticPlateScene s = cleanScene();
    s.tiltDeg = 80;
    EXPECT_FALSE(renderSyntheticPlatePhoto(s).ok());
    s = cleanScene();
    s.distCoeffs = {0.1, 0.2};
    EXPECT_FALSE(renderSyntheticPlatePhoto(s).ok());
    s = cleanScene();
    s.occludedTarget = 3;
    EXPECT_FALSE(renderSyntheticPlatePhoto(s).ok());
}
