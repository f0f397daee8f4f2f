// SPDX-License-Identifier: BSD-3-Clause
// The OpenIGTLink tracker against real peers: Debian's example TrackerServer (built from
// openigtlink-examples), and a server made here that sends damaged messages.
#include "drivertest.h"
#include "devices/igtl/igtlframe.h"
#include "devices/igtl/igtlserver.h"
#include "devices/igtl/igtltracker.h"

#include <igtlCapabilityMessage.h>
#include <igtlMessageHeader.h>
#include <igtlPointMessage.h>
#include <igtlPolyDataMessage.h>
#include <igtlStatusMessage.h>
#include <igtlTransformMessage.h>
#include <igtl_header.h>
#include <igtl_util.h>

#include <QCoreApplication>
#include <QJsonDocument>
#include <QJsonObject>
#include <QNetworkInterface>
#include <QProcess>
#include <QTcpServer>
#include <QTcpSocket>

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <iostream>
#include <map>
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

void putBigEndian(std::string &out, std::uint64_t v, int bytes)
{
    for (int i = bytes - 1; i >= 0; --i)
        out.push_back(char((v >> (8 * i)) & 0xFF));
}

void putFloat(std::string &out, float f)
{
    std::uint32_t bits;
    std::memcpy(&bits, &f, sizeof bits);
    putBigEndian(out, bits, 4);
}

/// A message made by hand: the 58-byte header, then `body`, its CRC-64 by the library.
std::string message(std::uint16_t version, const char *type, const char *device, const std::string &body)
{
    std::string out;
    putBigEndian(out, version, 2);
    std::string name(12, '\0');
    std::memcpy(name.data(), type, std::min<std::size_t>(std::strlen(type), 12));
    out += name;
    std::string dev(20, '\0');
    std::memcpy(dev.data(), device, std::min<std::size_t>(std::strlen(device), 20));
    out += dev;
    putBigEndian(out, 0, 8); // time stamp: unused
    putBigEndian(out, body.size(), 8);
    putBigEndian(out, crc64(reinterpret_cast<unsigned char *>(const_cast<char *>(body.data())), body.size(), 0), 8);
    return out + body;
}

/// A TRANSFORM's content: the 3×3 column by column, then the translation.
std::string transformContent(const Eigen::Matrix3d &r, const Eigen::Vector3d &t)
{
    std::string out;
    for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 3; ++i)
            putFloat(out, float(r(i, j)));
    for (int i = 0; i < 3; ++i)
        putFloat(out, float(t(i)));
    return out;
}

/// An OpenIGTLink 3 body: extended header (size 12, metadata header size, metadata size,
/// message id), the content, then the metadata header (count; key size, encoding, value
/// size per entry) and the keys and values.
std::string version2Body(const std::string &content, const std::vector<std::pair<std::string, std::string>> &meta,
                         std::uint32_t id = 7)
{
    std::string header, data;
    putBigEndian(header, meta.size(), 2);
    for (const auto &[key, value] : meta) {
        putBigEndian(header, key.size(), 2);
        putBigEndian(header, 3, 2); // US-ASCII
        putBigEndian(header, value.size(), 4);
        data += key + value;
    }
    std::string out;
    putBigEndian(out, 12, 2);
    putBigEndian(out, header.size(), 2);
    putBigEndian(out, data.size(), 4);
    putBigEndian(out, id, 4);
    return out + content + header + data;
}

/// A tracker dialling a QTcpServer made here, the test playing the other side.
struct HandMadePeer {
    QTcpServer server;
    std::unique_ptr<IgtlTracker> tracker;
    QTcpSocket *peer = nullptr;
    int accepted = 0;

    explicit HandMadePeer(std::map<std::string, std::string> tools = {{"TipToTracker", "Tip"}})
    {
        server.listen(QHostAddress::LocalHost, 0);
        IgtlTracker::Settings s;
        s.host = QStringLiteral("127.0.0.1");
        s.port = server.serverPort();
        s.tools = std::move(tools);
        tracker = std::make_unique<IgtlTracker>(s);
    }
    void accept()
    {
        if (server.waitForNewConnection(0)) {
            peer = server.nextPendingConnection();
            ++accepted;
        }
    }
    bool start()
    {
        if (!tracker->connect())
            return false;
        tracker->start();
        return ::pollUntil(*tracker, [&] { return peer != nullptr; }, 3000ms, [&] { accept(); });
    }
    void send(const std::string &bytes)
    {
        peer->write(bytes.data(), qint64(bytes.size()));
        peer->waitForBytesWritten(1000);
    }
    bool pollUntil(const std::function<bool()> &done, std::chrono::milliseconds limit)
    {
        return ::pollUntil(*tracker, done, limit, [&] { accept(); });
    }
};

/// An IPv4 address of this machine that is not loopback, if it has one.
QHostAddress outwardAddress()
{
    for (const QHostAddress &a : QNetworkInterface::allAddresses())
        if (a.protocol() == QAbstractSocket::IPv4Protocol && !a.isLoopback())
            return a;
    return {};
}

bool reachable(const QHostAddress &address, quint16 port)
{
    QTcpSocket s;
    s.connectToHost(address, port);
    return s.waitForConnected(1000);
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
    // Hanging up is losing the link, as when the server closes it.
    EXPECT_EQ(tracker.linkHealth().lost, 1u);
    EXPECT_EQ(tracker.linkHealth().disconnects, 1u);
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
    robot.targetsMm = {{10, 0, 40}, {0, 10, 41.5}};
    robot.backboneMm = {{0, 0, 0}, {0, 0, 20}, {1.5, -2.0, 40.25}};
    server.value()->setPath({{10, 0, 40}, {0, 10, 40}, {-10, 0, 40}});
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
    EXPECT_TRUE(out.contains(QStringLiteral("Receiving POINT data type."))) << out.left(600).toStdString(); // the targets
    EXPECT_TRUE(out.contains(QStringLiteral("Target 2"))) << out.left(600).toStdString();
    EXPECT_TRUE(out.contains(QStringLiteral("Receiving : POLYDATA"))); // the path and backbone: skipped whole, in step
    EXPECT_FALSE(out.contains(QStringLiteral("CRC"))); // nothing the client had to refuse
}

