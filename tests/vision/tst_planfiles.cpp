// SPDX-License-Identifier: BSD-3-Clause
#include "core/vision/calibrationfile.h"
#include "core/vision/targetsfile.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

using namespace coil::vision;

namespace {

std::string tempFile(const std::string &name, const std::string &text)
{
    const auto path = (std::filesystem::path(::testing::TempDir()) / ("coilpilot_vision_" + name)).string();
    std::ofstream(path, std::ios::binary) << text;
    return path;
}

const char *kCalibration = R"({"schema": "coilpilot.camera/1", "imageSize": [4000, 3000],
 "cameraMatrix": [[3200.5, 0, 1999.5], [0, 3201, 1500.25], [0, 0, 1]],
 "distCoeffs": [-0.12, 0.05, 0.0001, -0.0002, 0.01]})";

struct Bad {
    std::string text;
    std::string message;
};

} // namespace

TEST(TargetsFile, ReadsThePlan)
{
    const auto plan = parseTargetsJson(R"({"schema": "coilpilot.targets/1", "targetsMm": [[30, 12.5], [-4, 0]],
                                           "anchorsPerTarget": 3})");
    ASSERT_TRUE(plan.ok()) << plan.error();
    ASSERT_EQ(plan.value().targetsMm.size(), 2u);
    EXPECT_EQ(plan.value().targetsMm[0], cv::Point2d(30, 12.5));
    EXPECT_EQ(plan.value().anchorsPerTarget, 3);

    const auto bare = parseTargetsJson(R"({"schema":"coilpilot.targets/1","targetsMm":[[1,2]]})");
    ASSERT_TRUE(bare.ok()) << bare.error();
    EXPECT_FALSE(bare.value().anchorsPerTarget.has_value());
}

TEST(TargetsFile, ErrorsNameTheField)
{
    const std::string head = R"({"schema": "coilpilot.targets/1", )";
    for (const Bad &bad : {
             Bad{head + R"("targetsMm": [[1, 2]], "units": "mm"})", "unknown field \"units\""},
             Bad{R"({"schema": "coilpilot.targets/2", "targetsMm": [[1, 2]]})", "schema: expected \"coilpilot.targets/1\""},
             Bad{R"({"targetsMm": [[1, 2]]})", "schema: missing"},
             Bad{head + "\"targetsMm\": []}", "targetsMm: the list is empty"},
             Bad{head + "\"targetsMm\": {}}", "targetsMm: expected an array of [x, y] pairs, found an object"},
             Bad{head + "\"targetsMm\": [[1, 2], [3, 4, 5]]}", "targetsMm[1]: expected [x, y] (two numbers, mm), found an array of 3"},
             Bad{head + "\"targetsMm\": [[1, 2], [3, \"4\"]]}", "targetsMm[1][1]: expected a number, found a string"},
             Bad{head + "\"targetsMm\": [[1e6, 2]]}", "targetsMm[0][0]: 1e+06 mm is beyond"},
             Bad{head + "\"targetsMm\": [[1, 2]], \"anchorsPerTarget\": 2.5}", "anchorsPerTarget: expected an integer"},
             Bad{head + "\"targetsMm\": [[1, 2]]", "line 1, column"},
             Bad{"[[1, 2]]", "expected an object"},
         }) {
        const auto r = parseTargetsJson(bad.text);
        ASSERT_FALSE(r.ok()) << bad.text;
        EXPECT_NE(r.error().find(bad.message), std::string::npos) << bad.text << " -> " << r.error();
    }
}

