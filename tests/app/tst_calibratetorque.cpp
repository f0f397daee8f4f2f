// SPDX-License-Identifier: BSD-3-Clause
// `coilpilot calibrate torque`, end to end: pairs made with the simulated handle clamped in
// the calibration fixture beside the simulated reference sensor, the command run as a user
// runs it, the written profile loaded and its map checked against the handle's truth.
#include "clirun.h"

#include "core/procedure/torquecalibration.h"
#include "core/procedure/torquepairs.h"
#include "devices/benchprofile.h"
#include "devices/sim/simhandle.h"

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QRegularExpression>
#include <QTemporaryDir>
#include <QtTest>

#include <chrono>
#include <cmath>

#include <sys/stat.h>
#include <unistd.h>

using namespace coil;
using coil::devices::seconds;
using namespace std::chrono_literals;

namespace {

constexpr double kReferenceResolutionNmm = 0.03; // the paper's Nano17
constexpr double kTopNmm = 7.0;

/// The handle in the fixture, held at 0, 0.5, … 7 N·mm for a second each; what both
/// sensors read.
struct FixtureRun {
    std::vector<CalibrationPair> holds;       ///< the last 0.5 s of each hold, averaged
    std::vector<TimedValue> countsLog;        ///< every handle sample
    std::vector<TimedValue> referenceLog;     ///< every reference sample
};

FixtureRun runFixture(devices::SimHandle &handle)
{
    FixtureRun run;
    devices::Timestamp now{};
    for (double torqueNmm = 0.0; torqueNmm <= kTopNmm + 1e-9; torqueNmm += 0.5) {
        handle.applyFixtureTorque(torqueNmm);
        std::vector<double> counts, reference;
        for (int half = 0; half < 2; ++half) {
            now += 500ms;
            handle.advanceTo(now);
            for (const auto &s : handle.takeSamples()) {
                run.countsLog.push_back({seconds(s.time), double(s.hallCounts)});
                if (half == 1)
                    counts.push_back(double(s.hallCounts));
            }
            for (const auto &r : handle.takeReferenceSamples()) {
                run.referenceLog.push_back({seconds(r.time), r.torqueNmm});
                if (half == 1)
                    reference.push_back(r.torqueNmm);
            }
        }
        const auto c = steadyHold(counts, 3.0, 3.0);
        const auto t = steadyHold(reference, 0.1, 0.1);
        if (c && t)
            run.holds.push_back({c.value().mean, t.value().mean});
    }
    return run;
}

QString writeText(const QString &path, const QByteArray &text)
{
    QFile f(path);
    if (!f.open(QIODevice::WriteOnly))
        return {};
    f.write(text);
    return path;
}

QByteArray pairsCsv(const std::vector<CalibrationPair> &pairs)
{
    QByteArray text = "counts,torqueNmm\n";
    for (const auto &p : pairs)
        text += QByteArray::number(p.hallCounts, 'g', 10) + ',' + QByteArray::number(p.torqueNmm, 'g', 10) + '\n';
    return text;
}

QByteArray logCsv(const char *header, const std::vector<TimedValue> &log)
{
    QByteArray text = QByteArray(header) + '\n';
    for (const auto &s : log)
        text += QByteArray::number(s.timeS, 'f', 6) + ',' + QByteArray::number(s.value, 'g', 10) + '\n';
    return text;
}

QJsonObject readJson(const QString &path)
{
    QFile f(path);
    return f.open(QIODevice::ReadOnly) ? QJsonDocument::fromJson(f.readAll()).object() : QJsonObject{};
}

/// The largest |map(true counts(τ)) − τ| over 0 … 7 N·mm.
double worstErrorNmm(const TorqueCalibration &map, const devices::SimHandle &handle)
{
    double worst = 0.0;
    for (double t = 0.0; t <= kTopNmm + 1e-9; t += 0.05)
        worst = std::max(worst, std::abs(map.torqueNmm(handle.trueCounts(t)) - t));
    return worst;
}

} // namespace