TEST(OpenIgtLink, TheServerListensOnLoopbackUnlessOpenedUp)
{
    auto closed = IgtlServer::listen(0);
    ASSERT_TRUE(closed) << closed.error();
    EXPECT_EQ(closed.value()->address(), QHostAddress(QHostAddress::LocalHost));
    EXPECT_TRUE(reachable(QHostAddress(QHostAddress::LocalHost), closed.value()->port()));
    auto open = IgtlServer::listen(0, QHostAddress(QHostAddress::AnyIPv4)); // --igtl-bind 0.0.0.0
    ASSERT_TRUE(open) << open.error();
    EXPECT_EQ(open.value()->address(), QHostAddress(QHostAddress::AnyIPv4));
    const QHostAddress outward = outwardAddress();
    if (outward.isNull()) {
        GTEST_SKIP() << "no network interface but loopback: the outward connection is not tried";
    }
    EXPECT_FALSE(reachable(outward, closed.value()->port())) << outward.toString().toStdString();
    EXPECT_TRUE(reachable(outward, open.value()->port())) << outward.toString().toStdString();
}

TEST(OpenIgtLink, EveryMessageIsStampedWithTheWallClockOfItsSample)
{
    auto server = IgtlServer::listen(0);
    ASSERT_TRUE(server) << server.error();
    QTcpSocket client;
    client.connectToHost(QHostAddress(QHostAddress::LocalHost), server.value()->port());
    ASSERT_TRUE(client.waitForConnected(2000));
    RobotBroadcast robot;
    robot.tipValid = true;
    robot.haveGoal = true;
    robot.goalMm = {1, 2, 3};
    robot.tipAge = 250ms; // the tip's reading was this old when the loop sampled it
    QByteArray bytes;
    const auto start = std::chrono::steady_clock::now();
    while (std::chrono::steady_clock::now() - start < 600ms) {
        QCoreApplication::processEvents();
        robot.mode = std::chrono::steady_clock::now() - start > 300ms ? LoopMode::Auto : LoopMode::Idle;
        server.value()->publish(robot, now());
        client.waitForReadyRead(2);
        bytes += client.readAll();
    }
    const double wallNow = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
    // As a client unpacks them: the library's header, one message after the other.
    std::map<std::string, std::vector<double>> stamps;
    std::size_t at = 0;
    while (bytes.size() - qsizetype(at) >= IGTL_HEADER_SIZE) {
        igtl::MessageHeader::Pointer header = igtl::MessageHeader::New();
        header->InitPack();
        std::memcpy(header->GetPackPointer(), bytes.constData() + at, IGTL_HEADER_SIZE);
        ASSERT_NE(header->Unpack(), 0);
        igtl::TimeStamp::Pointer ts = igtl::TimeStamp::New();
        header->GetTimeStamp(ts);
        stamps[header->GetDeviceName()].push_back(ts->GetTimeStamp());
        at += IGTL_HEADER_SIZE + std::size_t(header->GetBodySizeToRead());
    }
    ASSERT_GE(stamps["TipToBase"].size(), 10u);
    ASSERT_GE(stamps["GoalToBase"].size(), 10u);
    ASSERT_GE(stamps["CoilPilot"].size(), 2u); // the first, and the mode's change
    for (const auto &[device, times] : stamps) {
        for (std::size_t i = 0; i < times.size(); ++i) {
            EXPECT_LT(std::abs(times[i] - wallNow), 1.0) << device << " " << std::fixed << times[i];
            if (i > 0) {
                EXPECT_GT(times[i], times[i - 1]) << device << " message " << i;
            }
        }
    }
    // The tip is stamped with its reading's time, the goal with the sample's.
    EXPECT_NEAR(stamps["GoalToBase"].back() - stamps["TipToBase"].back(), 0.25, 0.02);
}

