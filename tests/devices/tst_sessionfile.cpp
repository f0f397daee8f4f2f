// SPDX-License-Identifier: BSD-3-Clause
// The session file: what is written reads back exactly; damaged, foreign and newer files
// are refused with a message that names them; replay devices give back what was recorded.
#include "devices/replay/replaydevices.h"
#include "devices/session/sessionfile.h"
#include "devices/session/sessionpoints.h"

#include "../files/smalldisk.h"

#include <QCoreApplication>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QSqlDatabase>
#include <QSqlQuery>
#include <QTemporaryDir>

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <thread>

#include <sys/stat.h>
#include <unistd.h>

using namespace coil;
using namespace coil::devices;
using std::chrono::milliseconds;

namespace {

SessionInfo info()
{
    SessionInfo i;
    i.appVersion = "test";
    i.command = "trace";
    i.clock = "virtual";
    i.seed = 7;
    i.trackerRateHz = 40.0;
    i.profileSource = "test.json";
    i.profileJson = R"({"name": "x"})";
    i.plateTargetsMm = {{1.5, 2.25, 0.0}, {-3.0, 1e-17, 0.0}};
    return i;
}

/// A tick with every field set to something that depends on n, awkward doubles included.
TickRecord tick(int n)
{
    TickRecord r;
    LoopSample &s = r.sample;
    s.time = milliseconds(n);
    s.mode = n % 2 ? LoopMode::Auto : LoopMode::Manual;
    s.pumpState = PumpState::Run;
    s.setpointKPa = {0.1 * n, 1.0 / 3.0, std::sqrt(2.0) * n};
    s.measuredKPa = {n * 0.7, 2.0, 3.0 + 1e-13};
    s.volumeUl = {10.0, 20.0, 30.0};
    s.tipValid = n % 3 != 0;
    s.tipMm = {1.0 / (n + 1), 2.0, 40.0};
    s.estimatedTipMm = {1.5, 2.5, 39.5};
    s.goalIndex = std::size_t(n);
    s.goalCount = 500;
    s.haveGoal = true;
    s.goalMm = {0.25, 0.5, 41.0};
    s.errorMm = 0.123456789012345;
    s.reachedGoal = n % 5 == 0 ? n : -1;
    s.target = 2;
    s.plateValid = true;
    s.plateToBase.linear() = Eigen::AngleAxisd(0.3 + 0.001 * n, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    s.plateToBase.translation() = Eigen::Vector3d(0.5, -0.25, 44.0 + n);
    s.targetsMm = {{n * 1.0, 0.0, 44.0}};
    s.projectedTargetsMm = {{n * 1.0, 0.0, 38.0}};
    s.anchorsMm = n > 2 ? std::vector<Eigen::Vector3d>{{3.0, 4.0, 5.0}} : std::vector<Eigen::Vector3d>{};
    s.procedureState = ProcedureState::Implant;
    s.anchor = 1;
    s.torqueNmm = 1.23;
    s.tickMicros = 12.5;
    PressureTelemetry t;
    t.time = milliseconds(n / 10 * 10);
    t.sequence = std::uint64_t(n / 10);
    t.state = PumpState::Run;
    t.chambers[1].measuredKPa = n / 10 * 0.5;
    r.readings.telemetry = t;
    ToolPose tip;
    tip.time = milliseconds(n / 25 * 25);
    tip.frame = std::uint32_t(n / 25);
    tip.status = n / 25 == 2 ? PoseStatus::Missing : PoseStatus::Valid;
    tip.positionMm = {0.1 * (n / 25), 0.0, 150.0};
    tip.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.01 * (n / 25), Eigen::Vector3d::UnitZ()));
    r.readings.poses = {{"Tip", tip}};
    if (n % 4 == 0)
        r.readings.torque = {{milliseconds(n), 0.01 * n, 512 + n, std::uint32_t(n)}};
    r.readings.batteryPercent = 90.0;
    r.readings.states = {{"pressure", {DeviceState::Streaming, ""}}, {"tracker", {DeviceState::Streaming, ""}}};
    if (n >= 80)
        r.readings.states[1].second = {DeviceState::Fault, "cable pulled"};
    r.truth = GroundTruth{{1.0, 2.0, 3.0 + n}, 0.5 * n};
    return r;
}

