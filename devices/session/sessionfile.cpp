// SPDX-License-Identifier: BSD-3-Clause
#include "sessionfile.h"
#include "sessionpoints.h"

#include "core/files/pathcheck.h"
#include "core/format.h"

#include <QFile>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QSqlDatabase>
#include <QSqlDriver>
#include <QSqlError>
#include <QSqlQuery>
#include <QSqlRecord>
#include <QUrl>
#include <QVariant>

#include <sqlite3.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <limits>
#include <map>
#include <memory>
#include <cstring>
#include <string_view>

#include <fcntl.h>
#include <unistd.h>

namespace coil::devices {

namespace {

std::atomic<std::uint64_t> g_connections{0};

QString nextConnection(const char *kind)
{
    return QStringLiteral("coilpilot-session-%1-%2").arg(QLatin1String(kind)).arg(++g_connections);
}

template <typename E>
std::optional<E> enumFromString(const std::string &name, E last)
{
    for (int i = 0; i <= int(last); ++i)
        if (name == toString(E(i)))
            return E(i);
    return std::nullopt;
}

// What a stored value may be. A REAL column holds a number, or NULL, which is how SQLite
// stores NaN; an INTEGER column an integer in its range; a TEXT column one of its names.
std::optional<double> realOf(const QVariant &v)
{
    if (v.isNull())
        return std::numeric_limits<double>::quiet_NaN();
    if (v.typeId() == QMetaType::Double || v.typeId() == QMetaType::LongLong || v.typeId() == QMetaType::Int)
        return v.toDouble();
    return std::nullopt;
}

std::optional<long long> integerOf(const QVariant &v, long long lo, long long hi)
{
    if (v.isNull() || (v.typeId() != QMetaType::LongLong && v.typeId() != QMetaType::Int))
        return std::nullopt;
    const long long n = v.toLongLong();
    return n >= lo && n <= hi ? std::optional<long long>(n) : std::nullopt;
}

// One column of the samples table: its name, how a tick gives its value and how a value
// goes back into a tick (false: the value is not one this column can hold, `expects` says
// what it can). The list below is the schema, the insert and the select at once.
struct Column {
    const char *name;
    const char *type;
    QVariant (*get)(const TickRecord &);
    bool (*set)(TickRecord &, const QVariant &);
    const char *expects;
};

#define COIL_REAL(NAME, FIELD)                                                                              \
    Column{NAME, "REAL", [](const TickRecord &r) { return QVariant(r.FIELD); },                             \
           [](TickRecord &r, const QVariant &v) {                                                           \
               const auto x = realOf(v);                                                                    \
               if (x)                                                                                       \
                   r.FIELD = *x;                                                                            \
               return bool(x);                                                                              \
           },                                                                                               \
           "a number"}
#define COIL_INT(NAME, FIELD, TYPE, LO, HI)                                                                 \
    Column{NAME, "INTEGER", [](const TickRecord &r) { return QVariant(qlonglong(r.FIELD)); },               \
           [](TickRecord &r, const QVariant &v) {                                                           \
               const auto n = integerOf(v, LO, HI);                                                         \
               if (n)                                                                                       \
                   r.FIELD = TYPE(*n);                                                                      \
               return bool(n);                                                                              \
           },                                                                                               \
           "an integer from " #LO " to " #HI}
#define COIL_BOOL(NAME, FIELD) COIL_INT(NAME, FIELD, bool, 0, 1)
#define COIL_VEC(PREFIX, FIELD)                                                                             \
    COIL_REAL(PREFIX "_x", FIELD.x()), COIL_REAL(PREFIX "_y", FIELD.y()), COIL_REAL(PREFIX "_z", FIELD.z())
#define COIL_TEXT(NAME, FIELD, PARSE)                                                                       \
    Column{NAME, "TEXT", [](const TickRecord &r) { return QVariant(QString::fromLatin1(toString(r.FIELD))); }, \
           [](TickRecord &r, const QVariant &v) {                                                           \
               const auto e = v.typeId() == QMetaType::QString && !v.isNull()                               \
                                  ? PARSE(v.toString().toStdString())                                       \
                                  : std::nullopt;                                                           \
               if (e)                                                                                       \
                   r.FIELD = *e;                                                                            \
               return bool(e);                                                                              \
           },                                                                                               \
           "a name this CoilPilot knows"}
// The ground truth is there when its columns are not NULL; a row with some of them NULL is
// found by rowProblem.
#define COIL_TRUTH(NAME, EXPR)                                                                              \
    Column{NAME, "REAL",                                                                                    \
           [](const TickRecord &r) { return r.truth ? QVariant(r.truth->EXPR) : QVariant(); },               \
           [](TickRecord &r, const QVariant &v) {                                                           \
               if (v.isNull())                                                                              \
                   return true;                                                                             \
               const auto x = realOf(v);                                                                    \
               if (!x)                                                                                      \
                   return false;                                                                            \
               if (!r.truth)                                                                                \
                   r.truth = GroundTruth{Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN()),   \
                                         std::numeric_limits<double>::quiet_NaN()};                         \
               r.truth->EXPR = *x;                                                                          \
               return true;                                                                                 \
           },                                                                                               \
           "a number or NULL"}

const std::vector<Column> &sampleColumns()
{
    static const std::vector<Column> columns{
        COIL_TEXT("mode", sample.mode, loopModeFromString),
        COIL_BOOL("expert", sample.expertChambers),
        COIL_TEXT("pump", sample.pumpState, pumpStateFromString),
        COIL_REAL("sp1_kpa", sample.setpointKPa(0)), COIL_REAL("sp2_kpa", sample.setpointKPa(1)),
        COIL_REAL("sp3_kpa", sample.setpointKPa(2)),
        COIL_REAL("p1_kpa", sample.measuredKPa(0)), COIL_REAL("p2_kpa", sample.measuredKPa(1)),
        COIL_REAL("p3_kpa", sample.measuredKPa(2)),
        COIL_REAL("v1_ul", sample.volumeUl(0)), COIL_REAL("v2_ul", sample.volumeUl(1)),
        COIL_REAL("v3_ul", sample.volumeUl(2)),
        COIL_BOOL("tip_valid", sample.tipValid),
        COIL_VEC("tip_mm", sample.tipMm),
        COIL_VEC("est_mm", sample.estimatedTipMm),
        COIL_REAL("tracker_age_ms", sample.trackerAgeMs),
        COIL_REAL("tracker_rate_hz", sample.trackerRateHz),
        COIL_INT("goal_index", sample.goalIndex, std::size_t, 0, 1000000000),
        COIL_INT("goal_count", sample.goalCount, std::size_t, 0, 1000000000),
        COIL_BOOL("have_goal", sample.haveGoal),
        COIL_VEC("goal_mm", sample.goalMm),
        COIL_REAL("error_mm", sample.errorMm),
        COIL_INT("reached", sample.reachedGoal, long, -1, 1000000000),
        COIL_INT("skipped", sample.skippedGoal, long, -1, 1000000000),
        COIL_INT("target", sample.target, int, -1, 1000000),
        COIL_BOOL("plate_valid", sample.plateValid),
        COIL_VEC("plate_mm", sample.plateToBase.translation()),
        // The plate's orientation as a unit quaternion (w, x, y, z): readable, and within
        // 1e-15 of the matrix it came from.
        Column{"plate_qw", "REAL", [](const TickRecord &r) { return QVariant(Eigen::Quaterniond(r.sample.plateToBase.linear()).w()); },
               [](TickRecord &, const QVariant &v) { return bool(realOf(v)); }, "a number"},
        Column{"plate_qx", "REAL", [](const TickRecord &r) { return QVariant(Eigen::Quaterniond(r.sample.plateToBase.linear()).x()); },
               [](TickRecord &, const QVariant &v) { return bool(realOf(v)); }, "a number"},
        Column{"plate_qy", "REAL", [](const TickRecord &r) { return QVariant(Eigen::Quaterniond(r.sample.plateToBase.linear()).y()); },
               [](TickRecord &, const QVariant &v) { return bool(realOf(v)); }, "a number"},
        Column{"plate_qz", "REAL", [](const TickRecord &r) { return QVariant(Eigen::Quaterniond(r.sample.plateToBase.linear()).z()); },
               [](TickRecord &, const QVariant &v) { return bool(realOf(v)); }, "a number"}, // readSampleRow sets the rotation from all four
        COIL_REAL("plate_gap_mm", sample.plateGapMm),
        COIL_BOOL("contact", sample.inContact),
        COIL_REAL("contact_force_n", sample.contactForceEstimateN),
        COIL_TEXT("procedure", sample.procedureState, procedureStateFromString),
        COIL_INT("anchor", sample.anchor, int, -1, 1000000),
        COIL_INT("anchors_planned", sample.anchorsPlanned, int, 0, 1000000),
        COIL_INT("anchor_target", sample.anchorTarget, int, -1, 1000000),
        COIL_REAL("torque_nmm", sample.torqueNmm),
        COIL_REAL("preload_nmm", sample.preloadNmm),
        COIL_REAL("expected_peak_nmm", sample.expectedPeakNmm),
        COIL_BOOL("preload_reached", sample.preloadReached),
        COIL_BOOL("handle_turning", sample.handleTurning),
        COIL_REAL("tick_us", sample.tickMicros),
        COIL_TRUTH("true_tip_x_mm", tipMm.x()), COIL_TRUTH("true_tip_y_mm", tipMm.y()),
        COIL_TRUTH("true_tip_z_mm", tipMm.z()), COIL_TRUTH("true_force_n", contactForceN),
    };
    return columns;
}

#undef COIL_REAL
#undef COIL_INT
#undef COIL_BOOL
#undef COIL_VEC
#undef COIL_TEXT
#undef COIL_TRUTH

/// A shapes column back as points; nullopt for a damaged one (see pointsFromText).
std::optional<std::vector<Eigen::Vector3d>> pointsColumn(const QVariant &value)
{
    return pointsFromText(value.toString().toStdString());
}

constexpr int kMaxValueBytes = 16 << 20;                              // one field
constexpr std::int64_t kMaxSpanNs = 7LL * 86'400'000'000'000LL;        // one session's time
constexpr std::int64_t kMaxTimeNs = std::int64_t(1) << 62;            // a clock's reading (146 years)
constexpr qint64 kMaxHeldRows = 1'000'000;                           // events, device changes
constexpr int kMaxTools = 64;

/// The tables every session has, whatever its schema.
constexpr const char *kTables[] = {"meta", "shapes", "telemetry", "poses", "torque", "battery", "devices", "events"};

/// The columns that change at nearly every tick: the loop's own timing, the tracker's age and
/// the simulator's truth. Schema 2 keeps them in `ticks`, one row per tick; the rest, which
/// holds still between device frames (a console's recording repeats it whole in 80–90 % of
/// its ticks), in `states`, one row per change, that each tick names.
bool perTick(const Column &c)
{
    for (const char *name : {"tick_us", "tracker_age_ms", "true_tip_x_mm", "true_tip_y_mm", "true_tip_z_mm", "true_force_n"})
        if (std::string_view(c.name) == name)
            return true;
    return false;
}

/// sampleColumns() as schema 2 divides them, once: each tick's own, and its state's.
struct ColumnSplit {
    std::vector<const Column *> tick, state;
};

const ColumnSplit &columnSplit()
{
    static const ColumnSplit split = [] {
        ColumnSplit s;
        for (const Column &c : sampleColumns())
            (perTick(c) ? s.tick : s.state).push_back(&c);
        return s;
    }();
    return split;
}

/// The samples as one row per tick, columns in sampleColumns() order, from schema 2's
/// `ticks` and `states` in `schema` ("main." for the reader's own view of a file).
std::string samplesSelect(const std::string &schema)
{
    std::string select = "SELECT ticks.t AS t";
    for (const Column &c : sampleColumns())
        select += std::string(", ") + (perTick(c) ? "ticks." : "states.") + c.name + " AS " + c.name;
    return select + " FROM " + schema + "ticks AS ticks LEFT JOIN " + schema + "states AS states ON states.id = ticks.state";
}

/// Schema 1's samples table: every column in every row (1 kHz), as sessions were written
/// before schema 2; still read.
std::string legacySamplesTable(const char *name)
{
    std::string samples = std::string("CREATE TABLE ") + name + "(t INTEGER PRIMARY KEY";
    for (const Column &c : sampleColumns())
        samples += std::string(", ") + c.name + " " + c.type;
    return samples + ")";
}

/// The tables that hold the samples in a file of `schema`.
std::vector<const char *> sampleTables(int schema)
{
    return schema >= 2 ? std::vector<const char *>{"ticks", "states"} : std::vector<const char *>{"samples"};
}

/// The statements that make a session's tables: what the writer runs, and what a file read
/// as a session must match (expectedColumns).
const std::vector<std::string> &schemaStatements()
{
    static const std::vector<std::string> statements = [] {
        std::string ticks = "CREATE TABLE ticks(t INTEGER PRIMARY KEY, state INTEGER NOT NULL";
        std::string states = "CREATE TABLE states(id INTEGER PRIMARY KEY";
        for (const Column *c : columnSplit().tick)
            ticks += std::string(", ") + c->name + " " + c->type;
        for (const Column *c : columnSplit().state)
            states += std::string(", ") + c->name + " " + c->type;
        ticks += ")";
        states += ")";
        return std::vector<std::string>{
            "CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT NOT NULL)",
            ticks,
            states,
            // For people (sqlite3, pandas): the samples as one row per tick. The reader
            // never reads a file's views; it makes this one of its own.
            "CREATE VIEW samples AS " + samplesSelect(""),
            "CREATE TABLE shapes(t INTEGER PRIMARY KEY, targets_mm TEXT, projected_targets_mm TEXT, anchors_mm TEXT)",
            "CREATE TABLE telemetry(t INTEGER PRIMARY KEY, time INTEGER, seq INTEGER, state TEXT, "
            "sp1_kpa REAL, sp2_kpa REAL, sp3_kpa REAL, p1_kpa REAL, p2_kpa REAL, p3_kpa REAL, "
            "v1_ul REAL, v2_ul REAL, v3_ul REAL)",
            "CREATE TABLE poses(tool TEXT, t INTEGER, time INTEGER, frame INTEGER, status TEXT, x_mm REAL, "
            "y_mm REAL, z_mm REAL, qw REAL, qx REAL, qy REAL, qz REAL, rms_mm REAL, PRIMARY KEY(tool, t)) WITHOUT ROWID",
            "CREATE TABLE torque(id INTEGER PRIMARY KEY, t INTEGER, time INTEGER, seq INTEGER, torque_nmm REAL, "
            "hall_counts INTEGER)",
            "CREATE INDEX torque_t ON torque(t)",
            "CREATE TABLE battery(t INTEGER PRIMARY KEY, percent REAL)",
            "CREATE TABLE devices(id INTEGER PRIMARY KEY, t INTEGER, role TEXT, state TEXT, reason TEXT)",
            "CREATE TABLE events(id INTEGER PRIMARY KEY, t INTEGER, kind TEXT, severity TEXT, cause TEXT, "
            "text TEXT, data TEXT)",
            "CREATE INDEX events_t ON events(t)",
        };
    }();
    return statements;
}

using Statement = std::unique_ptr<sqlite3_stmt, int (*)(sqlite3_stmt *)>;

Statement prepared(sqlite3 *db, const char *sql)
{
    sqlite3_stmt *statement = nullptr;
    if (sqlite3_prepare_v2(db, sql, -1, &statement, nullptr) != SQLITE_OK)
        statement = nullptr;
    return Statement(statement, sqlite3_finalize);
}

std::string columnText(sqlite3_stmt *statement, int column)
{
    const auto *text = reinterpret_cast<const char *>(sqlite3_column_text(statement, column));
    return text ? std::string(text, std::size_t(sqlite3_column_bytes(statement, column))) : std::string();
}

/// A table's columns as "name TYPE", in order.
std::vector<std::string> columnsOf(sqlite3 *db, const char *table)
{
    std::vector<std::string> out;
    Statement q = prepared(db, "SELECT name, type FROM pragma_table_info(?1)");
    if (!q)
        return out;
    sqlite3_bind_text(q.get(), 1, table, -1, SQLITE_STATIC);
    while (sqlite3_step(q.get()) == SQLITE_ROW)
        out.push_back(columnText(q.get(), 0) + " " + columnText(q.get(), 1));
    return out;
}

/// Each table's columns as the writer makes them, asked of SQLite itself.
const std::map<std::string, std::vector<std::string>> &expectedColumns()
{
    static const auto columns = [] {
        std::map<std::string, std::vector<std::string>> out;
        sqlite3 *db = nullptr;
        if (sqlite3_open(":memory:", &db) == SQLITE_OK) {
            for (const std::string &sql : schemaStatements())
                sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr);
            sqlite3_exec(db, legacySamplesTable("legacy_samples").c_str(), nullptr, nullptr, nullptr);
            for (const char *table : kTables)
                out[table] = columnsOf(db, table);
            for (const char *table : sampleTables(kSessionSchema))
                out[table] = columnsOf(db, table);
            out["samples"] = columnsOf(db, "legacy_samples");
        }
        sqlite3_close(db);
        return out;
    }();
    return columns;
}

/// Why a file's tables are not the ones a CoilPilot session has, or nullopt. Only real
/// tables are read: a view (or a virtual table) is a query that can be made to run forever
/// or to make gigabytes. With a `schema` (once meta has said it), the tables of its samples
/// too, and each table's columns must be the writer's.
std::optional<std::string> tablesProblem(sqlite3 *db, std::optional<int> schema)
{
    const bool columns = schema.has_value();
    Statement q = prepared(db, "SELECT type, sql FROM sqlite_master WHERE name = ?1 COLLATE NOCASE "
                               "AND type IN ('table', 'view')");
    if (!q)
        return std::string(sqlite3_errmsg(db));
    std::vector<const char *> tables(std::begin(kTables), std::end(kTables));
    if (schema)
        for (const char *table : sampleTables(*schema))
            tables.push_back(table);
    for (const char *table : tables) {
        sqlite3_reset(q.get());
        sqlite3_bind_text(q.get(), 1, table, -1, SQLITE_STATIC);
        const int step = sqlite3_step(q.get());
        if (step == SQLITE_DONE)
            return std::string_view(table) == "meta"
                       ? std::string("not a CoilPilot session (it has no meta table)")
                       : "not a whole CoilPilot session: it has no " + std::string(table) + " table";
        if (step != SQLITE_ROW)
            return std::string(sqlite3_errmsg(db));
        const std::string type = columnText(q.get(), 0), sql = columnText(q.get(), 1);
        if (type != "table" || sql.rfind("CREATE VIRTUAL", 0) == 0)
            return "not a session CoilPilot wrote: its " + std::string(table) + " is a "
                   + (type == "table" ? "virtual table" : type) + ", not a table";
        if (columns) {
            const std::vector<std::string> found = columnsOf(db, table), &expected = expectedColumns().at(table);
            if (found != expected) {
                std::size_t i = 0;
                while (i < found.size() && i < expected.size() && found[i] == expected[i])
                    ++i;
                return "not a session CoilPilot wrote: the " + std::string(table) + " table's column "
                       + std::to_string(i + 1) + " is "
                       + (i < found.size() ? quote(found[i]) : std::string("missing")) + " where session schema "
                       + std::to_string(*schema) + " has "
                       + (i < expected.size() ? quote(expected[i]) : std::string("none"));
            }
        }
    }
    return std::nullopt;
}

/// The SQLite connection under a QtSql one, or nullptr.
sqlite3 *sqliteOf(const QSqlDatabase &db)
{
    const QVariant handle = db.driver() ? db.driver()->handle() : QVariant();
    if (!handle.isValid() || qstrcmp(handle.typeName(), "sqlite3*") != 0)
        return nullptr;
    return *static_cast<sqlite3 *const *>(handle.constData());
}

std::string sqlError(const QSqlError &e)
{
    return e.text().toStdString();
}

} // namespace