class TestCalibrateTorque : public QObject {
    Q_OBJECT

private:
    using Run = clitest::CliRun;
    static Run run(const QStringList &arguments) { return clitest::runCoilpilot(arguments, 60000); }
    static QString defaultProfile() { return QStringLiteral(COILPILOT_SOURCE_DIR "/resources/profiles/sim.json"); }

    /// The profile the command wrote, loaded as the console loads it; its map refitted.
    static std::optional<TorqueCalibration> loadedMap(const QString &path)
    {
        auto profile = devices::loadBenchProfile(path);
        if (!profile) {
            qWarning("%s", profile.error().c_str());
            return std::nullopt;
        }
        auto map = TorqueCalibration::fit(profile.value().torqueCalibration.pairs,
                                          profile.value().torqueCalibration.degree);
        if (!map)
            return std::nullopt;
        return map.value();
    }

private slots:
    void pairsFromTheFixtureCalibrateTheHandle_data()
    {
        QTest::addColumn<int>("degree");
        QTest::newRow("degree 2 (default)") << 0;
        QTest::newRow("degree 3") << 3;
    }
    void pairsFromTheFixtureCalibrateTheHandle()
    {
        QFETCH(int, degree);
        devices::SimHandle handle(11);
        const FixtureRun fixture = runFixture(handle);
        QCOMPARE(fixture.holds.size(), std::size_t(15));

        QTemporaryDir dir;
        const QString pairs = writeText(dir.filePath(QStringLiteral("pairs.csv")), pairsCsv(fixture.holds));
        const QString out = dir.filePath(QStringLiteral("calibrated.json"));
        const QString report = dir.filePath(QStringLiteral("report.json"));
        QStringList args{QStringLiteral("calibrate"), QStringLiteral("torque"), pairs, QStringLiteral("--profile"),
                         defaultProfile(), QStringLiteral("--report"), report, QStringLiteral("--out"), out};
        if (degree != 0)
            args << QStringLiteral("--degree") << QString::number(degree);
        const Run r = run(args);
        QVERIFY2(r.exitCode == 0, qPrintable(r.err));
        QVERIFY2(r.out.startsWith(QStringLiteral("calibrate torque: 15 pairs; degree %1, monotonic")
                                      .arg(degree == 0 ? 2 : degree)),
                 qPrintable(r.out));
        QVERIFY2(r.out.contains(QStringLiteral("covers the tissue preload 4.2 N·mm")), qPrintable(r.out));

        const auto map = loadedMap(out);
        QVERIFY(map);
        QCOMPARE(map->degree(), degree == 0 ? 2 : degree);
        const double worst = worstErrorNmm(*map, handle);
        qInfo("degree %d: the loaded map is within %.4f N·mm of the handle's truth over 0 to 7 N·mm; %s",
              map->degree(), worst, qPrintable(r.out.trimmed()));
        QVERIFY2(worst <= kReferenceResolutionNmm, qPrintable(QString::number(worst)));

        // The report: the fit's figures, its coefficients and the profile's before.
        const QJsonObject j = readJson(report);
        QCOMPARE(j.value(QStringLiteral("degree")).toInt(), map->degree());
        QCOMPARE(j.value(QStringLiteral("pairs")).toInt(), 15);
        QVERIFY(j.value(QStringLiteral("rmsErrorNmm")).toDouble() > 0.0);
        QVERIFY(j.value(QStringLiteral("rmsErrorNmm")).toDouble() <= j.value(QStringLiteral("maxErrorNmm")).toDouble());
        QVERIFY(j.value(QStringLiteral("maxErrorNmm")).toDouble() < kReferenceResolutionNmm);
        QVERIFY(j.value(QStringLiteral("meanAbsPercentError")).isDouble());
        QCOMPARE(j.value(QStringLiteral("normalizedCoefficientsNmm")).toArray().size(), map->degree() + 1);
        QCOMPARE(j.value(QStringLiteral("minCounts")).toDouble(), map->minCounts());
        QCOMPARE(j.value(QStringLiteral("maxCounts")).toDouble(), map->maxCounts());
        const QJsonObject before = j.value(QStringLiteral("before")).toObject();
        QCOMPARE(before.value(QStringLiteral("pairs")).toInt(), 15);
        QVERIFY(before.value(QStringLiteral("rmsErrorNmm")).isDouble());

        // Only torqueCalibration changed.
        QJsonObject original = readJson(defaultProfile());
        QJsonObject written = readJson(out);
        QVERIFY(original.value(QStringLiteral("torqueCalibration")) != written.value(QStringLiteral("torqueCalibration")));
        original.remove(QStringLiteral("torqueCalibration"));
        written.remove(QStringLiteral("torqueCalibration"));
        QCOMPARE(written, original);
        // Nothing but the outputs in the folder: no temporary left behind.
        QCOMPARE(QDir(dir.path()).entryList(QDir::AllEntries | QDir::Hidden | QDir::NoDotAndDotDot, QDir::Name),
                 (QStringList{QStringLiteral("calibrated.json"), QStringLiteral("pairs.csv"),
                              QStringLiteral("report.json")}));
    }