QString writeSession(const QTemporaryDir &dir, int ticks = 100, const char *name = "s.coilsession")
{
    const QString path = dir.filePath(QString::fromLatin1(name));
    auto writer = SessionWriter::create(path, info());
    EXPECT_TRUE(writer) << (writer ? "" : writer.error());
    std::vector<TickRecord> batch;
    for (int n = 0; n < ticks; ++n)
        batch.push_back(tick(n));
    EXPECT_TRUE(writer.value()->append(batch, {{milliseconds(5), "message", Severity::Error, "estop", "E-STOP", {}},
                                               {milliseconds(9), "path", Severity::Info, "path", "3 goals", "[[1,2,3]]"}}));
    return path;
}

bool sameSample(const LoopSample &a, const LoopSample &b)
{
    return a.time == b.time && a.mode == b.mode && a.pumpState == b.pumpState && a.setpointKPa == b.setpointKPa
           && a.measuredKPa == b.measuredKPa && a.volumeUl == b.volumeUl && a.tipValid == b.tipValid && a.tipMm == b.tipMm
           && a.estimatedTipMm == b.estimatedTipMm && a.goalIndex == b.goalIndex && a.goalCount == b.goalCount
           && a.haveGoal == b.haveGoal && a.goalMm == b.goalMm && a.errorMm == b.errorMm && a.reachedGoal == b.reachedGoal
           && a.target == b.target && a.plateValid == b.plateValid
           && a.plateToBase.translation() == b.plateToBase.translation() && a.targetsMm == b.targetsMm
           && a.projectedTargetsMm == b.projectedTargetsMm && a.anchorsMm == b.anchorsMm
           && a.procedureState == b.procedureState && a.anchor == b.anchor && a.torqueNmm == b.torqueNmm;
}

} // namespace

TEST(SessionFile, EverySampleReadsBackExactly)
{
    QTemporaryDir dir;
    const QString path = writeSession(dir);
    auto reader = SessionReader::open(path);
    ASSERT_TRUE(reader) << reader.error();
    SessionReader &r = *reader.value();
    EXPECT_EQ(r.info().command, "trace");
    EXPECT_EQ(r.info().seed, 7u);
    EXPECT_EQ(r.info().trackerRateHz, 40.0);
    EXPECT_EQ(r.info().plateTargetsMm, info().plateTargetsMm);
    EXPECT_EQ(r.firstTime(), milliseconds(0));
    EXPECT_EQ(r.lastTime(), milliseconds(99));
    ASSERT_EQ(r.events().size(), 2u);
    EXPECT_EQ(r.events()[0].cause, "estop");
    EXPECT_EQ(r.events()[0].severity, Severity::Error);
    EXPECT_EQ(r.events()[1].data, "[[1,2,3]]");

    int n = 0;
    ASSERT_TRUE(r.forEachSample([&](const LoopSample &s, const std::optional<GroundTruth> &truth) {
        const TickRecord expected = tick(n);
        EXPECT_TRUE(sameSample(s, expected.sample)) << "sample " << n;
        EXPECT_TRUE(s.plateToBase.linear().isApprox(expected.sample.plateToBase.linear(), 1e-14));
        EXPECT_TRUE(truth && truth->tipMm == expected.truth->tipMm && truth->contactForceN == expected.truth->contactForceN);
        ++n;
        return true;
    }));
    EXPECT_EQ(n, 100);

    // Between ticks: the newest at or before; before the first: the first.
    auto at = r.sampleAt(milliseconds(42) + std::chrono::microseconds(500));
    ASSERT_TRUE(at);
    EXPECT_TRUE(sameSample(at.value().sample, tick(42).sample));
    EXPECT_TRUE(sameSample(r.sampleAt(milliseconds(-5)).value().sample, tick(0).sample));
}