TEST(TargetsFile, FileErrorsStartWithThePath)
{
    const std::string path = tempFile("targets.json", R"({"schema": "coilpilot.targets/1", "targetsMm": [[1]]})");
    const auto r = readTargetsFile(path);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().rfind(path + ": targetsMm[0]: expected [x, y]", 0), 0u) << r.error();

    const std::string syntax = tempFile("targets-syntax.json", "{\n  \"schema\": \"coilpilot.targets/1\",\n  oops\n}");
    const auto s = readTargetsFile(syntax);
    ASSERT_FALSE(s.ok());
    EXPECT_EQ(s.error().rfind(syntax + ": line 3, column 3:", 0), 0u) << s.error();

    const auto missing = readTargetsFile("/nonexistent/targets.json");
    ASSERT_FALSE(missing.ok());
    EXPECT_EQ(missing.error(), "/nonexistent/targets.json: no such file");
    // Named for what it is (core/files), not "cannot open".
    const auto folder = readTargetsFile("/tmp");
    ASSERT_FALSE(folder.ok());
    EXPECT_EQ(folder.error(), "/tmp: is a directory");

    const std::string good = tempFile("targets-good.json", R"({"schema": "coilpilot.targets/1", "targetsMm": [[1, -2]]})");
    const auto plan = readTargetsFile(good);
    ASSERT_TRUE(plan.ok()) << plan.error();
    EXPECT_EQ(plan.value().targetsMm.at(0), cv::Point2d(1, -2));
}

TEST(CalibrationFile, ReadsACalibration)
{
    const auto c = parseCalibrationJson(kCalibration);
    ASSERT_TRUE(c.ok()) << c.error();
    EXPECT_EQ(c.value().imageSize, cv::Size(4000, 3000));
    EXPECT_EQ(c.value().cameraMatrix(1, 2), 1500.25);
    EXPECT_EQ(c.value().distCoeffs.size(), 5u);

    const std::string path = tempFile("camera.json", kCalibration);
    const auto f = readCalibrationFile(path);
    ASSERT_TRUE(f.ok()) << f.error();
    EXPECT_EQ(f.value().cameraMatrix(0, 0), 3200.5);
}

TEST(CalibrationFile, ErrorsNameTheField)
{
    auto with = [](const std::string &from, const std::string &to) {
        std::string text = kCalibration;
        const auto at = text.find(from);
        EXPECT_NE(at, std::string::npos) << from;
        return text.replace(at, from.size(), to);
    };
    for (const Bad &bad : {
             Bad{with("\"schema\": \"coilpilot.camera/1\", ", ""), "schema: missing"},
             Bad{with("\"imageSize\": [4000, 3000],", "\"imageSize\": [4000, 3000], \"rms\": 0.3,"), "unknown field \"rms\""},
             Bad{with("[4000, 3000]", "[4000]"), "imageSize: expected [width, height], found 1 values"},
             Bad{with("[4000, 3000]", "[4000, -3]"), "imageSize[1]: expected a whole number"},
             Bad{with("[0, 3201, 1500.25], ", ""), "cameraMatrix: expected 3 rows"},
             Bad{with("[0, 3201, 1500.25]", "[0, 3201]"), "cameraMatrix[1]: expected 3 values, found 2"},
             Bad{with("3201,", "\"3201\","), "cameraMatrix[1][1]: expected a number, found a string"},
             Bad{with("3201,", "0,"), "cameraMatrix[1][1]: fy must be > 0"},
             Bad{with("[3200.5, 0,", "[3200.5, 2,"), "cameraMatrix[0][1]: the skew must be 0"},
             Bad{with("[0, 0, 1]", "[0, 0, 2]"), "cameraMatrix: rows 2 and 3 must be"},
             Bad{with("1999.5", "5000"), "cameraMatrix[0][2]: cx 5000 px lies outside"},
             Bad{with(", 0.01]", ", 0.01, 0]"), "distCoeffs: expected 4, 5 or 8 values"},
             Bad{with("[-0.12,", "[null,"), "distCoeffs[0]: expected a number, found null"},
             Bad{"[]", "expected an object"},
         }) {
        const auto r = parseCalibrationJson(bad.text);
        ASSERT_FALSE(r.ok()) << bad.text;
        EXPECT_NE(r.error().find(bad.message), std::string::npos) << bad.text << " -> " << r.error();
    }
    const std::string path = tempFile("camera-bad.json", with("3201,", "-1,"));
    const auto f = readCalibrationFile(path);
    ASSERT_FALSE(f.ok());
    EXPECT_EQ(f.error().rfind(path + ": cameraMatrix[1][1]: fy must be > 0", 0), 0u) << f.error();
}