    // The handle's counts log and the reference's, on one clock but not one tick (100 Hz
    // and 500 Hz, 0.7 ms apart), with the handle's radio spikes in it.
    void twoLogsAlignedByTime()
    {
        devices::SimHandleParams params;
        params.glitchProbability = 0.01; // a spike every second or so
        devices::SimHandle handle(12, params);
        const FixtureRun fixture = runFixture(handle);
        QTemporaryDir dir;
        const QString counts = writeText(dir.filePath(QStringLiteral("counts.csv")), logCsv("timeS,counts", fixture.countsLog));
        const QString reference = writeText(dir.filePath(QStringLiteral("reference.csv")),
                                            logCsv("timeS,torqueNmm", fixture.referenceLog));
        const QString out = dir.filePath(QStringLiteral("calibrated.json"));
        const QString report = dir.filePath(QStringLiteral("report.json"));
        const Run r = run({QStringLiteral("calibrate"), QStringLiteral("torque"), counts, reference,
                           QStringLiteral("--degree"), QStringLiteral("3"), QStringLiteral("--report"), report,
                           QStringLiteral("--out"), out});
        QVERIFY2(r.exitCode == 0, qPrintable(r.err));

        // Which counts samples lie inside the reference's span: all but the first few.
        std::size_t inside = 0;
        for (const auto &c : fixture.countsLog)
            inside += c.timeS >= fixture.referenceLog.front().timeS && c.timeS <= fixture.referenceLog.back().timeS;
        QVERIFY(inside < fixture.countsLog.size());
        const QRegularExpression said(QStringLiteral("^calibrate torque: (\\d+) pairs aligned by time \\(of (\\d+) counts "
                                                     "samples, (\\d+) outside the reference's span, (\\d+) spikes left out"));
        const auto m = said.match(r.out);
        QVERIFY2(m.hasMatch(), qPrintable(r.out));
        const std::size_t pairs = m.captured(1).toULong();
        const std::size_t spikes = m.captured(4).toULong();
        QCOMPARE(m.captured(2).toULong(), fixture.countsLog.size());
        QCOMPARE(m.captured(3).toULong() + pairs + spikes, fixture.countsLog.size());
        QCOMPARE(pairs + spikes, inside);
        QVERIFY2(spikes >= 5 && spikes < 60, qPrintable(r.out));
        // About 1500 pairs: the figures are over all of them, the profile keeps 1000 group
        // means (its most) and the map is fitted to those, as the profile loads it.
        const QJsonObject j = readJson(report);
        QCOMPARE(j.value(QStringLiteral("pairs")).toInt(), int(pairs));
        QCOMPARE(j.value(QStringLiteral("profilePairs")).toInt(), int(devices::kMaxProfileTorquePairs));
        QVERIFY2(r.out.contains(QStringLiteral("(1000 group means of the pairs in the profile)")), qPrintable(r.out));

        const auto map = loadedMap(out);
        QVERIFY(map);
        const double worst = worstErrorNmm(*map, handle);
        qInfo("two logs: the loaded map is within %.4f N·mm of the handle's truth; %s", worst, qPrintable(r.out.trimmed()));
        QVERIFY2(worst <= kReferenceResolutionNmm, qPrintable(QString::number(worst)));
    }

