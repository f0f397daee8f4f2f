// SPDX-License-Identifier: BSD-3-Clause
// The command line against files written to hurt, as a careless or hostile user would give
// them: each is refused (exit 2, one line naming the file and the place), nothing is
// written, and no run takes more than a bounded amount of memory.
#include "clirun.h"

#include <QBuffer>
#include <QDir>
#include <QFile>
#include <QImage>
#include <QJsonDocument>
#include <QJsonObject>
#include <QRegularExpression>
#include <QTemporaryDir>
#include <QtTest>

#include <sys/resource.h>

#include <cmath>

class TestHostileInput : public QObject {
    Q_OBJECT

private:
    using Run = coil::clitest::CliRun;

    /// The largest resident set of any coilpilot run so far, in MiB (every child this test
    /// has waited for).
    static double childrenPeakMiB()
    {
        rusage usage{};
        getrusage(RUSAGE_CHILDREN, &usage);
        return double(usage.ru_maxrss) / 1024.0;
    }

    static QString write(const QTemporaryDir &dir, const QString &name, const QByteArray &bytes)
    {
        const QString path = dir.filePath(name);
        QFile f(path);
        if (!f.open(QIODevice::WriteOnly) || f.write(bytes) != bytes.size())
            return {};
        return path;
    }

    /// `run` refuses with exit 2 and `message`, and writes nothing into `dir` but `inputs`.
    static void expectRefused(const QTemporaryDir &dir, const QStringList &arguments, const QString &message,
                              int inputs)
    {
        const Run r = coil::clitest::runCoilpilot(arguments, 120000);
        QVERIFY2(r.exitCode == 2, qPrintable(QStringLiteral("exit %1: %2%3").arg(r.exitCode).arg(r.out, r.err)));
        QVERIFY2(r.err.contains(message), qPrintable(r.err));
        QVERIFY2(r.err.count(QLatin1Char('\n')) <= 2, qPrintable(r.err));
        QCOMPARE(QDir(dir.path()).entryList(QDir::Files | QDir::NoDotAndDotDot).size(), inputs);
        QVERIFY2(childrenPeakMiB() < 1024.0, qPrintable(QStringLiteral("peak %1 MiB").arg(childrenPeakMiB())));
    }

    static QByteArray sampleCsv()
    {
        QFile f(QStringLiteral(COILPILOT_SOURCE_DIR "/resources/landmarks/sample-annulus.csv"));
        return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
    }

private slots:
    void declaredSizesBeyondTheFileAreRefusedBeforeVtkAllocates_data()
    {
        QTest::addColumn<QString>("name");
        QTest::addColumn<QByteArray>("bytes");
        QTest::addColumn<QString>("message");
        const QByteArray vtp = "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\">\n<PolyData>\n"
                               "<Piece NumberOfPoints=\"1000000000000\" NumberOfVerts=\"0\" NumberOfLines=\"0\" "
                               "NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n<Points><DataArray type=\"Float32\" "
                               "NumberOfComponents=\"3\" format=\"ascii\">0 0 0</DataArray></Points>\n</Piece>\n"
                               "</PolyData>\n</VTKFile>\n";
        QTest::newRow("vtp 1e12 points") << QStringLiteral("huge.vtp") << vtp << QStringLiteral("huge.vtp: NumberOfPoints");
        QByteArray legacy = "# vtk DataFile Version 4.2\nannulus\nASCII\nDATASET POLYDATA\nPOINTS 15 double\n";
        const QList<QByteArray> rows = sampleCsv().split('\n');
        for (const QByteArray &row : rows)
            if (!row.isEmpty() && (row[0] == '-' || (row[0] >= '0' && row[0] <= '9')))
                legacy += QByteArray(row).replace(',', ' ') + '\n';
        QTest::newRow("legacy polygons") << QStringLiteral("polygons.vtk")
                                         << legacy + "POLYGONS 1000000000 1000000001\n3 0 1 2\n"
                                         << QStringLiteral("polygons.vtk: line 21 ('POLYGONS 1000000000 1000000001')");
        QByteArray binary = "# vtk DataFile Version 5.1\nvtk output\nBINARY\nDATASET POLYDATA\nPOINTS 1000000000 double\n";
        binary += QByteArray(178 - binary.size(), '\x01');
        QTest::newRow("binary 1e9 points") << QStringLiteral("points.vtk") << binary
                                           << QStringLiteral("POINTS 1000000000 double");
    }
    void declaredSizesBeyondTheFileAreRefusedBeforeVtkAllocates()
    {
        QFETCH(QString, name);
        QFETCH(QByteArray, bytes);
        QFETCH(QString, message);
        QTemporaryDir dir;
        const QString file = write(dir, name, bytes);
        const QString out = dir.filePath(QStringLiteral("path.csv"));
        expectRefused(dir, {QStringLiteral("fit"), file, QStringLiteral("--out"), out}, message, 1);
        expectRefused(dir, {QStringLiteral("trace"), file, QStringLiteral("--report"), dir.filePath(QStringLiteral("r.json"))},
                      message, 1);
    }

