// SPDX-License-Identifier: BSD-3-Clause
// Recording and replay: the control loop run on a recorded session sees what it saw live;
// `coilpilot replay` recomputes a run's figures from the file alone; damaged files get a
// message, not a crash; a recording killed with SIGKILL stays readable and lost ≤ 250 ms.
#include "clirun.h"

#include "app/runtime/controlengine.h"
#include "app/runtime/landmarkfile.h"
#include "app/runtime/sessionjson.h"
#include "app/runtime/sessionrecorder.h"

#include "devices/benchprofile.h"
#include "devices/deviceregistry.h"
#include "devices/replay/replaydevices.h"
#include "devices/session/sessionfile.h"

#include <QCoreApplication>
#include <QDateTime>
#include <QFile>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QSqlDatabase>
#include <QSqlError>
#include <QSqlQuery>
#include <QSqlRecord>
#include <QTemporaryDir>
#include <QThread>

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <optional>

using namespace coil;
using namespace coil::app;
using namespace std::chrono_literals;
using devices::Timestamp;

namespace {

const QString kProfile = QStringLiteral(COILPILOT_SOURCE_DIR "/resources/profiles/sim.json");
const QString kAnnulus = QStringLiteral(COILPILOT_SOURCE_DIR "/resources/landmarks/sample-annulus.csv");

using clitest::CliRun;
CliRun coilpilot(const QStringList &arguments)
{
    return clitest::runCoilpilot(arguments);
}

QJsonObject readJson(const QString &path)
{
    QFile f(path);
    EXPECT_TRUE(f.open(QIODevice::ReadOnly)) << path.toStdString();
    return QJsonDocument::fromJson(f.readAll()).object();
}

/// Runs `statements` on the session file at `path`, as a person with sqlite3 would; the
/// rows the last one gives, each as its columns joined by a space. An error names the statement.
Result<QStringList> editSession(const QString &path, const QStringList &statements)
{
    Result<QStringList> out = QStringList{};
    {
        QSqlDatabase db = QSqlDatabase::addDatabase(QStringLiteral("QSQLITE"), QStringLiteral("edit"));
        db.setDatabaseName(path);
        if (!db.open())
            return Error{db.lastError().text().toStdString()};
        QSqlQuery q(db);
        for (const QString &statement : statements) {
            if (!q.exec(statement)) {
                out = Error{statement.toStdString() + ": " + q.lastError().text().toStdString()};
                break;
            }
            QStringList rows;
            while (q.isSelect() && q.next()) {
                QStringList columns;
                for (int i = 0; i < q.record().count(); ++i)
                    columns << q.value(i).toString();
                rows << columns.join(QLatin1Char(' '));
            }
            out = rows;
        }
        q.finish();
        db.close();
    }
    QSqlDatabase::removeDatabase(QStringLiteral("edit"));
    return out;
}

/// A closed loop on `bench`, ticked at `times`: the path set before the first tick, the
/// trace started after tick `startAfter`. Every sample is kept.
std::vector<LoopSample> runLoop(devices::Bench bench, const devices::BenchProfile &profile,
                                const std::vector<Eigen::Vector3d> &path, const std::vector<Timestamp> &times,
                                std::size_t startAfter, SessionRecorder *recorder)
{
    std::vector<LoopSample> samples;
    auto engine = ControlEngine::create(std::move(bench), profile, {}, [&](const LoopSample &s) { samples.push_back(s); });
    EXPECT_TRUE(engine) << (engine ? "" : engine.error());
    ControlEngine &loop = *engine.value();
    loop.setRecorder(recorder);
    EXPECT_TRUE(loop.connect(Timestamp(0)));
    EXPECT_TRUE(loop.setPath(path));
    for (std::size_t i = 0; i < times.size(); ++i) {
        loop.tick(times[i]);
        if (i == startAfter) {
            EXPECT_TRUE(loop.startTrace());
        }
    }
    loop.shutdown();
    return samples;
}

/// runLoop on the simulated bench (seed 3), recorded into `file`; the trace started after
/// tick 300. Every tick's sample must have been written.
std::vector<LoopSample> recordLoop(const devices::BenchProfile &profile, const std::vector<Eigen::Vector3d> &path,
                                   const std::vector<Timestamp> &times, const QString &file)
{
    auto bench = devices::DeviceRegistry::instance().create(profile, 3);
    EXPECT_TRUE(bench);
    if (!bench)
        return {};
    auto recorder = SessionRecorder::start(file, sessionInfo(profile, kProfile, "test", true, 3,
                                                             bench.value().tracker->nominalRateHz()));
    EXPECT_TRUE(recorder) << (recorder ? "" : recorder.error());
    if (!recorder)
        return {};
    std::vector<LoopSample> live = runLoop(std::move(bench).value(), profile, path, times, 300, recorder.value().get());
    EXPECT_TRUE(recorder.value()->flush());
    EXPECT_EQ(recorder.value()->stats().samplesWritten, times.size());
    return live;
}

} // namespace