TEST(SessionFile, DeviceStreamsAreStoredWhenTheyChangeAndReadBackAsTheLoopSawThem)
{
    QTemporaryDir dir;
    auto reader = SessionReader::open(writeSession(dir));
    ASSERT_TRUE(reader);
    SessionReader &r = *reader.value();
    for (int n : {0, 9, 10, 37, 99}) {
        const TickRecord expected = tick(n);
        auto t = r.telemetryAt(milliseconds(n));
        ASSERT_TRUE(t && t.value());
        EXPECT_EQ(t.value()->sequence, expected.readings.telemetry->sequence);
        EXPECT_EQ(t.value()->chambers[1].measuredKPa, expected.readings.telemetry->chambers[1].measuredKPa);
        auto p = r.poseAt("Tip", milliseconds(n));
        ASSERT_TRUE(p && p.value());
        const ToolPose &want = expected.readings.poses[0].second;
        EXPECT_EQ(p.value()->frame, want.frame);
        EXPECT_EQ(p.value()->status, want.status);
        EXPECT_EQ(p.value()->positionMm, want.positionMm);
        EXPECT_EQ(p.value()->orientation.coeffs(), want.orientation.coeffs());
    }
    EXPECT_FALSE(r.poseAt("Plate", milliseconds(50)).value()) << "a tool never seen has no pose";
    auto torque = r.torqueIn(milliseconds(10), milliseconds(20));
    ASSERT_TRUE(torque);
    ASSERT_EQ(torque.value().size(), 3u); // ticks 12, 16, 20
    EXPECT_EQ(torque.value()[0].hallCounts, 524);

    // Stored on change: 10 telemetry frames, 4 tip frames (+ their status change), not 100.
    QSqlDatabase db = QSqlDatabase::addDatabase(QStringLiteral("QSQLITE"), QStringLiteral("count"));
    {
        db.setDatabaseName(r.path());
        ASSERT_TRUE(db.open());
        QSqlQuery q(db);
        ASSERT_TRUE(q.exec(QStringLiteral("SELECT (SELECT count(*) FROM telemetry), (SELECT count(*) FROM poses), "
                                          "(SELECT count(*) FROM devices)")));
        ASSERT_TRUE(q.next());
        EXPECT_EQ(q.value(0).toInt(), 10);
        EXPECT_EQ(q.value(1).toInt(), 4);
        EXPECT_EQ(q.value(2).toInt(), 3); // two at the start, the tracker's fault
        db.close();
    }
    db = QSqlDatabase();
    QSqlDatabase::removeDatabase(QStringLiteral("count"));
}

TEST(SessionFile, ReplayDevicesGiveBackTheRecordingAndFailWhenTheRecordedDeviceFailed)
{
    QTemporaryDir dir;
    auto reader = SessionReader::open(writeSession(dir));
    ASSERT_TRUE(reader);
    ReplayPoseTracker tracker(*reader.value());
    ReplayTorqueHandle handle(*reader.value());
    ASSERT_FALSE(handle.connect()) << "the session has no torque device";
    ASSERT_TRUE(tracker.connect());
    tracker.start();
    for (int n = 0; n < 80; ++n) {
        tracker.poll(milliseconds(n));
        ASSERT_EQ(tracker.state(), DeviceState::Streaming);
        EXPECT_EQ(tracker.latest("Tip").frame, tick(n).readings.poses[0].second.frame);
    }
    EXPECT_EQ(tracker.nominalRateHz(), 40.0);
    tracker.poll(milliseconds(80));
    EXPECT_EQ(tracker.state(), DeviceState::Fault);
    EXPECT_NE(tracker.faultReason().find("cable pulled"), std::string::npos) << tracker.faultReason();
}

TEST(SessionFile, OfWritersRacingForOneNameExactlyOneGetsIt)
{
    // Two consoles started in the same second both found the default name free; the one
    // that lost used to open the winner's database and fail half-way ("table meta already
    // exists"). Now the name is taken by creating the file exclusively.
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("race.coilsession"));
    constexpr int writers = 8;
    std::atomic<int> ready = 0;
    std::atomic<int> won = 0;
    std::vector<std::string> errors(writers);
    std::vector<std::thread> threads;
    for (int i = 0; i < writers; ++i)
        threads.emplace_back([&, i] {
            ++ready;
            while (ready < writers) {
            }
            auto w = SessionWriter::create(path, info());
            if (w) {
                ++won;
                std::vector<TickRecord> batch{tick(0), tick(1)};
                EXPECT_TRUE(w.value()->append(batch, {}));
            } else {
                errors[i] = w.error();
            }
        });
    for (std::thread &t : threads)
        t.join();
    EXPECT_EQ(won, 1);
    for (const std::string &e : errors) {
        if (!e.empty()) {
            EXPECT_NE(e.find("already exists"), std::string::npos) << e;
        }
    }
    auto reader = SessionReader::open(path);
    ASSERT_TRUE(reader) << reader.error();
    EXPECT_EQ(reader.value()->info().command, "trace");
}

