// SPDX-License-Identifier: BSD-3-Clause
// The check in front of OpenCV's decoders, against files as OpenCV's own writers make them
// (baseline, progressive and restart-marker JPEG, PNG, TIFF, BMP, PNM, WebP) and against
// files made to hurt: a 30000 × 30000 PNG header, a JPEG cut short anywhere.

#include "scenes.h"

#include "core/vision/imageheader.h"
#include "core/vision/platephoto.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <gtest/gtest.h>

#include <sys/resource.h>

#include <filesystem>
#include <fstream>

using namespace coil::vision;

namespace {

std::string encode(const cv::Mat &image, const std::string &ext, const std::vector<int> &params = {})
{
    std::vector<uchar> bytes;
    EXPECT_TRUE(cv::imencode(ext, image, bytes, params)) << ext;
    return {bytes.begin(), bytes.end()};
}

std::string tempFile(const std::string &name, const std::string &bytes)
{
    const auto dir = std::filesystem::temp_directory_path() / "coilpilot-tst-imageheader";
    std::filesystem::create_directories(dir);
    const std::string path = (dir / name).string();
    std::ofstream(path, std::ios::binary) << bytes;
    return path;
}

cv::Mat photo()
{
    coil::vision::testing::TruthScene truth = coil::vision::testing::makeTruthScene(2, {640, 480});
    return coil::vision::testing::renderTruthScene(truth).image;
}

} // namespace

TEST(ImageHeader, FilesAsOpenCvWritesThemGiveTheirSize)
{
    const cv::Mat image = photo();
    const std::vector<std::pair<std::string, std::vector<int>>> kinds = {
        {".png", {}},
        {".jpg", {cv::IMWRITE_JPEG_QUALITY, 80}},
        {".jpg", {cv::IMWRITE_JPEG_PROGRESSIVE, 1}},
        {".jpg", {cv::IMWRITE_JPEG_RST_INTERVAL, 4}},
        {".tiff", {}},
        {".bmp", {}},
        {".ppm", {}},
        {".webp", {cv::IMWRITE_WEBP_QUALITY, 90}},
        {".webp", {cv::IMWRITE_WEBP_QUALITY, 101}}, // lossless
    };
    for (const auto &[ext, params] : kinds) {
        const auto header = readImageHeader(encode(image, ext, params), "photo" + ext);
        ASSERT_TRUE(header.ok()) << ext << ": " << header.error();
        EXPECT_EQ(header.value().width, 640u) << ext;
        EXPECT_EQ(header.value().height, 480u) << ext;
    }
    cv::Mat grey;
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
    const auto pgm = readImageHeader(encode(grey, ".pgm"), "photo.pgm");
    ASSERT_TRUE(pgm.ok()) << pgm.error();
    EXPECT_EQ(pgm.value().formatName, "PNM");
}

TEST(ImageHeader, AJpegCutShortAnywhereIsRefusedAsTruncated)
{
    // libjpeg decodes a cut JPEG with a warning and grey below the cut: measure used to
    // report numbers from such a photo.
    const cv::Mat image = photo();
    for (const auto &params : std::vector<std::vector<int>>{{cv::IMWRITE_JPEG_QUALITY, 95},
                                                              {cv::IMWRITE_JPEG_PROGRESSIVE, 1}}) {
        const std::string jpeg = encode(image, ".jpg", params);
        for (double fraction : {0.8, 0.9, 0.95, 0.99, 0.995}) {
            const std::string cut = jpeg.substr(0, std::size_t(double(jpeg.size()) * fraction));
            const auto header = readImageHeader(cut, "cut.jpg");
            ASSERT_FALSE(header.ok()) << fraction;
            EXPECT_NE(header.error().find("cut.jpg: is a JPEG cut short"), std::string::npos) << header.error();
            const auto read = readPlatePhoto(tempFile("cut.jpg", cut));
            ASSERT_FALSE(read.ok());
            EXPECT_NE(read.error().find("truncated"), std::string::npos) << read.error();
        }
        // Bytes after the end-of-image marker (some cameras append data) are no harm.
        EXPECT_TRUE(readImageHeader(jpeg + std::string(100, '\x7f'), "tail.jpg").ok());
    }
}

TEST(ImageHeader, AHugeDeclaredSizeIsRefusedBeforeDecoding)
{
    // A 30000 × 30000 PNG compresses to under 1 MB and decoded to 2.7 GB: keep its header.
    std::string png = encode(cv::Mat(4, 4, CV_8UC3, cv::Scalar(200, 200, 200)), ".png");
    auto put32 = [&](std::size_t at, std::uint32_t v) {
        for (int i = 0; i < 4; ++i)
            png[at + std::size_t(i)] = char((v >> (24 - 8 * i)) & 0xFF);
    };
    put32(16, 30000);
    put32(20, 30000);
    const auto header = readImageHeader(png, "flat.png");
    ASSERT_FALSE(header.ok());
    EXPECT_NE(header.error().find("30000 × 30000 pixels, more than the 64 megapixels"), std::string::npos)
        << header.error();
    const auto read = readPlatePhoto(tempFile("flat.png", png));
    ASSERT_FALSE(read.ok());
    EXPECT_NE(read.error().find("megapixels"), std::string::npos) << read.error();
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    EXPECT_LT(usage.ru_maxrss / 1024, 1024) << "peak MiB";

    const auto zero = readImageHeader(encode(cv::Mat(1, 1, CV_8UC3), ".bmp").replace(18, 4, std::string(4, '\0')),
                                      "zero.bmp");
    ASSERT_FALSE(zero.ok());
    EXPECT_NE(zero.error().find("nothing to measure"), std::string::npos) << zero.error();
}

TEST(ImageHeader, OtherBytesAreNotAPhoto)
{
    for (const std::string &bytes : {std::string("lab notes\n"), std::string("\xFF\xD8\xFF"), std::string("\x89PNG\r\n\x1a\n"),
                                    std::string("II*\0\xff\xff\xff\x7f", 8), std::string("GIF89a")}) {
        const auto header = readImageHeader(bytes, "x.img");
        ASSERT_FALSE(header.ok());
        EXPECT_EQ(header.error().rfind("x.img: ", 0), 0u) << header.error();
    }
}
