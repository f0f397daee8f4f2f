// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "core/loopstate.h"
#include "core/result.h"

#include <Eigen/Geometry>

#include <QObject>

#include <memory>
#include <optional>
#include <string>
#include <vector>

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
};

/// An OpenIGTLink server (protocols/openigtlink.md) that streams the robot to every client
/// that connects (3D Slicer's OpenIGTLinkIF, PLUS, the example ReceiveClient): TRANSFORM
/// "TipToBase" (while the tip is tracked) and "GoalToBase" (while there is a goal), at most
/// 30 times a second, and STATUS "CoilPilot" with the mode (OK, or PANIC in E-STOP, and
/// not ready in SAFE HOLD) when it changes and every second. It only sends: nothing a
/// client says can move the robot. Clients that lag behind by more than a second of data
/// are dropped. Threads: the thread that made it (the GUI thread), with its event loop.
class IgtlServer : public QObject {
    Q_OBJECT
public:
    /// Listens on `port` (18944 is Slicer's default); the error names the port and why.
    static Result<std::unique_ptr<IgtlServer>> listen(quint16 port);
    ~IgtlServer() override;

    quint16 port() const;
    int clients() const { return int(m_clients.size()); }
    /// Sends what is due at `now` (a steady clock), to every client.
    void publish(const RobotBroadcast &robot, Timestamp now);

private:
    explicit IgtlServer(std::unique_ptr<QTcpServer> server);
    void send(const std::string &message);

    std::unique_ptr<QTcpServer> m_server;
    std::vector<QTcpSocket *> m_clients; ///< children of m_server
    std::optional<Timestamp> m_lastPose;
    std::optional<Timestamp> m_lastStatus;
    std::optional<LoopMode> m_lastMode;
};

} // namespace coil::devices