TEST(OpenIgtLink, FramesArePureFunctionsOfTheirBytes)
{
    // Version 1 as the library packs it, cut anywhere: Incomplete, until whole.
    const std::string v1 = transform("TipToTracker", 1, 2, 3);
    for (std::size_t n = 0; n < v1.size(); ++n)
        EXPECT_EQ(parseIgtlFrame(std::string_view(v1).substr(0, n)).outcome, IgtlFrame::Outcome::Incomplete) << n;
    const IgtlFrame whole = parseIgtlFrame(v1 + "next");
    ASSERT_EQ(whole.outcome, IgtlFrame::Outcome::Message) << whole.error;
    EXPECT_EQ(whole.size, v1.size());
    EXPECT_EQ(whole.device, "TipToTracker");
    ASSERT_EQ(whole.tools.size(), 1u);
    EXPECT_EQ(whole.tools[0].name, "TipToTracker");
    EXPECT_EQ(whole.tools[0].pose.positionMm, Eigen::Vector3d(1, 2, 3));

    // Version 2: extended header, content, metadata header, metadata.
    const Eigen::Matrix3d r = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    const std::string v2 = message(2, "TRANSFORM", "TipToTracker",
                                   version2Body(transformContent(r, Eigen::Vector3d(4, 5, 6)), {{"Status", "OK"}, {"Units", "mm"}}, 42));
    const IgtlFrame three = parseIgtlFrame(v2);
    ASSERT_EQ(three.outcome, IgtlFrame::Outcome::Message) << three.error;
    EXPECT_EQ(three.version, 2);
    EXPECT_EQ(three.messageId, 42u);
    ASSERT_EQ(three.metadata.size(), 2u);
    EXPECT_EQ(three.metadata[1], std::make_pair(std::string("Units"), std::string("mm")));
    ASSERT_EQ(three.tools.size(), 1u);
    EXPECT_TRUE(three.tools[0].seen);
    EXPECT_TRUE(three.tools[0].pose.positionMm.isApprox(Eigen::Vector3d(4, 5, 6)));
    EXPECT_TRUE(three.tools[0].pose.orientation.toRotationMatrix().isApprox(r, 1e-6));
    EXPECT_EQ(parseIgtlFrame(message(2, "TRANSFORM", "T", version2Body(transformContent(r, Eigen::Vector3d::Zero()), {}))).outcome,
              IgtlFrame::Outcome::Message);

    // A shear or a scale whose determinant is 1 is not a rotation.
    Eigen::Matrix3d shear = Eigen::Matrix3d::Identity();
    shear(0, 1) = 0.2;
    const Eigen::Matrix3d scale = Eigen::Vector3d(2.0, 0.5, 1.0).asDiagonal();
    for (const Eigen::Matrix3d &m : {shear, scale}) {
        ASSERT_NEAR(m.determinant(), 1.0, 1e-12);
        const IgtlFrame f = parseIgtlFrame(message(1, "TRANSFORM", "TipToTracker", transformContent(m, Eigen::Vector3d::Zero())));
        EXPECT_EQ(f.outcome, IgtlFrame::Outcome::Refused);
        EXPECT_NE(f.error.find("not a rotation"), std::string::npos) << f.error;
    }

    // Version-2 sizes that do not add up are refused, the stream kept (the body size holds).
    std::string tooBig = version2Body(transformContent(r, Eigen::Vector3d::Zero()), {{"k", "v"}});
    tooBig[7] = char(0x7F); // metadata size
    EXPECT_EQ(parseIgtlFrame(message(2, "TRANSFORM", "TipToTracker", tooBig)).outcome, IgtlFrame::Outcome::Refused);
    std::string badCount = version2Body(transformContent(r, Eigen::Vector3d::Zero()), {{"k", "v"}});
    badCount[12 + 48 + 1] = 3; // three entries announced, one there
    const IgtlFrame counted = parseIgtlFrame(message(2, "TRANSFORM", "TipToTracker", badCount));
    EXPECT_EQ(counted.outcome, IgtlFrame::Outcome::Refused);
    EXPECT_NE(counted.error.find("metadata header"), std::string::npos) << counted.error;
    EXPECT_EQ(parseIgtlFrame(message(2, "TRANSFORM", "TipToTracker", "short")).outcome, IgtlFrame::Outcome::Refused);

    // Garbage: an unknown version, no type name, an absurd size.
    EXPECT_EQ(parseIgtlFrame(message(3, "TRANSFORM", "TipToTracker", transformContent(r, Eigen::Vector3d::Zero()))).outcome,
              IgtlFrame::Outcome::OutOfStep);
    EXPECT_EQ(parseIgtlFrame(std::string(58, '\0')).outcome, IgtlFrame::Outcome::OutOfStep);
    EXPECT_EQ(parseIgtlFrame("GET / HTTP/1.1\r\nHost: localhost:18944\r\nUser-Agent: curl/7.88\r\n\r\n").outcome,
              IgtlFrame::Outcome::OutOfStep);
}

TEST(OpenIgtLink, TakesHeaderVersion2FromAnOpenIgtLink3Peer)
{
    HandMadePeer p;
    ASSERT_TRUE(p.start());
    const Eigen::Matrix3d r = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    std::string inconsistent = version2Body(transformContent(r, Eigen::Vector3d(9, 9, 9)), {{"Status", "OK"}});
    inconsistent[2] = char(0x40); // a metadata header larger than the body
    p.send(message(2, "TRANSFORM", "TipToTracker", inconsistent)
           + message(2, "TRANSFORM", "TipToTracker",
                     version2Body(transformContent(r, Eigen::Vector3d(10, 20, 30)), {{"Status", "OK"}, {"Units", "mm"}})));
    ASSERT_TRUE(p.pollUntil([&] { return p.tracker->latest("Tip").valid(); }, 2000ms)) << p.tracker->linkHealth().lastProblem;
    const ToolPose tip = p.tracker->latest("Tip");
    EXPECT_TRUE(tip.positionMm.isApprox(Eigen::Vector3d(10, 20, 30)));
    EXPECT_TRUE(tip.orientation.toRotationMatrix().isApprox(r, 1e-6));
    EXPECT_EQ(p.tracker->linkHealth().corrupt, 1u); // the inconsistent one, refused and counted
    EXPECT_NE(p.tracker->linkHealth().lastProblem.find("exceed the body"), std::string::npos)
        << p.tracker->linkHealth().lastProblem;
    EXPECT_EQ(p.accepted, 1); // the stream kept its place: no need to dial again
}

TEST(OpenIgtLink, GarbageIsCountedCorruptAndTheStreamHungUp)
{
    const std::vector<std::string> garbage = {
        std::string(58, '\0'), // no version, no type: what a half-open link may read
        message(3, "TRANSFORM", "TipToTracker", transformContent(Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero())),
        "GET / HTTP/1.1\r\nHost: localhost:18944\r\nUser-Agent: curl/7.88\r\n\r\n"};
    for (const std::string &bytes : garbage) {
        HandMadePeer p;
        ASSERT_TRUE(p.start());
        p.send(transform("TipToTracker", 1, 2, 3) + bytes + transform("TipToTracker", 4, 5, 6));
        ASSERT_TRUE(p.pollUntil([&] { return p.tracker->linkHealth().corrupt >= 1; }, 2000ms))
            << bytes.substr(0, 20);
        EXPECT_NE(p.tracker->linkHealth().lastProblem.find("not OpenIGTLink"), std::string::npos)
            << p.tracker->linkHealth().lastProblem;
        EXPECT_EQ(p.tracker->latest("Tip").positionMm, Eigen::Vector3d(1, 2, 3)); // nothing after it believed
        ASSERT_TRUE(p.pollUntil([&] { return p.accepted >= 2; }, 3000ms)); // dialled again
    }
}

TEST(OpenIgtLink, APeerThatHangsUpAtOnceIsDialledWithBackOff)
{
    HandMadePeer p;
    ASSERT_TRUE(p.tracker->connect());
    p.tracker->start();
    // It accepts and closes straight away (once the tracker has seen the connection up),
    // again and again.
    ::pollUntil(*p.tracker, [] { return false; }, 2500ms, [&] {
        p.accept();
        if (p.peer && p.tracker->linked()) {
            p.peer->close();
            p.peer = nullptr;
        }
    });
    // 100, 200, 400, 800, 1600 ms apart: six dials at most, not one every 100 ms.
    std::cout << "accepted and hung up: " << p.accepted << " dials in 2.5 s\n";
    EXPECT_GE(p.accepted, 3);
    EXPECT_LE(p.accepted, 7);
    EXPECT_GE(p.tracker->backoff(), 800ms);
}

