// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "pumpprotocol.h"

#include "devices/pressurecontroller.h"

#include <QJsonObject>
#include <QString>

#include <atomic>
#include <memory>
#include <mutex>

class QSerialPort;

namespace coil::devices {

/// The real pump controller over USB serial (QSerialPort), speaking
/// protocols/pump-controller.md: HELLO and its identity, set points, the heartbeat, VENT,
/// ESTOP and CLEAR; telemetry read every tick without blocking. Bad lines (truncated,
/// garbled, overlong) are counted and dropped, never waited on; a link that fails or goes
/// silent is a Fault with the reason, and the loop holds.
///
/// Threads: the control thread, which also makes the port (in connect()); emergencyStop()
/// from any thread writes ESTOP to the port's file descriptor directly, under its own lock.
class SerialPumpController final : public PressureController {
public:
    struct Settings {
        QString port;                 ///< "/dev/ttyACM0"
        qint32 baud = 115200;         ///< USB CDC ignores it; a UART bridge does not
        int telemetryRateHz = 100;
        int handshakeMs = 300;        ///< HELLO retried with back-off within this time
        int silenceMs = 250;          ///< no line at all for this long: Fault
    };
    /// From the profile's `devices.pressure` object: `port` (required), `baud`,
    /// `telemetryRateHz`, `handshakeMs`, `silenceMs`; errors name the field.
    static Result<Settings> settingsFrom(const QJsonObject &json);

    /// What came over the link, for `coilpilot probe` and the devices panel.
    struct LinkStats {
        std::uint64_t lines = 0;          ///< lines read, good or bad
        std::uint64_t telemetryFrames = 0;
        std::uint64_t badLines = 0;       ///< not a report, or a report that does not parse
        std::uint64_t refusals = 0;       ///< ERR replies
        std::uint64_t events = 0;         ///< EVT reports
        std::string lastProblem;          ///< the newest bad line's or refusal's reason
        std::string firstRefusal;         ///< the first ERR since connect(): what set a FAULT off
        std::string firmware;             ///< from the identity
    };

    explicit SerialPumpController(Settings settings);
    ~SerialPumpController() override;

    void setSetpoints(const Eigen::Vector3d &pressuresKPa) override;
    void sendHeartbeat(std::uint32_t sequence) override;
    void vent() override;
    void clearFault() override;
    void emergencyStop() override;
    PressureTelemetry telemetry() const override { return m_telemetry; }

    const LinkStats &stats() const { return m_stats; }
    LinkHealth linkHealth() const override { return {m_stats.badLines, 0, m_stats.refusals, m_stats.lastProblem}; }

protected:
    Status onConnect() override;
    void onDisconnect() override;
    void onPoll(Timestamp now) override;

private:
    void send(const pump::Command &command);
    /// Reads what has arrived, without waiting; false when the link itself failed.
    bool readLines(const std::function<void(std::string_view)> &line);
    void handle(std::string_view line, Timestamp now);

    Settings m_settings;
    std::unique_ptr<QSerialPort> m_port;
    std::string m_partial; ///< bytes of a line not yet ended
    bool m_overlong = false; ///< inside a line already too long: dropped up to its '\n'
    PressureTelemetry m_telemetry;
    LinkStats m_stats;
    Eigen::Vector3d m_lastSent = Eigen::Vector3d::Constant(-1.0);
    Timestamp m_lastSentAt{};
    Timestamp m_now{};
    Timestamp m_lastLineAt{};
    bool m_heardAnything = false;

    std::mutex m_fdMutex; ///< guards m_fd against emergencyStop() from another thread
    int m_fd = -1;
    std::atomic<bool> m_estopRequested{false};
};

} // namespace coil::devices
