// SPDX-License-Identifier: BSD-3-Clause
#include "core/procedure/anchormedium.h"

#include <gtest/gtest.h>

using namespace coil;

TEST(AnchorMedium, NamesRoundTrip)
{
    for (AnchorMedium medium : {AnchorMedium::EF30, AnchorMedium::Tissue}) {
        const auto parsed = parseAnchorMedium(toString(medium));
        ASSERT_TRUE(parsed.ok()) << toString(medium);
        EXPECT_EQ(parsed.value(), medium);
    }
    EXPECT_STREQ(toString(AnchorMedium::EF30), "ef30");
    EXPECT_STREQ(toString(AnchorMedium::Tissue), "tissue");
}

TEST(AnchorMedium, ParsesAnyLetterCase)
{
    EXPECT_EQ(parseAnchorMedium("EF30").value(), AnchorMedium::EF30);
    EXPECT_EQ(parseAnchorMedium("Tissue").value(), AnchorMedium::Tissue);
}

TEST(AnchorMedium, RefusesAnUnknownWordAndNamesIt)
{
    for (const char *bad : {"", "ef 30", "silicone", "tissue2"}) {
        const auto parsed = parseAnchorMedium(bad);
        ASSERT_FALSE(parsed.ok()) << bad;
        EXPECT_NE(parsed.error().find(std::string("\"") + bad + "\""), std::string::npos)
            << parsed.error();
        EXPECT_NE(parsed.error().find("ef30"), std::string::npos) << parsed.error();
    }
}

TEST(AnchorMedium, PresetsAreThePapersNumbers)
{
    const MediumPreset ef30 = mediumPreset(AnchorMedium::EF30);
    EXPECT_DOUBLE_EQ(ef30.preloadNmm, 2.5);
    EXPECT_DOUBLE_EQ(ef30.expectedPeakNmm, 1.23);
    EXPECT_DOUBLE_EQ(ef30.contactForceN, 0.5);
    const MediumPreset tissue = mediumPreset(AnchorMedium::Tissue);
    EXPECT_DOUBLE_EQ(tissue.preloadNmm, 4.2);
    EXPECT_DOUBLE_EQ(tissue.expectedPeakNmm, 2.55);
    EXPECT_DOUBLE_EQ(tissue.contactForceN, 0.5);
}
