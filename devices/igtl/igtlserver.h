// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "core/loopstate.h"
#include "core/result.h"

#include <Eigen/Geometry>

#include <QObject>

#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

class QHostAddress;
class QTcpServer;
class QTcpSocket;

namespace coil::devices {

/// What the console tells 3D Slicer (OpenIGTLinkIF) about the robot, in {B}.
struct RobotBroadcast {
    Eigen::Isometry3d tipToBase = Eigen::Isometry3d::Identity();
    bool tipValid = false;
    Eigen::Vector3d goalMm = Eigen::Vector3d::Zero();
    bool haveGoal = false;
    LoopMode mode = LoopMode::Idle;
    /// When the loop sampled this, by the wall clock: every message's time stamp, which
    /// Slicer shows and records. The default (the epoch) stands for the time of sending.
    std::chrono::system_clock::time_point sampledAt{};
    /// How old the tip's reading was then: TipToBase is stamped with the reading's time.
    std::chrono::nanoseconds tipAge{0};
};

/// An OpenIGTLink server (protocols/openigtlink.md) that streams the robot to every client
/// that connects (3D Slicer's OpenIGTLinkIF, PLUS, the example ReceiveClient): TRANSFORM
/// "TipToBase" (while the tip is tracked) and "GoalToBase" (while there is a goal), at most
/// 30 times a second, and STATUS "CoilPilot" with the mode (OK, or PANIC in E-STOP, and
/// not ready in SAFE HOLD) when it changes and every second, each message stamped with
/// the sample's wall-clock time (never decreasing per device name). It only sends: nothing
/// a client says can move the robot; still, it listens on loopback unless told otherwise,
/// since anyone who can connect sees where the robot is. Clients that lag behind by more
/// than a second of data are dropped. Threads: the thread that made it (the GUI thread), with its event loop.
class IgtlServer : public QObject {
    Q_OBJECT
public:
    /// Listens on `address` and `port` (18944 is Slicer's default; 0 picks a free one); the
    /// error names both and why.
    static Result<std::unique_ptr<IgtlServer>> listen(quint16 port, const QHostAddress &address);
    /// Listens on loopback (127.0.0.1: this computer only), as the console does unless the
    /// operator opens it up. Slicer's OpenIGTLinkIF and the library's clients dial IPv4.
    static Result<std::unique_ptr<IgtlServer>> listen(quint16 port);
    ~IgtlServer() override;

    quint16 port() const;
    QHostAddress address() const;
    int clients() const { return int(m_clients.size()); }
    /// Sends what is due at `now` (a steady clock), to every client.
    void publish(const RobotBroadcast &robot, Timestamp now);

private:
    explicit IgtlServer(std::unique_ptr<QTcpServer> server);
    void send(const std::string &message);
    /// `wall` as a message's time stamp, no earlier than the last one sent under `device`.
    std::pair<std::uint32_t, std::uint32_t> stamp(const std::string &device, std::chrono::system_clock::time_point wall);

    std::unique_ptr<QTcpServer> m_server;
    std::vector<QTcpSocket *> m_clients; ///< children of m_server
    std::optional<Timestamp> m_lastPose;
    std::optional<Timestamp> m_lastStatus;
    std::optional<LoopMode> m_lastMode;
    std::map<std::string, std::chrono::nanoseconds> m_lastStamp; ///< by device name, since 1970
};

} // namespace coil::devices