TEST(OpenIgtLink, PosesUnderNamesTheProfileDoesNotMapAreNamed)
{
    HandMadePeer p({{"TipToTracker", "Tip"}, {"PlateToTracker", "Plate"}});
    ASSERT_TRUE(p.start());
    p.send(transform("ProbeToTracker", 1, 2, 3) + transform("StylusToTracker", 1, 2, 3));
    ASSERT_TRUE(p.pollUntil([&] { return p.tracker->unmappedDevices().size() == 2; }, 2000ms));
    const std::string problem = p.tracker->linkHealth().lastProblem;
    EXPECT_NE(problem.find("received TRANSFORM from ProbeToTracker, StylusToTracker, not mapped; the profile maps "
                           "PlateToTracker, TipToTracker"),
              std::string::npos)
        << problem;
    EXPECT_FALSE(p.tracker->latest("Tip").valid());
    EXPECT_EQ(p.tracker->linkHealth().corrupt, 0u);
}

TEST(OpenIgtLink, AServerThatGoesAwayIsCountedLost)
{
    HandMadePeer p;
    ASSERT_TRUE(p.start());
    p.send(transform("TipToTracker", 1, 2, 3));
    ASSERT_TRUE(p.pollUntil([&] { return p.tracker->latest("Tip").valid(); }, 2000ms));
    p.peer->close(); // the server dies
    ASSERT_TRUE(p.pollUntil([&] { return p.tracker->linkHealth().disconnects >= 1; }, 2000ms))
        << p.tracker->linkHealth().lastProblem;
    EXPECT_EQ(p.tracker->linkHealth().lost, 1u);
    EXPECT_EQ(p.tracker->reconnects(), 1u);
}

namespace {

/// A TDATA element: name[20], type (2: a 6-D instrument, 3: a tip alone), reserved, then
/// a TRANSFORM's 12 float32.
std::string tdataElement(const char *name, std::uint8_t type, const Eigen::Matrix3d &r, const Eigen::Vector3d &t)
{
    std::string out(20, '\0');
    std::memcpy(out.data(), name, std::min<std::size_t>(std::strlen(name), 20));
    out.push_back(char(type));
    out.push_back('\0');
    return out + transformContent(r, t);
}

/// Debian's example program `path` serving on a free port; the tracker maps its "Channel 1".
struct ExampleServer {
    QProcess process;
    quint16 port = freePort();
    explicit ExampleServer(const char *path)
    {
        process.setProcessChannelMode(QProcess::ForwardedErrorChannel);
        process.setStandardOutputFile(QProcess::nullDevice());
        process.start(QString::fromLatin1(path), {QString::number(port)});
    }
    ~ExampleServer()
    {
        process.kill();
        process.waitForFinished();
    }
};

} // namespace

TEST(OpenIgtLink, AToolTheSenderMarksNotSeenIsADropoutNotAPoseAtTheOrigin)
{
    HandMadePeer p;
    ASSERT_TRUE(p.start());
    const Eigen::Matrix3d r = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    p.send(message(2, "TRANSFORM", "TipToTracker",
                   version2Body(transformContent(r, Eigen::Vector3d(10, 20, 30)), {{"TransformStatus", "OK"}})));
    ASSERT_TRUE(p.pollUntil([&] { return p.tracker->latest("Tip").valid(); }, 2000ms)) << p.tracker->linkHealth().lastProblem;
    const std::uint32_t seenFrame = p.tracker->latest("Tip").frame;

    // PLUS, set to send invalid transforms too: an identity matrix, TransformStatus INVALID.
    std::string invalid;
    for (int i = 0; i < 5; ++i)
        invalid += message(2, "TRANSFORM", "TipToTracker",
                           version2Body(transformContent(Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero()),
                                        {{"TransformStatus", "INVALID"}}));
    p.send(invalid);
    ASSERT_TRUE(p.pollUntil([&] { return p.tracker->linkHealth().unseen >= 5; }, 2000ms));
    const ToolPose tip = p.tracker->latest("Tip");
    EXPECT_FALSE(tip.valid());
    EXPECT_EQ(tip.status, PoseStatus::Missing);
    EXPECT_EQ(tip.frame, seenFrame); // no new frame to steer by
    EXPECT_NE(tip.positionMm, Eigen::Vector3d::Zero());
    EXPECT_EQ(p.tracker->linkHealth().corrupt, 0u);
    const std::string problem = p.tracker->linkHealth().lastProblem;
    EXPECT_NE(problem.find("TipToTracker not seen"), std::string::npos) << problem;
    EXPECT_NE(problem.find("TransformStatus INVALID"), std::string::npos) << problem;

    // Out of the volume, by the tool's own key, in a TDATA; a status that is not OK, whatever
    // it says, is not a pose either; and the tool seen again is a pose again.
    p.send(message(2, "TDATA", "Tracker",
                   version2Body(tdataElement("TipToTracker", 2, Eigen::Matrix3d::Zero(), Eigen::Vector3d::Zero()),
                                {{"TipToTrackerTransformStatus", "OUT_OF_VOLUME"}, {"TransformStatus", "OK"}})));
    ASSERT_TRUE(p.pollUntil([&] { return p.tracker->latest("Tip").status == PoseStatus::OutOfVolume; }, 2000ms));
    p.send(message(2, "POSITION", "TipToTracker", version2Body(std::string(28, '\0'), {{"Status", "PROCESSING"}})));
    ASSERT_TRUE(p.pollUntil([&] { return p.tracker->latest("Tip").status == PoseStatus::Missing; }, 2000ms));
    EXPECT_EQ(p.tracker->linkHealth().unseen, 7u);
    p.send(message(1, "TRANSFORM", "TipToTracker", transformContent(r, Eigen::Vector3d(11, 21, 31))));
    ASSERT_TRUE(p.pollUntil([&] { return p.tracker->latest("Tip").valid(); }, 2000ms));
    EXPECT_TRUE(p.tracker->latest("Tip").positionMm.isApprox(Eigen::Vector3d(11, 21, 31)));
}

