// SPDX-License-Identifier: BSD-3-Clause
// The NDI Aurora driver against the tracker's emulator over a pseudo-terminal: the real
// QSerialPort, the Combined API with its CRCs, real time.
#include "drivertest.h"
#include "emulators/aurorafirmware.h"

#include "devices/ndi/auroratracker.h"
#include "devices/ndi/combinedapi.h"

#include <QJsonDocument>
#include <QJsonObject>

#include <gtest/gtest.h>

#include <functional>
#include <thread>

using namespace coil;
using namespace coil::devices;
using namespace std::chrono_literals;

namespace {

using test::kStall;
using test::now;
using test::Poller;

AuroraTracker::Settings settingsFor(const test::AuroraFirmware &firmware, bool binary = true)
{
    AuroraTracker::Settings s;
    s.port = QString::fromStdString(firmware.portName());
    s.resetByNul = true;
    s.binary = binary;
    return s;
}

/// Connects and waits for tracking; fails the test with the phase it stopped in.
void bringUp(AuroraTracker &tracker, Poller &poller)
{
    ASSERT_TRUE(tracker.connect());
    tracker.start();
    poller.runUntil([&] { return tracker.tracking() && tracker.latest("Tip").valid(); }, 3000ms);
    ASSERT_TRUE(tracker.tracking()) << "stopped in " << tracker.stats().phase << ": " << tracker.faultReason();
}

} // namespace

TEST(Aurora, BringsTheTrackerUpAndStreamsPosesAtItsRate)
{
    for (const bool binary : {true, false}) {
        test::AuroraFirmware firmware;
        AuroraTracker tracker(settingsFor(firmware, binary));
        Poller poller{tracker};
        bringUp(tracker, poller);
        // The bring-up the protocol page gives, in order, at the working rate.
        const auto commands = firmware.commands();
        const std::vector<std::string> expected = {"INIT:", "COMM:50000", "PHSR:01", "PHSR:02", "PINIT:0A",
                                                   "PINIT:0B", "PHSR:02", "PHSR:03", "PENA:0AD", "PENA:0BD",
                                                   "PHSR:03", "TSTART:"};
        ASSERT_GE(commands.size(), expected.size());
        EXPECT_EQ(std::vector<std::string>(commands.begin(), commands.begin() + long(expected.size())), expected);
        EXPECT_EQ(commands.back(), binary ? "BX:0001" : "TX:0001");

        const auto framesBefore = tracker.stats().frames;
        poller.run(1000ms);
        const double rate = double(tracker.stats().frames - framesBefore);
        EXPECT_GT(rate, 30.0);
        EXPECT_LT(rate, 50.0);
        const ToolPose tip = tracker.latest("Tip");
        ASSERT_TRUE(tip.valid());
        const auto truth = test::AuroraFirmware::tipAt(tip.frame);
        EXPECT_NEAR(tip.positionMm.x(), truth[0], binary ? 1e-4 : 0.006);
        EXPECT_NEAR(tip.positionMm.y(), truth[1], binary ? 1e-4 : 0.006);
        EXPECT_NEAR(tip.positionMm.z(), -150.0, 1e-4);
        EXPECT_TRUE(tracker.latest("Plate").valid());
        EXPECT_EQ(tracker.stats().crcErrors, 0u);
        EXPECT_EQ(tracker.stats().badReplies, 0u);
        EXPECT_LT(poller.longestPoll, kStall);
        EXPECT_EQ(firmware.badCrcCommands(), 0);
    }
}

TEST(Aurora, MissingOutOfVolumeAndStalePosesAreNeverValid)
{
    test::AuroraFirmware firmware;
    AuroraTracker tracker(settingsFor(firmware));
    Poller poller{tracker};
    bringUp(tracker, poller);
    firmware.setMissing(0x0A, true);
    poller.runUntil([&] { return tracker.latest("Tip").status == PoseStatus::Missing; }, 500ms);
    EXPECT_EQ(tracker.latest("Tip").status, PoseStatus::Missing);
    EXPECT_TRUE(tracker.latest("Plate").valid());
    firmware.setMissing(0x0A, false);
    firmware.setOutOfVolume(0x0A, true);
    poller.runUntil([&] { return tracker.latest("Tip").status == PoseStatus::OutOfVolume; }, 500ms);
    EXPECT_EQ(tracker.latest("Tip").status, PoseStatus::OutOfVolume);
    firmware.setOutOfVolume(0x0A, false);
    poller.runUntil([&] { return tracker.latest("Tip").valid(); }, 500ms);
    ASSERT_TRUE(tracker.latest("Tip").valid());

    // The frame counter stops: the same frame keeps coming, and soon counts as missing.
    firmware.setFrozen(true);
    poller.runUntil([&] { return !tracker.latest("Tip").valid(); }, 1000ms);
    EXPECT_EQ(tracker.latest("Tip").status, PoseStatus::Missing);
    EXPECT_GT(tracker.stats().frames, 0u);
    firmware.setFrozen(false);
    poller.runUntil([&] { return tracker.latest("Tip").valid(); }, 500ms);
    EXPECT_TRUE(tracker.latest("Tip").valid());
    EXPECT_EQ(tracker.latest("Nobody").status, PoseStatus::Missing);
}