TEST(SessionFile, NeverWritesOverAnotherSession)
{
    QTemporaryDir dir;
    const QString path = writeSession(dir);
    const qint64 size = QFileInfo(path).size();
    auto again = SessionWriter::create(path, info());
    ASSERT_FALSE(again);
    EXPECT_NE(again.error().find("already exists"), std::string::npos) << again.error();
    EXPECT_EQ(QFileInfo(path).size(), size);
}

TEST(SessionFile, ADanglingSymlinkIsNamedForWhatItIs)
{
    // Issue 28: a session name that is a symlink to a missing file was "already exists".
    QTemporaryDir dir;
    const QString link = dir.filePath(QStringLiteral("link.coilsession"));
    ASSERT_TRUE(QFile::link(dir.filePath(QStringLiteral("gone.coilsession")), link));
    auto w = SessionWriter::create(link, info());
    ASSERT_FALSE(w);
    EXPECT_NE(w.error().find("link.coilsession: is a symlink to a missing file"), std::string::npos) << w.error();
    EXPECT_FALSE(QFileInfo::exists(dir.filePath(QStringLiteral("gone.coilsession"))));
}

TEST(SessionFile, NewerSchemaIsRefusedWithTheVersions)
{
    QTemporaryDir dir;
    const QString path = writeSession(dir);
    {
        QSqlDatabase db = QSqlDatabase::addDatabase(QStringLiteral("QSQLITE"), QStringLiteral("bump"));
        db.setDatabaseName(path);
        ASSERT_TRUE(db.open());
        QSqlQuery q(db);
        ASSERT_TRUE(q.exec(QStringLiteral("UPDATE meta SET value = '%1' WHERE key = 'schema'").arg(kSessionSchema + 1)));
        db.close();
    }
    QSqlDatabase::removeDatabase(QStringLiteral("bump"));
    auto r = SessionReader::open(path);
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().find(path.toStdString()), std::string::npos);
    EXPECT_NE(r.error().find("newer CoilPilot (session schema 3; this one reads up to 2)"), std::string::npos) << r.error();
}

TEST(SessionFile, TruncatedFileIsRefusedWithItsSizes)
{
    QTemporaryDir dir;
    const QString path = writeSession(dir, 3000);
    const qint64 size = QFileInfo(path).size();
    ASSERT_GT(size, 100000);
    ASSERT_TRUE(QFile::resize(path, size / 2));
    auto r = SessionReader::open(path);
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().find(path.toStdString()), std::string::npos);
    EXPECT_NE(r.error().find("truncated"), std::string::npos) << r.error();
}

TEST(SessionFile, CorruptPagesAreFoundAndNamed)
{
    QTemporaryDir dir;
    const QString path = writeSession(dir, 3000);
    {
        QFile f(path);
        ASSERT_TRUE(f.open(QIODevice::ReadWrite));
        f.seek(f.size() / 2 / 4096 * 4096);
        f.write(QByteArray(3 * 4096, char(0x5a)));
    }
    auto r = SessionReader::open(path);
    // The header may still read; then reading what is damaged must fail, and say so.
    if (r) {
        const Status check = r.value()->check();
        ASSERT_FALSE(check);
        EXPECT_NE(check.error().find(path.toStdString()), std::string::npos);
        EXPECT_NE(check.error().find("corrupt"), std::string::npos) << check.error();
        const Status all = r.value()->forEachSample([](const LoopSample &, const std::optional<GroundTruth> &) { return true; });
        EXPECT_FALSE(all) << "reading every sample through damaged pages must fail";
    } else {
        EXPECT_NE(r.error().find("corrupt"), std::string::npos) << r.error();
    }
}