std::optional<LoopMode> loopModeFromString(const std::string &n) { return enumFromString(n, LoopMode::EStop); }
std::optional<PumpState> pumpStateFromString(const std::string &n) { return enumFromString(n, PumpState::Fault); }
std::optional<ProcedureState> procedureStateFromString(const std::string &n) { return enumFromString(n, ProcedureState::SafeHold); }
std::optional<PoseStatus> poseStatusFromString(const std::string &n) { return enumFromString(n, PoseStatus::Disabled); }
std::optional<DeviceState> deviceStateFromString(const std::string &n) { return enumFromString(n, DeviceState::Fault); }
std::optional<Severity> severityFromString(const std::string &n) { return enumFromString(n, Severity::Error); }

// ---------------------------------------------------------------------------------------
// Writer

struct SessionWriter::Last {
    std::optional<PressureTelemetry> telemetry;
    std::map<std::string, ToolPose> poses;
    std::optional<double> battery;
    std::map<std::string, std::pair<DeviceState, std::string>> states;
    bool haveShapes = false;
    std::vector<Eigen::Vector3d> targets, projected, anchors;
    std::optional<QSqlQuery> tick, state, shapes, telemetryQ, pose, torque, batteryQ, device, event;
    std::vector<QVariant> stateValues; ///< the states row the ticks name now
    qlonglong stateId = 0;             ///< its id; 0: none written yet
};