TEST(Aurora, WrongCrcsAndGarbageAreCountedAndTrackingGoesOn)
{
    for (const bool binary : {true, false}) {
        test::AuroraFirmware firmware;
        AuroraTracker tracker(settingsFor(firmware, binary));
        Poller poller{tracker};
        bringUp(tracker, poller);
        firmware.corruptReplies(5);
        poller.run(400ms);
        EXPECT_EQ(tracker.stats().crcErrors, 5u) << tracker.stats().lastProblem;
        const auto frames = tracker.stats().frames;
        firmware.inject(std::string("\x01\x02\xff\xfe", 4));           // noise
        firmware.inject("OKAY\r");                                       // no CRC at all
        firmware.inject(std::string("\xC4\xA5\x10\x00\x00\x00", 6));   // a BX header with a wrong CRC
        poller.run(400ms);
        EXPECT_GE(tracker.stats().badReplies + tracker.stats().crcErrors, 5u + 3u);
        EXPECT_GT(tracker.stats().frames, frames + 8);
        EXPECT_TRUE(tracker.latest("Tip").valid());
        EXPECT_EQ(tracker.state(), DeviceState::Streaming);
        EXPECT_LT(poller.longestPoll, kStall);
    }
}

TEST(Aurora, ASilentTrackerIsAFaultAndAnUnpluggedOneToo)
{
    {
        test::AuroraFirmware firmware;
        AuroraTracker tracker(settingsFor(firmware));
        Poller poller{tracker};
        bringUp(tracker, poller);
        firmware.setSilent(true);
        poller.runUntil([&] { return tracker.state() == DeviceState::Fault; }, 2000ms);
        ASSERT_EQ(tracker.state(), DeviceState::Fault);
        EXPECT_NE(tracker.faultReason().find("no frame for"), std::string::npos) << tracker.faultReason();
        EXPECT_FALSE(tracker.latest("Tip").valid());
        EXPECT_GT(tracker.stats().timeouts, 0u);
        // The reset reconnects: a new bring-up from the tracker's reset.
        firmware.setSilent(false);
        tracker.disconnect();
        bringUp(tracker, poller);
    }
    {
        test::AuroraFirmware firmware;
        AuroraTracker tracker(settingsFor(firmware));
        Poller poller{tracker};
        bringUp(tracker, poller);
        firmware.unplug();
        poller.runUntil([&] { return tracker.state() == DeviceState::Fault; }, 2000ms);
        ASSERT_EQ(tracker.state(), DeviceState::Fault);
        EXPECT_FALSE(tracker.latest("Tip").valid());
        EXPECT_LT(poller.longestPoll, kStall);
    }
}

TEST(Aurora, ATrackerThatNeverAnswersTheResetFailsTheBringUpByName)
{
    test::AuroraFirmware firmware;
    firmware.setDeaf(true);
    auto settings = settingsFor(firmware);
    settings.resetMs = 300; // the real one waits 7 s
    AuroraTracker tracker(settings);
    Poller poller{tracker};
    ASSERT_TRUE(tracker.connect()); // the port opens; the tracker's reply is awaited in polls
    poller.runUntil([&] { return tracker.state() == DeviceState::Fault; }, 2000ms);
    ASSERT_EQ(tracker.state(), DeviceState::Fault);
    EXPECT_NE(tracker.faultReason().find("no reply to the reset within 300 ms"), std::string::npos)
        << tracker.faultReason();
    EXPECT_LT(poller.longestPoll, kStall);
}

TEST(Aurora, SettingsNameTheField)
{
    const auto json = [](const char *text) { return QJsonDocument::fromJson(QByteArray(text)).object(); };
    EXPECT_NE(AuroraTracker::settingsFrom(json(R"({"driver": "aurora"})"), {}).error().find("devices.tracker.port"),
              std::string::npos);
    EXPECT_NE(AuroraTracker::settingsFrom(json(R"({"port": "/dev/ttyUSB0", "baud": 12345})"), {}).error().find("baud"),
              std::string::npos);
    EXPECT_NE(AuroraTracker::settingsFrom(json(R"({"port": "/dev/ttyUSB0", "mode": "fast"})"), {}).error().find("mode"),
              std::string::npos);
    EXPECT_NE(AuroraTracker::settingsFrom(json(R"({"port": "/dev/ttyUSB0", "colour": 1})"), {}).error().find("colour"),
              std::string::npos);
    auto s = AuroraTracker::settingsFrom(json(R"({"port": "/dev/ttyUSB0", "mode": "tx", "tools": ["Probe", "Ref"]})"),
                                         {"Tip", "Plate"});
    ASSERT_TRUE(s) << s.error();
    EXPECT_FALSE(s.value().binary);
    EXPECT_EQ(s.value().tools, (std::vector<std::string>{"Probe", "Ref"}));
    EXPECT_EQ(ndi::crc16("RESET"), 0xBE6F); // the reset reply the page gives
}