TEST(SessionFile, ForeignFilesAreNotSessions)
{
    QTemporaryDir dir;
    const QString text = dir.filePath(QStringLiteral("notes.coilsession"));
    {
        QFile f(text);
        ASSERT_TRUE(f.open(QIODevice::WriteOnly));
        f.write("time,pressure\n0,1\n");
    }
    auto r = SessionReader::open(text);
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().find("not a database"), std::string::npos) << r.error();

    const QString empty = dir.filePath(QStringLiteral("empty.coilsession"));
    QFile(empty).open(QIODevice::WriteOnly);
    EXPECT_NE(SessionReader::open(empty).error().find("empty"), std::string::npos);

    const QString other = dir.filePath(QStringLiteral("other.sqlite"));
    {
        QSqlDatabase db = QSqlDatabase::addDatabase(QStringLiteral("QSQLITE"), QStringLiteral("other"));
        db.setDatabaseName(other);
        ASSERT_TRUE(db.open());
        QSqlQuery(db).exec(QStringLiteral("CREATE TABLE t(x)"));
        db.close();
    }
    QSqlDatabase::removeDatabase(QStringLiteral("other"));
    auto o = SessionReader::open(other);
    ASSERT_FALSE(o);
    EXPECT_NE(o.error().find("not a CoilPilot session"), std::string::npos) << o.error();
    EXPECT_NE(SessionReader::open(dir.filePath(QStringLiteral("missing"))).error().find("no such file"), std::string::npos);
}

TEST(SessionFile, AFinishedSessionIsReadWithoutWalOrShm)
{
    // A replay only reads: it makes no -wal or -shm beside the session, not even while open.
    QTemporaryDir dir;
    const QString path = writeSession(dir);
    ASSERT_FALSE(QFileInfo::exists(path + QStringLiteral("-wal")));
    {
        auto reader = SessionReader::open(path);
        ASSERT_TRUE(reader) << reader.error();
        ASSERT_TRUE(reader.value()->check());
        EXPECT_FALSE(QFileInfo::exists(path + QStringLiteral("-wal")));
        EXPECT_FALSE(QFileInfo::exists(path + QStringLiteral("-shm")));
    }
    EXPECT_EQ(QDir(dir.path()).entryList(QDir::Files | QDir::Hidden), QStringList{QStringLiteral("s.coilsession")});
}

TEST(SessionFile, ASessionInAReadOnlyFolderOpens)
{
    // Root writes through any permission bits: a read-only mount is read-only for root too.
    testsupport::SmallDisk disk("1m");
    if (!disk.mounted())
        GTEST_SKIP() << "SKIPPED, the read-only folder is not tested: " << disk.why();
    QTemporaryDir dir;
    const QString made = writeSession(dir);
    const QString path = QString::fromStdString(disk / "s.coilsession");
    ASSERT_TRUE(QFile::copy(made, path));
    ASSERT_TRUE(disk.remountReadOnly());
    ASSERT_NE(::access(disk.path().c_str(), W_OK), 0);
    auto reader = SessionReader::open(path);
    ASSERT_TRUE(reader) << reader.error();
    EXPECT_EQ(reader.value()->info().command, "trace");
    EXPECT_TRUE(reader.value()->check());
    EXPECT_TRUE(reader.value()->sampleAt(milliseconds(50)));
}

TEST(SessionFile, ACutShortSessionInAReadOnlyFolderSaysReadOnly)
{
    // A -wal beside it (the recording was killed) needs a -shm SQLite cannot make here.
    testsupport::SmallDisk disk("1m");
    if (!disk.mounted())
        GTEST_SKIP() << "SKIPPED, the read-only folder is not tested: " << disk.why();
    QTemporaryDir dir;
    const QString path = QString::fromStdString(disk / "s.coilsession");
    ASSERT_TRUE(QFile::copy(writeSession(dir), path));
    {
        QFile wal(path + QStringLiteral("-wal"));
        ASSERT_TRUE(wal.open(QIODevice::WriteOnly));
    }
    ASSERT_TRUE(disk.remountReadOnly());
    auto reader = SessionReader::open(path);
    ASSERT_FALSE(reader);
    EXPECT_NE(reader.error().find(path.toStdString() + ": "), std::string::npos) << reader.error();
    EXPECT_NE(reader.error().find("read-only"), std::string::npos) << reader.error();
}

TEST(SessionFile, AFullDiskLeavesNoSessionBehind)
{
    testsupport::SmallDisk disk("12k");
    if (!disk.mounted())
        GTEST_SKIP() << "SKIPPED, the full disk is not tested: " << disk.why();
    const QString path = QString::fromStdString(disk / "s.coilsession");
    auto writer = SessionWriter::create(path, info());
    ASSERT_FALSE(writer);
    EXPECT_NE(writer.error().find(path.toStdString()), std::string::npos) << writer.error();
    EXPECT_TRUE(QDir(QString::fromStdString(disk.path())).entryList(QDir::AllEntries | QDir::Hidden | QDir::NoDotAndDotDot).isEmpty());
}