    void logsThatDoNotOverlapAreRefused()
    {
        QTemporaryDir dir;
        const QString counts = writeText(dir.filePath(QStringLiteral("counts.csv")), "timeS,counts\n0,512\n1,530\n2,560\n");
        const QString reference = writeText(dir.filePath(QStringLiteral("reference.csv")), "timeS,torqueNmm\n5,0\n6,1\n");
        const QString out = dir.filePath(QStringLiteral("calibrated.json"));
        const Run r = run({QStringLiteral("calibrate"), QStringLiteral("torque"), counts, reference, QStringLiteral("--out"), out});
        QCOMPARE(r.exitCode, 2);
        QVERIFY2(r.err.contains(QStringLiteral("do not overlap in time")) && r.err.contains(counts)
                     && r.err.contains(reference),
                 qPrintable(r.err));
        QVERIFY(!QFileInfo::exists(out));
    }

    // Each refused with exit 2, one line naming the file, the line and the value where there
    // is one, and no profile written.
    void badInputIsRefused_data()
    {
        QTest::addColumn<QByteArray>("content");
        QTest::addColumn<QStringList>("extra");
        QTest::addColumn<QStringList>("expected"); // each in the message
        QByteArray good = "counts,torqueNmm\n";
        for (int i = 0; i <= 12; ++i)
            good += QByteArray::number(512 + 15 * i) + ',' + QByteArray::number(0.5 * i) + '\n';
        QTest::newRow("text") << QByteArray("counts,torqueNmm\n512,0\n520,abc\n") << QStringList{}
                              << QStringList{QStringLiteral("line 3"), QStringLiteral("'abc'"), QStringLiteral("not a number")};
        QTest::newRow("NaN") << QByteArray("512,0\nNaN,1\n") << QStringList{}
                             << QStringList{QStringLiteral("line 2"), QStringLiteral("counts is 'NaN'")};
        QTest::newRow("inf") << QByteArray("512,0\n520,inf\n") << QStringList{}
                             << QStringList{QStringLiteral("line 2"), QStringLiteral("torqueNmm is 'inf'")};
        QTest::newRow("1e308") << QByteArray("512,0\n520,1e308\n") << QStringList{}
                               << QStringList{QStringLiteral("line 2"), QStringLiteral("'1e308'"), QStringLiteral("beyond")};
        QTest::newRow("1e999") << QByteArray("512,0\n1e999,1\n") << QStringList{}
                               << QStringList{QStringLiteral("line 2"), QStringLiteral("'1e999'"), QStringLiteral("beyond")};
        QTest::newRow("three fields") << QByteArray("512,0\n520,1,2\n") << QStringList{}
                                      << QStringList{QStringLiteral("line 2"), QStringLiteral("found 3")};
        QTest::newRow("empty file") << QByteArray() << QStringList{} << QStringList{QStringLiteral("is empty")};
        QTest::newRow("header only") << QByteArray("counts,torqueNmm\n") << QStringList{}
                                     << QStringList{QStringLiteral("no rows")};
        QTest::newRow("wrong header") << QByteArray("torque,counts\n1,512\n") << QStringList{}
                                      << QStringList{QStringLiteral("line 1"), QStringLiteral("'torque,counts'"),
                                                     QStringLiteral("counts,torqueNmm")};
        QTest::newRow("a log alone") << QByteArray("timeS,counts\n0,512\n") << QStringList{}
                                     << QStringList{QStringLiteral("line 1"), QStringLiteral("COUNTS_LOG.csv REFERENCE_LOG.csv")};
        QTest::newRow("one row") << QByteArray("512,0\n") << QStringList{}
                                 << QStringList{QStringLiteral("at least 4"), QStringLiteral("got 1")};
        QTest::newRow("too few for degree 3") << QByteArray("512,0\n530,1\n560,3\n600,5\n") << QStringList{QStringLiteral("--degree"), QStringLiteral("3")}
                                              << QStringList{QStringLiteral("at least 5"), QStringLiteral("got 4")};
        QTest::newRow("duplicate counts only") << QByteArray("512,0\n512,1\n512,3\n512,5\n512,6\n") << QStringList{}
                                               << QStringList{QStringLiteral("1 distinct")};
        QTest::newRow("not monotonic") << QByteArray("500,0\n520,4\n540,6\n560,4\n580,0\n") << QStringList{}
                                       << QStringList{QStringLiteral("not monotonic")};
        QTest::newRow("short of the preload") << QByteArray("512,0\n527,1\n542,2\n557,3\n") << QStringList{}
                                              << QStringList{QStringLiteral("does not cover the tissue preload 4.2 N·mm")};
        QTest::newRow("degree 4") << good << QStringList{QStringLiteral("--degree"), QStringLiteral("4")}
                                  << QStringList{QStringLiteral("--degree '4'")};
        QTest::newRow("degree text") << good << QStringList{QStringLiteral("--degree"), QStringLiteral("two")}
                                     << QStringList{QStringLiteral("--degree 'two'")};
        QByteArray huge;
        huge.reserve(1600000);
        for (int i = 0; i <= 100000; ++i)
            huge += QByteArray::number(512 + i % 100) + ",1\n";
        QTest::newRow("huge") << huge << QStringList{}
                              << QStringList{QStringLiteral("line 100001"), QStringLiteral("more than 100000 rows")};
    }
    void badInputIsRefused()
    {
        QFETCH(QByteArray, content);
        QFETCH(QStringList, extra);
        QFETCH(QStringList, expected);
        QTemporaryDir dir;
        const QString pairs = writeText(dir.filePath(QStringLiteral("pairs.csv")), content);
        const QString out = dir.filePath(QStringLiteral("calibrated.json"));
        const Run r = run(QStringList{QStringLiteral("calibrate"), QStringLiteral("torque"), pairs, QStringLiteral("--out"), out}
                          + extra);
        QCOMPARE(r.exitCode, 2);
        QCOMPARE(r.err.count(QLatin1Char('\n')), 1);
        QVERIFY2(r.err.startsWith(QStringLiteral("coilpilot calibrate torque: ")), qPrintable(r.err));
        if (!extra.contains(QStringLiteral("--degree")) || expected.front().startsWith(QStringLiteral("at least")))
            QVERIFY2(r.err.contains(pairs), qPrintable(r.err));
        for (const QString &e : expected)
            QVERIFY2(r.err.contains(e), qPrintable(r.err + QStringLiteral(" lacks ") + e));
        QVERIFY(!QFileInfo::exists(out));
        QCOMPARE(QDir(dir.path()).entryList(QDir::AllEntries | QDir::Hidden | QDir::NoDotAndDotDot),
                 QStringList{QStringLiteral("pairs.csv")});
    }

