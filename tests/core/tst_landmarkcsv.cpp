// SPDX-License-Identifier: BSD-3-Clause
#include "core/path/landmarkcsv.h"

#include <gtest/gtest.h>

using namespace coil;

TEST(LandmarkCsv, ReadsRowsWithOrWithoutHeader)
{
    for (const char *text : {"x,y,z\n1,2,3\n4,5,6\n", "1,2,3\r\n4,5,6", " 1 , 2 ,3\n\n# note\n4,5,+6\n"}) {
        const auto points = parseLandmarkCsv(text);
        ASSERT_TRUE(points.ok()) << text;
        ASSERT_EQ(points.value().size(), 2u);
        EXPECT_EQ(points.value()[1], Eigen::Vector3d(4, 5, 6));
    }
    const auto exponent = parseLandmarkCsv("1e1,-2.5E-1,0\n");
    ASSERT_TRUE(exponent.ok());
    EXPECT_EQ(exponent.value()[0], Eigen::Vector3d(10, -0.25, 0));
}

TEST(LandmarkCsv, ErrorsNameTheLineAndTheField)
{
    struct Bad {
        const char *text;
        const char *message;
    };
    for (const Bad &bad : {Bad{"x,y,z\n1,2,3\n4,abc,6\n", "line 3: y is 'abc', not a number"},
                           Bad{"1,2,3\n4,5\n", "line 2: expected 3 fields x,y,z in mm, found 2"},
                           Bad{"1,2,3,4\n", "line 1: expected 3 fields"},
                           Bad{"1,2,3\n4,5,nan\n", "line 2: z is 'nan', not a finite number"},
                           Bad{"1,2,3\n4,inf,6\n", "line 2: y is 'inf', not a finite number"},
                           Bad{"1,2,3\n4,,6\n", "line 2: y is '', not a number"},
                           Bad{"x,y,z\nname,y,z\n", "line 2: x is 'name', not a number"},
                           Bad{"1.0.0,2,3\n4,5,6\n", "line 1: x is '1.0.0', not a number"},
                           Bad{"1,2,3\n4,5,1e30\n", "line 2: z is 1e+30 mm, beyond"},
                           Bad{"", "no landmark rows"},
                           Bad{"x,y,z\n# only a header\n", "no landmark rows"}}) {
        const auto points = parseLandmarkCsv(bad.text);
        ASSERT_FALSE(points.ok()) << bad.text;
        EXPECT_NE(points.error().find(bad.message), std::string::npos) << points.error();
    }
}

TEST(LandmarkCsv, ByteOrderMarkIsNotData)
{
    const auto points = parseLandmarkCsv("\xEF\xBB\xBF" "x,y,z\n1,2,3\n4,5,6\n7,8,9\n");
    ASSERT_TRUE(points.ok()) << points.error();
    EXPECT_EQ(points.value().size(), 3u);
    const auto noHeader = parseLandmarkCsv("\xEF\xBB\xBF" "1,2,3\n4,5,6\n");
    ASSERT_TRUE(noHeader.ok());
    EXPECT_EQ(noHeader.value().front(), Eigen::Vector3d(1, 2, 3));
}

TEST(LandmarkCsv, WrittenPointsReadBack)
{
    const std::vector<Eigen::Vector3d> points{{1.25, -3.5, 40.0000001}, {0, 0, 0}};
    const auto back = parseLandmarkCsv(writePointsCsv(points));
    ASSERT_TRUE(back.ok());
    ASSERT_EQ(back.value().size(), 2u);
    EXPECT_LT((back.value()[0] - points[0]).norm(), 1e-7);
}

TEST(LandmarkCsv, AHugeFieldMakesAShortMessage)
{
    // A 10 MB field and a 309-digit number: the message names the line and the axis, and
    // shows the start of the value and its length, not the whole of it.
    const std::string big(10 * 1024 * 1024, 'a');
    const std::string digits = "1" + std::string(309, '0');
    struct Case {
        std::string text;
        const char *message;
    };
    for (const Case &c : {Case{"1,2,3\n4," + big + ",6\n", "line 2: y is 'aaaa"},
                          Case{"1,2,3\n4,5," + digits + "\n", "line 2: z is '1000"}}) {
        const auto points = parseLandmarkCsv(c.text);
        ASSERT_FALSE(points.ok());
        EXPECT_LT(points.error().size(), 300u) << points.error().substr(0, 400);
        EXPECT_EQ(points.error().rfind(c.message, 0), 0u) << points.error().substr(0, 400);
        EXPECT_NE(points.error().find(" characters)"), std::string::npos) << points.error().substr(0, 400);
    }
}