    void farCoordinatesAreRefusedByEveryReaderAndNothingIsWritten_data()
    {
        QTest::addColumn<QString>("name");
        QTest::addColumn<QByteArray>("bytes");
        for (const char *far : {"1e308", "1e6"}) {
            const QByteArray v(far);
            QTest::addRow("mrk.json %s", far)
                << QStringLiteral("far.mrk.json")
                << "{\"@schema\": \"https://raw.githubusercontent.com/slicer/slicer/master/Modules/Loadable/Markups/"
                   "Resources/Schema/markups-schema-v1.0.3.json#\", \"markups\": [{\"type\": \"ClosedCurve\", "
                   "\"controlPoints\": [{\"position\": [0, 0, 40]}, {\"position\": [10, 0, 40]}, {\"position\": ["
                       + v + ", 10, 40]}, {\"position\": [0, 10, 40]}]}]}";
            QTest::addRow("fcsv %s", far) << QStringLiteral("far.fcsv")
                                          << "# Markups fiducial file version = 4.11\n# CoordinateSystem = LPS\n"
                                             "1,0,0,40,0,0,0,1,1,1,0,F-1,,\n2,10,0,40,0,0,0,1,1,1,0,F-2,,\n3,"
                                                 + v + ",10,40,0,0,0,1,1,1,0,F-3,,\n4,0,10,40,0,0,0,1,1,1,0,F-4,,\n";
            QTest::addRow("vtk %s", far) << QStringLiteral("far.vtk")
                                         << "# vtk DataFile Version 4.2\nannulus\nASCII\nDATASET POLYDATA\nPOINTS 4 "
                                            "double\n0 0 40 10 0 40 "
                                                + v + " 10 40 0 10 40\n";
            QTest::addRow("vtp %s", far)
                << QStringLiteral("far.vtp")
                << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\">\n<PolyData>\n<Piece "
                   "NumberOfPoints=\"4\" NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" "
                   "NumberOfPolys=\"0\">\n<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" "
                   "format=\"ascii\">0 0 40 10 0 40 "
                       + v + " 10 40 0 10 40</DataArray></Points>\n</Piece>\n</PolyData>\n</VTKFile>\n";
        }
    }
    void farCoordinatesAreRefusedByEveryReaderAndNothingIsWritten()
    {
        // fit used to exit 0 here, print "perimeter nan" and write 500 rows of -nan.
        QFETCH(QString, name);
        QFETCH(QByteArray, bytes);
        QTemporaryDir dir;
        const QString file = write(dir, name, bytes);
        expectRefused(dir, {QStringLiteral("fit"), file, QStringLiteral("--out"), dir.filePath(QStringLiteral("p.csv"))},
                      name + QStringLiteral(": "), 1);
        const Run r = coil::clitest::runCoilpilot({QStringLiteral("fit"), file});
        QVERIFY2(r.err.contains(QStringLiteral("beyond")), qPrintable(r.err));
        QVERIFY2(!r.out.contains(QStringLiteral("nan")), qPrintable(r.out));
    }

