// SPDX-License-Identifier: BSD-3-Clause
// NDI Combined API framing and replies against the protocol page's own vectors.
#include "devices/ndi/combinedapi.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace coil::devices;
using namespace coil::devices::ndi;

TEST(CombinedApi, Crc16MatchesTheProtocolsVectors)
{
    EXPECT_EQ(crc16("123456789"), 0xBB3D);
    EXPECT_EQ(command("TSTART:"), "TSTART:5423\r");
    EXPECT_EQ(command("TSTOP:"), "TSTOP:2C14\r");
    EXPECT_EQ(command("TX:0001"), "TX:0001031A\r");
    EXPECT_EQ(command("COMM:50000"), "COMM:500000048\r");
    EXPECT_EQ(command("PHSR:02"), "PHSR:02E17E\r");
    // CRC-16/ARC over data and its own CRC (little-endian) is 0, as BX relies on.
    const std::uint8_t data[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9', 0x3D, 0xBB};
    EXPECT_EQ(crc16(std::span(data)), 0);
}

TEST(CombinedApi, TheProtocolsTxExampleReadsAsItSays)
{
    const std::string payload = "010A+10000+00000+00000+00000+001000-002050-015025+00123000000310000012C\n0000";
    auto checked = checkedReply(payload + "7E06\r");
    ASSERT_TRUE(checked) << checked.error();
    auto frame = parseTx(checked.value());
    ASSERT_TRUE(frame) << frame.error();
    ASSERT_EQ(frame.value().handles.size(), 1u);
    const HandleFrame &h = frame.value().handles[0];
    EXPECT_EQ(h.handle, 0x0A);
    EXPECT_EQ(h.status, PoseStatus::Valid);
    EXPECT_DOUBLE_EQ(h.q[0], 1.0);
    EXPECT_DOUBLE_EQ(h.positionMm[0], 10.0);
    EXPECT_DOUBLE_EQ(h.positionMm[1], -20.5);
    EXPECT_DOUBLE_EQ(h.positionMm[2], -150.25);
    EXPECT_DOUBLE_EQ(h.rmsError, 0.0123);
    EXPECT_EQ(h.portStatus, 0x31u);
    EXPECT_EQ(h.frame, 300u);
    EXPECT_EQ(frame.value().systemStatus, 0);
    EXPECT_EQ(encodeTx(frame.value()), payload);
}

TEST(CombinedApi, MissingAndOutOfVolumePosesAreNeverValid)
{
    TrackingFrame f;
    f.handles.push_back({0x0A, PoseStatus::Missing, {1, 0, 0, 0}, {0, 0, 0}, 0, 0x11, 7});
    HandleFrame out{0x0B, PoseStatus::Valid, {1, 0, 0, 0}, {1, 2, 3}, 0.1, kPortOccupied | kPortOutOfVolume, 8};
    f.handles.push_back(out);
    f.handles.push_back({0x0C, PoseStatus::Disabled});
    for (const auto &parsed : {parseTx(encodeTx(f)), parseBx(encodeBx(f))}) {
        ASSERT_TRUE(parsed) << parsed.error();
        ASSERT_EQ(parsed.value().handles.size(), 3u);
        EXPECT_EQ(parsed.value().handles[0].status, PoseStatus::Missing);
        EXPECT_EQ(parsed.value().handles[0].frame, 7u);
        EXPECT_EQ(parsed.value().handles[1].status, PoseStatus::OutOfVolume);
        EXPECT_EQ(parsed.value().handles[2].status, PoseStatus::Disabled);
    }
}

TEST(CombinedApi, BxRoundTripsAndRefusesWhatIsDamaged)
{
    TrackingFrame f;
    f.handles.push_back({0x0A, PoseStatus::Valid, {0.5, 0.5, -0.5, 0.5}, {10.25, -3.5, -120.0}, 0.03, 0x31, 1234});
    f.systemStatus = 0x0100;
    const auto bytes = encodeBx(f);
    auto length = bxLength(bytes);
    ASSERT_TRUE(length);
    EXPECT_EQ(*length.value(), bytes.size());
    EXPECT_FALSE(bxLength(std::span(bytes).first(5)).value().has_value()); // not enough yet
    auto back = parseBx(bytes);
    ASSERT_TRUE(back) << back.error();
    EXPECT_FLOAT_EQ(float(back.value().handles[0].positionMm[0]), 10.25f);
    EXPECT_EQ(back.value().handles[0].frame, 1234u);
    EXPECT_EQ(back.value().systemStatus, 0x0100);

    auto flipped = bytes;
    flipped[10] ^= 0x40;
    EXPECT_NE(parseBx(flipped).error().find("body's CRC"), std::string::npos);
    auto header = bytes;
    header[2] ^= 0x01;
    EXPECT_NE(bxLength(header).error().find("header's CRC"), std::string::npos);
    auto wrongStart = bytes;
    wrongStart[0] = 0x00;
    EXPECT_NE(bxLength(wrongStart).error().find("not C4 A5"), std::string::npos);
    EXPECT_FALSE(parseBx(std::span(bytes).first(bytes.size() - 3)));
}

TEST(CombinedApi, ABxPoseWhoseRmsErrorIsNotFiniteIsRefused)
{
    // Found by fuzz_combinedapi: the transform was checked, its RMS error was not.
    TrackingFrame f;
    f.handles.push_back({0x0A, PoseStatus::Valid, {1, 0, 0, 0}, {1, 2, 3}, std::nan(""), 0x01, 5});
    auto parsed = parseBx(encodeBx(f));
    ASSERT_FALSE(parsed);
    EXPECT_NE(parsed.error().find("handle 10: a transform value is not finite"), std::string::npos) << parsed.error();
}

TEST(CombinedApi, DamagedTextRepliesSayWhatIsWrong)
{
    EXPECT_NE(checkedReply("OKAYA897").error().find("CRC is A897, its bytes give A896"), std::string::npos);
    EXPECT_TRUE(checkedReply("OKAYA896\r"));
    EXPECT_FALSE(checkedReply("OK"));
    EXPECT_EQ(errorCode("ERROR0D"), 0x0D);
    EXPECT_FALSE(errorCode("OKAY"));
    const std::string good = "010A+10000+00000+00000+00000+001000-002050-015025+00123000000310000012C\n0000";
    EXPECT_NE(parseTx(good.substr(0, 30)).error().find("ends early"), std::string::npos);
    std::string letters = good;
    letters[6] = 'x';
    EXPECT_NE(parseTx(letters).error().find("not a signed number"), std::string::npos);
    EXPECT_FALSE(parseTx(good + "00"));
    auto phsr = parsePhsr("020A0010B001");
    ASSERT_TRUE(phsr) << phsr.error();
    EXPECT_EQ(phsr.value(), (std::vector<std::pair<int, int>>{{0x0A, 1}, {0x0B, 1}}));
    EXPECT_FALSE(parsePhsr("020A001"));
}
