// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "core/loopstate.h"
#include "core/result.h"

#include <Eigen/Geometry>

#include <QObject>

#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

class QHostAddress;
class QTcpServer;
class QTcpSocket;

namespace coil::devices {

struct IgtlFrame;

/// Landmarks a client sent (3D Slicer pushing a markups node or a model), as received.
struct IgtlLandmarks {
    std::string type;   ///< POINT or POLYDATA
    std::string device; ///< the name they came under
    std::string peer;   ///< the client's address and port
    std::vector<std::pair<std::string, Eigen::Vector3d>> points; ///< name (POINT) and position, the sender's frame, mm
};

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
    std::vector<Eigen::Vector3d> backboneMm; ///< the model's backbone, base to tip
    std::vector<Eigen::Vector3d> targetsMm;  ///< the anchor targets now (they move with the plate)
};

/// An OpenIGTLink server (protocols/openigtlink.md) for every client that connects (3D
/// Slicer's OpenIGTLinkIF, PLUS, the library's example clients). It streams TRANSFORM
/// "TipToBase" (while the tip is tracked) and "GoalToBase" (while there is a goal), at most
/// 30 times a second; STATUS "CoilPilot" with the mode (OK, or PANIC in E-STOP, and not
/// ready in SAFE HOLD) on connecting, when it changes and every second; the plan: POLYDATA
/// "CoilPilotPath" (the path as a closed line) on connecting and whenever it changes, POINT
/// "CoilPilotTargets" (the anchor targets, which move with the plate) on connecting and when
/// they move, at most 5 times a second; and POLYDATA "CoilPilotBackbone" 5 times a second.
/// It answers GET_TRANS (GET_TRANSFORM), GET_STATUS, GET_POLYDATA, GET_POINT and GET_CAPABIL (with
/// CAPABILITY; a peer's own CAPABILITY is answered too), an unknown name with STATUS
/// NOT_FOUND. POINT or POLYDATA under the configured name are landmarks (takeLandmarks()). A
/// peer that spoke header version 2 (OpenIGTLink 3) is answered and streamed in
/// version 2 with metadata (status, units, frame, time stamp); any other in version 1. Each
/// message is stamped with the sample's wall-clock time (never decreasing per device name).
/// Nothing a client says can move the robot; still, it listens on loopback unless told
/// otherwise, since anyone who can connect sees where the robot is. A client that lags
/// behind by more than a second of data, or whose stream is not OpenIGTLink, is dropped.
/// Threads: the thread that made it (the GUI thread), with its event loop.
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
    /// Why clients that dial IPv4 (Debian's libopenigtlink, the upstream library's example
    /// clients) cannot reach where it listens (an IPv6 address, `::` included); empty when they can.
    std::string reachWarning() const;
    int clients() const { return int(m_clients.size()); }
    /// Queries answered since listening (GET_TRANS …), for the log and the tests.
    std::uint64_t answered() const { return m_answered; }
    /// The path being traced, in {B}: sent to every client now if it changed, and to each newcomer.
    void setPath(std::vector<Eigen::Vector3d> pathMm);
    /// Sends what is due at `now` (a steady clock), to every client.
    void publish(const RobotBroadcast &robot, Timestamp now);
    /// POINT and POLYDATA messages under `device` (from any client) go to `sink`, as they
    /// come: the console offers them as an import, which the operator confirms. Nothing else
    /// a client sends is taken.
    void takeLandmarks(std::string device, std::function<void(const IgtlLandmarks &)> sink);

private:
    struct Client {
        QTcpSocket *socket = nullptr; ///< a child of m_server
        std::string buffer;           ///< what it sent, not yet a whole message
        std::uint16_t version = 1;    ///< the header version it spoke; 1 until it speaks 2
        std::uint32_t nextId = 1;     ///< version 2: the message id
    };
    using Metadata = std::vector<std::pair<std::string, std::string>>;

    explicit IgtlServer(std::unique_ptr<QTcpServer> server);
    void accept();
    void read(Client &client);
    void answer(Client &client, const IgtlFrame &frame);
    /// `message` (version 1) to `client`, in its version; false when the client was dropped.
    bool deliver(Client &client, const std::string &message, const Metadata &metadata);
    void send(const std::string &message, const Metadata &metadata);
    /// `wall` as a message's time stamp, no earlier than the last one sent under `device`.
    std::pair<std::uint32_t, std::uint32_t> stamp(const std::string &device, std::chrono::system_clock::time_point wall);
    std::chrono::system_clock::time_point wallOf(const RobotBroadcast &robot) const;

    // The messages, version 1, with their version-2 metadata.
    std::pair<std::string, Metadata> tip(std::chrono::system_clock::time_point wall);
    std::pair<std::string, Metadata> goal(std::chrono::system_clock::time_point wall);
    std::pair<std::string, Metadata> status(std::chrono::system_clock::time_point wall);
    std::pair<std::string, Metadata> path(std::chrono::system_clock::time_point wall);
    std::pair<std::string, Metadata> targets(std::chrono::system_clock::time_point wall,
                                             const std::vector<Eigen::Vector3d> &points);
    std::pair<std::string, Metadata> backbone(std::chrono::system_clock::time_point wall);

    std::unique_ptr<QTcpServer> m_server;
    std::vector<std::unique_ptr<Client>> m_clients;
    RobotBroadcast m_robot; ///< the last published: what queries are answered with
    std::vector<Eigen::Vector3d> m_path;
    std::vector<Eigen::Vector3d> m_sentTargets; ///< as last streamed to every client
    std::optional<Timestamp> m_lastPose;
    std::optional<Timestamp> m_lastStatus;
    std::optional<Timestamp> m_lastPlan; ///< the moving targets and the backbone
    std::optional<LoopMode> m_lastMode;
    std::map<std::string, std::chrono::nanoseconds> m_lastStamp; ///< by device name, since 1970
    std::uint64_t m_answered = 0;
    std::string m_landmarkDevice;
    std::function<void(const IgtlLandmarks &)> m_landmarkSink;
};

} // namespace coil::devices