    void landmarksOnALineAreRefusedWithTheReason()
    {
        QTemporaryDir dir;
        const QString file = write(dir, QStringLiteral("line.csv"), "-5,0,37\n0,0,37\n5,0,37\n");
        for (const char *command : {"fit", "trace", "implant"})
            expectRefused(dir, {QString::fromLatin1(command), file}, QStringLiteral("line.csv: the 3 landmarks lie on a line"),
                          1);
    }

    void aPathTooCoarseForTheGoalToleranceIsRefusedWithTheCountThatWouldDo()
    {
        // "3 of 3 reached" while the tip never followed the annulus between them.
        QTemporaryDir dir;
        const QString sample = QStringLiteral(COILPILOT_SOURCE_DIR "/resources/landmarks/sample-annulus.csv");
        for (const char *points : {"3", "12"}) {
            const Run r = coil::clitest::runCoilpilot({QStringLiteral("trace"), sample, QStringLiteral("--points"),
                                                       QString::fromLatin1(points), QStringLiteral("--report"),
                                                       dir.filePath(QStringLiteral("r.json"))});
            QCOMPARE(r.exitCode, 2);
            QVERIFY2(r.err.contains(QStringLiteral("--points %1: the path's chords cut the annulus by up to")
                                        .arg(QLatin1String(points))),
                     qPrintable(r.err));
            const QRegularExpression enough(QStringLiteral("use --points (\\d+) or more"));
            const auto match = enough.match(r.err);
            QVERIFY2(match.hasMatch(), qPrintable(r.err));
            QVERIFY(!QFile::exists(dir.filePath(QStringLiteral("r.json"))));
            // The count it names is enough, and not wildly more than needed.
            const int named = match.captured(1).toInt();
            QVERIFY2(named > 12 && named < 400, qPrintable(r.err));
        }
    }

    void goalsTooFarApartToSettleOnAreRefusedWithTheCountThatWouldDo()
    {
        // Issue 28: --points 30 gave median 0.99 mm, max 1.45 mm with exit 0: far-apart goals
        // are passed at speed, not settled on. The count named is then traced within bounds.
        QTemporaryDir dir;
        const QString sample = QStringLiteral(COILPILOT_SOURCE_DIR "/resources/landmarks/sample-annulus.csv");
        const Run coarse = coil::clitest::runCoilpilot({QStringLiteral("trace"), sample, QStringLiteral("--points"),
                                                        QStringLiteral("30")});
        QCOMPARE(coarse.exitCode, 2);
        QVERIFY2(coarse.err.contains(QStringLiteral("--points 30: the path's points are 2.5")), qPrintable(coarse.err));
        const auto match = QRegularExpression(QStringLiteral("use --points (\\d+) or more")).match(coarse.err);
        QVERIFY2(match.hasMatch(), qPrintable(coarse.err));
        const QString report = dir.filePath(QStringLiteral("r.json"));
        const Run enough = coil::clitest::runCoilpilot({QStringLiteral("trace"), sample, QStringLiteral("--points"),
                                                        match.captured(1), QStringLiteral("--report"), report});
        QCOMPARE(enough.exitCode, 0);
        QFile file(report);
        QVERIFY(file.open(QIODevice::ReadOnly));
        const QJsonObject o = QJsonDocument::fromJson(file.readAll()).object();
        QVERIFY2(o.value(QStringLiteral("medianErrorMm")).toDouble() <= 0.25, qPrintable(enough.out));
        QVERIFY2(o.value(QStringLiteral("maxErrorMm")).toDouble() <= 1.0, qPrintable(enough.out));
    }

