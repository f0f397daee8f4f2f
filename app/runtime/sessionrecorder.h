// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "app/runtime/realtime.h"
#include "devices/session/sessionfile.h"

#include "core/result.h"

#include <QString>

class QThread;

#include <condition_variable>
#include <memory>
#include <mutex>

#include <optional>
#include <string>
#include <vector>

namespace coil::devices {
struct BenchProfile;
}

namespace coil::app {

/// The header of a session recorded with `profile` by `command` ("console", "trace", …).
devices::SessionInfo sessionInfo(const devices::BenchProfile &profile, const QString &profileSource,
                                 const std::string &command, bool virtualClock, std::uint64_t seed,
                                 double trackerRateHz);

/// Figures of a recording, for the benchmarks and the closing summary.
struct RecorderStats {
    std::uint64_t samplesQueued = 0;
    std::uint64_t samplesWritten = 0;
    std::uint64_t eventsWritten = 0;
    std::uint64_t batches = 0;
    double maxBatchMs = 0.0;     ///< the longest write-and-commit
    std::size_t maxBacklog = 0;  ///< the most samples ever waiting
};

/// The recorder thread ("coilpilot-recorder"): takes every tick and event from any thread
/// without blocking on the disk, and writes them to the session file in one transaction
/// every 100 ms, so that a crash or a kill loses at most the last batch and readers see the
/// file grow. Nothing is ever dropped: the queue grows while the disk is slow.
///
/// Threads: record(), event(), setMeta(), stats() and takeError() from any thread; the
/// owner's thread makes and destroys it.
class SessionRecorder {
public:
    static constexpr int kBatchPeriodMs = 100;

    /// Creates the file (never over another) and starts the thread; the error names the file.
    static Result<std::unique_ptr<SessionRecorder>> start(const QString &path, const devices::SessionInfo &info);
    /// Writes what is queued and closes the file.
    ~SessionRecorder();
    SessionRecorder(const SessionRecorder &) = delete;
    SessionRecorder &operator=(const SessionRecorder &) = delete;

    void record(devices::TickRecord tick);
    void event(devices::SessionEvent event);
    void setMeta(std::string key, std::string value);

    /// Writes everything queued so far and waits for it; returns the first write error.
    Status flush();
    /// A write error not reported yet (the recording stops at the first one).
    std::optional<std::string> takeError();
    RecorderStats stats() const;
    const QString &path() const { return m_path; }

private:
    explicit SessionRecorder(QString path);
    void run(devices::SessionInfo info);

    QString m_path;
    std::unique_ptr<QThread> m_thread;
    mutable PiMutex m_mutex;                ///< the control thread records under it: no inversion
    std::condition_variable_any m_wake;     ///< to the thread: stop, or flush now
    std::condition_variable_any m_written;  ///< from the thread: a batch is on disk
    std::vector<devices::TickRecord> m_ticks;
    std::vector<devices::SessionEvent> m_events;
    std::vector<std::pair<std::string, std::string>> m_meta;
    bool m_stop = false;
    bool m_flushNow = false;
    std::uint64_t m_queuedTotal = 0;   ///< ticks and events ever queued
    std::uint64_t m_writtenTotal = 0;  ///< ticks and events ever written
    bool m_created = false;
    std::optional<std::string> m_createError;
    std::optional<std::string> m_error;
    bool m_errorReported = false;
    RecorderStats m_stats;
};

} // namespace coil::app