TEST(SessionFile, AWriterIntoAMissingFolderSaysSo)
{
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("none/s.coilsession"));
    auto writer = SessionWriter::create(path, info());
    ASSERT_FALSE(writer);
    EXPECT_NE(writer.error().find("does not exist"), std::string::npos) << writer.error();
}

TEST(SessionFile, WhatIsNotAFileIsNamedNotMissing)
{
    QTemporaryDir dir;
    const QString fifo = dir.filePath(QStringLiteral("fifo"));
    ASSERT_EQ(::mkfifo(QFile::encodeName(fifo).constData(), 0600), 0);
    const QString loop = dir.filePath(QStringLiteral("loop"));
    ASSERT_TRUE(QFile::link(loop, loop));
    struct Case {
        QString path;
        const char *said;
    };
    for (const Case &c : {Case{dir.path(), "is a directory"}, Case{fifo, "is a FIFO, not a file"},
                          Case{QStringLiteral("/dev/zero"), "is a device, not a file"}, Case{loop, "symlink loop"}}) {
        auto r = SessionReader::open(c.path); // a FIFO must not block here
        ASSERT_FALSE(r);
        EXPECT_EQ(r.error(), c.path.toStdString() + ": " + c.said);
    }
}

int main(int argc, char **argv)
{
    QCoreApplication app(argc, argv);
    testing::InitGoogleTest(&argc, argv);
    return RUN_ALL_TESTS();
}

TEST(SessionPoints, ADamagedListIsRefusedWholeNotReadAsPointsAtZero)
{
    using coil::devices::pointsFromText;
    using coil::devices::pointsText;
    // Written and read back exactly, whatever the values.
    const std::vector<Eigen::Vector3d> points{{0.1, -2.5, 40.0}, {1e-300, 12345.678901234567, -0.0}};
    const auto back = pointsFromText(pointsText(points));
    ASSERT_TRUE(back.has_value());
    ASSERT_EQ(back->size(), points.size());
    for (std::size_t i = 0; i < points.size(); ++i)
        EXPECT_EQ((*back)[i], points[i]);
    EXPECT_TRUE(pointsFromText("").has_value() && pointsFromText("")->empty());
    // A field that is not a number used to be read as 0, and a short entry dropped.
    for (const char *damaged : {"1 abc 3", "1 2", "1 2 3;4 5", "1 2 3 4", "nan 1 2", "1e999 0 0", "1  2 3", " 1 2 3",
                                "1 2 3x"})
        EXPECT_FALSE(pointsFromText(damaged).has_value()) << damaged;
}

// Issue 28: a -wal that came from another database made a good session read as foreign.
TEST(SessionFile, AForeignWalBesideASessionIsNamed)
{
    QTemporaryDir dir;
    const QString path = writeSession(dir);
    ASSERT_TRUE(SessionReader::open(path));
    // Another database's -wal, left where this session's would be.
    const QString other = dir.filePath(QStringLiteral("other.db"));
    {
        QSqlDatabase db = QSqlDatabase::addDatabase(QStringLiteral("QSQLITE"), QStringLiteral("other"));
        db.setDatabaseName(other);
        ASSERT_TRUE(db.open());
        QSqlQuery q(db);
        ASSERT_TRUE(q.exec(QStringLiteral("PRAGMA journal_mode=WAL")));
        ASSERT_TRUE(q.exec(QStringLiteral("PRAGMA wal_autocheckpoint=0")));
        ASSERT_TRUE(q.exec(QStringLiteral("CREATE TABLE t(x)")));
        ASSERT_TRUE(q.exec(QStringLiteral("INSERT INTO t VALUES(1)")));
        ASSERT_TRUE(QFile::copy(other + QStringLiteral("-wal"), path + QStringLiteral("-wal")));
        q.finish();
        db.close();
    }
    QSqlDatabase::removeDatabase(QStringLiteral("other"));
    QFile::remove(path + QStringLiteral("-shm"));
    auto r = SessionReader::open(path);
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().find("the -wal file beside it"), std::string::npos) << r.error();
    EXPECT_NE(r.error().find("is not this session's: the session reads whole without it; move that file away"),
              std::string::npos)
        << r.error();
}
