// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "combinedapi.h"

#include "devices/posetracker.h"

#include <QJsonObject>
#include <QString>

#include <memory>
#include <vector>

class QSerialPort;

namespace coil::devices {

/// The NDI Aurora over serial (protocols/ndi-combined-api.md). connect() opens the port at
/// 9600 baud and resets the tracker; every poll then moves the bring-up on by one reply,
/// never waiting — INIT, COMM to the working rate, freeing stale port handles, PINIT and
/// PENA for each, TSTART — and, once tracking, asks for a frame (BX, or TX as a fallback)
/// at the tracker's rate. Every reply's CRC is checked; a bad one is counted and dropped.
/// A pose is Valid only when the tracker says so, its port is in the volume and its frame
/// number is newer than `staleMs` ago: missing, out-of-volume and stale poses are never
/// shown as fresh. Threads: the control thread, which also makes the port (in connect()).
class AuroraTracker final : public PoseTracker {
public:
    struct Settings {
        QString port;
        qint32 baud = 115200;          ///< the working rate COMM switches to
        bool binary = true;            ///< BX:0001; false: TX:0001
        bool resetByNul = false;       ///< a NUL byte instead of a BREAK (emulators: a BREAK does not cross a pseudo-terminal)
        std::vector<std::string> tools = {"Tip", "Plate"}; ///< names of the port handles, in the order the tracker enables them
        double rateHz = 40.0;
        int resetMs = 7000;            ///< the tracker's own reset time
        int replyMs = 500;             ///< any other reply
        int staleMs = 100;             ///< a pose whose frame has not changed for this long is Missing
    };
    /// From `devices.tracker`: `port` (required), `baud`, `mode` ("bx" or "tx"), `reset`
    /// ("break" or "nul"), `tools` (names), `rateHz`; errors name the field.
    static Result<Settings> settingsFrom(const QJsonObject &json, const std::vector<std::string> &defaultTools);

    struct LinkStats {
        std::uint64_t frames = 0;       ///< tracking replies read
        std::uint64_t crcErrors = 0;
        std::uint64_t badReplies = 0;   ///< garbled, truncated, unexpected
        std::uint64_t timeouts = 0;     ///< a request that got no reply in time (asked again)
        std::uint64_t errorReplies = 0; ///< ERRORnn
        std::string lastProblem;
        std::string phase = "closed";   ///< where the bring-up is
    };

    explicit AuroraTracker(Settings settings);
    ~AuroraTracker() override;

    std::vector<std::string> tools() const override { return m_settings.tools; }
    ToolPose latest(const std::string &tool) const override;
    double nominalRateHz() const override { return m_settings.rateHz; }
    const LinkStats &stats() const { return m_stats; }
    LinkHealth linkHealth() const override
    {
        return {m_stats.crcErrors + m_stats.badReplies, m_stats.timeouts, m_stats.errorReplies, m_stats.lastProblem};
    }
    /// Tracking: the bring-up is done and frames come.
    bool tracking() const { return m_phase == Phase::Tracking; }

protected:
    Status onConnect() override;
    void onDisconnect() override;
    void onPoll(Timestamp now) override;

private:
    enum class Phase { Reset, Init, Comm, Switch, FreeStale, InitHandles, EnableHandles, Start, Tracking };
    void request(const std::string &commandAndArgs, Timestamp now);
    /// The next whole reply in the buffer, if any: text up to '\r', or a whole BX.
    std::optional<std::string> nextReply();
    void onReply(const std::string &reply, Timestamp now);
    /// A tracking frame, from BX or TX: the poses it gives, their frame numbers' ages.
    void applyFrame(const ndi::TrackingFrame &frame, Timestamp now);
    void fail(const std::string &why);
    void enter(Phase phase, Timestamp now);

    Settings m_settings;
    std::unique_ptr<QSerialPort> m_port;
    std::string m_buffer;
    Phase m_phase = Phase::Reset;
    Timestamp m_now{};
    Timestamp m_asked{};       ///< when the outstanding request went out
    Timestamp m_phaseSince{};
    bool m_waiting = false;    ///< a request is outstanding
    std::string m_asking;      ///< its command, for messages
    std::vector<int> m_pending; ///< port handles still to free, initialise or enable
    std::vector<int> m_handles; ///< enabled, in order: m_handles[i] is tools[i]
    std::vector<ToolPose> m_poses;
    std::vector<Timestamp> m_frameSeen; ///< when each handle's frame number last changed
    Timestamp m_lastFrameAt{};
    LinkStats m_stats;
};

} // namespace coil::devices
