// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "sessiondata.h"

#include "core/result.h"

#include <Eigen/Core>

#include <QString>

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

class QSqlDatabase;
class QSqlQuery;

namespace coil::devices {

/// The session file's schema version. A reader refuses a newer file: its columns may
/// mean something this build does not know. 1: every sample in one table, `samples`; 2 (written
/// since issue 30): `ticks`, one row per tick, and `states`, one row per change of what holds
/// still between device frames, with a view `samples` that joins them as 1 had it. Both read.
inline constexpr int kSessionSchema = 2;

/// What a session is, stored once at its start.
struct SessionInfo {
    int schema = kSessionSchema;
    std::string appVersion;
    std::string command;             ///< "console", "trace", "implant"
    std::string clock = "real";      ///< "real" (wall time) or "virtual" (simulated, headless)
    std::int64_t startUtcMs = 0;     ///< the wall clock at session time 0
    std::uint64_t seed = 0;
    double trackerRateHz = 0.0;      ///< the tracker's nominal frame rate
    std::string profileSource;       ///< where the bench profile came from
    std::string profileJson;         ///< the bench profile as it was read
    /// The recorder closed the file (true) or never did: a crash, a kill, a power cut
    /// (false); none in a session older than the mark.
    std::optional<bool> closed;
    std::vector<Eigen::Vector3d> plateTargetsMm; ///< the targets in use, in {S}
};

/// A device's lifecycle change, as recorded.
struct DeviceChange {
    Timestamp time{};
    std::string role;
    DeviceState state = DeviceState::Disconnected;
    std::string reason;
};

/// One SQLite file per session (WAL, so that it can be read while it is written). Every
/// tick's sample; the devices' readings, stored when they change; events. The tables are
/// meant to be read by people too (`sqlite3 run.coilsession 'select t, p1 from samples'`):
/// times are session nanoseconds in `t`, units are in the column names' documentation
/// (devices/README.md, "Session files").
///
/// Threads: a writer or reader is used on the thread that made it.
class SessionWriter {
public:
    /// Creates `path` (never overwrites: an existing file is an error naming it) and writes
    /// the schema and `info`. On an error (a full disk, a read-only folder) no file is left.
    static Result<std::unique_ptr<SessionWriter>> create(const QString &path, const SessionInfo &info);
    ~SessionWriter();
    SessionWriter(const SessionWriter &) = delete;
    SessionWriter &operator=(const SessionWriter &) = delete;

    /// Appends in one transaction, committed (and synced) before it returns: after a crash
    /// the file holds everything appended before.
    Status append(const std::vector<TickRecord> &ticks, const std::vector<SessionEvent> &events);
    /// Sets one header value (a fact learnt after the start, such as the tracker's rate).
    Status setMeta(const std::string &key, const std::string &value);

    std::uint64_t samplesWritten() const { return m_samples; }
    const QString &path() const { return m_path; }

private:
    SessionWriter(QString path, QString connection);
    /// create() after its checks: makes the file; on an error the caller removes it.
    static Result<std::unique_ptr<SessionWriter>> build(const QString &path, const SessionInfo &info);
    Status exec(const char *sql);

    QString m_path;
    QString m_connection;
    std::uint64_t m_samples = 0;
    struct Last; ///< what was last written per stream, to store changes only
    std::unique_ptr<Last> m_last;
};

/// Reads a session file, also one being written. Opening reads the header, the events and
/// the device changes (all small); samples and device streams are looked up by time on
/// demand, so a long session opens at once.
class SessionReader {
public:
    /// The error names the file and says what is wrong: not a session, truncated or
    /// corrupt, or written by a newer CoilPilot.
    static Result<std::unique_ptr<SessionReader>> open(const QString &path);
    ~SessionReader();
    SessionReader(const SessionReader &) = delete;
    SessionReader &operator=(const SessionReader &) = delete;

    const SessionInfo &info() const { return m_info; }
    const QString &path() const { return m_path; }
    /// The first and last sample's time; both zero in a session without samples.
    Timestamp firstTime() const { return m_first; }
    Timestamp lastTime() const { return m_last; }
    /// Every event, in time order.
    const std::vector<SessionEvent> &events() const { return m_events; }
    const std::vector<DeviceChange> &deviceChanges() const { return m_deviceChanges; }

