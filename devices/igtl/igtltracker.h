// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "devices/posetracker.h"

#include <QJsonObject>
#include <QString>

#include <map>
#include <memory>
#include <vector>

class QTcpSocket;

namespace coil::devices {

struct IgtlFrame;

/// Tracking over OpenIGTLink (protocols/openigtlink.md; devices/README.md) from PLUS Server
/// or 3D Slicer: TRANSFORM, POSITION, TDATA and QTDATA (asked for with STT_TDATA and
/// STT_QTDATA on connecting), in header version 1 or 2, their device or element names
/// mapped to the profile's tools ("TipToTracker" → "Tip"). A tool the sender marks not seen
/// (v2 metadata TransformStatus INVALID …) is a dropout, counted `unseen`; a damaged message
/// is counted and skipped, a stream out of step is hung up; names and types that are not
/// tracked are named in the link's last problem. A lost or silent server is dialled again
/// with back-off while the poses age into Missing. Threads: the control thread; the socket
/// progresses in its event loop (ControlLoop runs one between ticks; `probe` and the tests
/// process events as they poll).
class IgtlTracker final : public PoseTracker {
public:
    struct Settings {
        QString host = QStringLiteral("localhost");
        quint16 port = 18944;
        std::map<std::string, std::string> tools; ///< device name → tool name
        double rateHz = 40.0;
        int staleMs = 100;
        int silenceMs = 1000;
    };
    /// From `devices.tracker`: `host`, `port`, `tools` ({"TipToTracker": "Tip", …}; by
    /// default "<tool>ToTracker" for the profile's tools), `rateHz`; errors name the field.
    static Result<Settings> settingsFrom(const QJsonObject &json, const std::vector<std::string> &defaultTools);

    explicit IgtlTracker(Settings settings);
    ~IgtlTracker() override;

    std::vector<std::string> tools() const override;
    ToolPose latest(const std::string &tool) const override;
    double nominalRateHz() const override { return m_settings.rateHz; }
    LinkHealth linkHealth() const override { return m_health; }
    bool linked() const;
    /// Connections lost (and made again) since connect().
    std::uint64_t reconnects() const { return m_reconnects; }
    std::uint64_t messages() const { return m_messages; }
    /// Device (or TDATA element) names of poses that arrived but that the profile does not map (at most 8).
    const std::vector<std::string> &unmappedDevices() const { return m_unmapped; }
    /// Types of messages that arrived and are not tracking data (IMAGE, STRING …; at most 8).
    const std::vector<std::string> &unsupportedTypes() const { return m_unsupported; }
    /// The wait before the next dial after a loss (100 ms to 2 s).
    std::chrono::milliseconds backoff() const { return m_backoff; }

protected:
    Status onConnect() override;
    void onDisconnect() override;
    void onPoll(Timestamp now) override;

private:
    void dial(Timestamp now);
    void drop(const std::string &why, Timestamp now);
    /// Takes every whole message from the buffer; false when the stream cannot be trusted.
    bool readMessages(Timestamp now);
    void take(const IgtlFrame &frame, Timestamp now);
    /// STT_TDATA and STT_QTDATA, once the connection is up.
    void askForTrackingData();

    Settings m_settings;
    std::unique_ptr<QTcpSocket> m_socket;
    std::string m_buffer;
    std::map<std::string, ToolPose> m_poses; ///< by tool name
    LinkHealth m_health;
    Timestamp m_now{};
    Timestamp m_nextDial{};
    Timestamp m_lastMessage{};
    std::chrono::milliseconds m_backoff{100};
    bool m_wasLinked = false;  ///< this socket reached ConnectedState
    bool m_goodOnLink = false; ///< and delivered a valid message
    Timestamp m_linkedAt{};
    std::vector<std::string> m_unmapped;
    std::vector<std::string> m_unsupported; ///< message types that are not tracking data (at most 8)
    std::map<std::string, std::uint64_t> m_unseenBy; ///< by tool name as sent
    std::uint64_t m_reconnects = 0;
    std::uint64_t m_messages = 0;
    std::uint32_t m_frame = 0;
};

} // namespace coil::devices
