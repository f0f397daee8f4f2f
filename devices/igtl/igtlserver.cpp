// SPDX-License-Identifier: BSD-3-Clause
#include "igtlserver.h"

#include "igtlframe.h"

#include "core/format.h"

#include <igtlCapabilityMessage.h>
#include <igtlPointMessage.h>
#include <igtlPolyDataMessage.h>
#include <igtlStatusMessage.h>
#include <igtlTimeStamp.h>
#include <igtlTransformMessage.h>

#include <QTcpServer>
#include <QTcpSocket>

#include <algorithm>
#include <list>

namespace coil::devices {

namespace {

using namespace std::chrono_literals;
constexpr auto kPosePeriod = 33ms;   // 30 Hz is what a display needs
constexpr auto kStatusPeriod = 1000ms;
constexpr auto kPlanPeriod = 200ms;  // the backbone and the moving targets: 5 Hz
constexpr double kTargetMoveMm = 0.05; // targets that moved less are not sent again
constexpr qint64 kMaxBacklogBytes = 64 * 1024; // about a second of everything: beyond, a stuck client

using Stamp = std::pair<std::uint32_t, std::uint32_t>; // seconds since 1970, nanoseconds

std::string packed(igtl::MessageBase *m, Stamp time)
{
    igtl::TimeStamp::Pointer ts = igtl::TimeStamp::New();
    ts->SetTime(time.first, time.second);
    m->SetTimeStamp(ts);
    m->Pack();
    return std::string(static_cast<const char *>(m->GetPackPointer()), std::size_t(m->GetPackSize()));
}

std::string stampText(Stamp time)
{
    return format("{}.{}", time.first, fixed(double(time.second) * 1e-9, 9).substr(2));
}

std::string transform(const char *device, const Eigen::Isometry3d &pose, Stamp time)
{
    igtl::TransformMessage::Pointer m = igtl::TransformMessage::New();
    m->SetDeviceName(device);
    igtl::Matrix4x4 t;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
            t[i][j] = float(pose.matrix()(i, j));
    m->SetMatrix(t);
    return packed(m, time);
}

std::string statusMessage(const char *device, int code, const std::string &errorName, const std::string &text,
                          Stamp time)
{
    igtl::StatusMessage::Pointer m = igtl::StatusMessage::New();
    m->SetDeviceName(device);
    m->SetCode(code);
    m->SetSubCode(0);
    m->SetErrorName(errorName.substr(0, 19).c_str());
    m->SetStatusString(text.c_str());
    return packed(m, time);
}

/// POLYDATA: `points` joined by one line, closed back to the first when `closed`.
std::string polyline(const char *device, const std::vector<Eigen::Vector3d> &points, bool closed, Stamp time)
{
    igtl::PolyDataMessage::Pointer m = igtl::PolyDataMessage::New();
    m->SetDeviceName(device);
    igtl::PolyDataPointArray::Pointer array = igtl::PolyDataPointArray::New();
    std::list<igtlUint32> line;
    for (const Eigen::Vector3d &p : points) {
        line.push_back(igtlUint32(array->GetNumberOfPoints()));
        array->AddPoint(float(p.x()), float(p.y()), float(p.z()));
    }
    if (closed && !line.empty())
        line.push_back(0);
    m->SetPoints(array);
    if (line.size() >= 2) {
        igtl::PolyDataCellArray::Pointer lines = igtl::PolyDataCellArray::New();
        lines->AddCell(line);
        m->SetLines(lines);
    }
    return packed(m, time);
}

/// POINT: one element per target, "Target 1" …, group "CoilPilot", owner the targets' device.
std::string pointList(const char *device, const std::vector<Eigen::Vector3d> &points, Stamp time)
{
    igtl::PointMessage::Pointer m = igtl::PointMessage::New();
    m->SetDeviceName(device);
    for (std::size_t i = 0; i < points.size(); ++i) {
        igtl::PointElement::Pointer e = igtl::PointElement::New();
        e->SetName(format("Target {}", i + 1).c_str());
        e->SetGroupName("CoilPilot");
        e->SetRGBA(255, 191, 0, 255);
        e->SetPosition(float(points[i].x()), float(points[i].y()), float(points[i].z()));
        e->SetRadius(1.5f);
        e->SetOwner(device);
        m->AddPointElement(e);
    }
    return packed(m, time);
}

bool moved(const std::vector<Eigen::Vector3d> &a, const std::vector<Eigen::Vector3d> &b)
{
    if (a.size() != b.size())
        return true;
    for (std::size_t i = 0; i < a.size(); ++i)
        if ((a[i] - b[i]).norm() > kTargetMoveMm)
            return true;
    return false;
}

/// What this server sends and answers, as CAPABILITY lists it.
const std::vector<std::string> kCapabilities = {"TRANSFORM", "STATUS",        "POLYDATA",   "POINT",
                                                "GET_TRANS",  "GET_STATUS", "GET_POLYDATA", "GET_POINT",
                                                "GET_CAPABIL"};

} // namespace

Result<std::unique_ptr<IgtlServer>> IgtlServer::listen(quint16 port)
{
    return listen(port, QHostAddress(QHostAddress::LocalHost));
}

Result<std::unique_ptr<IgtlServer>> IgtlServer::listen(quint16 port, const QHostAddress &address)
{
    auto server = std::make_unique<QTcpServer>();
    if (!server->listen(address, port))
        return Error{"OpenIGTLink server: cannot listen on " + address.toString().left(60).toStdString() + " port "
                     + std::to_string(port) + ": " + server->errorString().toStdString()};
    return std::unique_ptr<IgtlServer>(new IgtlServer(std::move(server)));
}

IgtlServer::IgtlServer(std::unique_ptr<QTcpServer> server) : m_server(std::move(server))
{
    connect(m_server.get(), &QTcpServer::newConnection, this, &IgtlServer::accept);
}

IgtlServer::~IgtlServer() = default;

quint16 IgtlServer::port() const
{
    return m_server->serverPort();
}

QHostAddress IgtlServer::address() const
{
    return m_server->serverAddress();
}

std::string IgtlServer::reachWarning() const
{
    const QHostAddress a = address();
    // QHostAddress::Any is both; an IPv6 address, :: (AnyIPv6) included, is IPv6 only.
    if (a == QHostAddress(QHostAddress::Any) || a.protocol() != QAbstractSocket::IPv6Protocol)
        return {};
    return format("the OpenIGTLink server listens on {} (IPv6) only: clients that dial IPv4 — Debian's "
                  "libopenigtlink, the OpenIGTLink library's example clients, a Slicer given 127.0.0.1 — cannot "
                  "reach it; --igtl-bind 127.0.0.1 is this computer over IPv4",
                  a.toString().left(60).toStdString());
}

void IgtlServer::accept()
{
    while (QTcpSocket *socket = m_server->nextPendingConnection()) {
        socket->setSocketOption(QAbstractSocket::LowDelayOption, 1);
        auto client = std::make_unique<Client>();
        client->socket = socket;
        Client *c = client.get();
        m_clients.push_back(std::move(client));
        // Removed later, not while a send may be walking the list.
        connect(socket, &QTcpSocket::disconnected, this, [this, socket] {
            std::erase_if(m_clients, [socket](const auto &c) { return c->socket == socket; });
            socket->deleteLater();
        }, Qt::QueuedConnection);
        connect(socket, &QTcpSocket::readyRead, this, [this, socket] {
            for (const auto &c : m_clients)
                if (c->socket == socket)
                    return read(*c);
        });
        // A newcomer hears the mode at once, and the plan.
        m_lastStatus.reset();
        const auto wall = std::chrono::system_clock::now();
        if (!m_path.empty()) {
            const auto [message, metadata] = path(wall);
            deliver(*c, message, metadata);
        }
        if (!m_robot.targetsMm.empty()) {
            const auto [message, metadata] = targets(wall, m_robot.targetsMm);
            deliver(*c, message, metadata);
        }
    }
}

void IgtlServer::read(Client &client)
{
    const QByteArray bytes = client.socket->readAll();
    client.buffer.append(bytes.constData(), std::size_t(bytes.size()));
    std::size_t at = 0;
    for (;;) {
        const IgtlFrame frame = parseIgtlFrame(std::string_view(client.buffer).substr(at));
        if (frame.outcome == IgtlFrame::Outcome::Incomplete)
            break;
        if (frame.outcome == IgtlFrame::Outcome::OutOfStep) {
            client.socket->abort(); // not OpenIGTLink: nothing it says can be read
            return;
        }
        if (frame.version == 2)
            client.version = 2; // it speaks OpenIGTLink 3: answered in kind from now on
        if (frame.outcome == IgtlFrame::Outcome::Message)
            answer(client, frame);
        at += frame.size;
    }
    client.buffer.erase(0, at); // what is left is less than one message, at most 16 MB (parseIgtlFrame)
}

void IgtlServer::takeLandmarks(std::string device, std::function<void(const IgtlLandmarks &)> sink)
{
    m_landmarkDevice = std::move(device);
    m_landmarkSink = std::move(sink);
}

void IgtlServer::answer(Client &client, const IgtlFrame &frame)
{
    const std::string &type = frame.type, &device = frame.device;
    if ((type == "POINT" || type == "POLYDATA") && m_landmarkSink && device == m_landmarkDevice) {
        IgtlLandmarks landmarks{type, device,
                                format("{}:{}", client.socket->peerAddress().toString().toStdString(),
                                       client.socket->peerPort()),
                                {}};
        for (const IgtlPoint &p : frame.points)
            landmarks.points.emplace_back(p.name, p.positionMm);
        m_landmarkSink(landmarks);
        return;
    }
    const auto wall = std::chrono::system_clock::now();
    const auto reply = [&](const std::pair<std::string, Metadata> &m) {
        ++m_answered;
        deliver(client, m.first, m.second);
    };
    const auto notFound = [&](const std::string &what) {
        const Stamp t = stamp("CoilPilot", wall);
        reply({statusMessage(device.c_str(), igtl::StatusMessage::STATUS_NOT_FOUND, "NOT_FOUND", what, t),
               {{"Status", "NOT_FOUND"}, {"Timestamp", stampText(t)}}});
    };
    const bool all = device.empty();
    if (type == "GET_TRANS") { // GET_TRANSFORM, as the 12 bytes of a type name hold it
        const bool tipAsked = all || device == "TipToBase", goalAsked = all || device == "GoalToBase";
        if (!tipAsked && !goalAsked)
            return notFound(format("no TRANSFORM {}: this server has TipToBase and GoalToBase", device));
        if (tipAsked && m_robot.tipValid)
            reply(tip(wallOf(m_robot)));
        if (goalAsked && m_robot.haveGoal)
            reply(goal(wallOf(m_robot)));
        if ((!tipAsked || !m_robot.tipValid) && (!goalAsked || !m_robot.haveGoal))
            notFound(all ? "the tip is not tracked and there is no goal now"
                         : device == "TipToBase" ? "the tip is not tracked now" : "there is no goal now");
    } else if (type == "GET_STATUS") {
        reply(status(wall));
    } else if (type == "GET_CAPABIL" || type == "CAPABILITY") {
        // A peer that says what it can is told what we can, as one that asks.
        igtl::CapabilityMessage::Pointer m = igtl::CapabilityMessage::New();
        m->SetDeviceName("CoilPilot");
        m->SetTypes(kCapabilities);
        const Stamp t = stamp("CoilPilot", wall);
        reply({packed(m, t), {{"Timestamp", stampText(t)}}});
    } else if (type == "GET_POLYDATA") {
        const bool pathAsked = all || device == "CoilPilotPath", backboneAsked = all || device == "CoilPilotBackbone";
        if (!pathAsked && !backboneAsked)
            return notFound(format("no POLYDATA {}: this server has CoilPilotPath and CoilPilotBackbone", device));
        if (pathAsked && !m_path.empty())
            reply(path(wall));
        if (backboneAsked && !m_robot.backboneMm.empty())
            reply(backbone(wall));
        if ((!pathAsked || m_path.empty()) && (!backboneAsked || m_robot.backboneMm.empty()))
            notFound("no path is loaded");
    } else if (type == "GET_POINT") {
        if (!all && device != "CoilPilotTargets")
            return notFound(format("no POINT {}: this server has CoilPilotTargets", device));
        if (m_robot.targetsMm.empty())
            return notFound("no targets now");
        reply(targets(wall, m_robot.targetsMm));
    }
    // Anything else (a TRANSFORM, a STRING, a command) is not for us: nothing a client
    // says moves the robot.
}

std::chrono::system_clock::time_point IgtlServer::wallOf(const RobotBroadcast &robot) const
{
    return robot.sampledAt == std::chrono::system_clock::time_point{} ? std::chrono::system_clock::now()
                                                                      : robot.sampledAt;
}

std::pair<std::uint32_t, std::uint32_t> IgtlServer::stamp(const std::string &device,
                                                          std::chrono::system_clock::time_point wall)
{
    auto sinceEpoch = std::chrono::duration_cast<std::chrono::nanoseconds>(wall.time_since_epoch());
    auto &last = m_lastStamp[device];
    sinceEpoch = std::max(sinceEpoch, last); // a receiver orders by it: never back in time
    last = sinceEpoch;
    const auto seconds = std::chrono::duration_cast<std::chrono::seconds>(sinceEpoch);
    return {std::uint32_t(seconds.count()), std::uint32_t((sinceEpoch - seconds).count())};
}

std::pair<std::string, IgtlServer::Metadata> IgtlServer::tip(std::chrono::system_clock::time_point wall)
{
    const auto measured = wall - std::chrono::duration_cast<std::chrono::system_clock::duration>(m_robot.tipAge);
    const Stamp t = stamp("TipToBase", measured);
    return {transform("TipToBase", m_robot.tipToBase, t),
            {{"TransformStatus", "OK"}, {"Units", "mm"}, {"Frame", "Base"}, {"Timestamp", stampText(t)}}};
}

std::pair<std::string, IgtlServer::Metadata> IgtlServer::goal(std::chrono::system_clock::time_point wall)
{
    const Stamp t = stamp("GoalToBase", wall);
    return {transform("GoalToBase", Eigen::Isometry3d(Eigen::Translation3d(m_robot.goalMm)), t),
            {{"TransformStatus", "OK"}, {"Units", "mm"}, {"Frame", "Base"}, {"Timestamp", stampText(t)}}};
}

std::pair<std::string, IgtlServer::Metadata> IgtlServer::status(std::chrono::system_clock::time_point wall)
{
    const LoopMode mode = m_robot.mode;
    const int code = mode == LoopMode::EStop      ? igtl::StatusMessage::STATUS_PANICK_MODE
                     : mode == LoopMode::SafeHold ? igtl::StatusMessage::STATUS_NOT_READY
                                                  : igtl::StatusMessage::STATUS_OK;
    const Stamp t = stamp("CoilPilot", wall);
    return {statusMessage("CoilPilot", code, mode == LoopMode::EStop ? "E-STOP" : "", toString(mode), t),
            {{"Status", code == igtl::StatusMessage::STATUS_OK ? "OK" : toString(mode)},
             {"Mode", toString(mode)},
             {"Timestamp", stampText(t)}}};
}

std::pair<std::string, IgtlServer::Metadata> IgtlServer::path(std::chrono::system_clock::time_point wall)
{
    const Stamp t = stamp("CoilPilotPath", wall);
    return {polyline("CoilPilotPath", m_path, true, t),
            {{"Units", "mm"}, {"Frame", "Base"}, {"Points", std::to_string(m_path.size())}, {"Timestamp", stampText(t)}}};
}

std::pair<std::string, IgtlServer::Metadata> IgtlServer::targets(std::chrono::system_clock::time_point wall,
                                                                 const std::vector<Eigen::Vector3d> &points)
{
    const Stamp t = stamp("CoilPilotTargets", wall);
    return {pointList("CoilPilotTargets", points, t),
            {{"Units", "mm"}, {"Frame", "Base"}, {"Timestamp", stampText(t)}}};
}

std::pair<std::string, IgtlServer::Metadata> IgtlServer::backbone(std::chrono::system_clock::time_point wall)
{
    const Stamp t = stamp("CoilPilotBackbone", wall);
    return {polyline("CoilPilotBackbone", m_robot.backboneMm, false, t),
            {{"Units", "mm"}, {"Frame", "Base"}, {"Timestamp", stampText(t)}}};
}

bool IgtlServer::deliver(Client &client, const std::string &message, const Metadata &metadata)
{
    if (client.socket->state() != QAbstractSocket::ConnectedState)
        return false;
    if (client.socket->bytesToWrite() > kMaxBacklogBytes) {
        client.socket->abort(); // it stopped reading: let it go rather than hold its data
        return false;
    }
    const std::string bytes = client.version == 2 ? igtlVersion2(message, metadata, client.nextId++) : message;
    client.socket->write(bytes.data(), qint64(bytes.size()));
    return true;
}

void IgtlServer::send(const std::string &message, const Metadata &metadata)
{
    for (const auto &client : m_clients)
        deliver(*client, message, metadata);
}

void IgtlServer::setPath(std::vector<Eigen::Vector3d> pathMm)
{
    if (pathMm == m_path)
        return;
    m_path = std::move(pathMm);
    if (!m_path.empty() && !m_clients.empty()) {
        const auto [message, metadata] = path(std::chrono::system_clock::now());
        send(message, metadata);
    }
}

void IgtlServer::publish(const RobotBroadcast &robot, Timestamp now)
{
    m_robot = robot;
    if (m_clients.empty())
        return;
    const auto wall = wallOf(robot);
    const auto sendNow = [this](const std::pair<std::string, Metadata> &m) { send(m.first, m.second); };
    if (!m_lastMode || *m_lastMode != robot.mode || !m_lastStatus || now - *m_lastStatus >= kStatusPeriod) {
        sendNow(status(wall));
        m_lastMode = robot.mode;
        m_lastStatus = now;
    }
    if (!m_lastPlan || now - *m_lastPlan >= kPlanPeriod) {
        if (moved(robot.targetsMm, m_sentTargets)) {
            m_sentTargets = robot.targetsMm;
            sendNow(targets(wall, m_sentTargets));
        }
        if (!robot.backboneMm.empty())
            sendNow(backbone(wall));
        m_lastPlan = now;
    }
    if (m_lastPose && now - *m_lastPose < kPosePeriod)
        return;
    m_lastPose = now;
    if (robot.tipValid)
        sendNow(tip(wall));
    if (robot.haveGoal)
        sendNow(goal(wall));
}

} // namespace coil::devices
