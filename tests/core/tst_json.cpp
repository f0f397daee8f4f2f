// SPDX-License-Identifier: BSD-3-Clause
#include "core/json.h"

#include <gtest/gtest.h>

using coil::json::parse;
using coil::json::Value;

TEST(Json, ParsesEveryKindOfValueWithItsLine)
{
    auto doc = parse("{\n \"a\": [1, -2.5e3, true, false, null],\n \"b\": {\"c\": \"x\\u00e9\\n\\ud83d\\ude00\"}\n}");
    ASSERT_TRUE(doc.ok()) << doc.error();
    const Value &root = doc.value();
    ASSERT_TRUE(root.isObject());
    const Value *a = root.find("a");
    ASSERT_TRUE(a && a->isArray());
    EXPECT_EQ(a->line(), 2);
    EXPECT_EQ(a->array()[1].number(), -2500.0);
    EXPECT_TRUE(a->array()[2].boolean());
    EXPECT_TRUE(a->array()[4].isNull());
    const Value *c = root.find("b")->find("c");
    ASSERT_TRUE(c && c->isString());
    EXPECT_EQ(c->string(), "x\xC3\xA9\n\xF0\x9F\x98\x80");
    EXPECT_EQ(c->line(), 3);
    EXPECT_EQ(root.find("missing"), nullptr);
}

TEST(Json, AcceptsAByteOrderMark)
{
    EXPECT_TRUE(parse("\xEF\xBB\xBF{}").ok());
}

struct Bad {
    const char *text;
    const char *mustSay;
};

class JsonRejects : public testing::TestWithParam<Bad> {};

TEST_P(JsonRejects, WithLineColumnAndWhat)
{
    auto doc = parse(GetParam().text);
    ASSERT_FALSE(doc.ok()) << GetParam().text;
    EXPECT_EQ(doc.error().rfind("line ", 0), 0u) << doc.error();
    EXPECT_NE(doc.error().find(GetParam().mustSay), std::string::npos) << doc.error();
}

INSTANTIATE_TEST_SUITE_P(
    Strict, JsonRejects,
    testing::Values(Bad{"", "ends where a value"}, Bad{"{\"a\": 1,}", "quoted member name"},
                    Bad{"[1, 2,]", "expected a value"}, Bad{"[NaN]", "'NaN'"}, Bad{"[Infinity]", "'Infinity'"},
                    Bad{"[01]", "expected ',' or ']'"}, Bad{"[1.]", "decimal point"}, Bad{"[1e]", "exponent"},
                    Bad{"[1e999]", "out of range"}, Bad{"{\"a\": 1, \"a\": 2}", "appears twice"},
                    Bad{"{\"a\" 1}", "expected ':'"}, Bad{"\"abc", "ends inside a string"},
                    Bad{"\"a\nb\"", "control character"}, Bad{"\"\\x\"", "not a JSON escape"},
                    Bad{"\"\\ud800\"", "surrogate"}, Bad{"// comment\n{}", "expected a value"},
                    Bad{"{} {}", "after the end"}, Bad{"{\n\n  \"a\": tru}", "line 3, column 8"},
                    Bad{"[[[[", "ends"}));

TEST(Json, BoundsNestingInsteadOfOverflowingTheStack)
{
    const std::string deep(100000, '[');
    auto doc = parse(deep);
    ASSERT_FALSE(doc.ok());
    EXPECT_NE(doc.error().find("nested deeper"), std::string::npos) << doc.error();
}

TEST(Json, ADocumentOfMoreValuesThanTheBudgetIsRefusedNotParsedIntoGigabytes)
{
    // "[0,0,0,...]": two bytes a value, 140 bytes a parsed value. 4 million values parse;
    // one more is refused with the place.
    std::string text = "[";
    text.reserve(2 * 4'000'001 + 2);
    for (int i = 0; i < 4'000'000; ++i)
        text += "0,";
    text += "0]";
    const auto parsed = coil::json::parse(text);
    ASSERT_FALSE(parsed.ok());
    EXPECT_NE(parsed.error().find("more than 4000000 values"), std::string::npos) << parsed.error();
    text.erase(text.size() - 4, 2); // 4 000 000 values with the array itself: within
    text.replace(1, 2, "");
    EXPECT_TRUE(coil::json::parse(text).ok());
}
