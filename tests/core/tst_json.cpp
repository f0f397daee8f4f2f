// SPDX-License-Identifier: BSD-3-Clause
#include "core/json.h"

#include <gtest/gtest.h>

#include <string>
#include <tuple>
#include <vector>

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

TEST(Json, ADuplicateMemberIsNamedWhereItsSecondNameStarts)
{
    auto doc = parse("{\n  \"limits\": {\"maxPressureKPa\": 1,\n    \"maxPressureKPa\": 100}\n}");
    ASSERT_FALSE(doc.ok());
    EXPECT_EQ(doc.error(), "line 3, column 5: limits: the member \"maxPressureKPa\" appears twice");
}

TEST(Json, MessagesCapWhatTheyQuote)
{
    // A 10 MB member name repeated, and a 400-digit number: the message names them, short.
    const std::string key(10 * 1024 * 1024, 'k');
    auto twice = parse("{\"" + key + "\": 1, \"" + key + "\": 2}");
    ASSERT_FALSE(twice.ok());
    EXPECT_LT(twice.error().size(), 200u) << twice.error().substr(0, 300);
    EXPECT_NE(twice.error().find("appears twice"), std::string::npos);
    EXPECT_NE(twice.error().find("(10485760 characters)"), std::string::npos) << twice.error();

    auto huge = parse("[1" + std::string(400, '0') + "]");
    ASSERT_FALSE(huge.ok());
    EXPECT_LT(huge.error().size(), 200u) << huge.error();
    EXPECT_NE(huge.error().find("out of range"), std::string::npos) << huge.error();
    EXPECT_NE(huge.error().find("(401 characters)"), std::string::npos) << huge.error();
}

TEST(Json, AnErrorNamesTheMemberItIsIn)
{
    auto doc = parse("{\"markups\": [{\"position\": [1, NaN]}]}");
    ASSERT_FALSE(doc.ok());
    EXPECT_EQ(doc.error(), "line 1, column 31: markups[0].position[1]: expected a value, found 'NaN'");
    // A deep path keeps its innermost part, and stays short.
    std::string deep;
    for (int i = 0; i < 150; ++i)
        deep += "{\"level\": ";
    auto nested = parse(deep + "tru");
    ASSERT_FALSE(nested.ok());
    EXPECT_LT(nested.error().size(), 200u) << nested.error();
    EXPECT_EQ(nested.error().rfind("line 1, column 1501: …level.level.", 0), 0u) << nested.error();
    EXPECT_NE(nested.error().find(".level: expected a value"), std::string::npos) << nested.error();
}

TEST(Json, AnErrorIsOneLineWhateverTheInput)
{
    // Found by fuzz_profile: a backslash before a line break put the break in the message.
    for (const char *text : {"{\"name\": \"a\\\n\"}", "[\"\\\x01\"]"}) {
        auto doc = parse(text);
        ASSERT_FALSE(doc.ok());
        EXPECT_EQ(doc.error().find('\n'), std::string::npos) << doc.error();
        EXPECT_NE(doc.error().find("is not a JSON escape"), std::string::npos) << doc.error();
    }
}

TEST(Json, AMemberNameThatIsNotPlainIsQuotedInThePath)
{
    // Found by fuzz_profile: a member name with a control character went into the path raw.
    auto doc = parse("{\"a\\nb\": {\"c d\": [x]}}");
    ASSERT_FALSE(doc.ok());
    EXPECT_EQ(doc.error(), "line 1, column 19: \"a?b\".\"c d\"[0]: expected a value, found 'x'");
}

// Issue 28: a profile saved as "Unicode" by a Windows editor was "found '��{?'".
TEST(Json, WideUnicodeTextIsNamedForWhatItIs)
{
    auto wide = [](std::string_view ascii, int width, bool little, bool mark) {
        std::string out;
        auto put = [&](char32_t c) {
            for (int b = 0; b < width; ++b) {
                const int shift = 8 * (little ? b : width - 1 - b);
                out += char((c >> shift) & 0xFF);
            }
        };
        if (mark)
            put(0xFEFF);
        for (char c : ascii)
            put(char32_t(c));
        return out;
    };
    const std::string_view doc = R"({"name": "bench", "limits": {"maxPressureKPa": 90}})";
    for (const auto &[width, little, mark, name] :
         std::vector<std::tuple<int, bool, bool, const char *>>{{2, true, true, "UTF-16 (little-endian)"},
                                                                {2, false, true, "UTF-16 (big-endian)"},
                                                                {2, true, false, "UTF-16 (little-endian)"},
                                                                {4, true, true, "UTF-32 (little-endian)"},
                                                                {4, false, false, "UTF-32 (big-endian)"}}) {
        auto r = coil::json::parse(wide(doc, width, little, mark));
        ASSERT_FALSE(r.ok()) << name;
        EXPECT_EQ(r.error(), std::string("the document is ") + name + " text; CoilPilot reads UTF-8 (save it as UTF-8)");
    }
    EXPECT_TRUE(coil::json::parse(doc).ok());
}