TEST(OpenIgtLink, TrackingDataElementsAreToolsWithTheirOwnStatus)
{
    const Eigen::Matrix3d r = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
    // Three elements: a 6-D tool, a tip alone (its matrix no rotation: ignored), one not seen.
    const std::string content = tdataElement("TipToTracker", 2, r, Eigen::Vector3d(1, 2, 3))
                                + tdataElement("NeedleToTracker", 3, Eigen::Matrix3d::Zero(), Eigen::Vector3d(4, 5, 6))
                                + tdataElement("PlateToTracker", 2, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero());
    const IgtlFrame f = parseIgtlFrame(message(2, "TDATA", "Tracker", version2Body(content, {{"PlateToTrackerStatus", "MISSING"}})));
    ASSERT_EQ(f.outcome, IgtlFrame::Outcome::Message) << f.error;
    ASSERT_EQ(f.tools.size(), 3u);
    EXPECT_EQ(f.tools[0].name, "TipToTracker");
    EXPECT_TRUE(f.tools[0].pose.orientation.toRotationMatrix().isApprox(r, 1e-6));
    EXPECT_TRUE(f.tools[1].seen);
    EXPECT_EQ(f.tools[1].pose.positionMm, Eigen::Vector3d(4, 5, 6));
    EXPECT_FALSE(f.tools[2].seen);
    EXPECT_EQ(f.tools[2].status, "PlateToTrackerStatus MISSING");

    // A seen element that is not a rotation refuses the message, naming the element.
    const IgtlFrame sheared = parseIgtlFrame(
        message(1, "TDATA", "Tracker",
                tdataElement("TipToTracker", 2, r, Eigen::Vector3d::Zero())
                    + tdataElement("PlateToTracker", 2, 2.0 * Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero())));
    EXPECT_EQ(sheared.outcome, IgtlFrame::Outcome::Refused);
    EXPECT_NE(sheared.error.find("element 2 (PlateToTracker): not a rotation"), std::string::npos) << sheared.error;
    EXPECT_TRUE(sheared.tools.empty());
    // A content that is not whole elements.
    EXPECT_EQ(parseIgtlFrame(message(1, "TDATA", "Tracker", content + "x")).outcome, IgtlFrame::Outcome::Refused);
    EXPECT_EQ(parseIgtlFrame(message(1, "QTDATA", "Tracker", std::string(49, '\0'))).outcome, IgtlFrame::Outcome::Refused);
}

TEST(OpenIgtLink, TakesTdataAndQtdataFromDebiansExampleServers)
{
    for (const char *path : {COILPILOT_IGTL_TDATA_SERVER, COILPILOT_IGTL_QTDATA_SERVER}) {
        SCOPED_TRACE(path);
        ExampleServer server(path);
        ASSERT_TRUE(server.process.waitForStarted());
        IgtlTracker::Settings s;
        s.host = QStringLiteral("127.0.0.1");
        s.port = server.port;
        s.tools = {{"Channel 1", "Tip"}}; // the examples' second element, a 6-D instrument
        IgtlTracker tracker(s);
        ASSERT_TRUE(tracker.connect());
        tracker.start();
        // They stream only when asked (STT_TDATA, STT_QTDATA), at the resolution asked for.
        ASSERT_TRUE(pollUntil(tracker, [&] { return tracker.latest("Tip").valid(); }, 5000ms))
            << tracker.linkHealth().lastProblem;
        const auto before = tracker.messages();
        pollUntil(tracker, [] { return false; }, 1000ms);
        const auto perSecond = tracker.messages() - before;
        std::cout << path << ": " << perSecond << " messages/s\n";
        EXPECT_GT(perSecond, 25u);
        EXPECT_LT(perSecond, 45u);
        // The examples' path: x = 50 cos φ, y = 50 sin φ, z = 50 cos φ.
        const ToolPose tip = tracker.latest("Tip");
        EXPECT_NEAR(tip.positionMm.x(), tip.positionMm.z(), 1e-4);
        EXPECT_NEAR(std::hypot(tip.positionMm.x(), tip.positionMm.y()), 50.0, 1e-3);
        EXPECT_EQ(tracker.linkHealth().corrupt, 0u) << tracker.linkHealth().lastProblem;
        // "Channel 0" and "Channel 2" are not mapped: named.
        EXPECT_EQ(tracker.unmappedDevices(), (std::vector<std::string>{"Channel 0", "Channel 2"}));
    }
}

TEST(OpenIgtLink, MessagesThatAreNotTrackingDataAreNamed)
{
    HandMadePeer p;
    ASSERT_TRUE(p.start());
    std::string text;
    putBigEndian(text, 3, 2);
    putBigEndian(text, 5, 2);
    text += "hello";
    p.send(message(1, "STRING", "Console", text) + message(1, "IMAGE", "Image", std::string(72, '\0'))
           + message(1, "STATUS", "Server", std::string(30, '\0')));
    ASSERT_TRUE(p.pollUntil([&] { return p.tracker->messages() >= 3; }, 2000ms));
    EXPECT_EQ(p.tracker->unsupportedTypes(), (std::vector<std::string>{"STRING", "IMAGE"})); // a STATUS is expected
    const std::string problem = p.tracker->linkHealth().lastProblem;
    EXPECT_NE(problem.find("received STRING, IMAGE: not tracking data"), std::string::npos) << problem;
    EXPECT_FALSE(p.tracker->latest("Tip").valid());
}