    void pathsThatAreNotFilesAreRefused()
    {
        QTemporaryDir dir;
        const QString fifo = dir.filePath(QStringLiteral("pairs.fifo"));
        QCOMPARE(::mkfifo(QFile::encodeName(fifo).constData(), 0600), 0);
        const QString out = dir.filePath(QStringLiteral("calibrated.json"));
        for (const auto &[path, why] : {std::pair{dir.path(), QStringLiteral("is a directory")},
                                        std::pair{fifo, QStringLiteral("is a FIFO, not a file")},
                                        std::pair{QStringLiteral("/dev/zero"), QStringLiteral("is a device, not a file")},
                                        std::pair{dir.filePath(QStringLiteral("none.csv")), QStringLiteral("no such file")}}) {
            const Run r = run({QStringLiteral("calibrate"), QStringLiteral("torque"), path, QStringLiteral("--out"), out});
            QCOMPARE(r.exitCode, 2);
            QVERIFY2(r.err.contains(path + QStringLiteral(": ") + why), qPrintable(r.err));
            QVERIFY(!QFileInfo::exists(out));
        }
    }

    // --out is a new file: never the input profile, however it is spelled.
    void theInputProfileIsNeverOverwritten()
    {
        QTemporaryDir dir;
        const QString profile = dir.filePath(QStringLiteral("bench.json"));
        QVERIFY(QFile::copy(defaultProfile(), profile));
        QFile::setPermissions(profile, QFile::ReadOwner | QFile::WriteOwner);
        QFile in(profile);
        QVERIFY(in.open(QIODevice::ReadOnly));
        const QByteArray original = in.readAll();
        in.close();
        QByteArray good = "counts,torqueNmm\n";
        for (int i = 0; i <= 12; ++i)
            good += QByteArray::number(512 + 15 * i) + ',' + QByteArray::number(0.5 * i) + '\n';
        const QString pairs = writeText(dir.filePath(QStringLiteral("pairs.csv")), good);
        const QString link = dir.filePath(QStringLiteral("link.json"));
        QVERIFY(QFile::link(profile, link));
        const QString hard = dir.filePath(QStringLiteral("hard.json"));
        QCOMPARE(::link(QFile::encodeName(profile).constData(), QFile::encodeName(hard).constData()), 0);
        QDir sub(dir.path());
        QVERIFY(sub.mkdir(QStringLiteral("sub")));
        for (const QString &spelling : QStringList{profile, dir.path() + QStringLiteral("/./bench.json"),
                                        dir.path() + QStringLiteral("/sub/../bench.json"), link, hard}) {
            const Run r = run({QStringLiteral("calibrate"), QStringLiteral("torque"), pairs, QStringLiteral("--profile"),
                               profile, QStringLiteral("--out"), spelling});
            QCOMPARE(r.exitCode, 2);
            QVERIFY2(r.err.contains(QStringLiteral("is the input profile")), qPrintable(r.err));
            QFile again(profile);
            QVERIFY(again.open(QIODevice::ReadOnly));
            QCOMPARE(again.readAll(), original);
        }
        // Nor the report over the profile or the pairs.
        for (const QString &report : {profile, pairs}) {
            const QString out = dir.filePath(QStringLiteral("new.json"));
            const Run r = run({QStringLiteral("calibrate"), QStringLiteral("torque"), pairs, QStringLiteral("--profile"),
                               profile, QStringLiteral("--report"), report, QStringLiteral("--out"), out});
            QCOMPARE(r.exitCode, 2);
            QVERIFY2(r.err.contains(report + QStringLiteral(": is the input ")), qPrintable(r.err));
            QVERIFY(!QFileInfo::exists(out));
        }
        QFile again(profile);
        QVERIFY(again.open(QIODevice::ReadOnly));
        QCOMPARE(again.readAll(), original);
        const Run missing = run({QStringLiteral("calibrate"), QStringLiteral("torque"), pairs});
        QCOMPARE(missing.exitCode, 2);
        QVERIFY2(missing.err.contains(QStringLiteral("--out NEW.json is required")), qPrintable(missing.err));
    }

    void theKindComesFirst()
    {
        const Run none = run({QStringLiteral("calibrate")});
        QCOMPARE(none.exitCode, 2);
        QVERIFY2(none.err.contains(QStringLiteral("actuator, tracker or torque")), qPrintable(none.err));
        const Run other = run({QStringLiteral("calibrate"), QStringLiteral("pump")});
        QCOMPARE(other.exitCode, 2);
        QVERIFY2(other.err.contains(QStringLiteral("'pump' is not a kind of calibration (actuator, tracker or torque")),
                 qPrintable(other.err));
    }
};

QTEST_GUILESS_MAIN(TestCalibrateTorque)
#include "tst_calibratetorque.moc"