    /// SQLite's own check of the whole file (reads every page: seconds for a long session).
    Status check();
    /// The same check of every table but the samples, for a reader that walks every sample
    /// anyway (a damaged page of them fails the walk): half the time over an hour.
    Status checkAllButSamples();

    /// The newest sample at or before `t` (the first one before the first), with its
    /// ground truth when the bench was simulated.
    Result<TickRecord> sampleAt(Timestamp t);
    /// Every sample in order; `visit` returns false to stop. The error names the file.
    Status forEachSample(const std::function<bool(const LoopSample &, const std::optional<GroundTruth> &)> &visit);
    /// The same with only the named columns of the samples table read (devices/README.md,
    /// "Session files"); every other field keeps its default, the plate's shapes too. A walk
    /// that needs a third of the columns takes well under half the time over a long session.
    /// A name that is not a column is an error.
    Status forEachSample(const std::vector<std::string> &columns,
                         const std::function<bool(const LoopSample &, const std::optional<GroundTruth> &)> &visit);

    /// The samples at which one of the named columns changes (the first sample too), as
    /// forEachSample(columns) gives them, the rows that repeat the one before left out by
    /// SQLite itself: the walk over an hour's modes decodes only their changes.
    Status forEachChange(const std::vector<std::string> &columns,
                         const std::function<bool(const LoopSample &, const std::optional<GroundTruth> &)> &visit);

    // The device streams, for the replay devices.
    /// The telemetry the loop had at `t`; none before the first frame.
    Result<std::optional<PressureTelemetry>> telemetryAt(Timestamp t);
    /// The pose of `tool` the loop had at `t`; none before the first.
    Result<std::optional<ToolPose>> poseAt(const std::string &tool, Timestamp t);
    /// The torque samples the loop took in (after, upTo].
    Result<std::vector<TorqueSample>> torqueIn(Timestamp after, Timestamp upTo);
    /// The handle's battery at `t`.
    Result<double> batteryAt(Timestamp t);
    /// Every recorded pose in order: the tick the loop saw it at, the tool, the pose.
    Status forEachPose(const std::function<void(Timestamp, const std::string &, const ToolPose &)> &visit);
    /// The tools with recorded poses.
    const std::vector<std::string> &tools() const { return m_tools; }

    /// The tables and their rows, for export: `header(columns)` once, then `row(values)` per
    /// row in time order (an empty string for NULL).
    static const std::vector<std::string> &tableNames();
    Status forEachRow(const std::string &table, const std::function<void(const std::vector<QString> &)> &header,
                      const std::function<void(const std::vector<QString> &)> &row);

private:
    SessionReader(QString path, QString connection);
    /// open() with its -wal read (`live`) or not (immutable).
    static Result<std::unique_ptr<SessionReader>> openAs(const QString &path, bool live);
    Error fail(const std::string &what) const;
    Status walkSamples(const std::vector<std::string> &columns, bool changesOnly,
                       const std::function<bool(const LoopSample &, const std::optional<GroundTruth> &)> &visit);
    Status quickCheck(const QString &pragma);
    /// Runs a prepared query and decodes its first row; none when it has no row.
    template <typename T, typename Decode>
    Result<std::optional<T>> first(QSqlQuery &q, Decode decode) const;

    QString m_path;
    QString m_connection;
    SessionInfo m_info;
    Timestamp m_first{};
    Timestamp m_last{};
    std::vector<SessionEvent> m_events;
    std::vector<DeviceChange> m_deviceChanges;
    std::vector<std::string> m_tools;
    struct Queries;
    std::unique_ptr<Queries> m_q;
};

/// For names in the file: the enum whose toString() is `name`.
std::optional<LoopMode> loopModeFromString(const std::string &name);
std::optional<PumpState> pumpStateFromString(const std::string &name);
std::optional<ProcedureState> procedureStateFromString(const std::string &name);
std::optional<PoseStatus> poseStatusFromString(const std::string &name);
std::optional<DeviceState> deviceStateFromString(const std::string &name);
std::optional<Severity> severityFromString(const std::string &name);

} // namespace coil::devices