namespace {

/// A client of the server made here, as the upstream library's clients talk: it sends
/// queries (in header version 1 or 2) and takes apart what comes back.
struct QueryingClient {
    QTcpSocket socket;
    std::string bytes;
    explicit QueryingClient(quint16 port)
    {
        socket.connectToHost(QHostAddress(QHostAddress::LocalHost), port);
        socket.waitForConnected(2000);
    }
    void ask(const char *type, const char *device, bool version2)
    {
        const std::string q = message(1, type, device, "");
        const std::string out = version2 ? igtlVersion2(q, {{"RequestedBy", "test"}}, 1) : q;
        socket.write(out.data(), qint64(out.size()));
        socket.flush();
    }
    /// Runs the server's event loop for `span`, publishing `robot` as the console does.
    void serve(IgtlServer &server, RobotBroadcast *robot, std::chrono::milliseconds span)
    {
        const auto start = std::chrono::steady_clock::now();
        while (std::chrono::steady_clock::now() - start < span) {
            QCoreApplication::processEvents();
            if (robot)
                server.publish(*robot, now());
            socket.waitForReadyRead(2);
            const QByteArray got = socket.readAll();
            bytes.append(got.constData(), std::size_t(got.size()));
        }
    }
    /// Every whole message received, taken apart, and the raw bytes of each.
    std::vector<std::pair<IgtlFrame, std::string>> messages() const
    {
        std::vector<std::pair<IgtlFrame, std::string>> out;
        std::size_t at = 0;
        for (;;) {
            IgtlFrame f = parseIgtlFrame(std::string_view(bytes).substr(at));
            if (f.outcome == IgtlFrame::Outcome::Incomplete || f.outcome == IgtlFrame::Outcome::OutOfStep)
                break;
            EXPECT_EQ(f.outcome, IgtlFrame::Outcome::Message) << f.error;
            out.emplace_back(f, bytes.substr(at, f.size));
            at += f.size;
        }
        return out;
    }
};

std::string metadataValue(const IgtlFrame &f, const std::string &key)
{
    for (const auto &[k, v] : f.metadata)
        if (k == key)
            return v;
    return {};
}

/// A version-1 message unpacked by Debian's library, as its clients read it.
template <typename Message>
typename Message::Pointer unpacked(const std::string &bytes)
{
    igtl::MessageHeader::Pointer header = igtl::MessageHeader::New();
    header->InitPack();
    std::memcpy(header->GetPackPointer(), bytes.data(), IGTL_HEADER_SIZE);
    header->Unpack();
    typename Message::Pointer m = Message::New();
    m->SetMessageHeader(header);
    m->AllocatePack();
    std::memcpy(m->GetPackBodyPointer(), bytes.data() + IGTL_HEADER_SIZE, bytes.size() - IGTL_HEADER_SIZE);
    EXPECT_TRUE(m->Unpack(1) & igtl::MessageHeader::UNPACK_BODY); // the CRC-64 checked
    return m;
}

RobotBroadcast aRobot()
{
    RobotBroadcast robot;
    robot.tipToBase = Eigen::Translation3d(1.5, -2.0, 40.25) * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ());
    robot.tipValid = true;
    robot.goalMm = {4, 5, 6};
    robot.haveGoal = true;
    robot.mode = LoopMode::Auto;
    robot.targetsMm = {{10, 0, 40}, {0, 10, 41}, {-10, 0, 42}};
    robot.backboneMm = {{0, 0, 0}, {0, 0, 10}, {0.5, 0, 20}, {1.5, 0, 30}};
    return robot;
}

} // namespace

TEST(OpenIgtLink, TheServerAnswersAVersion2PeerInVersion2AndOthersInVersion1)
{
    auto server = IgtlServer::listen(0);
    ASSERT_TRUE(server) << server.error();
    QueryingClient three(server.value()->port()), one(server.value()->port());
    ASSERT_EQ(three.socket.state(), QAbstractSocket::ConnectedState);
    RobotBroadcast robot = aRobot();
    three.serve(*server.value(), nullptr, 100ms);
    one.serve(*server.value(), nullptr, 1ms);
    three.ask("GET_STATUS", "", true);
    one.ask("GET_TRANS", "TipToBase", false); // GET_TRANSFORM, as the library names it
    three.serve(*server.value(), &robot, 200ms);
    one.serve(*server.value(), &robot, 200ms);

    const auto v2 = three.messages();
    ASSERT_GE(v2.size(), 5u);
    std::uint32_t lastId = 0;
    bool sawStatus = false, sawTip = false;
    for (const auto &[f, raw] : v2) {
        if (f.version == 1) {
            // Before it spoke, what is sent to every newcomer: the mode, in version 1.
            EXPECT_FALSE(sawStatus) << f.type << " " << f.device;
            continue;
        }
        EXPECT_GT(f.messageId, lastId);
        lastId = f.messageId;
        EXPECT_FALSE(metadataValue(f, "Timestamp").empty()) << f.type;
        if (f.type == "STATUS")
            sawStatus = true;
        if (f.type == "TRANSFORM" && f.device == "TipToBase") {
            sawTip = true;
            EXPECT_EQ(metadataValue(f, "TransformStatus"), "OK");
            EXPECT_EQ(metadataValue(f, "Units"), "mm");
            ASSERT_EQ(f.tools.size(), 1u);
            EXPECT_TRUE(f.tools[0].pose.positionMm.isApprox(Eigen::Vector3d(1.5, -2.0, 40.25), 1e-6));
        }
    }
    EXPECT_TRUE(sawStatus);
    EXPECT_TRUE(sawTip);

    // The one that spoke version 1 hears version 1 only, and its answer reads in Debian's library.
    const auto v1 = one.messages();
    ASSERT_FALSE(v1.empty());
    bool answered = false;
    for (const auto &[f, raw] : v1) {
        EXPECT_EQ(f.version, 1) << f.type;
        if (f.type == "TRANSFORM" && f.device == "TipToBase" && !answered) {
            answered = true;
            auto m = unpacked<igtl::TransformMessage>(raw);
            igtl::Matrix4x4 t;
            m->GetMatrix(t);
            EXPECT_NEAR(t[2][3], 40.25, 1e-5);
        }
    }
    EXPECT_TRUE(answered);
    EXPECT_GE(server.value()->answered(), 2u);
}

