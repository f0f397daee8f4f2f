// SPDX-License-Identifier: BSD-3-Clause
#include "core/format.h"

#include <gtest/gtest.h>

using coil::quote;

TEST(Quoted, ShowsAShortValueWhole)
{
    EXPECT_EQ(quote("fast"), "\"fast\"");
    EXPECT_EQ(quote("1e309", '\''), "'1e309'");
    EXPECT_EQ(quote(""), "\"\"");
    EXPECT_EQ(quote(std::string(60, 'a')), "\"" + std::string(60, 'a') + "\"");
}

TEST(Quoted, CutsALongValueAndSaysHowLongItWas)
{
    EXPECT_EQ(quote(std::string(10 * 1024 * 1024, 'a')),
              "\"" + std::string(60, 'a') + "…\" (10485760 characters)");
    EXPECT_EQ(quote(std::string(61, 'a')), "\"" + std::string(60, 'a') + "…\" (61 characters)");
}

TEST(Quoted, CountsAndCutsWholeUtf8Characters)
{
    std::string accents;
    for (int i = 0; i < 70; ++i)
        accents += "\xC3\xA9"; // é
    const std::string shown = quote(accents);
    EXPECT_EQ(shown.substr(0, 121), "\"" + accents.substr(0, 120));
    EXPECT_EQ(shown.substr(121), "…\" (70 characters)");
}

TEST(Quoted, KeepsTheMessageOnOneLine)
{
    EXPECT_EQ(quote("a\nb\tc\x7F"), "\"a?b?c?\"");
}

TEST(Quoted, CutsBytesThatAreNotUtf8AsWell)
{
    // Found by fuzz_combinedapi: 400 continuation bytes were no characters, and all shown.
    const std::string stray(400, '\x98');
    EXPECT_EQ(quote(stray), "\"" + std::string(60, '?') + "…\" (400 characters)");
    // A sequence cut short is one bad character; the character after it is kept.
    EXPECT_EQ(quote("a\xC3" "b\xE2\x82"), "\"a?b??\"");
    EXPECT_EQ(quote("\xE2\x82\xAC"), "\"\xE2\x82\xAC\""); // €
}