    void aWeakPlantStopsATraceInsteadOfTimingOutEveryGoal()
    {
        // Issue 28: a weak plant's goal timeouts added up to 300,630 s of virtual time and
        // trace ran for minutes; with nothing reached, stdout said "median 0.000 mm".
        QTemporaryDir dir;
        QFile base(QStringLiteral(COILPILOT_SOURCE_DIR "/resources/profiles/sim.json"));
        QVERIFY(base.open(QIODevice::ReadOnly));
        QJsonObject profile = QJsonDocument::fromJson(base.readAll()).object();
        QJsonObject sim = profile.value(QStringLiteral("sim")).toObject();
        QJsonObject pump = sim.value(QStringLiteral("pump")).toObject();
        pump.insert(QStringLiteral("maxFlowUlPerS"), 12); // a hundredth of the nominal
        sim.insert(QStringLiteral("pump"), pump);
        profile.insert(QStringLiteral("sim"), sim);
        QJsonObject limits = profile.value(QStringLiteral("limits")).toObject();
        limits.insert(QStringLiteral("goalTimeoutS"), 0.5);
        profile.insert(QStringLiteral("limits"), limits);
        const QString weak = write(dir, QStringLiteral("weak.json"), QJsonDocument(profile).toJson());
        const Run r = coil::clitest::runCoilpilot({QStringLiteral("trace"),
                                                   QStringLiteral(COILPILOT_SOURCE_DIR "/resources/landmarks/sample-annulus.csv"),
                                                   QStringLiteral("--profile"), weak});
        QCOMPARE(r.exitCode, 1);
        QVERIFY2(r.out.contains(QStringLiteral("0 reached, 10 skipped; true tip error median \u2014 mm, p95 \u2014")),
                 qPrintable(r.out));
        QVERIFY2(r.err.contains(QStringLiteral("the loop stopped in HOLD: 10 goals in a row not reached in time")),
                 qPrintable(r.err));
    }

    void anAnnulusOfAFewMicrometresIsAFileInOtherUnits()
    {
        // Issue 28: an annulus 0.002 mm across traced "500 reached, median 0.099 mm".
        QTemporaryDir dir;
        const QString tiny = dir.filePath(QStringLiteral("metres.csv"));
        {
            QFile f(tiny);
            QVERIFY(f.open(QIODevice::WriteOnly));
            f.write("x,y,z\n0.012,0,0.044\n-0.006,0.0104,0.044\n-0.006,-0.0104,0.044\n");
        }
        for (const char *command : {"fit", "trace"}) {
            const Run r = coil::clitest::runCoilpilot({QString::fromLatin1(command), tiny});
            QCOMPARE(r.exitCode, 2);
            QVERIFY2(r.err.contains(QStringLiteral("metres.csv: the landmarks are 0.0208 mm across at most, smaller "
                                                   "than any annulus (5 mm or more): are their units millimetres?")),
                     qPrintable(r.err));
        }
    }

    void targetsCloserThanTwoHeadsAreRefused()
    {
        // Issue 28: "3 of 3" implanted on targets 0.87 mm apart with 2 mm heads.
        const Run r = coil::clitest::runCoilpilot({QStringLiteral("implant"), QStringLiteral("--anchors"), QStringLiteral("3"),
                                                   QStringLiteral("--circle-radius-mm"), QStringLiteral("0.5")});
        QCOMPARE(r.exitCode, 2);
        QVERIFY2(r.err.contains(QStringLiteral("targets 1 and 2 are 0.87 mm apart, closer than two anchor heads (4 mm)")),
                 qPrintable(r.err));
    }

    void plansAndCalibrationsOfGigabytesAreRefusedUnread()
    {
        // Issue 28: a 6 GB sparse --targets file took 4.2 GB before measure aborted; 300 MB of
        // spaces took 680 MB.
        QTemporaryDir dir;
        const QString photo = QStringLiteral(COILPILOT_SOURCE_DIR "/tests/data/photos/seed.png");
        const QString sparse = dir.filePath(QStringLiteral("sparse.json"));
        {
            QFile f(sparse);
            QVERIFY(f.open(QIODevice::WriteOnly));
            QVERIFY(f.resize(6LL << 30));
        }
        const QString spaces = dir.filePath(QStringLiteral("spaces.json"));
        {
            QFile f(spaces);
            QVERIFY(f.open(QIODevice::WriteOnly));
            f.write(QByteArray(3 << 20, ' '));
        }
        for (const QString &option : {QStringLiteral("--targets"), QStringLiteral("--calibration")}) {
            for (const QString &file : {sparse, spaces}) {
                const Run r = coil::clitest::runCoilpilot({QStringLiteral("measure"), photo, option, file});
                QCOMPARE(r.exitCode, 2);
                QVERIFY2(r.err.contains(file + QStringLiteral(": is ")), qPrintable(r.err));
                QVERIFY2(r.err.contains(QStringLiteral("larger than the 1024 KiB a plan or a calibration file holds")),
                         qPrintable(r.err));
            }
        }
    }

