// SPDX-License-Identifier: BSD-3-Clause
// The OpenIGTLink tracker against real peers: Debian's example TrackerServer (built from
// openigtlink-examples), and a server made here that sends damaged messages.
#include "drivertest.h"
#include "devices/igtl/igtlserver.h"
#include "devices/igtl/igtltracker.h"

#include <igtlTransformMessage.h>

#include <QCoreApplication>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QTcpServer>
#include <QTcpSocket>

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

bool pollUntil(IgtlTracker &t, const std::function<bool()> &done, std::chrono::milliseconds limit,
               const std::function<void()> &alongside = {})
{
    test::Poller poller{t, alongside};
    return poller.runUntil(done, limit);
}

quint16 freePort()
{
    QTcpServer probe;
    probe.listen(QHostAddress::LocalHost, 0);
    return probe.serverPort();
}

std::string transform(const char *device, double x, double y, double z)
{
    igtl::TransformMessage::Pointer m = igtl::TransformMessage::New();
    m->SetDeviceName(device);
    igtl::Matrix4x4 t;
    igtl::IdentityMatrix(t);
    t[0][3] = float(x);
    t[1][3] = float(y);
    t[2][3] = float(z);
    m->SetMatrix(t);
    m->Pack();
    return std::string(static_cast<const char *>(m->GetPackPointer()), std::size_t(m->GetPackSize()));
}

} // namespace

TEST(OpenIgtLink, TakesTransformsFromDebiansTrackerServerAndDialsAgainWhenItHangsUp)
{
    const quint16 port = freePort();
    QProcess server;
    server.setProcessChannelMode(QProcess::ForwardedErrorChannel);
    server.setStandardOutputFile(QProcess::nullDevice());
    server.start(QStringLiteral(COILPILOT_IGTL_TRACKER_SERVER), {QString::number(port), QStringLiteral("40")});
    ASSERT_TRUE(server.waitForStarted());

    IgtlTracker::Settings s;
    s.host = QStringLiteral("127.0.0.1");
    s.port = port;
    s.tools = {{"Tracker", "Tip"}}; // the example's device name
    IgtlTracker tracker(s);
    ASSERT_TRUE(tracker.connect());
    tracker.start();
    ASSERT_TRUE(pollUntil(tracker, [&] { return tracker.latest("Tip").valid(); }, 5000ms))
        << tracker.linkHealth().lastProblem;
    // The example's path: x = 50 cos φ, y = 50 sin φ, z = 50 cos φ.
    const ToolPose tip = tracker.latest("Tip");
    EXPECT_NEAR(tip.positionMm.x(), tip.positionMm.z(), 1e-4);
    EXPECT_NEAR(std::hypot(tip.positionMm.x(), tip.positionMm.y()), 50.0, 1e-3);
    EXPECT_NEAR(tip.orientation.norm(), 1.0, 1e-9);

    const auto before = tracker.messages();
    pollUntil(tracker, [] { return false; }, 1000ms);
    const auto perSecond = tracker.messages() - before;
    EXPECT_GT(perSecond, 25u);
    EXPECT_LT(perSecond, 45u);

    // It sends 100 frames per connection and hangs up; the tracker dials again and the
    // frames come back, the pose Missing in between.
    bool sawMissing = false;
    ASSERT_TRUE(pollUntil(tracker, [&] { return tracker.reconnects() >= 1 && tracker.latest("Tip").valid(); }, 10000ms,
                          [&] { sawMissing = sawMissing || !tracker.latest("Tip").valid(); }))
        << tracker.linkHealth().lastProblem;
    EXPECT_TRUE(sawMissing);
    EXPECT_EQ(tracker.state(), DeviceState::Streaming);
    EXPECT_EQ(tracker.linkHealth().corrupt, 0u);
    server.kill();
    server.waitForFinished();
    ASSERT_TRUE(pollUntil(tracker, [&] { return !tracker.latest("Tip").valid(); }, 2000ms)); // stale, never fresh
}

TEST(OpenIgtLink, DamagedMessagesAreCountedAndAnOutOfStepStreamIsDialledAgain)
{
    QTcpServer server;
    ASSERT_TRUE(server.listen(QHostAddress::LocalHost, 0));
    IgtlTracker::Settings s;
    s.host = QStringLiteral("127.0.0.1");
    s.port = server.serverPort();
    s.tools = {{"TipToTracker", "Tip"}};
    IgtlTracker tracker(s);
    ASSERT_TRUE(tracker.connect());
    tracker.start();
    QTcpSocket *peer = nullptr;
    auto accept = [&] {
        if (!peer && server.waitForNewConnection(0))
            peer = server.nextPendingConnection();
    };
    ASSERT_TRUE(pollUntil(tracker, [&] { return peer != nullptr; }, 3000ms, accept));

    std::string good = transform("TipToTracker", 1, 2, 3);
    std::string bad = transform("TipToTracker", 4, 5, 6);
    bad[58 + 4] ^= 0x20; // a body byte: the CRC-64 no longer matches
    const std::string other = transform("NeedleToTracker", 7, 8, 9); // not ours: skipped
    const std::string stream = good + bad + other;
    peer->write(stream.data(), qint64(stream.size()));
    peer->waitForBytesWritten(1000);
    ASSERT_TRUE(pollUntil(tracker, [&] { return tracker.linkHealth().corrupt >= 1; }, 2000ms));
    EXPECT_EQ(tracker.latest("Tip").positionMm, Eigen::Vector3d(1, 2, 3)); // the damaged one changed nothing
    EXPECT_TRUE(tracker.latest("Tip").valid());

    // A header announcing a gigabyte: the stream is out of step; hang up and dial again.
    std::string garbage = transform("TipToTracker", 0, 0, 0).substr(0, 58);
    for (int i = 42; i < 50; ++i)
        garbage[std::size_t(i)] = char(0x7F);
    peer->write(garbage.data(), qint64(garbage.size()));
    peer->waitForBytesWritten(1000);
    ASSERT_TRUE(pollUntil(tracker, [&] { return tracker.linkHealth().corrupt >= 2; }, 2000ms));
    EXPECT_NE(tracker.linkHealth().lastProblem.find("out of step"), std::string::npos) << tracker.linkHealth().lastProblem;
    QTcpSocket *second = nullptr;
    ASSERT_TRUE(pollUntil(tracker, [&] { return second != nullptr; }, 3000ms, [&] {
        if (server.waitForNewConnection(0))
            second = server.nextPendingConnection();
    }));
    EXPECT_EQ(tracker.state(), DeviceState::Streaming);
}