SessionWriter::SessionWriter(QString path, QString connection)
    : m_path(std::move(path)), m_connection(std::move(connection)), m_last(std::make_unique<Last>())
{
}

SessionWriter::~SessionWriter()
{
    m_last.reset(); // the queries go before their connection
    {
        QSqlDatabase db = QSqlDatabase::database(m_connection, false);
        if (db.isOpen())
            db.close();
    }
    QSqlDatabase::removeDatabase(m_connection);
}

Status SessionWriter::exec(const char *sql)
{
    QSqlQuery q(QSqlDatabase::database(m_connection, false));
    if (!q.exec(QString::fromLatin1(sql)))
        return Error{m_path.toStdString() + ": " + sqlError(q.lastError())};
    return {};
}

Result<std::unique_ptr<SessionWriter>> SessionWriter::create(const QString &path, const SessionInfo &info)
{
    const std::string name = path.toStdString();
    // A dangling symlink "exists" too: a session is never written through a link.
    if (QFileInfo(path).isSymLink() && !QFileInfo::exists(path))
        return Error{name + ": is a symlink to a missing file; a session is never written through a link (choose "
                            "a new name)"};
    if (QFileInfo::exists(path) || QFileInfo(path).isSymLink())
        return Error{name + ": already exists; a session is never written over another (choose a new name)"};
    const QFileInfo folder(QFileInfo(path).absolutePath());
    if (!folder.isDir())
        return Error{name + ": cannot create: the folder " + folder.filePath().toStdString() + " does not exist"};
    if (!QSqlDatabase::isDriverAvailable(QStringLiteral("QSQLITE")))
        return Error{name + ": Qt's SQLite driver is not installed (Debian: libqt6sql6-sqlite)"};
    // The name is taken by creating the file, exclusively: of two recorders that both found
    // it free (two consoles started in one second), one gets it and the other is told. An
    // empty file is a new database to SQLite.
    const QByteArray native = QFile::encodeName(path);
    const int fd = ::open(native.constData(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (fd < 0) {
        const int errnum = errno;
        if (errnum == EEXIST)
            return Error{name + ": already exists; a session is never written over another (choose a new name)"};
        return Error{name + ": cannot create: " + files::errorText(errnum)};
    }
    ::close(fd);
    auto made = build(path, info);
    if (!made) {
        // Nothing half-made is left: the file (a full disk leaves it empty or cut short) and
        // SQLite's companions go; none of them was there before.
        for (const char *suffix : {"", "-wal", "-shm", "-journal"})
            QFile::remove(path + QLatin1String(suffix));
    }
    return made;
}

Result<std::unique_ptr<SessionWriter>> SessionWriter::build(const QString &path, const SessionInfo &info)
{
    const std::string name = path.toStdString();
    const QString connection = nextConnection("writer");
    std::unique_ptr<SessionWriter> w(new SessionWriter(path, connection));
    {
        QSqlDatabase db = QSqlDatabase::addDatabase(QStringLiteral("QSQLITE"), connection);
        db.setDatabaseName(path);
        if (!db.open())
            return Error{name + ": cannot create: " + sqlError(db.lastError())};
    }
    // WAL: readers see every committed batch while the writer goes on. FULL: each commit
    // is on the disk when it returns, so a power cut costs at most the batch in flight.
    for (const char *pragma : {"PRAGMA journal_mode=WAL", "PRAGMA synchronous=FULL", "PRAGMA foreign_keys=OFF"})
        if (Status s = w->exec(pragma); !s)
            return Error{s.error()};

    for (const std::string &sql : schemaStatements())
        if (Status s = w->exec(sql.c_str()); !s)
            return Error{s.error()};

    QJsonArray targets;
    for (const auto &t : info.plateTargetsMm)
        targets.append(QJsonArray{t.x(), t.y(), t.z()});
    const std::vector<std::pair<const char *, QString>> meta{
        {"schema", QString::number(kSessionSchema)},
        {"app_version", QString::fromStdString(info.appVersion)},
        {"command", QString::fromStdString(info.command)},
        {"clock", QString::fromStdString(info.clock)},
        {"start_utc_ms", QString::number(info.startUtcMs)},
        {"seed", QString::number(info.seed)},
        {"tracker_rate_hz", QString::number(info.trackerRateHz, 'g', 17)},
        {"profile_source", QString::fromStdString(info.profileSource)},
        {"profile", QString::fromStdString(info.profileJson)},
        {"plate_targets_mm", QString::fromUtf8(QJsonDocument(targets).toJson(QJsonDocument::Compact))},
    };
    QSqlDatabase db = QSqlDatabase::database(connection, false);
    QSqlQuery q(db);
    q.prepare(QStringLiteral("INSERT INTO meta(key, value) VALUES(?, ?)"));
    for (const auto &[key, value] : meta) {
        q.addBindValue(QString::fromLatin1(key));
        q.addBindValue(value);
        if (!q.exec())
            return Error{name + ": " + sqlError(q.lastError())};
    }

    Last &l = *w->m_last;
    auto prepare = [&](std::optional<QSqlQuery> &slot, const QString &sql) -> Status {
        slot.emplace(db);
        if (!slot->prepare(sql))
            return Error{name + ": " + sqlError(slot->lastError())};
        return {};
    };
    QString insertTick = QStringLiteral("INSERT INTO ticks VALUES(?, ?"), insertState = QStringLiteral("INSERT INTO states VALUES(?");
    for (std::size_t i = 0; i < columnSplit().tick.size(); ++i)
        insertTick += QStringLiteral(", ?");
    for (std::size_t i = 0; i < columnSplit().state.size(); ++i)
        insertState += QStringLiteral(", ?");
    insertTick += QLatin1Char(')');
    insertState += QLatin1Char(')');
    for (Status s : {prepare(l.tick, insertTick), prepare(l.state, insertState),
                     prepare(l.shapes, QStringLiteral("INSERT OR REPLACE INTO shapes VALUES(?, ?, ?, ?)")),
                     prepare(l.telemetryQ, QStringLiteral("INSERT OR REPLACE INTO telemetry VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)")),
                     prepare(l.pose, QStringLiteral("INSERT OR REPLACE INTO poses VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)")),
                     prepare(l.torque, QStringLiteral("INSERT INTO torque(t, time, seq, torque_nmm, hall_counts) VALUES(?, ?, ?, ?, ?)")),
                     prepare(l.batteryQ, QStringLiteral("INSERT OR REPLACE INTO battery VALUES(?, ?)")),
                     prepare(l.device, QStringLiteral("INSERT INTO devices(t, role, state, reason) VALUES(?, ?, ?, ?)")),
                     prepare(l.event, QStringLiteral("INSERT INTO events(t, kind, severity, cause, text, data) VALUES(?, ?, ?, ?, ?, ?)"))})
        if (!s)
            return Error{s.error()};
    return w;
}

Status SessionWriter::setMeta(const std::string &key, const std::string &value)
{
    QSqlQuery q(QSqlDatabase::database(m_connection, false));
    q.prepare(QStringLiteral("INSERT OR REPLACE INTO meta(key, value) VALUES(?, ?)"));
    q.addBindValue(QString::fromStdString(key));
    q.addBindValue(QString::fromStdString(value));
    if (!q.exec())
        return Error{m_path.toStdString() + ": cannot write: " + sqlError(q.lastError())};
    return {};
}

namespace {

bool samePose(const ToolPose &a, const ToolPose &b)
{
    return a.time == b.time && a.frame == b.frame && a.status == b.status && a.positionMm == b.positionMm
           && a.orientation.coeffs() == b.orientation.coeffs() && a.rmsErrorMm == b.rmsErrorMm;
}

/// The same value stored the same way: bit for bit (NaN is NaN, -0 is not 0).
bool sameStored(const QVariant &a, const QVariant &b)
{
    if (a.typeId() != b.typeId() || a.isNull() != b.isNull())
        return false;
    if (a.typeId() == QMetaType::Double) {
        const double x = a.toDouble(), y = b.toDouble();
        return std::memcmp(&x, &y, sizeof x) == 0;
    }
    return a == b;
}

bool sameTelemetry(const PressureTelemetry &a, const PressureTelemetry &b)
{
    if (a.time != b.time || a.sequence != b.sequence || a.state != b.state)
        return false;
    for (std::size_t i = 0; i < 3; ++i)
        if (a.chambers[i].measuredKPa != b.chambers[i].measuredKPa || a.chambers[i].setpointKPa != b.chambers[i].setpointKPa
            || a.chambers[i].volumeUl != b.chambers[i].volumeUl)
            return false;
    return true;
}

} // namespace

Status SessionWriter::append(const std::vector<TickRecord> &ticks, const std::vector<SessionEvent> &events)
{
    if (ticks.empty() && events.empty())
        return {};
    QSqlDatabase db = QSqlDatabase::database(m_connection, false);
    const std::string name = m_path.toStdString();
    if (!db.transaction())
        return Error{name + ": cannot write: " + sqlError(db.lastError())};
    Last &l = *m_last;
    auto run = [&](QSqlQuery &q) -> Status {
        if (!q.exec())
            return Error{name + ": cannot write: " + sqlError(q.lastError())};
        return {};
    };
    // A failed batch is rolled back: the state the ticks name is then the last committed one.
    const std::vector<QVariant> stateBefore = l.stateValues;
    const qlonglong stateIdBefore = l.stateId;
    auto fail = [&](const Status &s) {
        db.rollback();
        l.stateValues = stateBefore;
        l.stateId = stateIdBefore;
        return s;
    };
    std::vector<QVariant> values;
    for (const TickRecord &r : ticks) {
        const qlonglong t = r.sample.time.count();
        values.clear();
        for (const Column *c : columnSplit().state)
            values.push_back(c->get(r));
        const bool changed = l.stateId == 0 || !std::equal(values.begin(), values.end(), l.stateValues.begin(),
                                                           l.stateValues.end(), sameStored);
        if (changed) {
            QSqlQuery &q = *l.state;
            q.addBindValue(l.stateId + 1);
            for (const QVariant &v : values)
                q.addBindValue(v);
            if (Status st = run(q); !st)
                return fail(st);
            ++l.stateId;
            std::swap(l.stateValues, values);
        }
        QSqlQuery &s = *l.tick;
        s.addBindValue(t);
        s.addBindValue(l.stateId);
        for (const Column *c : columnSplit().tick)
            s.addBindValue(c->get(r));
        if (Status st = run(s); !st)
            return fail(st);
        const LoopSample &x = r.sample;
        if (!l.haveShapes || x.targetsMm != l.targets || x.projectedTargetsMm != l.projected || x.anchorsMm != l.anchors) {
            l.haveShapes = true;
            l.targets = x.targetsMm;
            l.projected = x.projectedTargetsMm;
            l.anchors = x.anchorsMm;
            QSqlQuery &q = *l.shapes;
            q.addBindValue(t);
            q.addBindValue(QString::fromStdString(pointsText(l.targets)));
            q.addBindValue(QString::fromStdString(pointsText(l.projected)));
            q.addBindValue(QString::fromStdString(pointsText(l.anchors)));
            if (Status st = run(q); !st)
                return fail(st);
        }
        const DeviceReadings &d = r.readings;
        if (d.telemetry && (!l.telemetry || !sameTelemetry(*d.telemetry, *l.telemetry))) {
            l.telemetry = d.telemetry;
            const PressureTelemetry &p = *d.telemetry;
            QSqlQuery &q = *l.telemetryQ;
            q.addBindValue(t);
            q.addBindValue(qlonglong(p.time.count()));
            q.addBindValue(qulonglong(p.sequence));
            q.addBindValue(QString::fromLatin1(toString(p.state)));
            for (const auto &c : p.chambers)
                q.addBindValue(c.setpointKPa);
            for (const auto &c : p.chambers)
                q.addBindValue(c.measuredKPa);
            for (const auto &c : p.chambers)
                q.addBindValue(c.volumeUl);
            if (Status st = run(q); !st)
                return fail(st);
        }
        for (const auto &[tool, pose] : d.poses) {
            auto it = l.poses.find(tool);
            if (it != l.poses.end() && samePose(it->second, pose))
                continue;
            l.poses[tool] = pose;
            QSqlQuery &q = *l.pose;
            q.addBindValue(QString::fromStdString(tool));
            q.addBindValue(t);
            q.addBindValue(qlonglong(pose.time.count()));
            q.addBindValue(qlonglong(pose.frame));
            q.addBindValue(QString::fromLatin1(toString(pose.status)));
            q.addBindValue(pose.positionMm.x());
            q.addBindValue(pose.positionMm.y());
            q.addBindValue(pose.positionMm.z());
            q.addBindValue(pose.orientation.w());
            q.addBindValue(pose.orientation.x());
            q.addBindValue(pose.orientation.y());
            q.addBindValue(pose.orientation.z());
            q.addBindValue(pose.rmsErrorMm);
            if (Status st = run(q); !st)
                return fail(st);
        }
        for (const TorqueSample &ts : d.torque) {
            QSqlQuery &q = *l.torque;
            q.addBindValue(t);
            q.addBindValue(qlonglong(ts.time.count()));
            q.addBindValue(qlonglong(ts.sequence));
            q.addBindValue(ts.torqueNmm);
            q.addBindValue(ts.hallCounts);
            if (Status st = run(q); !st)
                return fail(st);
        }
        if (!l.battery || *l.battery != d.batteryPercent) {
            l.battery = d.batteryPercent;
            QSqlQuery &q = *l.batteryQ;
            q.addBindValue(t);
            q.addBindValue(d.batteryPercent);
            if (Status st = run(q); !st)
                return fail(st);
        }
        for (const auto &[role, state] : d.states) {
            auto it = l.states.find(role);
            if (it != l.states.end() && it->second == state)
                continue;
            l.states[role] = state;
            QSqlQuery &q = *l.device;
            q.addBindValue(t);
            q.addBindValue(QString::fromStdString(role));
            q.addBindValue(QString::fromLatin1(toString(state.first)));
            q.addBindValue(QString::fromStdString(state.second));
            if (Status st = run(q); !st)
                return fail(st);
        }
    }
    for (const SessionEvent &e : events) {
        QSqlQuery &q = *l.event;
        q.addBindValue(qlonglong(e.time.count()));
        q.addBindValue(QString::fromStdString(e.kind));
        q.addBindValue(QString::fromLatin1(toString(e.severity)));
        q.addBindValue(QString::fromStdString(e.cause));
        q.addBindValue(QString::fromStdString(e.text));
        q.addBindValue(e.data.empty() ? QVariant() : QVariant(QString::fromStdString(e.data)));
        if (Status st = run(q); !st)
            return fail(st);
    }
    if (!db.commit())
        return fail(Error{name + ": cannot commit: " + sqlError(db.lastError())});
    m_samples += ticks.size();
    return {};
}

// ---------------------------------------------------------------------------------------
// Reader

struct SessionReader::Queries {
    std::optional<QSqlQuery> sampleAt, firstSample, shapesAt, telemetryAt, poseAt, torqueIn, batteryAt;
};

SessionReader::SessionReader(QString path, QString connection)
    : m_path(std::move(path)), m_connection(std::move(connection)), m_q(std::make_unique<Queries>())
{
}

SessionReader::~SessionReader()
{
    m_q.reset();
    {
        QSqlDatabase db = QSqlDatabase::database(m_connection, false);
        if (db.isOpen())
            db.close();
    }
    QSqlDatabase::removeDatabase(m_connection);
}

Error SessionReader::fail(const std::string &what) const
{
    // SQLite's words for a value over the length limit, said plainly and alone.
    if (what.find("string or blob too big") != std::string::npos)
        return Error{m_path.toStdString()
                     + format(": a value in it is larger than the {} MiB any CoilPilot session holds (SQLite: string or "
                              "blob too big)",
                              kMaxValueBytes >> 20)};
    std::string message = m_path.toStdString() + ": " + what;
    // SQLite's words for a damaged file, said plainly.
    if (what.find("malformed") != std::string::npos || what.find("not a database") != std::string::npos)
        message += " (the file is truncated or corrupt)";
    return Error{message};
}

template <typename T, typename Decode>
Result<std::optional<T>> SessionReader::first(QSqlQuery &q, Decode decode) const
{
    if (!q.exec())
        return fail(sqlError(q.lastError()));
    if (!q.next()) {
        if (q.lastError().isValid())
            return fail(sqlError(q.lastError()));
        return std::optional<T>{};
    }
    std::optional<T> value = decode(q);
    q.finish();
    return value;
}

namespace {

/// A file shorter than its own header says was cut off (a copy interrupted, a full disk).
std::optional<std::string> truncation(const QString &path)
{
    QFile f(path);
    if (!f.open(QIODevice::ReadOnly))
        return std::nullopt;
    const QByteArray header = f.read(100);
    if (header.size() < 100 || !header.startsWith("SQLite format 3"))
        return std::nullopt; // SQLite itself says "not a database"
    auto be32 = [&](int at) {
        return (quint32(quint8(header[at])) << 24) | (quint32(quint8(header[at + 1])) << 16)
               | (quint32(quint8(header[at + 2])) << 8) | quint32(quint8(header[at + 3]));
    };
    quint32 pageSize = (quint32(quint8(header[16])) << 8) | quint32(quint8(header[17]));
    if (pageSize == 1)
        pageSize = 65536;
    const quint32 pages = be32(28);
    const bool sizeValid = pages != 0 && be32(24) == be32(92);
    const qint64 expected = qint64(pages) * pageSize;
    if (sizeValid && f.size() < expected)
        return "truncated: the file is " + std::to_string(f.size()) + " bytes, its header says "
               + std::to_string(expected);
    return std::nullopt;
}

} // namespace

Result<std::unique_ptr<SessionReader>> SessionReader::open(const QString &path)
{
    const std::string name = path.toStdString();
    // stat only, before anything opens it: a FIFO must not block, a folder is not "missing".
    if (auto why = files::whyNotReadableFile(QFile::encodeName(path).toStdString()))
        return Error{name + ": " + *why};
    if (QFileInfo(path).size() == 0)
        return Error{name + ": empty, not a session file"};
    if (auto cut = truncation(path))
        return Error{name + ": " + *cut};
    if (!QSqlDatabase::isDriverAvailable(QStringLiteral("QSQLITE")))
        return Error{name + ": Qt's SQLite driver is not installed (Debian: libqt6sql6-sqlite)"};
    const QString wal = QFileInfo(path).absoluteFilePath() + QStringLiteral("-wal");
    const bool live = QFileInfo::exists(wal);
    auto opened = openAs(path, live);
    // A -wal beside a session is applied over it. One that came from another file (copied
    // with the wrong session, left by an older one of the same name) makes a good session
    // read as damaged or foreign: when the file reads as a session without it, say so.
    auto foreignLooking = [](const std::string &e) {
        return e.find("not a CoilPilot session") != std::string::npos || e.find("not a whole CoilPilot session") != std::string::npos
               || e.find("not a session CoilPilot wrote") != std::string::npos
               || e.find("truncated or corrupt") != std::string::npos;
    };
    if (!opened && live && foreignLooking(opened.error()) && openAs(path, false))
        return Error{name + ": the -wal file beside it (" + wal.toStdString()
                     + ") is not this session's: the session reads whole without it; move that file away"};
    return opened;
}

Result<std::unique_ptr<SessionReader>> SessionReader::openAs(const QString &path, bool live)
{
    const QString connection = nextConnection("reader");
    std::unique_ptr<SessionReader> r(new SessionReader(path, connection));
    QSqlDatabase db = QSqlDatabase::addDatabase(QStringLiteral("QSQLITE"), connection);
    // Read-only, always: replay never changes a session, and a session in a read-only
    // folder (an archive, a CD, another user's) opens as well as any. A finished session
    // (its writer closed, so no -wal beside it) opens immutable: SQLite then makes no -wal
    // or -shm beside it and takes no lock. A session with a -wal is being written, or its
    // writer stopped without closing (a crash, kill -9): the -wal holds committed batches, so
    // it is read as WAL, which needs the -shm and thus a folder SQLite can write to.
    const QString absolute = QFileInfo(path).absoluteFilePath();
    if (live && !QFileInfo::exists(absolute + QStringLiteral("-shm"))
        && !QFileInfo(QFileInfo(absolute).absolutePath()).isWritable())
        return r->fail("has a -wal file (still being written, or its recording was cut short) and its folder is "
                       "read-only: SQLite cannot read the -wal there; copy the session and its -wal to a "
                       "writable folder");
    db.setDatabaseName(QUrl::fromLocalFile(absolute).toString(QUrl::FullyEncoded)
                       + (live ? QStringLiteral("?mode=ro") : QStringLiteral("?mode=ro&immutable=1")));
    db.setConnectOptions(QStringLiteral("QSQLITE_OPEN_URI;QSQLITE_OPEN_READONLY;QSQLITE_BUSY_TIMEOUT=2000"));
    // SQLite's "attempt to write a readonly database" is not the file's fault: say so.
    auto readOnlyNote = [&](const QSqlError &e) {
        return e.text().contains(QLatin1String("readonly"), Qt::CaseInsensitive)
                   ? std::string(" (the session or its folder is read-only)")
                   : std::string();
    };
    if (!db.open())
        return r->fail("cannot open: " + sqlError(db.lastError()) + readOnlyNote(db.lastError()));
    sqlite3 *handle = sqliteOf(db);
    if (!handle)
        return r->fail("Qt's SQLite driver gives no handle to read through");
    // A session is a file people send each other: no value in it is read whole if it is
    // larger than any CoilPilot writes (SQLite then says "string or blob too big").
    sqlite3_limit(handle, SQLITE_LIMIT_LENGTH, kMaxValueBytes);
    if (auto problem = tablesProblem(handle, std::nullopt))
        return r->fail(*problem);

    QSqlQuery q(db);
    if (!q.exec(QStringLiteral("SELECT key, value FROM meta")))
        return r->fail(q.lastError().text().contains(QLatin1String("no such table"))
                           ? std::string("not a CoilPilot session (it has no meta table)")
                       : !readOnlyNote(q.lastError()).empty()
                           ? "cannot read: " + sqlError(q.lastError()) + readOnlyNote(q.lastError())
                           : "not a CoilPilot session: " + sqlError(q.lastError()));
    std::map<std::string, QString> meta;
    while (q.next())
        meta[q.value(0).toString().toStdString()] = q.value(1).toString();
    if (q.lastError().isValid())
        return r->fail(sqlError(q.lastError()));
    if (!meta.count("schema"))
        return r->fail("not a CoilPilot session (meta has no schema)");
    bool ok = false;
    const int schema = meta["schema"].toInt(&ok);
    if (!ok || schema < 1)
        return r->fail("meta.schema " + quote(meta["schema"].toStdString()) + " is not a schema version");
    if (schema > kSessionSchema)
        return r->fail("written by a newer CoilPilot (session schema " + std::to_string(schema)
                       + "; this one reads up to " + std::to_string(kSessionSchema) + ")");
    if (auto problem = tablesProblem(handle, schema))
        return r->fail(*problem);
    // Schema 2's samples are its ticks, each with the state it names: read through a view of
    // the reader's own (the temporary schema's, which comes first in a name's lookup), never
    // the file's, so every query below reads them as schema 1's table.
    if (schema >= 2
        && !q.exec(QStringLiteral("CREATE TEMP VIEW samples AS ") + QString::fromStdString(samplesSelect("main."))))
        return r->fail(sqlError(q.lastError()));
    SessionInfo &info = r->m_info;
    info.schema = schema;
    info.appVersion = meta["app_version"].toStdString();
    info.command = meta["command"].toStdString();
    info.clock = meta["clock"].toStdString();
    info.startUtcMs = meta["start_utc_ms"].toLongLong();
    info.seed = meta["seed"].toULongLong();
    info.trackerRateHz = meta["tracker_rate_hz"].toDouble();
    info.profileSource = meta["profile_source"].toStdString();
    info.profileJson = meta["profile"].toStdString();
    if (meta.count("closed"))
        info.closed = meta["closed"] == QLatin1String("true");
    for (const char *key : {"start_utc_ms", "seed", "tracker_rate_hz"})
        if (meta.count(key) && !meta[key].isEmpty()) {
            bool number = false;
            meta[key].toDouble(&number);
            if (!number)
                return r->fail("meta." + std::string(key) + " " + quote(meta[key].toStdString()) + " is not a number");
        }
    if (meta.count("plate_targets_mm")) {
        const QJsonDocument targets = QJsonDocument::fromJson(meta["plate_targets_mm"].toUtf8());
        for (const QJsonValue &v : targets.array()) {
            const QJsonArray a = v.toArray();
            const Eigen::Vector3d p(a.at(0).toDouble(qQNaN()), a.at(1).toDouble(qQNaN()), a.at(2).toDouble(qQNaN()));
            if (a.size() != 3 || !p.allFinite())
                break;
            info.plateTargetsMm.push_back(p);
        }
        if (!targets.isArray() || info.plateTargetsMm.size() != std::size_t(targets.array().size()))
            return r->fail("meta.plate_targets_mm " + quote(meta["plate_targets_mm"].toStdString())
                           + " is not a list of targets of three numbers each");
    }

    if (!q.exec(QStringLiteral("SELECT min(t), max(t) FROM samples")) || !q.next())
        return r->fail(sqlError(q.lastError()));
    r->m_first = Timestamp(q.value(0).toLongLong());
    r->m_last = Timestamp(q.value(1).toLongLong());
    // Times are nanoseconds of a clock that starts at or after 0; a session spans days at most.
    auto badTime = [&](std::int64_t t) {
        return t < 0 || (r->m_last > r->m_first && (t < r->m_first.count() - kMaxSpanNs || t > r->m_last.count() + kMaxSpanNs));
    };
    if (r->m_first.count() < 0 || r->m_last.count() > kMaxTimeNs || r->m_last.count() - r->m_first.count() > kMaxSpanNs)
        return r->fail(format("the samples run from {} s to {} s: not the times of one session (at most {} days, from 0)",
                              double(r->m_first.count()) * 1e-9, double(r->m_last.count()) * 1e-9,
                              kMaxSpanNs / 86'400'000'000'000LL));

    // Everything below is held in memory: at most so many rows of it.
    for (const char *table : {"events", "devices"}) {
        if (!q.exec(QStringLiteral("SELECT count(*) FROM %1").arg(QLatin1String(table))) || !q.next())
            return r->fail(sqlError(q.lastError()));
        if (q.value(0).toLongLong() > kMaxHeldRows)
            return r->fail(format("its {} table has {} rows; a session has at most {}", table,
                                  q.value(0).toLongLong(), kMaxHeldRows));
    }
    if (!q.exec(QStringLiteral("SELECT t, kind, severity, cause, text, data, id FROM events ORDER BY t, id")))
        return r->fail(sqlError(q.lastError()));
    int openRuns = 0;
    while (q.next()) {
        SessionEvent e;
        e.time = Timestamp(q.value(0).toLongLong());
        e.kind = q.value(1).toString().toStdString();
        const std::string severity = q.value(2).toString().toStdString();
        const auto known = severityFromString(severity);
        e.cause = q.value(3).toString().toStdString();
        e.text = q.value(4).toString().toStdString();
        e.data = q.value(5).toString().toStdString();
        const std::string where = "the event " + q.value(6).toString().toStdString();
        if (badTime(e.time.count()))
            return r->fail(format("{} is at {} s, outside the session's time", where, double(e.time.count()) * 1e-9));
        if (!known)
            return r->fail(where + " has the severity " + quote(severity) + ", which is none of info, warning, error");
        e.severity = *known;
        if (e.kind == "run" && e.cause == "start")
            ++openRuns;
        if (e.kind == "run" && e.cause == "end" && openRuns-- <= 0)
            return r->fail(format("{} ends a run at {} s that never started", where, double(e.time.count()) * 1e-9));
        r->m_events.push_back(std::move(e));
    }
    if (q.lastError().isValid())
        return r->fail(sqlError(q.lastError()));
    if (!q.exec(QStringLiteral("SELECT t, role, state, reason, id FROM devices ORDER BY t, id")))
        return r->fail(sqlError(q.lastError()));
    while (q.next()) {
        const std::string state = q.value(2).toString().toStdString();
        const auto known = deviceStateFromString(state);
        if (!known || badTime(q.value(0).toLongLong()))
            return r->fail("the device change " + q.value(4).toString().toStdString() + " has "
                           + (known ? format("the time {} s, outside the session's", q.value(0).toLongLong() * 1e-9)
                                    : "the state " + quote(state) + ", which this CoilPilot does not know"));
        r->m_deviceChanges.push_back({Timestamp(q.value(0).toLongLong()), q.value(1).toString().toStdString(), *known,
                                      q.value(3).toString().toStdString()});
    }
    if (q.lastError().isValid())
        return r->fail(sqlError(q.lastError()));
    if (!q.exec(QStringLiteral("SELECT DISTINCT tool FROM poses LIMIT %1").arg(kMaxTools + 1)))
        return r->fail(sqlError(q.lastError()));
    while (q.next())
        r->m_tools.push_back(q.value(0).toString().toStdString());
    if (r->m_tools.size() > std::size_t(kMaxTools))
        return r->fail(format("its poses table names more than {} tools", kMaxTools));

    Queries &qs = *r->m_q;
    auto prepare = [&](std::optional<QSqlQuery> &slot, const char *sql) -> Status {
        slot.emplace(db);
        slot->setForwardOnly(true);
        if (!slot->prepare(QString::fromLatin1(sql)))
            return r->fail(sqlError(slot->lastError()));
        return {};
    };
    for (Status s : {prepare(qs.sampleAt, "SELECT * FROM samples WHERE t <= ? ORDER BY t DESC LIMIT 1"),
                     prepare(qs.firstSample, "SELECT * FROM samples ORDER BY t LIMIT 1"),
                     prepare(qs.shapesAt, "SELECT targets_mm, projected_targets_mm, anchors_mm FROM shapes "
                                          "WHERE t <= ? ORDER BY t DESC LIMIT 1"),
                     prepare(qs.telemetryAt, "SELECT * FROM telemetry WHERE t <= ? ORDER BY t DESC LIMIT 1"),
                     prepare(qs.poseAt, "SELECT * FROM poses WHERE tool = ? AND t <= ? ORDER BY t DESC LIMIT 1"),
                     prepare(qs.torqueIn, "SELECT time, seq, torque_nmm, hall_counts FROM torque "
                                          "WHERE t > ? AND t <= ? ORDER BY id"),
                     prepare(qs.batteryAt, "SELECT percent FROM battery WHERE t <= ? ORDER BY t DESC LIMIT 1")})
        if (!s)
            return Error{s.error()};
    return r;
}

namespace {

int sampleColumnIndex(const char *name)
{
    const auto &columns = sampleColumns();
    for (std::size_t i = 0; i < columns.size(); ++i)
        if (std::string_view(columns[i].name) == name)
            return int(i) + 1; // after t
    return -1;
}

/// A stored value as a message shows it.
std::string shown(const QVariant &v)
{
    if (v.isNull())
        return "NULL";
    if (v.typeId() == QMetaType::QString)
        return quote(v.toString().toStdString());
    if (v.typeId() == QMetaType::QByteArray)
        return format("a blob of {} bytes", v.toByteArray().size());
    return v.toString().toStdString();
}

/// Why a row read into `r` is not one a recorder wrote, or nullopt: its columns each held a
/// value of their kind (else `column` names the first that did not), and together they agree.
/// `truth` and `goals`: whether every ground-truth column, and goal_count, were read.
std::optional<std::string> rowProblem(const TickRecord &r, const Column *column, const QVariant &value, bool truth,
                                      bool goals)
{
    // Every row is checked, and nearly all pass: the words are made only for one that fails.
    auto where = [&] { return format("the samples row at {} s", double(r.sample.time.count()) * 1e-9); };
    if (column)
        return where() + ": " + column->name + " holds " + shown(value) + " where " + column->expects + " belongs";
    if (truth && r.truth && !(r.truth->tipMm.allFinite() && std::isfinite(r.truth->contactForceN)))
        return where() + " has part of a ground truth: true_tip_x_mm, _y_mm, _z_mm and true_force_n are all numbers or "
                    "all NULL";
    const LoopSample &s = r.sample;
    if (goals && (s.goalIndex > s.goalCount || s.reachedGoal >= long(s.goalCount) || s.skippedGoal >= long(s.goalCount)))
        return where() + format(" names goal {} of a path of {} goals", std::max<long long>({(long long)s.goalIndex, s.reachedGoal, s.skippedGoal}),
                           s.goalCount);
    return std::nullopt;
}

std::optional<std::string> readSampleRow(const QSqlQuery &q, TickRecord &r)
{
    r.sample.time = Timestamp(q.value(0).toLongLong());
    r.truth.reset();
    const auto &columns = sampleColumns();
    for (std::size_t i = 0; i < columns.size(); ++i)
        if (const QVariant v = q.value(int(i) + 1); !columns[i].set(r, v))
            return rowProblem(r, &columns[i], v, true, true);
    static const int qw = sampleColumnIndex("plate_qw");
    const Eigen::Quaterniond rotation(q.value(qw).toDouble(), q.value(qw + 1).toDouble(), q.value(qw + 2).toDouble(),
                                      q.value(qw + 3).toDouble());
    r.sample.plateToBase.linear() = rotation.squaredNorm() > 0.0 ? rotation.normalized().toRotationMatrix()
                                                                 : Eigen::Matrix3d::Identity();
    return rowProblem(r, nullptr, {}, true, true);
}

} // namespace

Status SessionReader::check()
{
    return quickCheck(QStringLiteral("PRAGMA quick_check"));
}

Status SessionReader::checkAllButSamples()
{
    for (const char *table : kTables)
        if (Status s = quickCheck(QStringLiteral("PRAGMA quick_check(%1)").arg(QLatin1String(table))); !s)
            return s;
    return {};
}

Status SessionReader::quickCheck(const QString &pragma)
{
    QSqlQuery q(QSqlDatabase::database(m_connection, false));
    if (!q.exec(pragma))
        return fail(sqlError(q.lastError()));
    std::string problems;
    while (q.next()) {
        const std::string line = q.value(0).toString().toStdString();
        if (line != "ok")
            problems += (problems.empty() ? "" : "; ") + line;
    }
    if (q.lastError().isValid())
        return fail(sqlError(q.lastError()));
    if (!problems.empty())
        return fail("corrupt: " + problems.substr(0, 300));
    return {};
}

Result<TickRecord> SessionReader::sampleAt(Timestamp t)
{
    std::optional<std::string> problem;
    auto decode = [&](const QSqlQuery &row) {
        TickRecord r;
        problem = readSampleRow(row, r);
        return r;
    };
    QSqlQuery &q = *m_q->sampleAt;
    q.addBindValue(qlonglong(t.count()));
    auto at = first<TickRecord>(q, decode);
    if (at && !at.value()) // before the first sample: the first
        at = first<TickRecord>(*m_q->firstSample, decode);
    if (!at)
        return Error{at.error()};
    if (!at.value())
        return fail("the session has no samples");
    if (problem)
        return fail(*problem);
    TickRecord r = std::move(*at.value());
    QSqlQuery &s = *m_q->shapesAt;
    s.addBindValue(qlonglong(r.sample.time.count()));
    if (!s.exec())
        return fail(sqlError(s.lastError()));
    if (s.next()) {
        auto targets = pointsColumn(s.value(0)), projected = pointsColumn(s.value(1)), anchors = pointsColumn(s.value(2));
        if (!targets || !projected || !anchors)
            return fail(format("the shapes row before {} s holds points that are not three numbers each",
                               double(r.sample.time.count()) * 1e-9));
        r.sample.targetsMm = std::move(*targets);
        r.sample.projectedTargetsMm = std::move(*projected);
        r.sample.anchorsMm = std::move(*anchors);
    }
    s.finish();
    return r;
}

Status SessionReader::forEachSample(const std::function<bool(const LoopSample &, const std::optional<GroundTruth> &)> &visit)
{
    QSqlQuery q(QSqlDatabase::database(m_connection, false));
    q.setForwardOnly(true);
    if (!q.exec(QStringLiteral("SELECT * FROM samples ORDER BY t")))
        return fail(sqlError(q.lastError()));
    QSqlQuery shapes(QSqlDatabase::database(m_connection, false));
    shapes.setForwardOnly(true);
    if (!shapes.exec(QStringLiteral("SELECT t, targets_mm, projected_targets_mm, anchors_mm FROM shapes ORDER BY t")))
        return fail(sqlError(shapes.lastError()));
    bool moreShapes = shapes.next();
    TickRecord r;
    while (q.next()) {
        if (auto problem = readSampleRow(q, r))
            return fail(*problem);
        while (moreShapes && shapes.value(0).toLongLong() <= r.sample.time.count()) {
            auto targets = pointsColumn(shapes.value(1)), projected = pointsColumn(shapes.value(2)),
                 anchors = pointsColumn(shapes.value(3));
            if (!targets || !projected || !anchors)
                return fail(format("the shapes row at {} s holds points that are not three numbers each",
                                   double(shapes.value(0).toLongLong()) * 1e-9));
            r.sample.targetsMm = std::move(*targets);
            r.sample.projectedTargetsMm = std::move(*projected);
            r.sample.anchorsMm = std::move(*anchors);
            moreShapes = shapes.next();
        }
        if (!visit(r.sample, r.truth))
            return {};
    }
    if (q.lastError().isValid())
        return fail(sqlError(q.lastError()));
    return {};
}

namespace {

/// One stored value as QtSql would give it: qlonglong, double, QString, QByteArray or null.
QVariant storedValue(sqlite3_stmt *statement, int column)
{
    switch (sqlite3_column_type(statement, column)) {
    case SQLITE_INTEGER: return QVariant(qlonglong(sqlite3_column_int64(statement, column)));
    case SQLITE_FLOAT: return QVariant(sqlite3_column_double(statement, column));
    case SQLITE_TEXT:
        return QVariant(QString::fromUtf8(reinterpret_cast<const char *>(sqlite3_column_text(statement, column)),
                                          sqlite3_column_bytes(statement, column)));
    case SQLITE_BLOB:
        return QVariant(QByteArray(static_cast<const char *>(sqlite3_column_blob(statement, column)),
                                   sqlite3_column_bytes(statement, column)));
    default: return QVariant();
    }
}

} // namespace

Status SessionReader::forEachSample(const std::vector<std::string> &columns,
                                    const std::function<bool(const LoopSample &, const std::optional<GroundTruth> &)> &visit)
{
    return walkSamples(columns, false, visit);
}

Status SessionReader::forEachChange(const std::vector<std::string> &columns,
                                    const std::function<bool(const LoopSample &, const std::optional<GroundTruth> &)> &visit)
{
    return walkSamples(columns, true, visit);
}

Status SessionReader::walkSamples(const std::vector<std::string> &columns, bool changesOnly,
                                  const std::function<bool(const LoopSample &, const std::optional<GroundTruth> &)> &visit)
{
    std::vector<const Column *> chosen;
    QString select = QStringLiteral("SELECT t");
    for (const std::string &name : columns) {
        const auto &all = sampleColumns();
        const auto found = std::find_if(all.begin(), all.end(), [&](const Column &c) { return name == c.name; });
        // The plate's orientation is set from its four columns together (readSampleRow).
        if (found == all.end() || name.rfind("plate_q", 0) == 0)
            return fail("the samples table has no column " + quote(name) + " to read alone");
        chosen.push_back(&*found);
        select += QStringLiteral(", ") + QLatin1String(found->name);
    }
    select += QStringLiteral(" FROM samples ORDER BY t");
    auto chose = [&](const char *name) {
        return std::any_of(chosen.begin(), chosen.end(), [&](const Column *c) { return std::string_view(c->name) == name; });
    };
    const bool truth = chose("true_tip_x_mm") && chose("true_tip_y_mm") && chose("true_tip_z_mm") && chose("true_force_n");
    const bool goals = chose("goal_count");
    // Through SQLite itself on the connection Qt opened: QtSql's row cache costs as much as
    // SQLite's own work, and an hour is 3.6 million rows.
    sqlite3 *db = sqliteOf(QSqlDatabase::database(m_connection, false));
    if (!db)
        return fail("Qt's SQLite driver gives no handle to read through");
    const QByteArray sql = select.toUtf8();
    const Statement statement = prepared(db, sql.constData());
    if (!statement)
        return fail(sqlite3_errmsg(db));
    TickRecord r;
    int step = SQLITE_ROW;
    // changesOnly: each column's stored bytes as the row before had them; a row that repeats
    // them all is skipped before anything is decoded.
    std::vector<std::string> before(chosen.size());
    std::vector<int> beforeType(chosen.size(), -1);
    while ((step = sqlite3_step(statement.get())) == SQLITE_ROW) {
        if (changesOnly) {
            bool changed = false;
            for (std::size_t i = 0; i < chosen.size(); ++i) {
                const int column = int(i) + 1;
                // Read as stored (a number as its bits, text as its bytes): no conversion, so
                // the row decodes as it would have.
                const int type = sqlite3_column_type(statement.get(), column);
                std::int64_t bits = 0;
                std::string_view now;
                if (type == SQLITE_INTEGER) {
                    bits = sqlite3_column_int64(statement.get(), column);
                    now = std::string_view(reinterpret_cast<const char *>(&bits), sizeof bits);
                } else if (type == SQLITE_FLOAT) {
                    const double v = sqlite3_column_double(statement.get(), column);
                    std::memcpy(&bits, &v, sizeof bits);
                    now = std::string_view(reinterpret_cast<const char *>(&bits), sizeof bits);
                } else if (type != SQLITE_NULL) {
                    const void *bytes = type == SQLITE_TEXT ? static_cast<const void *>(sqlite3_column_text(statement.get(), column))
                                                            : sqlite3_column_blob(statement.get(), column);
                    now = std::string_view(static_cast<const char *>(bytes ? bytes : ""),
                                           std::size_t(sqlite3_column_bytes(statement.get(), column)));
                }
                if (type != beforeType[i] || now != before[i]) {
                    changed = true;
                    beforeType[i] = type;
                    before[i].assign(now);
                }
            }
            if (!changed)
                continue;
        }
        r.sample.time = Timestamp(sqlite3_column_int64(statement.get(), 0));
        r.truth.reset();
        for (std::size_t i = 0; i < chosen.size(); ++i) {
            const QVariant value = storedValue(statement.get(), int(i) + 1);
            if (!chosen[i]->set(r, value))
                return fail(*rowProblem(r, chosen[i], value, truth, goals));
        }
        if (auto problem = rowProblem(r, nullptr, {}, truth, goals))
            return fail(*problem);
        if (!visit(r.sample, r.truth))
            return {};
    }
    if (step != SQLITE_DONE)
        return fail(sqlite3_errmsg(db));
    return {};
}

namespace {

// poses(tool, t, time, frame, status, x_mm, y_mm, z_mm, qw, qx, qy, qz, rms_mm)
ToolPose poseFromRow(const QSqlQuery &q)
{
    ToolPose p;
    p.time = Timestamp(q.value(2).toLongLong());
    p.frame = std::uint32_t(q.value(3).toLongLong());
    p.status = poseStatusFromString(q.value(4).toString().toStdString()).value_or(PoseStatus::Missing);
    p.positionMm = {q.value(5).toDouble(), q.value(6).toDouble(), q.value(7).toDouble()};
    p.orientation = Eigen::Quaterniond(q.value(8).toDouble(), q.value(9).toDouble(), q.value(10).toDouble(),
                                       q.value(11).toDouble());
    p.rmsErrorMm = q.value(12).toDouble();
    return p;
}

// telemetry(t, time, seq, state, sp1..3_kpa, p1..3_kpa, v1..3_ul)
PressureTelemetry telemetryFromRow(const QSqlQuery &q)
{
    PressureTelemetry p;
    p.time = Timestamp(q.value(1).toLongLong());
    p.sequence = q.value(2).toULongLong();
    p.state = pumpStateFromString(q.value(3).toString().toStdString()).value_or(PumpState::Fault);
    for (int i = 0; i < 3; ++i) {
        p.chambers[std::size_t(i)].setpointKPa = q.value(4 + i).toDouble();
        p.chambers[std::size_t(i)].measuredKPa = q.value(7 + i).toDouble();
        p.chambers[std::size_t(i)].volumeUl = q.value(10 + i).toDouble();
    }
    return p;
}

} // namespace

Result<std::optional<PressureTelemetry>> SessionReader::telemetryAt(Timestamp t)
{
    QSqlQuery &q = *m_q->telemetryAt;
    q.addBindValue(qlonglong(t.count()));
    return first<PressureTelemetry>(q, telemetryFromRow);
}

Result<std::optional<ToolPose>> SessionReader::poseAt(const std::string &tool, Timestamp t)
{
    QSqlQuery &q = *m_q->poseAt;
    q.addBindValue(QString::fromStdString(tool));
    q.addBindValue(qlonglong(t.count()));
    return first<ToolPose>(q, poseFromRow);
}

Status SessionReader::forEachPose(const std::function<void(Timestamp, const std::string &, const ToolPose &)> &visit)
{
    QSqlQuery q(QSqlDatabase::database(m_connection, false));
    q.setForwardOnly(true);
    if (!q.exec(QStringLiteral("SELECT * FROM poses ORDER BY t, tool")))
        return fail(sqlError(q.lastError()));
    while (q.next())
        visit(Timestamp(q.value(1).toLongLong()), q.value(0).toString().toStdString(), poseFromRow(q));
    if (q.lastError().isValid())
        return fail(sqlError(q.lastError()));
    return {};
}

Result<std::vector<TorqueSample>> SessionReader::torqueIn(Timestamp after, Timestamp upTo)
{
    QSqlQuery &q = *m_q->torqueIn;
    q.addBindValue(qlonglong(after.count()));
    q.addBindValue(qlonglong(upTo.count()));
    if (!q.exec())
        return fail(sqlError(q.lastError()));
    std::vector<TorqueSample> out;
    while (q.next())
        out.push_back({Timestamp(q.value(0).toLongLong()), q.value(2).toDouble(), q.value(3).toInt(),
                       std::uint32_t(q.value(1).toLongLong())});
    if (q.lastError().isValid())
        return fail(sqlError(q.lastError()));
    q.finish();
    return out;
}

Result<double> SessionReader::batteryAt(Timestamp t)
{
    QSqlQuery &q = *m_q->batteryAt;
    q.addBindValue(qlonglong(t.count()));
    auto percent = first<double>(q, [](const QSqlQuery &row) { return row.value(0).toDouble(); });
    if (!percent)
        return Error{percent.error()};
    return percent.value().value_or(0.0);
}

const std::vector<std::string> &SessionReader::tableNames()
{
    // The samples as one table, one row per tick, in every schema (schema 2's through the
    // reader's view).
    static const std::vector<std::string> names = [] {
        std::vector<std::string> out(std::begin(kTables), std::end(kTables));
        out.insert(out.begin() + 1, "samples");
        return out;
    }();
    return names;
}

Status SessionReader::forEachRow(const std::string &table, const std::function<void(const std::vector<QString> &)> &header,
                                 const std::function<void(const std::vector<QString> &)> &row)
{
    const auto &names = tableNames();
    if (std::find(names.begin(), names.end(), table) == names.end())
        return Error{"no table " + table + " in a session"};
    QSqlQuery q(QSqlDatabase::database(m_connection, false));
    q.setForwardOnly(true);
    const QString order = table == "meta" ? QStringLiteral("key") : table == "poses" ? QStringLiteral("t, tool")
                                                                                       : QStringLiteral("t");
    if (!q.exec(QStringLiteral("SELECT * FROM %1 ORDER BY %2").arg(QString::fromStdString(table), order)))
        return fail(sqlError(q.lastError()));
    std::vector<QString> columns;
    const QSqlRecord record = q.record();
    for (int i = 0; i < record.count(); ++i)
        columns.push_back(record.fieldName(i));
    header(columns);
    std::vector<QString> values(columns.size());
    while (q.next()) {
        for (int i = 0; i < int(columns.size()); ++i) {
            const QVariant v = q.value(i);
            values[std::size_t(i)] = v.isNull() ? QString()
                                     : v.typeId() == QMetaType::Double ? QString::number(v.toDouble(), 'g', 17)
                                                                       : v.toString();
        }
        row(values);
    }
    if (q.lastError().isValid())
        return fail(sqlError(q.lastError()));
    return {};
}

} // namespace coil::devices