    void photosThatDeclareTooMuchOrAreCutShortAreRefused()
    {
        QTemporaryDir dir;
        // A PNG header declaring 30000 × 30000 (a flat one is 950 KB and decoded to 9.7 GB).
        QImage small(4, 4, QImage::Format_RGB888);
        small.fill(Qt::gray);
        QByteArray png;
        {
            QBuffer buffer(&png);
            buffer.open(QIODevice::WriteOnly);
            QVERIFY(small.save(&buffer, "PNG"));
        }
        for (int at : {16, 20})
            for (int i = 0; i < 4; ++i)
                png[at + i] = char((30000u >> (24 - 8 * i)) & 0xFF);
        const QString flat = write(dir, QStringLiteral("flat.png"), png);
        const QString overlay = dir.filePath(QStringLiteral("overlay.png"));
        expectRefused(dir, {QStringLiteral("measure"), flat, QStringLiteral("--overlay"), overlay},
                      QStringLiteral("flat.png: is a PNG image of 30000 × 30000 pixels"), 1);

        QImage photo(1200, 900, QImage::Format_RGB888);
        photo.fill(QColor(90, 90, 90));
        QByteArray jpeg;
        {
            QBuffer buffer(&jpeg);
            buffer.open(QIODevice::WriteOnly);
            QVERIFY(photo.save(&buffer, "JPEG", 90));
        }
        const QString cut = write(dir, QStringLiteral("cut.jpg"), jpeg.left(jpeg.size() * 9 / 10));
        expectRefused(dir, {QStringLiteral("measure"), cut, QStringLiteral("--overlay"), overlay},
                      QStringLiteral("cut.jpg: is a JPEG cut short"), 2);

        // Issue 28: libpng's and OpenCV's own words ("libpng error: PNG input buffer is
        // incomplete", "Assertion failed) inv_scale_x > 0") instead of ours.
        QByteArray fullPng;
        {
            QBuffer buffer(&fullPng);
            buffer.open(QIODevice::WriteOnly);
            QVERIFY(photo.save(&buffer, "PNG"));
        }
        const QString cutPng = write(dir, QStringLiteral("cut.png"), fullPng.left(fullPng.size() / 2));
        expectRefused(dir, {QStringLiteral("measure"), cutPng, QStringLiteral("--overlay"), overlay},
                      QStringLiteral("cut.png: is a PNG cut short inside its 'IDAT' chunk"), 3);
        int inputs = 3;
        for (const QSize size : {QSize(1, 3000), QSize(65535, 1)}) {
            QImage thin(size, QImage::Format_RGB888);
            thin.fill(Qt::gray);
            QByteArray bytes;
            QBuffer buffer(&bytes);
            buffer.open(QIODevice::WriteOnly);
            QVERIFY(thin.save(&buffer, "PNG"));
            const QString name = QStringLiteral("thin%1.png").arg(size.width());
            write(dir, name, bytes);
            expectRefused(dir, {QStringLiteral("measure"), dir.filePath(name)},
                          QStringLiteral("%1: is a PNG image of %2 × %3 pixels; a photo of the plate is at least 200 "
                                         "pixels a side")
                              .arg(name)
                              .arg(size.width())
                              .arg(size.height()),
                          ++inputs);
        }
    }
};

QTEST_GUILESS_MAIN(TestHostileInput)
#include "tst_hostileinput.moc"
