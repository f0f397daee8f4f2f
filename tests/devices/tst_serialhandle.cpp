// SPDX-License-Identifier: BSD-3-Clause
// The torque handle's payload, and its serial fallback against the handle's emulator over
// a pseudo-terminal: samples, lost samples, corrupt frames, silence, a port that goes.
#include "drivertest.h"
#include "emulators/handlefirmware.h"

#include "devices/handle/handlepayload.h"
#include "devices/handle/serialtorquehandle.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <thread>

using namespace coil;
using namespace coil::devices;
using namespace std::chrono_literals;

namespace {

using test::kStall;
using test::now;

/// The poller, and the samples it takes from the handle after every poll.
struct Collecting {
    explicit Collecting(SerialTorqueHandle &handle)
        : poller{handle, [this, &handle] {
              for (const auto &s : handle.takeSamples())
                  samples.push_back(s);
          }}
    {
    }
    std::vector<TorqueSample> samples;
    test::Poller poller;
};

} // namespace

TEST(HandlePayload, TheLayoutIsThePages)
{
    // uint32 ms, uint16 seq, uint16 raw, float32 torque, uint8 battery, uint8 flags, LE.
    const std::uint8_t bytes[14] = {0x10, 0x27, 0, 0, 0x05, 0x00, 0x00, 0x02, 0x00, 0x00, 0xC0, 0x3F, 64, 0x01};
    auto p = handle::decode(bytes);
    ASSERT_TRUE(p) << p.error();
    EXPECT_EQ(p.value()[0].ms, 10000u);
    EXPECT_EQ(p.value()[0].sequence, 5);
    EXPECT_EQ(p.value()[0].raw, 512);
    EXPECT_EQ(p.value()[0].torqueNmm, 1.5f);
    EXPECT_EQ(p.value()[0].battery, 64);
    EXPECT_EQ(handle::encode(p.value()[0]), std::vector<std::uint8_t>(bytes, bytes + 14));
    EXPECT_FALSE(handle::decode(std::span(bytes).first(13)));
}

TEST(HandlePayload, GapsAreLostSamplesAndRepeatsAreNot)
{
    handle::LossCounter loss;
    for (std::uint16_t s : {std::uint16_t(65533), std::uint16_t(65534), std::uint16_t(1), std::uint16_t(2)})
        EXPECT_TRUE(loss.accept(s));
    EXPECT_EQ(loss.lost(), 2u); // 65535 and 0, across the wrap
    EXPECT_FALSE(loss.accept(2));
    EXPECT_EQ(loss.repeats(), 1u);
    EXPECT_TRUE(loss.accept(0)); // backwards: the handle restarted
    EXPECT_EQ(loss.restarts(), 1u);
    EXPECT_EQ(loss.lost(), 2u);
}

TEST(HandlePayload, TheDeframerResynchronisesAndRefusesBadCrcs)
{
    handle::Payload p;
    p.sequence = 7;
    p.torqueNmm = 2.0f;
    auto good = handle::frame(p);
    auto bad = good;
    bad[5] ^= 0x01;
    std::vector<std::uint8_t> stream = {0x00, 0xA5, 0x13, 0xA5}; // noise, a false start
    stream.insert(stream.end(), bad.begin(), bad.end());
    stream.insert(stream.end(), good.begin(), good.end());
    handle::Deframer d;
    std::vector<handle::Payload> got;
    for (std::uint8_t b : stream) // byte by byte, as a slow link delivers them
        for (const auto &s : d.push(std::span(&b, 1)))
            got.push_back(s);
    ASSERT_EQ(got.size(), 1u);
    EXPECT_EQ(got[0].sequence, 7);
    EXPECT_GE(d.corruptFrames(), 1u);
    EXPECT_GE(d.droppedBytes(), 2u);
}

TEST(SerialHandle, SamplesArriveAndLostOnesAreCounted)
{
    test::HandleFirmware firmware;
    SerialTorqueHandle::Settings s;
    s.port = QString::fromStdString(firmware.portName());
    SerialTorqueHandle handle(s);
    ASSERT_TRUE(handle.connect());
    handle.start();
    Collecting collecting(handle);
    auto &poller = collecting.poller;
    auto &samples = collecting.samples;
    poller.run(500ms);
    EXPECT_GT(samples.size(), 35u);
    EXPECT_EQ(handle.batteryPercent(), 87.0);
    ASSERT_FALSE(samples.empty());
    const TorqueSample &last = samples.back();
    EXPECT_NEAR(last.torqueNmm, 0.001 * (last.sequence % 3000), 1e-6);
    EXPECT_EQ(last.hallCounts, int(512 + 15 * float(0.001 * (last.sequence % 3000))));

    firmware.drop(7);
    firmware.corrupt(3);
    poller.run(400ms);
    EXPECT_EQ(handle.lostSamples(), 7u + 3u); // the corrupt frames' samples never arrived either
    EXPECT_EQ(handle.corruptFrames(), 3u);
    firmware.inject(std::string("\xA5\x5A garbage that is not a frame", 30));
    poller.run(200ms);
    EXPECT_GE(handle.corruptFrames() * 16 + handle.droppedBytes(), 28u);
    EXPECT_EQ(handle.state(), DeviceState::Streaming);
    EXPECT_LT(poller.longestPoll, kStall);
    for (std::size_t i = 1; i < samples.size(); ++i)
        EXPECT_NE(samples[i].sequence, samples[i - 1].sequence);
}

TEST(SerialHandle, SilenceAndAVanishedPortAreFaults)
{
    {
        test::HandleFirmware firmware;
        SerialTorqueHandle handle({QString::fromStdString(firmware.portName())});
        ASSERT_TRUE(handle.connect());
        handle.start();
        Collecting collecting(handle);
    auto &poller = collecting.poller;
        poller.run(100ms);
        firmware.setSilent(true);
        poller.runUntil([&] { return handle.state() == DeviceState::Fault; }, 2000ms);
        ASSERT_EQ(handle.state(), DeviceState::Fault);
        EXPECT_NE(handle.faultReason().find("sent nothing for 500 ms"), std::string::npos) << handle.faultReason();
    }
    {
        test::HandleFirmware firmware;
        SerialTorqueHandle handle({QString::fromStdString(firmware.portName())});
        ASSERT_TRUE(handle.connect());
        handle.start();
        Collecting collecting(handle);
    auto &poller = collecting.poller;
        poller.run(100ms);
        firmware.unplug();
        poller.runUntil([&] { return handle.state() == DeviceState::Fault; }, 2000ms);
        ASSERT_EQ(handle.state(), DeviceState::Fault);
        EXPECT_LT(poller.longestPoll, kStall);
    }
    EXPECT_NE(SerialTorqueHandle::settingsFrom({}).error().find("devices.torque.port"), std::string::npos);
}