TEST(Replay, RecordedPointsWithDamagedCoordinatesAreRefusedNotReadAsZero)
{
    const std::vector<Eigen::Vector3d> path = {{1, 2, 3}, {4.5, -5, 6}};
    EXPECT_EQ(coil::app::pointsFromJson(coil::app::pointsJson(path)), path);
    EXPECT_TRUE(coil::app::pointsFromJson(R"([[1, 2, 3], [4, "x", 6]])").empty());
    EXPECT_TRUE(coil::app::pointsFromJson(R"([[1, 2]])").empty());
    coil::app::AnchorRecord anchor;
    anchor.anchor = 2;
    anchor.anchorPlateMm = {7, 8, 9};
    coil::app::AnchorRecord back;
    ASSERT_TRUE(coil::app::anchorFromJson(coil::app::anchorJson(anchor), back));
    EXPECT_EQ(back.anchorPlateMm, anchor.anchorPlateMm);
    EXPECT_FALSE(coil::app::anchorFromJson(R"({"anchor": 1, "anchorPlateMm": [1, null, 3]})", back));
}

TEST(Replay, TheLoopOnARecordingSeesWhatItSawLive)
{
    // GIVEN a trace on the simulated bench, recorded
    auto profile = devices::loadBenchProfile(kProfile);
    ASSERT_TRUE(profile);
    auto fitted = fitLandmarkFile(kAnnulus, 500);
    ASSERT_TRUE(fitted);
    QTemporaryDir dir;
    const QString file = dir.filePath(QStringLiteral("live.coilsession"));
    std::vector<Timestamp> times;
    // 8 s: the trace, asked for at 0.3 s, begins once the plate has been watched for 1.8 s.
    for (int i = 1; i <= 8000; ++i)
        times.push_back(Timestamp(i * 1'000'000LL + (i % 7) * 13'000)); // uneven, as real ticks are
    const std::vector<LoopSample> live = recordLoop(profile.value(), fitted.value().pathMm, times, file);
    ASSERT_EQ(live.size(), times.size());

    // WHEN the same loop runs on the replay devices of that file, with the same commands
    auto session = devices::SessionReader::open(file);
    ASSERT_TRUE(session) << session.error();
    auto replayProfile = devices::replayProfile(*session.value());
    ASSERT_TRUE(replayProfile) << replayProfile.error();
    auto bench = devices::DeviceRegistry::instance().create(replayProfile.value(), 99);
    ASSERT_TRUE(bench) << bench.error();
    EXPECT_EQ(bench.value().sim, nullptr) << "nothing is simulated in a replay";
    const std::vector<LoopSample> replayed = runLoop(std::move(bench).value(), replayProfile.value(),
                                                     fitted.value().pathMm, times, 300, nullptr);

    // THEN every sample is the same, to the last bit
    ASSERT_EQ(replayed.size(), live.size());
    std::size_t reached = 0;
    for (std::size_t i = 0; i < live.size(); ++i) {
        const LoopSample &a = live[i], &b = replayed[i];
        ASSERT_EQ(a.mode, b.mode) << "tick " << i;
        ASSERT_EQ(a.setpointKPa, b.setpointKPa) << "tick " << i;
        ASSERT_EQ(a.measuredKPa, b.measuredKPa) << "tick " << i;
        ASSERT_EQ(a.tipValid, b.tipValid) << "tick " << i;
        ASSERT_EQ(a.tipMm, b.tipMm) << "tick " << i;
        ASSERT_EQ(a.estimatedTipMm, b.estimatedTipMm) << "tick " << i;
        ASSERT_EQ(a.goalIndex, b.goalIndex) << "tick " << i;
        ASSERT_EQ(a.reachedGoal, b.reachedGoal) << "tick " << i;
        ASSERT_EQ(a.errorMm, b.errorMm) << "tick " << i;
        ASSERT_EQ(a.plateToBase.matrix(), b.plateToBase.matrix()) << "tick " << i;
        ASSERT_EQ(a.projectedTargetsMm, b.projectedTargetsMm) << "tick " << i;
        ASSERT_EQ(a.inContact, b.inContact) << "tick " << i;
        ASSERT_EQ(a.trackerRateHz, b.trackerRateHz) << "tick " << i;
        reached += a.reachedGoal >= 0;
    }
    EXPECT_GT(reached, 20u) << "the run must have traced, or the comparison shows little";
}

// GIVEN a trace on the simulated bench with the model's adaptation on, recorded
// WHEN the session is read back
// THEN it holds the adapted model as the loop had it, every 2 s while it learnt: each "model"
//      event's gains, ℓ0 shifts and offset are the live sample's of that tick, within their
//      physical bounds, and the message log a replay shows does not list them
TEST(Replay, TheAdaptedModelIsRecordedAsTheLoopHadIt)
{
    auto profile = devices::loadBenchProfile(kProfile);
    ASSERT_TRUE(profile);
    profile.value().planner.adaptation.enabled = true;
    auto fitted = fitLandmarkFile(kAnnulus, 500);
    ASSERT_TRUE(fitted);
    QTemporaryDir dir;
    const QString file = dir.filePath(QStringLiteral("adapted.coilsession"));
    std::vector<Timestamp> times;
    for (int i = 1; i <= 10000; ++i)
        times.push_back(Timestamp(i * 1'000'000LL));
    const std::vector<LoopSample> live = recordLoop(profile.value(), fitted.value().pathMm, times, file);
    ASSERT_TRUE(std::any_of(live.begin(), live.end(), [](const LoopSample &s) { return s.modelAdapted; }));
    auto session = devices::SessionReader::open(file);
    ASSERT_TRUE(session) << session.error();
    int models = 0;
    std::optional<Timestamp> previous;
    for (const auto &e : session.value()->events()) {
        if (e.kind != "model")
            continue;
        ++models;
        Eigen::Vector3d gain, shift, offset;
        ASSERT_TRUE(adaptedModelFromJson(e.data, gain, shift, offset)) << e.data;
        const auto at = std::find_if(live.begin(), live.end(), [&](const LoopSample &s) { return s.time == e.time; });
        ASSERT_NE(at, live.end());
        ASSERT_TRUE(at->modelAdapted);
        EXPECT_LT((gain - at->modelGain).norm(), 1e-12) << e.text;
        EXPECT_LT((shift - at->modelShiftMm).norm(), 1e-9) << e.text;
        EXPECT_LT((offset - at->modelOffsetMm).norm(), 1e-12) << e.text;
        EXPECT_GE(gain.minCoeff(), profile.value().planner.adaptation.minGain);
        EXPECT_LE(gain.maxCoeff(), profile.value().planner.adaptation.maxGain);
        EXPECT_NE(e.text.find("(profile"), std::string::npos) << e.text;
        if (previous) {
            EXPECT_GE(e.time - *previous, 2s);
        }
        previous = e.time;
    }
    EXPECT_GE(models, 3);
    // A damaged event is not read as a model.
    Eigen::Vector3d g, sh, o;
    EXPECT_FALSE(adaptedModelFromJson(R"({"strokeGain": [1, 1]})", g, sh, o));
    EXPECT_FALSE(adaptedModelFromJson("not json", g, sh, o));
}

TEST(Replay, ReportRecomputesTheTraceFiguresExactly)
{
    QTemporaryDir dir;
    const QString session = dir.filePath(QStringLiteral("trace.coilsession"));
    const CliRun trace = coilpilot({QStringLiteral("trace"), kAnnulus, QStringLiteral("--seed"), QStringLiteral("5"),
                                 QStringLiteral("--session"), session, QStringLiteral("--report"), dir.filePath(QStringLiteral("live.json"))});
    ASSERT_EQ(trace.exitCode, 0) << trace.err.toStdString();
    const QString csv = dir.filePath(QStringLiteral("csv"));
    const QString sequence = dir.filePath(QStringLiteral("run.seq.mha"));
    const CliRun replay = coilpilot({QStringLiteral("replay"), session, QStringLiteral("--report"), dir.filePath(QStringLiteral("replay.json")),
                                  QStringLiteral("--csv"), csv, QStringLiteral("--sequence"), sequence});
    ASSERT_EQ(replay.exitCode, 0) << replay.err.toStdString();
    const QJsonObject live = readJson(dir.filePath(QStringLiteral("live.json")));
    const QJsonObject again = readJson(dir.filePath(QStringLiteral("replay.json")));
    const QJsonObject t = again.value(QLatin1String("trace")).toObject();
    for (const char *key : {"goals", "goalsReached", "goalsSkipped", "medianErrorMm", "p95ErrorMm", "maxErrorMm",
                            "minErrorMm", "meanErrorMm", "errorMmPerGoal"})
        EXPECT_EQ(t.value(QLatin1String(key)), live.value(QLatin1String(key))) << key;
    EXPECT_EQ(again.value(QLatin1String("virtualDurationS")), live.value(QLatin1String("virtualDurationS")));
    EXPECT_EQ(again.value(QLatin1String("errorSource")).toString(), QStringLiteral("ground truth"));

    // A CSV per stream, with a header; the sequence has a frame per tracker frame.
    for (const char *table : {"samples", "telemetry", "poses", "torque", "events", "devices", "meta"}) {
        QFile f(csv + QStringLiteral("/") + QLatin1String(table) + QStringLiteral(".csv"));
        ASSERT_TRUE(f.open(QIODevice::ReadOnly)) << table;
        EXPECT_FALSE(f.readLine().trimmed().isEmpty()) << table;
    }
    QFile samples(csv + QStringLiteral("/samples.csv"));
    ASSERT_TRUE(samples.open(QIODevice::ReadOnly));
    EXPECT_TRUE(samples.readLine().startsWith("t,mode,expert,pump,sp1_kpa"));
    QFile seq(sequence);
    ASSERT_TRUE(seq.open(QIODevice::ReadOnly));
    const QByteArray text = seq.readAll();
    EXPECT_TRUE(text.startsWith("ObjectType = Image\n"));
    EXPECT_TRUE(text.contains("Seq_Frame0100_TipToTrackerTransformStatus = OK"));
    EXPECT_TRUE(text.endsWith("ElementDataFile = LOCAL\n"));
    const int frames = text.count("_TipToTrackerTransform = ");
    const QByteArray dimSize = QByteArray("DimSize = 0 0 ") + QByteArray::number(frames) + QByteArray("\n");
    EXPECT_TRUE(text.contains(dimSize));
    EXPECT_GT(frames, 1000); // 35 s at 40 Hz
}

TEST(Replay, ReportRecomputesTheContactFiguresExactly)
{
    // A trace allowed through the tissue, and one at a stand-off (the session holds the
    // moved path): replay gives back every contact figure the live run reported.
    const QString through = QStringLiteral(COILPILOT_SOURCE_DIR "/tests/data/landmarks/through-tissue.csv");
    for (const QString &option : {QStringLiteral("--allow-contact"), QStringLiteral("--standoff-mm=2.5")}) {
        QTemporaryDir dir;
        const QString session = dir.filePath(QStringLiteral("trace.coilsession"));
        const CliRun trace = coilpilot({QStringLiteral("trace"), through, option, QStringLiteral("--seed"), QStringLiteral("3"),
                                        QStringLiteral("--session"), session, QStringLiteral("--report"),
                                        dir.filePath(QStringLiteral("live.json"))});
        ASSERT_TRUE(trace.exitCode == 0 || trace.exitCode == 1) << trace.err.toStdString();
        const CliRun replay = coilpilot({QStringLiteral("replay"), session, QStringLiteral("--report"),
                                         dir.filePath(QStringLiteral("replay.json"))});
        ASSERT_EQ(replay.exitCode, 0) << replay.err.toStdString();
        const QJsonObject live = readJson(dir.filePath(QStringLiteral("live.json")));
        const QJsonObject t = readJson(dir.filePath(QStringLiteral("replay.json"))).value(QLatin1String("trace")).toObject();
        for (const char *key : {"contactGoals", "timeInContactS", "maxSensedContactForceN", "maxTrueContactForceN",
                                "contactPerGoal", "freeSpaceGoals", "freeSpaceMedianErrorMm", "freeSpaceMaxErrorMm",
                                "medianErrorMm", "maxErrorMm", "errorMmPerGoal"})
            EXPECT_EQ(t.value(QLatin1String(key)), live.value(QLatin1String(key))) << key << " with " << option.toStdString();
        if (option == QStringLiteral("--allow-contact"))
            EXPECT_GT(live.value(QLatin1String("contactGoals")).toInt(), 0);
        else
            EXPECT_EQ(live.value(QLatin1String("contactGoals")).toInt(), 0);
    }
}

TEST(Replay, ReportRecomputesTheImplantFiguresExactly)
{
    QTemporaryDir dir;
    const QString session = dir.filePath(QStringLiteral("implant.coilsession"));
    const CliRun implant = coilpilot({QStringLiteral("implant"), QStringLiteral("--anchors"), QStringLiteral("3"),
                                   QStringLiteral("--seed"), QStringLiteral("4"), QStringLiteral("--session"), session,
                                   QStringLiteral("--report"), dir.filePath(QStringLiteral("live.json"))});
    ASSERT_EQ(implant.exitCode, 0) << implant.err.toStdString();
    const CliRun replay = coilpilot({QStringLiteral("replay"), session, QStringLiteral("--report"), dir.filePath(QStringLiteral("replay.json")),
                                  QStringLiteral("--sequence"), dir.filePath(QStringLiteral("run.igs.nrrd"))});
    ASSERT_EQ(replay.exitCode, 0) << replay.err.toStdString();
    const QJsonObject live = readJson(dir.filePath(QStringLiteral("live.json")));
    const QJsonObject i = readJson(dir.filePath(QStringLiteral("replay.json"))).value(QLatin1String("implant")).toObject();
    for (const char *key : {"anchorsImplanted", "meanErrorMm", "minErrorMm", "maxErrorMm", "maxContactForceN"})
        EXPECT_EQ(i.value(QLatin1String(key)), live.value(QLatin1String(key))) << key;
    const QJsonArray a = i.value(QLatin1String("perAnchor")).toArray(), b = live.value(QLatin1String("perAnchor")).toArray();
    ASSERT_EQ(a.size(), 3);
    ASSERT_EQ(a.size(), b.size());
    for (int n = 0; n < a.size(); ++n)
        for (const char *key : {"anchor", "target", "errorMm", "trackedErrorMm", "contactForceMaxN", "torquePeakNmm", "releaseTimeS"})
            EXPECT_EQ(a[n].toObject().value(QLatin1String(key)), b[n].toObject().value(QLatin1String(key))) << n << key;

    QFile seq(dir.filePath(QStringLiteral("run.igs.nrrd")));
    ASSERT_TRUE(seq.open(QIODevice::ReadOnly));
    const QByteArray text = seq.readAll();
    EXPECT_TRUE(text.startsWith("NRRD0004\n"));
    EXPECT_TRUE(text.contains("kinds: domain domain list\n"));
    EXPECT_TRUE(text.contains("Seq_Frame0000_TrackerToBaseTransform:=1 0 0 0 0 -1 0 0 0 0 -1 200 0 0 0 1\n"));
    EXPECT_TRUE(text.endsWith("\n\n"));
}

TEST(Replay, DamagedNewerAndForeignFilesGetAMessageNotACrash)
{
    QTemporaryDir dir;
    const QString good = dir.filePath(QStringLiteral("good.coilsession"));
    ASSERT_EQ(coilpilot({QStringLiteral("trace"), kAnnulus, QStringLiteral("--points"), QStringLiteral("200"),
                         QStringLiteral("--session"), good}).exitCode, 0);
    // A session is never written over.
    const qint64 size = QFileInfo(good).size();
    const CliRun again = coilpilot({QStringLiteral("trace"), kAnnulus, QStringLiteral("--session"), good});
    EXPECT_EQ(again.exitCode, 2);
    EXPECT_TRUE(again.err.contains(QStringLiteral("already exists"))) << again.err.toStdString();
    EXPECT_EQ(QFileInfo(good).size(), size);

    auto copy = [&](const char *name) {
        const QString path = dir.filePath(QLatin1String(name));
        EXPECT_TRUE(QFile::copy(good, path));
        return path;
    };
    const QString truncated = copy("truncated.coilsession");
    ASSERT_TRUE(QFile::resize(truncated, size / 3));
    const QString corrupt = copy("corrupt.coilsession");
    {
        QFile f(corrupt);
        ASSERT_TRUE(f.open(QIODevice::ReadWrite));
        f.seek(size / 2 / 4096 * 4096);
        f.write(QByteArray(4 * 4096, char(0xa5)));
    }
    const QString newer = copy("newer.coilsession");
    {
        QSqlDatabase db = QSqlDatabase::addDatabase(QStringLiteral("QSQLITE"), QStringLiteral("newer"));
        db.setDatabaseName(newer);
        ASSERT_TRUE(db.open());
        ASSERT_TRUE(QSqlQuery(db).exec(QStringLiteral("UPDATE meta SET value = '9' WHERE key = 'schema'")));
        db.close();
    }
    QSqlDatabase::removeDatabase(QStringLiteral("newer"));
    const QString text = dir.filePath(QStringLiteral("text.coilsession"));
    {
        QFile f(text);
        ASSERT_TRUE(f.open(QIODevice::WriteOnly));
        f.write(QByteArray(5000, 'x'));
    }
    for (const auto &[path, words] : std::vector<std::pair<QString, QString>>{
             {truncated, QStringLiteral("truncated")},
             {corrupt, QStringLiteral("corrupt")},
             {newer, QStringLiteral("newer CoilPilot (session schema 9")},
             {text, QStringLiteral("not a database")}}) {
        const CliRun r = coilpilot({QStringLiteral("replay"), path, QStringLiteral("--report"), dir.filePath(QStringLiteral("r.json"))});
        EXPECT_EQ(r.exitCode, 2) << path.toStdString() << ": " << r.err.toStdString();
        EXPECT_TRUE(r.err.startsWith(QStringLiteral("coilpilot replay: ") + path)) << r.err.toStdString();
        EXPECT_TRUE(r.err.contains(words)) << r.err.toStdString();
        EXPECT_EQ(r.err.count(QLatin1Char('\n')), 1) << "one line: " << r.err.toStdString();
        EXPECT_FALSE(QFileInfo::exists(dir.filePath(QStringLiteral("r.json")))) << "no report from a bad file";
    }
}

// A session is a file people send each other: each of these edits makes one that no
// recorder wrote, and each is refused with the row, column or table named, never read as
// values (a text in a number column used to be 0, a partial truth a tip at 0, an unknown
// mode the previous one) nor allowed to cost gigabytes or run forever.
TEST(Replay, HostileSessionsAreRefusedNamingWhatIsWrong)
{
    QTemporaryDir dir;
    const QString good = dir.filePath(QStringLiteral("good.coilsession"));
    ASSERT_EQ(coilpilot({QStringLiteral("trace"), kAnnulus, QStringLiteral("--points"), QStringLiteral("200"),
                         QStringLiteral("--session"), good}).exitCode, 0);
    ASSERT_EQ(coilpilot({QStringLiteral("replay"), good, QStringLiteral("--report"), dir.filePath(QStringLiteral("ok.json"))}).exitCode, 0);
    // Schema 2: a tick's own columns in ticks, the rest in the states row it names.
    const char *aRow = "t = (SELECT t FROM ticks ORDER BY t LIMIT 1 OFFSET 50)";
    const char *itsState = "id = (SELECT state FROM ticks ORDER BY t LIMIT 1 OFFSET 50)";
    const std::vector<std::pair<QString, QString>> cases{
        {QStringLiteral("UPDATE ticks SET true_tip_x_mm = 'abc' WHERE %1").arg(QLatin1String(aRow)),
         QStringLiteral("true_tip_x_mm holds \"abc\" where a number or NULL belongs")},
        {QStringLiteral("UPDATE ticks SET true_tip_y_mm = NULL WHERE %1").arg(QLatin1String(aRow)),
         QStringLiteral("has part of a ground truth")},
        {QStringLiteral("UPDATE states SET goal_count = 40"), QStringLiteral("of a path of 40 goals")},
        {QStringLiteral("UPDATE states SET mode = 'Warp' WHERE %1").arg(QLatin1String(itsState)),
         QStringLiteral("mode holds \"Warp\" where a name this CoilPilot knows belongs")},
        {QStringLiteral("UPDATE states SET reached = 2.5 WHERE %1").arg(QLatin1String(itsState)),
         QStringLiteral("reached holds 2.5 where an integer from -1 to 1000000000 belongs")},
        // A tick that names no state: its state's columns are missing, not the last ones.
        {QStringLiteral("UPDATE ticks SET state = 987654321 WHERE %1").arg(QLatin1String(aRow)),
         QStringLiteral("mode holds NULL where a name this CoilPilot knows belongs")},
        {QStringLiteral("UPDATE ticks SET t = -9223372036854775000 WHERE t = (SELECT min(t) FROM ticks)"),
         QStringLiteral("not the times of one session")},
        {QStringLiteral("UPDATE ticks SET t = t + 9200000000000000000"), QStringLiteral("not the times of one session")},
        {QStringLiteral("UPDATE events SET t = t + 600000000000 WHERE kind = 'run' AND cause = 'start'"),
         QStringLiteral("s that never started")},
        {QStringLiteral("UPDATE events SET severity = 'fatal'"), QStringLiteral("the severity \"fatal\"")},
        {QStringLiteral("UPDATE events SET t = 9000000000000000000"), QStringLiteral("outside the session's time")},
        {QStringLiteral("UPDATE events SET data = '[[1,2]]' WHERE kind = 'path'"), QStringLiteral("holds no path")},
        {QStringLiteral("DELETE FROM ticks"), QStringLiteral("has no samples")},
        {QStringLiteral("INSERT OR REPLACE INTO meta VALUES('plate_targets_mm', '[[1,2,\"x\"]]')"),
         QStringLiteral("is not a list of targets of three numbers each")},
        {QStringLiteral("UPDATE events SET text = zeroblob(20000000) WHERE id = (SELECT max(id) FROM events)"),
         QStringLiteral("larger than the 16 MiB any CoilPilot session holds")},
        {QStringLiteral("ALTER TABLE meta RENAME TO real_meta; CREATE VIEW meta AS WITH RECURSIVE c(x) AS "
                        "(SELECT 1 UNION ALL SELECT x + 1 FROM c) SELECT 'schema' AS key, x AS value FROM c"),
         QStringLiteral("its meta is a view, not a table")},
        {QStringLiteral("ALTER TABLE ticks RENAME TO t2; CREATE VIEW ticks AS SELECT * FROM t2, t2 AS b, t2 AS c"),
         QStringLiteral("its ticks is a view, not a table")},
        {QStringLiteral("ALTER TABLE states ADD COLUMN evil TEXT"), QStringLiteral("the states table's column 52 is \"evil TEXT\" where session schema 2 has none")},
        {QStringLiteral("DROP TABLE torque"), QStringLiteral("it has no torque table")},
    };
    int n = 0;
    for (const auto &[sql, words] : cases) {
        const QString path = dir.filePath(QStringLiteral("hostile%1.coilsession").arg(++n));
        ASSERT_TRUE(QFile::copy(good, path));
        const auto edited = editSession(path, sql.split(QStringLiteral("; ")));
        ASSERT_TRUE(edited) << edited.error();
        const QString out = dir.filePath(QStringLiteral("r%1.json").arg(n));
        const CliRun r = coilpilot({QStringLiteral("replay"), path, QStringLiteral("--report"), out});
        EXPECT_EQ(r.exitCode, 2) << sql.toStdString() << ": " << r.err.toStdString();
        EXPECT_TRUE(r.err.startsWith(QStringLiteral("coilpilot replay: ") + path)) << r.err.toStdString();
        EXPECT_TRUE(r.err.contains(words)) << sql.toStdString() << "\n  said: " << r.err.toStdString();
        EXPECT_FALSE(QFileInfo::exists(out)) << "no report from a hostile file";
        const CliRun report = coilpilot({QStringLiteral("report"), path, QStringLiteral("--out"), dir.filePath(QStringLiteral("rep%1").arg(n))});
        EXPECT_EQ(report.exitCode, 2) << sql.toStdString() << ": " << report.err.toStdString();
        EXPECT_TRUE(report.err.contains(words)) << sql.toStdString() << "\n  said: " << report.err.toStdString();
    }
}

// Issue 30: schema 2 keeps each tick's own columns in ticks and what holds still between
// device frames in states, once per change. A session of schema 1 (every column in every
// row of one samples table, as CoilPilot wrote until then) reads exactly as it always did,
// and the same session in schema 2 is a fraction of its size.
TEST(Replay, ASessionOfSchemaOneReadsAsItAlwaysDidAndSchemaTwoIsSmaller)
{
    QTemporaryDir dir;
    const QString now = dir.filePath(QStringLiteral("now.coilsession"));
    ASSERT_EQ(coilpilot({QStringLiteral("trace"), kAnnulus, QStringLiteral("--points"), QStringLiteral("200"),
                         QStringLiteral("--session"), now}).exitCode, 0);
    // The same session written as schema 1 wrote it: one table with every column's type,
    // every tick's full row.
    const QString old = dir.filePath(QStringLiteral("old.coilsession"));
    ASSERT_TRUE(QFile::copy(now, old));
    auto columns = editSession(old, {QStringLiteral("SELECT name, type FROM pragma_table_info('samples')")});
    ASSERT_TRUE(columns) << columns.error();
    ASSERT_EQ(columns.value().size(), 57); // t and 56 columns
    ASSERT_EQ(columns.value().front(), QStringLiteral("t INTEGER"));
    columns.value().front() = QStringLiteral("t INTEGER PRIMARY KEY");
    const auto converted = editSession(
        old, {QStringLiteral("CREATE TABLE v1(%1)").arg(columns.value().join(QStringLiteral(", "))),
              QStringLiteral("INSERT INTO v1 SELECT * FROM samples ORDER BY t"), QStringLiteral("DROP VIEW samples"),
              QStringLiteral("DROP TABLE ticks"), QStringLiteral("DROP TABLE states"),
              QStringLiteral("ALTER TABLE v1 RENAME TO samples"),
              QStringLiteral("UPDATE meta SET value = '1' WHERE key = 'schema'"), QStringLiteral("VACUUM")});
    ASSERT_TRUE(converted) << converted.error();
    const auto vacuumed = editSession(now, {QStringLiteral("VACUUM")});
    ASSERT_TRUE(vacuumed) << vacuumed.error();
    // Both read to the same report and the same CSV, row for row.
    for (const QString &which : {QStringLiteral("now"), QStringLiteral("old")})
        ASSERT_EQ(coilpilot({QStringLiteral("replay"), dir.filePath(which + QStringLiteral(".coilsession")), QStringLiteral("--report"),
                             dir.filePath(which + QStringLiteral(".json")), QStringLiteral("--csv"), dir.filePath(which + QStringLiteral("-csv"))})
                      .exitCode,
                  0)
            << which.toStdString();
    QJsonObject a = readJson(dir.filePath(QStringLiteral("now.json"))), b = readJson(dir.filePath(QStringLiteral("old.json")));
    EXPECT_EQ(a.value(QLatin1String("schema")).toInt(), 2);
    EXPECT_EQ(b.value(QLatin1String("schema")).toInt(), 1);
    for (QJsonObject *r : {&a, &b}) {
        r->remove(QStringLiteral("schema"));
        r->remove(QStringLiteral("session"));
    }
    EXPECT_GT(a.value(QLatin1String("samples")).toInteger(), 10000);
    EXPECT_EQ(a, b);
    for (const char *table : {"samples", "telemetry", "events"}) {
        QFile x(dir.filePath(QStringLiteral("now-csv/%1.csv").arg(QLatin1String(table))));
        QFile y(dir.filePath(QStringLiteral("old-csv/%1.csv").arg(QLatin1String(table))));
        ASSERT_TRUE(x.open(QIODevice::ReadOnly) && y.open(QIODevice::ReadOnly)) << table;
        const QByteArray xs = x.readAll(), ys = y.readAll();
        EXPECT_GT(xs.count('\n'), std::string_view(table) == "samples" ? 10000 : 1) << table;
        EXPECT_TRUE(xs == ys) << table;
    }
    // Schema 2 is under 40 % of schema 1's size.
    const double ratio = double(QFileInfo(now).size()) / double(QFileInfo(old).size());
    EXPECT_LT(ratio, 0.4) << QFileInfo(now).size() << " bytes against " << QFileInfo(old).size();

    // The file's own samples view is for people: replay never runs it, whatever it says.
    const QString odd = dir.filePath(QStringLiteral("odd.coilsession"));
    ASSERT_TRUE(QFile::copy(now, odd));
    const auto odder = editSession(odd, {QStringLiteral("DROP VIEW samples"),
                                         QStringLiteral("CREATE VIEW samples AS WITH RECURSIVE c(x) AS (SELECT 1 UNION ALL "
                                                        "SELECT x + 1 FROM c) SELECT x AS t FROM c")});
    ASSERT_TRUE(odder) << odder.error();
    ASSERT_EQ(coilpilot({QStringLiteral("replay"), odd, QStringLiteral("--report"), dir.filePath(QStringLiteral("odd.json"))}).exitCode, 0);
    QJsonObject c = readJson(dir.filePath(QStringLiteral("odd.json")));
    c.remove(QStringLiteral("schema"));
    c.remove(QStringLiteral("session"));
    EXPECT_EQ(c, a);
}

TEST(Replay, ARecordingClosedByItsRecorderSaysSo)
{
    QTemporaryDir dir;
    const QString file = dir.filePath(QStringLiteral("closed.coilsession"));
    auto profile = devices::loadBenchProfile(kProfile);
    ASSERT_TRUE(profile);
    {
        auto recorder = SessionRecorder::start(file, sessionInfo(profile.value(), kProfile, "test", true, 1, 40.0));
        ASSERT_TRUE(recorder) << recorder.error();
        recorder.value()->event({Timestamp(0), "run", Severity::Info, "start", "test", {}});
        ASSERT_TRUE(recorder.value()->flush());
        auto open = devices::SessionReader::open(file);
        ASSERT_TRUE(open) << open.error();
        EXPECT_EQ(open.value()->info().closed, std::optional<bool>(false)); // still being written
    }
    auto closed = devices::SessionReader::open(file);
    ASSERT_TRUE(closed) << closed.error();
    EXPECT_EQ(closed.value()->info().closed, std::optional<bool>(true));
}

TEST(Replay, AKilledRecordingIsReadableAndLostAtMostTheLastBatch)
{
    // GIVEN the console recording in real time, in a process of its own
    QTemporaryDir dir;
    const QString session = dir.filePath(QStringLiteral("killed.coilsession"));
    QProcess console;
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    env.insert(QStringLiteral("QT_QPA_PLATFORM"), QStringLiteral("offscreen"));
    console.setProcessEnvironment(env);
    console.start(QStringLiteral(COILPILOT_EXECUTABLE), {QStringLiteral("--session"), session});
    ASSERT_TRUE(console.waitForStarted());
    // Until it has recorded two seconds (read while it writes), then one more.
    double recordedS = 0.0;
    for (int i = 0; i < 600 && recordedS < 2.0; ++i) {
        QThread::msleep(100);
        if (auto r = devices::SessionReader::open(session))
            recordedS = devices::seconds(r.value()->lastTime());
    }
    ASSERT_GE(recordedS, 2.0) << "the console did not record";
    QThread::msleep(1000);

    // WHEN it is killed (SIGKILL: no chance to flush)
    console.kill();
    const qint64 killedAtMs = QDateTime::currentMSecsSinceEpoch();
    ASSERT_TRUE(console.waitForFinished());
    ASSERT_EQ(console.exitStatus(), QProcess::CrashExit);

    // THEN the file opens, passes SQLite's check, and ends at most 250 ms before the kill
    auto r = devices::SessionReader::open(session);
    ASSERT_TRUE(r) << r.error();
    ASSERT_TRUE(r.value()->check());
    // (How many ticks a second the loop made depends on the machine: what is asked of the
    // recording is that every tick it has is whole, once and in order.)
    std::size_t samples = 0;
    std::size_t outOfOrder = 0;
    devices::Timestamp previous{-1};
    ASSERT_TRUE(r.value()->forEachSample([&](const LoopSample &s, const std::optional<devices::GroundTruth> &) {
        ++samples;
        outOfOrder += s.time <= previous ? 1 : 0;
        previous = s.time;
        return true;
    }));
    EXPECT_EQ(outOfOrder, 0u);
    const qint64 lastSampleAtMs = r.value()->info().startUtcMs + qint64(devices::seconds(r.value()->lastTime()) * 1000.0);
    const qint64 lostMs = killedAtMs - lastSampleAtMs;
    std::printf("killed after %.2f s recorded: %zu samples, the last %lld ms before the kill\n",
                devices::seconds(r.value()->lastTime()), samples, static_cast<long long>(lostMs));
    EXPECT_LE(lostMs, 250);
    // AND it says it was cut short, as replay does
    EXPECT_EQ(r.value()->info().closed, std::optional<bool>(false));
    QProcess replay;
    replay.start(QStringLiteral(COILPILOT_EXECUTABLE), {QStringLiteral("replay"), session});
    ASSERT_TRUE(replay.waitForFinished(60000));
    EXPECT_EQ(replay.exitCode(), 0);
    EXPECT_TRUE(QString::fromUtf8(replay.readAllStandardError()).contains(QStringLiteral("the recording was cut short")));
    EXPECT_GE(lostMs, -20) << "the clocks disagree";
    EXPECT_GT(samples, 0u);
}

int main(int argc, char **argv)
{
    QCoreApplication app(argc, argv);
    testing::InitGoogleTest(&argc, argv);
    return RUN_ALL_TESTS();
}
