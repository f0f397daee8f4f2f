// SPDX-License-Identifier: BSD-3-Clause
// The torque handle over Bluetooth LE: what is done with each notification's bytes, and
// the refusal on a computer without an adapter. The GATT connection itself needs a
// Bluetooth controller, which this test machine does not have (no /dev/vhci either).
#include "devices/handle/bletorquehandle.h"
#include "devices/handle/handlepayload.h"

#include <QBluetoothLocalDevice>
#include <QJsonDocument>
#include <QJsonObject>

#include <gtest/gtest.h>

using namespace coil;
using namespace coil::devices;

namespace {

QByteArray notification(std::initializer_list<std::uint16_t> sequences)
{
    QByteArray out;
    for (std::uint16_t s : sequences) {
        handle::Payload p;
        p.sequence = s;
        p.raw = std::uint16_t(600 + s);
        p.torqueNmm = 0.5f * float(s);
        p.battery = 70;
        const auto bytes = handle::encode(p);
        out.append(reinterpret_cast<const char *>(bytes.data()), qsizetype(bytes.size()));
    }
    return out;
}

} // namespace

TEST(BleHandle, NotificationsOfOneOrTwoSamplesAreDecodedAndGapsCounted)
{
    BleTorqueHandle handle({QStringLiteral("C4:4F:33:12:34:56")});
    handle.receive(notification({1}), Timestamp(1000));
    handle.receive(notification({2, 3}), Timestamp(2000)); // two samples packed in one
    handle.receive(notification({6}), Timestamp(3000));    // 4 and 5 never came
    handle.receive(notification({6}), Timestamp(3500));    // a repeat: dropped
    handle.receive(QByteArray(20, '\x01'), Timestamp(4000)); // not a sample's size
    const auto samples = handle.takeSamples();
    ASSERT_EQ(samples.size(), 4u);
    EXPECT_EQ(samples[1].sequence, 2u);
    EXPECT_EQ(samples[2].hallCounts, 603);
    EXPECT_DOUBLE_EQ(samples[3].torqueNmm, 3.0);
    EXPECT_EQ(samples[3].time, Timestamp(3000));
    EXPECT_EQ(handle.lostSamples(), 2u);
    EXPECT_EQ(handle.linkHealth().corrupt, 1u);
    EXPECT_NE(handle.linkHealth().lastProblem.find("20 bytes"), std::string::npos) << handle.linkHealth().lastProblem;
    EXPECT_EQ(handle.batteryPercent(), 70.0);
    EXPECT_TRUE(handle.takeSamples().empty());
}

TEST(BleHandle, WithoutAnAdapterConnectSaysSoAndNamesTheFallback)
{
    if (!QBluetoothLocalDevice::allDevices().isEmpty())
        GTEST_SKIP() << "this computer has a Bluetooth adapter";
    BleTorqueHandle handle({QStringLiteral("C4:4F:33:12:34:56")});
    const Status s = handle.connect();
    ASSERT_FALSE(s);
    EXPECT_NE(s.error().find("no Bluetooth adapter"), std::string::npos) << s.error();
    EXPECT_NE(s.error().find("\"serial\""), std::string::npos) << s.error();
    EXPECT_EQ(handle.state(), DeviceState::Disconnected);
}

TEST(BleHandle, SettingsNameTheField)
{
    const auto json = [](const char *text) { return QJsonDocument::fromJson(QByteArray(text)).object(); };
    EXPECT_NE(BleTorqueHandle::settingsFrom(json(R"({"driver": "ble"})")).error().find("devices.torque.address"),
              std::string::npos);
    EXPECT_NE(BleTorqueHandle::settingsFrom(json(R"({"address": "not-an-address"})")).error().find("address"),
              std::string::npos);
    EXPECT_NE(BleTorqueHandle::settingsFrom(json(R"({"address": "C4:4F:33:12:34:56", "mtu": 23})")).error().find("mtu"),
              std::string::npos);
    EXPECT_TRUE(BleTorqueHandle::settingsFrom(json(R"({"address": "C4:4F:33:12:34:56", "silenceMs": 800})")));
}