TEST(OpenIgtLink, TheServerAnswersQueriesAndNamesWhatItDoesNotHave)
{
    auto server = IgtlServer::listen(0);
    ASSERT_TRUE(server) << server.error();
    const std::vector<Eigen::Vector3d> path = {{10, 0, 40}, {0, 10, 40}, {-10, 0, 40}, {0, -10, 40}};
    server.value()->setPath(path);
    RobotBroadcast robot = aRobot();
    server.value()->publish(robot, now()); // no client yet: only remembered
    QueryingClient c(server.value()->port());
    c.serve(*server.value(), nullptr, 100ms);
    const std::size_t before = c.messages().size();
    c.ask("GET_CAPABIL", "", false);
    c.ask("GET_TRANS", "NeedleToBase", false);
    c.ask("GET_POLYDATA", "CoilPilotPath", false);
    c.ask("GET_POINT", "", false);
    c.serve(*server.value(), nullptr, 300ms); // nothing published: only the answers come
    const auto all = c.messages();
    ASSERT_EQ(all.size(), before + 4);

    auto capability = unpacked<igtl::CapabilityMessage>(all[before].second);
    const std::vector<std::string> types = capability->GetTypes();
    for (const char *t : {"TRANSFORM", "STATUS", "POLYDATA", "POINT", "GET_TRANS", "GET_STATUS", "GET_CAPABIL"})
        EXPECT_NE(std::find(types.begin(), types.end(), t), types.end()) << t;

    EXPECT_EQ(all[before + 1].first.type, "STATUS");
    auto missing = unpacked<igtl::StatusMessage>(all[before + 1].second);
    EXPECT_EQ(missing->GetCode(), igtl::StatusMessage::STATUS_NOT_FOUND);
    EXPECT_NE(std::string(missing->GetStatusString()).find("no TRANSFORM NeedleToBase"), std::string::npos)
        << missing->GetStatusString();

    auto polydata = unpacked<igtl::PolyDataMessage>(all[before + 2].second);
    EXPECT_EQ(std::string(polydata->GetDeviceName()), "CoilPilotPath");
    ASSERT_NE(polydata->GetPoints(), nullptr);
    EXPECT_EQ(polydata->GetPoints()->GetNumberOfPoints(), 4);
    ASSERT_NE(polydata->GetLines(), nullptr);
    std::list<igtlUint32> line;
    polydata->GetLines()->GetCell(0, line);
    EXPECT_EQ(line, (std::list<igtlUint32>{0, 1, 2, 3, 0})); // closed

    auto points = unpacked<igtl::PointMessage>(all[before + 3].second);
    ASSERT_EQ(points->GetNumberOfPointElement(), 3);
    igtl::PointElement::Pointer second;
    points->GetPointElement(1, second);
    EXPECT_EQ(std::string(second->GetName()), "Target 2");
    igtlFloat32 xyz[3];
    second->GetPosition(xyz);
    EXPECT_FLOAT_EQ(xyz[2], 41.0f);
}

TEST(OpenIgtLink, TheServerSendsThePlanOnConnectingAndWhenItChanges)
{
    auto server = IgtlServer::listen(0);
    ASSERT_TRUE(server) << server.error();
    server.value()->setPath({{10, 0, 40}, {0, 10, 40}, {-10, 0, 40}});
    RobotBroadcast robot = aRobot();
    QueryingClient c(server.value()->port());
    c.serve(*server.value(), &robot, 1000ms);
    std::map<std::string, int> count;
    for (const auto &[f, raw] : c.messages())
        ++count[f.type + " " + f.device];
    EXPECT_EQ(count["POLYDATA CoilPilotPath"], 1);     // once, on connecting
    EXPECT_EQ(count["POINT CoilPilotTargets"], 1);     // still: not sent again
    EXPECT_GE(count["POLYDATA CoilPilotBackbone"], 4); // 5 a second
    EXPECT_LE(count["POLYDATA CoilPilotBackbone"], 6);
    EXPECT_GE(count["TRANSFORM TipToBase"], 25);

    // The targets move with the plate; a new path is loaded.
    for (auto &t : robot.targetsMm)
        t.z() += 0.5;
    server.value()->setPath({{10, 0, 40}, {0, 10, 40}, {-10, 0, 40}, {0, -10, 40}});
    server.value()->setPath({{10, 0, 40}, {0, 10, 40}, {-10, 0, 40}, {0, -10, 40}}); // the same: not sent again
    c.bytes.clear();
    c.serve(*server.value(), &robot, 500ms);
    count.clear();
    std::string lastPath;
    for (const auto &[f, raw] : c.messages()) {
        ++count[f.type + " " + f.device];
        if (f.device == "CoilPilotPath")
            lastPath = raw;
        if (f.device == "CoilPilotTargets") {
            auto points = unpacked<igtl::PointMessage>(raw);
            igtl::PointElement::Pointer first;
            points->GetPointElement(0, first);
            igtlFloat32 xyz[3];
            first->GetPosition(xyz);
            EXPECT_FLOAT_EQ(xyz[2], 40.5f);
        }
    }
    EXPECT_EQ(count["POLYDATA CoilPilotPath"], 1);
    EXPECT_EQ(count["POINT CoilPilotTargets"], 1);
    ASSERT_FALSE(lastPath.empty());
    EXPECT_EQ(unpacked<igtl::PolyDataMessage>(lastPath)->GetPoints()->GetNumberOfPoints(), 4);
}

TEST(OpenIgtLink, TheServerSaysWhenIpv4ClientsCannotReachIt)
{
    auto loopback = IgtlServer::listen(0);
    ASSERT_TRUE(loopback) << loopback.error();
    EXPECT_EQ(loopback.value()->reachWarning(), "");
    auto v6 = IgtlServer::listen(0, QHostAddress(QHostAddress::LocalHostIPv6)); // --igtl-bind ::1
    if (!v6) {
        GTEST_SKIP() << "no IPv6 loopback here: " << v6.error();
    }
    const std::string warning = v6.value()->reachWarning();
    EXPECT_NE(warning.find("listens on ::1 (IPv6) only"), std::string::npos) << warning;
    EXPECT_NE(warning.find("--igtl-bind 127.0.0.1"), std::string::npos) << warning;
    EXPECT_FALSE(reachable(QHostAddress(QHostAddress::LocalHost), v6.value()->port())); // as it says
}

namespace {

/// A POINT as Debian's library packs it (what Slicer's OpenIGTLinkIF sends for a markups node).
std::string pointMessage(const char *device, const std::vector<Eigen::Vector3d> &points)
{
    igtl::PointMessage::Pointer m = igtl::PointMessage::New();
    m->SetDeviceName(device);
    for (std::size_t i = 0; i < points.size(); ++i) {
        igtl::PointElement::Pointer e = igtl::PointElement::New();
        e->SetName(("F-" + std::to_string(i + 1)).c_str());
        e->SetGroupName("Annulus");
        e->SetPosition(float(points[i].x()), float(points[i].y()), float(points[i].z()));
        m->AddPointElement(e);
    }
    m->Pack();
    return std::string(static_cast<const char *>(m->GetPackPointer()), std::size_t(m->GetPackSize()));
}

} // namespace