TEST(OpenIgtLink, ARefusedServerIsDialledWithBackOffAndSaysWhy)
{
    IgtlTracker::Settings s;
    s.host = QStringLiteral("127.0.0.1");
    s.port = freePort(); // nobody listens
    IgtlTracker tracker(s);
    ASSERT_TRUE(tracker.connect());
    tracker.start();
    pollUntil(tracker, [] { return false; }, 800ms);
    EXPECT_NE(tracker.linkHealth().lastProblem.find("refused"), std::string::npos) << tracker.linkHealth().lastProblem;
    EXPECT_FALSE(tracker.latest("Tip").valid());
    EXPECT_EQ(tracker.state(), DeviceState::Streaming); // holding on stale data, not lost

    const auto json = [](const char *text) { return QJsonDocument::fromJson(QByteArray(text)).object(); };
    auto d = IgtlTracker::settingsFrom(json(R"({"driver": "openigtlink"})"), {"Tip", "Plate"});
    ASSERT_TRUE(d);
    EXPECT_EQ(d.value().tools.at("TipToTracker"), "Tip");
    EXPECT_EQ(d.value().tools.at("PlateToTracker"), "Plate");
    EXPECT_NE(IgtlTracker::settingsFrom(json(R"({"port": 99999})"), {}).error().find("devices.tracker.port"),
              std::string::npos);
    EXPECT_NE(IgtlTracker::settingsFrom(json(R"({"tools": {"AVeryLongDeviceNameIndeed": "Tip"}})"), {}).error().find("20 characters"),
              std::string::npos);
}

TEST(OpenIgtLink, StreamsTheRobotToDebiansReceiveClient)
{
    auto server = IgtlServer::listen(0);
    ASSERT_TRUE(server) << server.error();
    QProcess client;
    client.setProcessChannelMode(QProcess::MergedChannels);
    client.start(QStringLiteral(COILPILOT_IGTL_RECEIVE_CLIENT),
                 {QStringLiteral("127.0.0.1"), QString::number(server.value()->port())});
    ASSERT_TRUE(client.waitForStarted());
    RobotBroadcast robot;
    robot.tipToBase = Eigen::Translation3d(1.5, -2.0, 40.25) * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ());
    robot.tipValid = true;
    robot.goalMm = {4, 5, 6};
    robot.haveGoal = true;
    robot.mode = LoopMode::Auto;
    // Two seconds of streaming, the mode changing to E-STOP half-way; then the server goes
    // and the example client, which reads until the server hangs up, leaves.
    const auto start = std::chrono::steady_clock::now();
    bool sawClient = false;
    while (std::chrono::steady_clock::now() - start < 2s) {
        QCoreApplication::processEvents();
        sawClient = sawClient || server.value()->clients() > 0;
        if (std::chrono::steady_clock::now() - start > 1s)
            robot.mode = LoopMode::EStop;
        server.value()->publish(robot, now());
        std::this_thread::sleep_for(2ms);
    }
    const quint16 taken = server.value()->port();
    auto second = IgtlServer::listen(taken); // the port is taken: a second server says so, naming it
    ASSERT_FALSE(second);
    EXPECT_NE(second.error().find("port " + std::to_string(taken)), std::string::npos) << second.error();
    server.value().reset();
    client.waitForFinished(5000);
    ASSERT_EQ(client.state(), QProcess::NotRunning);
    EXPECT_TRUE(sawClient);
    const QString out = QString::fromLocal8Bit(client.readAll());
    EXPECT_GE(out.count(QStringLiteral("Receiving TRANSFORM data type.")), 50) << out.left(400).toStdString();
    EXPECT_TRUE(out.contains(QStringLiteral("Receiving STATUS data type.")));
    EXPECT_TRUE(out.contains(QStringLiteral(" Status    : AUTO")));
    EXPECT_TRUE(out.contains(QStringLiteral(" Status    : E-STOP")));
    EXPECT_TRUE(out.contains(QStringLiteral(" Code      : 3"))); // panic, in E-STOP
    EXPECT_TRUE(out.contains(QStringLiteral("40.25"))) << out.left(600).toStdString(); // the tip's z, in the matrix
    EXPECT_FALSE(out.contains(QStringLiteral("CRC"))); // nothing the client had to refuse
}
