// SPDX-License-Identifier: BSD-3-Clause
#include "igtlserver.h"

#include <igtlStatusMessage.h>
#include <igtlTimeStamp.h>
#include <igtlTransformMessage.h>

#include <QTcpServer>
#include <QTcpSocket>

#include <algorithm>

namespace coil::devices {

namespace {

using namespace std::chrono_literals;
constexpr auto kPosePeriod = 33ms;   // 30 Hz is what a display needs
constexpr auto kStatusPeriod = 1000ms;
constexpr qint64 kMaxBacklogBytes = 64 * 1024; // about a second of everything: beyond, a stuck client

std::string packed(igtl::MessageBase *m, std::pair<std::uint32_t, std::uint32_t> time)
{
    igtl::TimeStamp::Pointer ts = igtl::TimeStamp::New();
    ts->SetTime(time.first, time.second);
    m->SetTimeStamp(ts);
    m->Pack();
    return std::string(static_cast<const char *>(m->GetPackPointer()), std::size_t(m->GetPackSize()));
}

using Stamp = std::pair<std::uint32_t, std::uint32_t>; // seconds since 1970, nanoseconds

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

std::string status(LoopMode mode, Stamp time)
{
    igtl::StatusMessage::Pointer m = igtl::StatusMessage::New();
    m->SetDeviceName("CoilPilot");
    const int code = mode == LoopMode::EStop      ? igtl::StatusMessage::STATUS_PANICK_MODE
                     : mode == LoopMode::SafeHold ? igtl::StatusMessage::STATUS_NOT_READY
                                                  : igtl::StatusMessage::STATUS_OK;
    m->SetCode(code);
    m->SetSubCode(0);
    m->SetErrorName(mode == LoopMode::EStop ? "E-STOP" : "");
    m->SetStatusString(toString(mode));
    return packed(m, time);
}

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
    connect(m_server.get(), &QTcpServer::newConnection, this, [this] {
        while (QTcpSocket *client = m_server->nextPendingConnection()) {
            client->setSocketOption(QAbstractSocket::LowDelayOption, 1);
            m_clients.push_back(client);
            m_lastStatus.reset(); // a newcomer hears the mode at once
            connect(client, &QTcpSocket::disconnected, this, [this, client] {
                std::erase(m_clients, client);
                client->deleteLater();
            });
            connect(client, &QTcpSocket::readyRead, client, [client] { client->readAll(); }); // said to deaf ears
        }
    });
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

void IgtlServer::send(const std::string &message)
{
    for (QTcpSocket *client : std::vector<QTcpSocket *>(m_clients)) {
        if (client->bytesToWrite() > kMaxBacklogBytes) {
            client->abort(); // it stopped reading: let it go rather than hold its data
            continue;
        }
        client->write(message.data(), qint64(message.size()));
    }
}

void IgtlServer::publish(const RobotBroadcast &robot, Timestamp now)
{
    if (m_clients.empty())
        return;
    const auto wall = robot.sampledAt == std::chrono::system_clock::time_point{} ? std::chrono::system_clock::now()
                                                                                 : robot.sampledAt;
    if (!m_lastMode || *m_lastMode != robot.mode || !m_lastStatus || now - *m_lastStatus >= kStatusPeriod) {
        send(status(robot.mode, stamp("CoilPilot", wall)));
        m_lastMode = robot.mode;
        m_lastStatus = now;
    }
    if (m_lastPose && now - *m_lastPose < kPosePeriod)
        return;
    m_lastPose = now;
    if (robot.tipValid) {
        const auto measured = wall - std::chrono::duration_cast<std::chrono::system_clock::duration>(robot.tipAge);
        send(transform("TipToBase", robot.tipToBase, stamp("TipToBase", measured)));
    }
    if (robot.haveGoal)
        send(transform("GoalToBase", Eigen::Isometry3d(Eigen::Translation3d(robot.goalMm)), stamp("GoalToBase", wall)));
}

} // namespace coil::devices