TEST(OpenIgtLink, PointsAndPolyDataAreTakenApartAndTheirSizesChecked)
{
    const std::vector<Eigen::Vector3d> ring = {{10, 0, 40}, {0, 10, 41}, {-10, 0, 42}, {0, -10, 41}};
    const IgtlFrame points = parseIgtlFrame(pointMessage("Annulus", ring));
    ASSERT_EQ(points.outcome, IgtlFrame::Outcome::Message) << points.error;
    ASSERT_EQ(points.points.size(), 4u);
    EXPECT_EQ(points.points[2].name, "F-3");
    EXPECT_EQ(points.points[2].positionMm, Eigen::Vector3d(-10, 0, 42));

    // A closed curve as the library packs a POLYDATA: its points out of order, the line in order.
    igtl::PolyDataMessage::Pointer m = igtl::PolyDataMessage::New();
    m->SetDeviceName("Annulus");
    igtl::PolyDataPointArray::Pointer array = igtl::PolyDataPointArray::New();
    for (int i : {2, 0, 3, 1})
        array->AddPoint(float(ring[std::size_t(i)].x()), float(ring[std::size_t(i)].y()), float(ring[std::size_t(i)].z()));
    igtl::PolyDataCellArray::Pointer lines = igtl::PolyDataCellArray::New();
    lines->AddCell(std::list<igtlUint32>{1, 3, 0, 2, 1});
    m->SetPoints(array);
    m->SetLines(lines);
    m->Pack();
    const std::string packedPolyData(static_cast<const char *>(m->GetPackPointer()), std::size_t(m->GetPackSize()));
    const IgtlFrame curve = parseIgtlFrame(packedPolyData);
    ASSERT_EQ(curve.outcome, IgtlFrame::Outcome::Message) << curve.error;
    ASSERT_EQ(curve.points.size(), 4u); // the closing point once
    for (std::size_t i = 0; i < 4; ++i)
        EXPECT_EQ(curve.points[i].positionMm, ring[i]) << i;
    // The same in header version 2, as the upstream library writes it.
    const IgtlFrame three = parseIgtlFrame(igtlVersion2(packedPolyData, {{"Units", "mm"}}, 3));
    ASSERT_EQ(three.outcome, IgtlFrame::Outcome::Message) << three.error;
    EXPECT_EQ(three.points.size(), 4u);

    // Sizes that lie: refused, naming what does not add up.
    std::string content = packedPolyData.substr(58);
    content[3] = char(200); // 200 points announced
    IgtlFrame lying = parseIgtlFrame(message(1, "POLYDATA", "Annulus", content));
    EXPECT_EQ(lying.outcome, IgtlFrame::Outcome::Refused);
    EXPECT_NE(lying.error.find("exceed the content"), std::string::npos) << lying.error;
    content = packedPolyData.substr(58);
    content[40 + 48 + 4 + 3] = char(9); // the line names point 9 of 4
    lying = parseIgtlFrame(message(1, "POLYDATA", "Annulus", content));
    EXPECT_EQ(lying.outcome, IgtlFrame::Outcome::Refused);
    EXPECT_NE(lying.error.find("names point 9 of 4"), std::string::npos) << lying.error;
    EXPECT_EQ(parseIgtlFrame(message(1, "POINT", "Annulus", std::string(137, '\0'))).outcome, IgtlFrame::Outcome::Refused);
}

TEST(OpenIgtLink, TheServerTakesLandmarksUnderItsNameOnly)
{
    auto server = IgtlServer::listen(0);
    ASSERT_TRUE(server) << server.error();
    std::vector<IgtlLandmarks> received;
    server.value()->takeLandmarks("Annulus", [&](const IgtlLandmarks &l) { received.push_back(l); });
    QueryingClient slicer(server.value()->port());
    const std::vector<Eigen::Vector3d> ring = {{10, 0, 40}, {0, 10, 41}, {-10, 0, 42}};
    const std::string annulus = pointMessage("Annulus", ring);
    const std::string other = pointMessage("F", ring); // another markups node: not ours
    const std::string stream = annulus + other + igtlVersion2(annulus, {{"Units", "mm"}}, 1);
    slicer.socket.write(stream.data(), qint64(stream.size()));
    slicer.serve(*server.value(), nullptr, 300ms);
    ASSERT_EQ(received.size(), 2u);
    for (const IgtlLandmarks &l : received) {
        EXPECT_EQ(l.type, "POINT");
        EXPECT_EQ(l.device, "Annulus");
        EXPECT_EQ(l.peer.rfind("127.0.0.1:", 0), 0u) << l.peer;
        ASSERT_EQ(l.points.size(), 3u);
        EXPECT_EQ(l.points[1].first, "F-2");
        EXPECT_EQ(l.points[1].second, ring[1]);
    }
}

TEST(OpenIgtLink, TheServerDropsAClientThatDoesNotSpeakOpenIgtLinkAndServesTheOthers)
{
    auto server = IgtlServer::listen(0);
    ASSERT_TRUE(server) << server.error();
    QueryingClient browser(server.value()->port()), slicer(server.value()->port());
    RobotBroadcast robot = aRobot();
    slicer.serve(*server.value(), &robot, 100ms);
    ASSERT_EQ(server.value()->clients(), 2);
    const std::string http = "GET / HTTP/1.1\r\nHost: localhost:18944\r\nUser-Agent: curl/7.88\r\n\r\n";
    browser.socket.write(http.data(), qint64(http.size()));
    browser.socket.flush();
    slicer.bytes.clear();
    slicer.serve(*server.value(), &robot, 300ms);
    EXPECT_EQ(server.value()->clients(), 1);
    browser.socket.waitForDisconnected(1000);
    EXPECT_EQ(browser.socket.state(), QAbstractSocket::UnconnectedState);
    EXPECT_GE(slicer.messages().size(), 5u); // still streamed
    EXPECT_EQ(slicer.socket.state(), QAbstractSocket::ConnectedState);
}
