// SPDX-License-Identifier: BSD-3-Clause
// The coilpilot executable's headless command line, run as a user would run it.
#include "clirun.h"

#include "emulators/aurorafirmware.h"
#include "emulators/handlefirmware.h"
#include "emulators/pumpfirmware.h"

#include "core/path/closedspline.h"
#include "core/path/landmarkcsv.h"

#include "../files/smalldisk.h"

#include "devices/igtl/igtlframe.h"
#include "devices/session/sessionfile.h"

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QImage>
#include <QJsonDocument>
#include <QJsonArray>
#include <QJsonObject>
#include <QNetworkInterface>
#include <QProcess>
#include <QRegularExpression>
#include <QSet>
#include <QTcpServer>
#include <QTcpSocket>
#include <QTemporaryDir>
#include <QTimer>
#include <QtTest>

#include <cstring>

#include <csignal>
#include <map>

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/types.h>
#include <unistd.h>

class TestCli : public QObject {
    Q_OBJECT

private:
    using Run = coil::clitest::CliRun;
    static Run run(const QStringList &arguments) { return coil::clitest::runCoilpilot(arguments, 180000); }
    static QString data(const QString &name)
    {
        return QStringLiteral(COILPILOT_TEST_DATA_DIR "/") + name;
    }
    static QString sample()
    {
        return QStringLiteral(COILPILOT_SOURCE_DIR "/resources/landmarks/sample-annulus.csv");
    }

    /// The default profile with its devices replaced.
    static QString profileWith(const QTemporaryDir &dir, const QJsonObject &devices)
    {
        QFile in(QStringLiteral(COILPILOT_SOURCE_DIR "/resources/profiles/sim.json"));
        if (!in.open(QIODevice::ReadOnly))
            return {};
        QJsonObject profile = QJsonDocument::fromJson(in.readAll()).object();
        profile[QStringLiteral("devices")] = devices;
        const QString path = dir.filePath(QStringLiteral("bench.json"));
        QFile out(path);
        if (!out.open(QIODevice::WriteOnly))
            return {};
        out.write(QJsonDocument(profile).toJson());
        return path;
    }
    static QJsonObject device(const char *driver, const std::string &port = {}, const char *extraKey = nullptr,
                              const char *extraValue = nullptr)
    {
        QJsonObject o{{QStringLiteral("driver"), QString::fromLatin1(driver)}};
        if (!port.empty())
            o[QStringLiteral("port")] = QString::fromStdString(port);
        if (extraKey)
            o[QString::fromLatin1(extraKey)] = QString::fromLatin1(extraValue);
        return o;
    }
    static quint16 freePort()
    {
        QTcpServer probe;
        probe.listen(QHostAddress::LocalHost, 0);
        return probe.serverPort();
    }
    static QJsonObject readJson(const QString &path)
    {
        QFile f(path);
        return f.open(QIODevice::ReadOnly) ? QJsonDocument::fromJson(f.readAll()).object() : QJsonObject{};
    }

    /// Every entry of a folder, hidden ones too (a temporary left behind shows).
    static QStringList entries(const QString &dir)
    {
        return QDir(dir).entryList(QDir::AllEntries | QDir::Hidden | QDir::System | QDir::NoDotAndDotDot, QDir::Name);
    }
    static bool isCharDevice(const QString &path)
    {
        struct stat st {};
        return ::lstat(QFile::encodeName(path).constData(), &st) == 0 && S_ISCHR(st.st_mode);
    }
    /// Writes into `path` until the disk is full.
    static void fillDisk(const std::string &path)
    {
        const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        const std::string block(1024, 'x');
        while (fd >= 0 && ::write(fd, block.data(), block.size()) > 0) {
        }
        ::close(fd);
    }
    /// One implant run's session and photo, made once for the tests that read them.
    QTemporaryDir m_made;
    QString m_session, m_photo;
    bool implantOutputs()
    {
        if (!m_session.isEmpty())
            return true;
        const QString session = m_made.filePath(QStringLiteral("run.coilsession"));
        const QString photo = m_made.filePath(QStringLiteral("plate.png"));
        const Run r = run({QStringLiteral("implant"), QStringLiteral("--anchors"), QStringLiteral("1"), QStringLiteral("--seed"),
                           QStringLiteral("3"), QStringLiteral("--session"), session, QStringLiteral("--photo"), photo});
        if (r.exitCode != 0) {
            qWarning().noquote() << r.out << r.err;
            return false;
        }
        m_session = session;
        m_photo = photo;
        return true;
    }

private slots:
    void probeTheSimulatedBench()
    {
        QTemporaryDir dir;
        const QString report = dir.filePath(QStringLiteral("probe.json"));
        const Run r = run({QStringLiteral("probe"), QStringLiteral(COILPILOT_SOURCE_DIR "/resources/profiles/sim.json"),
                           QStringLiteral("--seconds"), QStringLiteral("1"), QStringLiteral("--report"), report});
        QVERIFY2(r.exitCode == 0, qPrintable(r.out + r.err));
        QVERIFY2(r.out.contains(QStringLiteral("probe: 4 of 4 devices streaming")), qPrintable(r.out));
        const QJsonArray devices = readJson(report)[QStringLiteral("devices")].toArray();
        QCOMPARE(devices.size(), 4);
        const std::map<QString, std::pair<double, double>> rates = {
            {QStringLiteral("pressure"), {80, 120}}, {QStringLiteral("tracker"), {30, 50}},
            {QStringLiteral("torque"), {80, 120}}, {QStringLiteral("stage"), {30, 50}}};
        for (const QJsonValue &d : devices) {
            const QJsonObject o = d.toObject();
            const auto [lo, hi] = rates.at(o[QStringLiteral("role")].toString());
            const double rate = o[QStringLiteral("ratePerS")].toDouble();
            QVERIFY2(rate > lo && rate < hi, qPrintable(o[QStringLiteral("role")].toString() + QString::number(rate)));
        }
    }

    void probeTheRealDriversAgainstTheirEmulators()
    {
        // The pump controller, the Aurora and the handle's serial fallback, each behind a
        // pseudo-terminal; the plate stays simulated.
        coil::test::PumpFirmware pump;
        coil::test::AuroraFirmware aurora;
        coil::test::HandleFirmware handle;
        handle.corruptEvery(25);
        QTemporaryDir dir;
        const QString profile = profileWith(dir, {{QStringLiteral("pressure"), device("serial", pump.portName())},
                                                  {QStringLiteral("tracker"), device("aurora", aurora.portName(), "reset", "nul")},
                                                  {QStringLiteral("torque"), device("serial", handle.portName())},
                                                  {QStringLiteral("stage"), device("sim")}});
        const QString report = dir.filePath(QStringLiteral("probe.json"));
        const Run r = run({QStringLiteral("probe"), profile, QStringLiteral("--seconds"), QStringLiteral("2"),
                           QStringLiteral("--report"), report});
        QVERIFY2(r.exitCode == 0, qPrintable(r.out + r.err));
        QVERIFY2(r.out.contains(QStringLiteral("probe: 4 of 4 devices streaming")), qPrintable(r.out));
        QVERIFY2(r.out.contains(QStringLiteral("NDI Aurora ")), qPrintable(r.out));
        qInfo().noquote() << r.out; // the figures, in the test's log
        for (const QJsonValue &d : readJson(report)[QStringLiteral("devices")].toArray()) {
            const QJsonObject o = d.toObject();
            const QString role = o[QStringLiteral("role")].toString();
            const double rate = o[QStringLiteral("ratePerS")].toDouble();
            if (role == QLatin1String("pressure"))
                QVERIFY2(rate > 70 && rate < 130, qPrintable(QString::number(rate)));
            if (role == QLatin1String("tracker")) // the bring-up takes part of the two seconds
                QVERIFY2(rate > 15 && rate < 50, qPrintable(QString::number(rate)));
            if (role == QLatin1String("torque")) {
                QVERIFY2(rate > 70 && rate < 130, qPrintable(QString::number(rate)));
                // A frame in 25 is corrupt: refused, and its sample counted lost. On a busy
                // machine the probe may fall behind the line and the terminal's buffer take
                // only part of a frame, or none: those are lost (and a part is corrupt) too.
                const int unsent = handle.unsent();
                const int corrupt = o[QStringLiteral("corrupt")].toInt();
                QVERIFY2(corrupt >= 4 && corrupt <= 10 + unsent, qPrintable(QStringLiteral("%1 corrupt, %2 unsent").arg(corrupt).arg(unsent)));
                // Each corrupt frame's sample is lost, found when the next one comes: the last
                // corrupt frame of the run, and the first one (the stale part of a frame the
                // port opened in, before any sample), may both not count.
                const int lost = o[QStringLiteral("lost")].toInt();
                QVERIFY2(lost >= corrupt - 2 - unsent && lost <= corrupt + unsent,
                         qPrintable(QStringLiteral("%1 lost, %2 corrupt, %3 unsent").arg(lost).arg(corrupt).arg(unsent)));
            }
        }
        QVERIFY(pump.heartbeats() > 20); // the probe kept the watchdog fed
        QCOMPARE(pump.watchdogTrips(), 0);
    }

    void probeNamesTheDeviceThatIsNotThere()
    {
        QTemporaryDir dir;
        const QString profile = profileWith(dir, {{QStringLiteral("pressure"), device("serial", "/dev/coilpilot-no-pump")},
                                                  {QStringLiteral("tracker"), device("sim")}});
        const Run r = run({QStringLiteral("probe"), profile, QStringLiteral("--seconds"), QStringLiteral("0.5")});
        QCOMPARE(r.exitCode, 1);
        QVERIFY2(r.out.contains(QStringLiteral("not connected: pump controller /dev/coilpilot-no-pump: cannot open "
                                               "/dev/coilpilot-no-pump")),
                 qPrintable(r.out));
        QVERIFY2(r.out.contains(QStringLiteral("probe: 1 of 2 devices streaming")), qPrintable(r.out));
        const Run bad = run({QStringLiteral("probe"), dir.filePath(QStringLiteral("none.json"))});
        QCOMPARE(bad.exitCode, 2);
        QVERIFY2(bad.err.contains(QStringLiteral("none.json")), qPrintable(bad.err));
        const Run setting = run({QStringLiteral("probe"),
                                 profileWith(dir, {{QStringLiteral("pressure"), device("serial")},
                                                   {QStringLiteral("tracker"), device("sim")}})});
        QCOMPARE(setting.exitCode, 2);
        // The file, then the field, once: "<file>: devices.pressure.port: what is wrong".
        QVERIFY2(setting.err.contains(QStringLiteral("bench.json: devices.pressure.port: missing;")), qPrintable(setting.err));
        QVERIFY2(!setting.err.contains(QStringLiteral("devices.pressure: devices.pressure")), qPrintable(setting.err));
    }

    void aHugeOptionValueMakesAShortMessage()
    {
        // A 309-digit number and a 100 000-character word (the kernel takes up to 128 KiB an
        // argument): each message names the option and shows only the start of the value.
        const QString digits = QStringLiteral("1") + QString(309, QLatin1Char('0'));
        const QString word(100000, QLatin1Char('w'));
        const QString fit = QStringLiteral("fit");
        const QString trace = QStringLiteral("trace");
        const std::pair<QStringList, QString> cases[] = {
            {{fit, sample(), QStringLiteral("--points"), digits}, QStringLiteral("--points '1000")},
            {{fit, sample(), QStringLiteral("--points"), word}, QStringLiteral("--points 'wwww")},
            {{trace, sample(), QStringLiteral("--seed"), word}, QStringLiteral("--seed 'wwww")},
            {{QStringLiteral("implant"), QStringLiteral("--anchors"), digits}, QStringLiteral("--anchors '1000")},
            {{fit, sample(), QStringLiteral("--knots"), word}, QStringLiteral("knot spacing 'wwww")},
            {{word}, QStringLiteral("'wwww")},
        };
        for (const auto &[arguments, message] : cases) {
            const Run r = run(arguments);
            QCOMPARE(r.exitCode, 2);
            QVERIFY2(r.err.contains(message), qPrintable(r.err.left(400)));
            QVERIFY2(r.err.contains(QStringLiteral(" characters)")), qPrintable(r.err.left(400)));
            QVERIFY2(r.err.size() < 300, qPrintable(r.err.left(400)));
        }
    }

    void probeSaysWhenTheOpenIgtLinkServerStopsMidRun()
    {
        // Debian's example TrackerServer sends "Tracker" at 40 Hz and is ended 0.8 s after
        // the probe's tracker has connected to it (seen in /proc/net/tcp: the start of a
        // process takes seconds on a loaded machine, so a fixed delay would race it). The
        // tracker holds on stale data, as it should in the loop; the probe must not call
        // that streaming.
        const quint16 port = freePort();
        QProcess server;
        server.setStandardOutputFile(QProcess::nullDevice());
        server.start(QStringLiteral(COILPILOT_IGTL_TRACKER_SERVER), {QString::number(port), QStringLiteral("40")});
        QVERIFY(server.waitForStarted());
        QTemporaryDir dir;
        const QJsonObject tracker{{QStringLiteral("driver"), QStringLiteral("openigtlink")},
                                  {QStringLiteral("host"), QStringLiteral("127.0.0.1")},
                                  {QStringLiteral("port"), port},
                                  {QStringLiteral("tools"), QJsonObject{{QStringLiteral("Tracker"), QStringLiteral("Tip")}}}};
        const QString report = dir.filePath(QStringLiteral("probe.json"));
        QProcess probe;
        probe.start(QStringLiteral(COILPILOT_EXECUTABLE),
                    {QStringLiteral("probe"), profileWith(dir, {{QStringLiteral("pressure"), device("sim")}, {QStringLiteral("tracker"), tracker}}),
                     QStringLiteral("--seconds"), QStringLiteral("4"), QStringLiteral("--report"), report});
        QVERIFY(probe.waitForStarted());
        auto connected = [port] {
            QFile tcp(QStringLiteral("/proc/net/tcp"));
            if (!tcp.open(QIODevice::ReadOnly))
                return false;
            const QByteArray local = ':' + QByteArray::number(port, 16).toUpper().rightJustified(4, '0') + ' ';
            for (const QByteArray &line : tcp.readAll().split('\n')) {
                const QList<QByteArray> f = line.simplified().split(' ');
                if (f.size() > 3 && QByteArray(f[1] + ' ').endsWith(local) && f[3] == "01")
                    return true; // the server's end of an established connection
            }
            return false;
        };
        QTRY_VERIFY_WITH_TIMEOUT(connected(), 60000);
        QTest::qWait(800);
        server.kill();
        QVERIFY(probe.waitForFinished(120000));
        const Run r{probe.exitCode(), QString::fromUtf8(probe.readAllStandardOutput()),
                    QString::fromUtf8(probe.readAllStandardError())};
        server.waitForFinished(5000);
        QVERIFY2(r.exitCode == 1, qPrintable(r.out + r.err));
        qInfo().noquote() << r.out;
        QVERIFY2(r.out.contains(QStringLiteral("probe: 1 of 2 devices streaming")), qPrintable(r.out));
        QVERIFY2(r.out.contains(QStringLiteral("stopped streaming: its link went down 1 time(s)")), qPrintable(r.out));
        const QJsonObject o = readJson(report)[QStringLiteral("devices")].toArray().at(1).toObject();
        QCOMPARE(o[QStringLiteral("role")].toString(), QStringLiteral("tracker"));
        QVERIFY2(o[QStringLiteral("lost")].toInt() >= 1, qPrintable(r.out));
        QCOMPARE(o[QStringLiteral("disconnects")].toInt(), 1);
        QVERIFY2(!o[QStringLiteral("stopped")].toString().isEmpty(), qPrintable(r.out));
    }

    void probeSaysWhyADeviceDeliveredNothing()
    {
        // Issue 28: "streaming, 0.0 frames/s, 0 corrupt" and no reason, for a tracker that
        // sees no tool and for a device that sends nothing.
        coil::test::AuroraFirmware aurora;
        aurora.setMissing(0x0A, true);
        aurora.setMissing(0x0B, true);
        coil::test::HandleFirmware handle;
        handle.setSilent(true);
        QTemporaryDir dir;
        const QString profile = profileWith(dir, {{QStringLiteral("pressure"), device("sim")},
                                                  {QStringLiteral("tracker"), device("aurora", aurora.portName(), "reset", "nul")},
                                                  {QStringLiteral("torque"), device("serial", handle.portName())}});
        const Run r = run({QStringLiteral("probe"), profile, QStringLiteral("--seconds"), QStringLiteral("2")});
        QVERIFY2(r.exitCode == 1, qPrintable(r.out + r.err));
        qInfo().noquote() << r.out;
        QVERIFY2(r.out.contains(QStringLiteral("0.0 frames/s")) && r.out.contains(QStringLiteral("; no tool seen in any frame (")),
                 qPrintable(r.out));
        QVERIFY2(r.out.contains(QStringLiteral("Tip MISSING")), qPrintable(r.out));
        QVERIFY2(r.out.contains(QStringLiteral("0.0 samples/s")) && r.out.contains(QStringLiteral("; nothing received in 2")),
                 qPrintable(r.out));
    }

    void probeFailsATrackerWhoseSenderMarksTheTipNotSeen()
    {
        // Issue 32: PLUS, set to send invalid transforms too, sends the identity with
        // TransformStatus INVALID in its version-2 metadata; the probe said "streaming".
        QTcpServer server;
        QVERIFY(server.listen(QHostAddress::LocalHost, 0));
        std::string v1(58, '\0');
        v1[1] = 1;
        std::memcpy(v1.data() + 2, "TRANSFORM", 9);
        std::memcpy(v1.data() + 14, "TipToTracker", 12);
        for (float f : {1.f, 0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f}) {
            std::uint32_t bits;
            std::memcpy(&bits, &f, 4);
            for (int i = 3; i >= 0; --i)
                v1.push_back(char(bits >> (8 * i)));
        }
        const std::string invalid = coil::devices::igtlVersion2(v1, {{"TransformStatus", "INVALID"}}, 1);
        std::vector<QTcpSocket *> peers;
        connect(&server, &QTcpServer::newConnection, &server, [&] {
            while (QTcpSocket *s = server.nextPendingConnection())
                peers.push_back(s);
        });
        QTimer stream;
        connect(&stream, &QTimer::timeout, &server, [&] {
            for (QTcpSocket *s : peers)
                if (s->state() == QAbstractSocket::ConnectedState)
                    s->write(invalid.data(), qint64(invalid.size()));
        });
        stream.start(25);
        QTemporaryDir dir;
        const QJsonObject tracker{{QStringLiteral("driver"), QStringLiteral("openigtlink")},
                                  {QStringLiteral("host"), QStringLiteral("127.0.0.1")},
                                  {QStringLiteral("port"), server.serverPort()}};
        const QString report = dir.filePath(QStringLiteral("probe.json"));
        QProcess probe;
        probe.start(QStringLiteral(COILPILOT_EXECUTABLE),
                    {QStringLiteral("probe"), profileWith(dir, {{QStringLiteral("pressure"), device("sim")}, {QStringLiteral("tracker"), tracker}}),
                     QStringLiteral("--seconds"), QStringLiteral("2"), QStringLiteral("--report"), report});
        QVERIFY(probe.waitForStarted());
        QTRY_VERIFY_WITH_TIMEOUT(probe.state() == QProcess::NotRunning, 120000); // serving while it probes
        const QString out = QString::fromUtf8(probe.readAllStandardOutput());
        qInfo().noquote() << out;
        QVERIFY2(probe.exitCode() == 1, qPrintable(out));
        QVERIFY2(out.contains(QStringLiteral("0.0 frames/s")) && out.contains(QStringLiteral("poses marked not seen by the sender")),
                 qPrintable(out));
        QVERIFY2(out.contains(QStringLiteral("TipToTracker not seen, its sender says (TransformStatus INVALID)")), qPrintable(out));
        const QJsonObject o = readJson(report)[QStringLiteral("devices")].toArray().at(1).toObject();
        QVERIFY2(o[QStringLiteral("unseen")].toInt() >= 20, qPrintable(out));
    }

    void probeNamesTheOpenIgtLinkDevicesThatCameUnmapped()
    {
        // The example server calls its tool "Tracker"; the profile maps the default names.
        const quint16 port = freePort();
        QProcess server;
        server.setStandardOutputFile(QProcess::nullDevice());
        server.start(QStringLiteral(COILPILOT_IGTL_TRACKER_SERVER), {QString::number(port), QStringLiteral("40")});
        QVERIFY(server.waitForStarted());
        QTemporaryDir dir;
        const QJsonObject tracker{{QStringLiteral("driver"), QStringLiteral("openigtlink")},
                                  {QStringLiteral("host"), QStringLiteral("127.0.0.1")},
                                  {QStringLiteral("port"), port}};
        const Run r = run({QStringLiteral("probe"), profileWith(dir, {{QStringLiteral("pressure"), device("sim")}, {QStringLiteral("tracker"), tracker}}),
                           QStringLiteral("--seconds"), QStringLiteral("1")});
        server.kill();
        server.waitForFinished();
        QVERIFY2(r.exitCode == 1, qPrintable(r.out + r.err));
        qInfo().noquote() << r.out;
        QVERIFY2(r.out.contains(QStringLiteral("received TRANSFORM from Tracker, not mapped; the profile maps "
                                               "PlateToTracker, TipToTracker")),
                 qPrintable(r.out));
    }

    void theConsoleStreamsTheRobotToSlicerOverOpenIgtLink()
    {
        quint16 port = 0;
        {
            QTcpServer probe;
            QVERIFY(probe.listen(QHostAddress::LocalHost, 0));
            port = probe.serverPort();
        }
        QProcess console;
        QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
        env.insert(QStringLiteral("QT_QPA_PLATFORM"), QStringLiteral("offscreen"));
        env.remove(QStringLiteral("DISPLAY"));
        console.setProcessEnvironment(env);
        console.setProcessChannelMode(QProcess::ForwardedChannels);
        console.start(QStringLiteral(COILPILOT_EXECUTABLE),
                      {QStringLiteral("--no-session"), QStringLiteral("--igtl"), QString::number(port)});
        QVERIFY(console.waitForStarted());
        // Debian's example client, as a stand-in for Slicer's OpenIGTLinkIF, once the console listens.
        QProcess client;
        client.setProcessChannelMode(QProcess::MergedChannels);
        QString out;
        for (int attempt = 0; attempt < 50 && !out.contains(QStringLiteral("Receiving TRANSFORM")); ++attempt) {
            QTest::qWait(200);
            if (client.state() == QProcess::NotRunning)
                client.start(QStringLiteral(COILPILOT_IGTL_RECEIVE_CLIENT), {QStringLiteral("127.0.0.1"), QString::number(port)});
            client.waitForReadyRead(100);
            out += QString::fromLocal8Bit(client.readAll());
        }
        // It listens on loopback only: from this machine's outward address nobody gets in.
        for (const QHostAddress &a : QNetworkInterface::allAddresses()) {
            if (a.protocol() != QAbstractSocket::IPv4Protocol || a.isLoopback())
                continue;
            QTcpSocket outside;
            outside.connectToHost(a, port);
            QVERIFY2(!outside.waitForConnected(1000), qPrintable(a.toString()));
            break;
        }
        QTest::qWait(500);
        console.terminate(); // the console closes its server; the client sees the hang-up and leaves
        QVERIFY(console.waitForFinished(15000));
        QVERIFY(client.waitForFinished(5000));
        out += QString::fromLocal8Bit(client.readAll());
        QVERIFY2(out.contains(QStringLiteral("Receiving TRANSFORM data type.")), qPrintable(out.left(300)));
        QVERIFY2(out.contains(QStringLiteral(" Status    : IDLE")), qPrintable(out.left(300)));
        // The plan beside the CT: the sample annulus's path (POLYDATA, skipped by this client
        // without losing its place) and the anchor targets on the plate (POINT).
        QVERIFY2(out.contains(QStringLiteral("Receiving : POLYDATA")), qPrintable(out.left(300)));
        QVERIFY2(out.contains(QStringLiteral("Receiving POINT data type.")), qPrintable(out.left(300)));
        QVERIFY2(!out.contains(QStringLiteral("CRC")), qPrintable(out.left(300)));

        // Bound where IPv4 clients cannot dial (::1): it listens, and says so at once.
        {
            QProcess v6;
            v6.setProcessEnvironment(env);
            v6.start(QStringLiteral(COILPILOT_EXECUTABLE), {QStringLiteral("--no-session"), QStringLiteral("--igtl"),
                                                            QString::number(port), QStringLiteral("--igtl-bind"),
                                                            QStringLiteral("::1")});
            QVERIFY(v6.waitForStarted());
            QString said;
            QTRY_VERIFY_WITH_TIMEOUT((said += QString::fromLocal8Bit(v6.readAllStandardError()),
                                      said.contains(QStringLiteral("warning: the OpenIGTLink server listens on ::1 (IPv6) only"))
                                          || v6.state() == QProcess::NotRunning),
                                     60000);
            v6.terminate();
            v6.waitForFinished(15000);
            said += QString::fromLocal8Bit(v6.readAllStandardError());
            if (!said.contains(QStringLiteral("cannot listen on ::1"))) // no IPv6 loopback on this machine
                QVERIFY2(said.contains(QStringLiteral("--igtl-bind 127.0.0.1 is this computer over IPv4")), qPrintable(said));
        }

        QProcess bad;
        bad.setProcessEnvironment(env);
        bad.start(QStringLiteral(COILPILOT_EXECUTABLE), {QStringLiteral("--no-session"), QStringLiteral("--igtl"), QStringLiteral("port")});
        QVERIFY(bad.waitForFinished(30000));
        QCOMPARE(bad.exitCode(), 2);
        const QString why = QString::fromLocal8Bit(bad.readAllStandardError());
        QVERIFY2(why.contains(QStringLiteral("--igtl 'port': not a TCP port")), qPrintable(why));

        // --igtl-bind opens it up, to an address that must be one.
        for (const auto &[arguments, expected] :
             std::initializer_list<std::pair<QStringList, QString>>{
                 {{QStringLiteral("--igtl"), QString::number(port), QStringLiteral("--igtl-bind"), QStringLiteral("nowhere")},
                  QStringLiteral("--igtl-bind nowhere: not an IP address")},
                 {{QStringLiteral("--igtl-bind"), QStringLiteral("0.0.0.0")}, QStringLiteral("--igtl-bind needs --igtl PORT")},
                 {{QStringLiteral("--igtl-landmarks"), QStringLiteral("Annulus")}, QStringLiteral("--igtl-landmarks needs --igtl PORT")},
                 {{QStringLiteral("--igtl"), QString::number(port), QStringLiteral("--igtl-landmarks"),
                   QStringLiteral("AnnulusFromTheCTScanOfToday")},
                  QStringLiteral("an OpenIGTLink device name has 1 to 20 characters")},
                 {{QStringLiteral("--igtl"), QString::number(port), QStringLiteral("--igtl-bind"), QStringLiteral("192.0.2.1")},
                  QStringLiteral("cannot listen on 192.0.2.1 port ")}}) {
            QProcess wrong;
            wrong.setProcessEnvironment(env);
            wrong.start(QStringLiteral(COILPILOT_EXECUTABLE), QStringList{QStringLiteral("--no-session")} + arguments);
            QVERIFY(wrong.waitForFinished(30000));
            QCOMPARE(wrong.exitCode(), 2);
            const QString message = QString::fromLocal8Bit(wrong.readAllStandardError());
            QVERIFY2(message.contains(expected), qPrintable(message));
        }
    }

    /// The commands `coilpilot --help` lists ("trace", "calibrate actuator"), and each one's options.
    static std::map<QString, QStringList> commandsAndOptions()
    {
        std::map<QString, QStringList> out;
        const Run usage = run({QStringLiteral("--help")});
        const QRegularExpression line(QStringLiteral("^  coilpilot ((?:calibrate )?[a-z]+)"));
        for (const QString &l : usage.out.split(QLatin1Char('\n'))) {
            const auto m = line.match(l);
            if (!m.hasMatch())
                continue;
            const Run help = run(QStringList{m.captured(1).split(QLatin1Char(' '))} << QStringLiteral("--help"));
            QStringList options;
            const QRegularExpression option(QStringLiteral("^  (--[a-z-]+)"), QRegularExpression::MultilineOption);
            for (auto it = option.globalMatch(help.out); it.hasNext();)
                options << it.next().captured(1);
            out[m.captured(1)] = options;
        }
        return out;
    }

    void everyCommandAnswersItsHelpFromOneDeclaration()
    {
        const auto commands = commandsAndOptions();
        QCOMPARE(int(commands.size()), 10); // fit, trace, implant, measure, replay, report, probe, calibrate ×3
        for (const auto &[command, options] : commands) {
            const QStringList words = command.split(QLatin1Char(' '));
            const Run help = run(words + QStringList{QStringLiteral("--help")});
            QVERIFY2(help.exitCode == 0, qPrintable(QString(command + help.err)));
            QVERIFY2(help.out.startsWith(QStringLiteral("usage: coilpilot ") + command), qPrintable(help.out));
            QVERIFY2(options.contains(QStringLiteral("--help")) && options.size() >= 2, qPrintable(help.out));
            const Run asked = run(QStringList{QStringLiteral("help")} + words);
            QCOMPARE(asked.exitCode, 0);
            QCOMPARE(asked.out, help.out);
            // Every option the help names is one the parser takes: given with no value, it is
            // a missing value or accepted, never an unknown option.
            for (const QString &o : options) {
                if (o == QLatin1String("--help"))
                    continue;
                const Run tried = run(words + QStringList{o});
                QVERIFY2(!tried.err.contains(QStringLiteral("Unknown option")), qPrintable(QString(command + QStringLiteral(" ") + o + QStringLiteral(": ") + tried.err)));
            }
        }
        const Run calibrate = run({QStringLiteral("calibrate"), QStringLiteral("--help")});
        QCOMPARE(calibrate.exitCode, 0);
        QVERIFY(calibrate.out.contains(QStringLiteral("calibrate actuator")) && calibrate.out.contains(QStringLiteral("calibrate torque")));
        const Run console = run({QStringLiteral("--help")});
        for (const char *o : {"--standoff-mm", "--allow-contact", "--photo", "--igtl-landmarks", "--igtl-bind"})
            QVERIFY2(console.out.contains(QLatin1String(o)), o); // once missing from the hand-written usage
        const Run nope = run({QStringLiteral("help"), QStringLiteral("nope")});
        QCOMPARE(nope.exitCode, 2);
        QVERIFY2(nope.err.contains(QStringLiteral("'nope' is not a command")), qPrintable(nope.err));
    }

    void theGuideListsEveryCommandAndOptionTheParserTakes()
    {
        QFile guide(QStringLiteral(COILPILOT_SOURCE_DIR "/resources/guide/command-line.md"));
        QVERIFY(guide.open(QIODevice::ReadOnly));
        const QString text = QString::fromUtf8(guide.readAll());
        QSet<QString> declared{QStringLiteral("--help"), QStringLiteral("--version"), QStringLiteral("--man"),
                               QStringLiteral("--completion")};
        const Run console = run({QStringLiteral("help")});
        const QRegularExpression consoleOption(QStringLiteral("^  (--[a-z-]+)"), QRegularExpression::MultilineOption);
        for (auto it = consoleOption.globalMatch(console.out.section(QStringLiteral("the console's options:"), 1)); it.hasNext();)
            declared << it.next().captured(1);
        for (const auto &[command, options] : commandsAndOptions()) {
            QVERIFY2(text.contains(QStringLiteral("coilpilot ") + command), qPrintable(command));
            for (const QString &o : options) {
                declared << o;
                QVERIFY2(text.contains(o), qPrintable(QString(command + QStringLiteral(": ") + o + QStringLiteral(" is not in the guide's command line page"))));
            }
        }
        // And nothing the page names is an option no command has.
        const QRegularExpression named(QStringLiteral("(?<![\\w-])(--[a-z][a-z-]+[a-z])"));
        for (auto it = named.globalMatch(text); it.hasNext();) {
            const QString o = it.next().captured(1);
            QVERIFY2(declared.contains(o) || o == QLatin1String("--preset") || o == QLatin1String("--target"),
                     qPrintable(QString(o + QStringLiteral(" is in the guide but no command declares it"))));
        }
    }

    void theManPageAndTheCompletionAreMadeFromTheSameDeclaration()
    {
        const Run man = run({QStringLiteral("help"), QStringLiteral("--man")});
        QCOMPARE(man.exitCode, 0);
        QVERIFY(man.out.contains(QStringLiteral(".TH COILPILOT 1")));
        for (const auto &[command, options] : commandsAndOptions()) {
            QVERIFY2(man.out.contains(QStringLiteral(".SS coilpilot ") + command), qPrintable(command));
            for (const QString &o : options)
                if (o != QLatin1String("--help"))
                    QVERIFY2(man.out.contains(QString(o).replace(QLatin1Char('-'), QLatin1String("\\-"))), qPrintable(QString(command + QStringLiteral(" ") + o)));
        }
        // groff reads it without a warning.
        QProcess groff;
        groff.start(QStringLiteral("groff"), {QStringLiteral("-man"), QStringLiteral("-Tutf8"), QStringLiteral("-ww"), QStringLiteral("-z")});
        if (groff.waitForStarted()) {
            groff.write(man.out.toUtf8());
            groff.closeWriteChannel();
            QVERIFY(groff.waitForFinished(30000));
            const QString warnings = QString::fromUtf8(groff.readAllStandardError());
            QVERIFY2(groff.exitCode() == 0 && warnings.isEmpty(), qPrintable(warnings));
        } else {
            qWarning("groff is not installed: the man page is not rendered");
        }

        // The completion, as bash runs it: commands, calibrate's kinds, a command's options.
        const Run completion = run({QStringLiteral("help"), QStringLiteral("--completion")});
        QCOMPARE(completion.exitCode, 0);
        QTemporaryDir dir;
        QFile script(dir.filePath(QStringLiteral("coilpilot")));
        QVERIFY(script.open(QIODevice::WriteOnly));
        script.write(completion.out.toUtf8());
        script.close();
        const auto complete = [&](const QString &line) {
            QProcess bash;
            bash.start(QStringLiteral("bash"),
                       {QStringLiteral("-c"),
                        QStringLiteral("source '%1'; COMP_WORDS=(%2); COMP_CWORD=$((${#COMP_WORDS[@]} - 1)); _coilpilot; "
                                       "echo \"${COMPREPLY[*]}\"")
                            .arg(script.fileName(), line)});
            bash.waitForFinished(10000);
            return QString::fromUtf8(bash.readAllStandardOutput()).trimmed();
        };
        QCOMPARE(complete(QStringLiteral("coilpilot tr")), QStringLiteral("trace"));
        QCOMPARE(complete(QStringLiteral("coilpilot calibrate a")), QStringLiteral("actuator"));
        QCOMPARE(complete(QStringLiteral("coilpilot trace sample.csv --st")), QStringLiteral("--standoff-mm"));
        QCOMPARE(complete(QStringLiteral("coilpilot calibrate torque --deg")), QStringLiteral("--degree"));
        QCOMPARE(complete(QStringLiteral("coilpilot --igtl-l")), QStringLiteral("--igtl-landmarks"));
        QCOMPARE(complete(QStringLiteral("coilpilot help calibrate")), QStringLiteral("calibrate"));
    }

    void version()
    {
        const Run r = run({QStringLiteral("--version")});
        QCOMPARE(r.exitCode, 0);
        QVERIFY(r.out.startsWith(QStringLiteral("coilpilot ")));
    }

    void fitSampleWritesThePath()
    {
        QTemporaryDir dir;
        const QString out = dir.filePath(QStringLiteral("path.csv"));
        const Run r = run({QStringLiteral("fit"), sample(), QStringLiteral("--out"), out});
        QCOMPARE(r.exitCode, 0);
        QCOMPARE(r.out.count(QLatin1Char('\n')), 1); // one summary line
        QVERIFY2(r.out.startsWith(QStringLiteral("fit: 15 landmarks -> 500 points, curve length 75.629 mm, polygon 75.6")),
                 qPrintable(r.out));
        QVERIFY(r.out.contains(QStringLiteral("(uniform knots; x,y,z text (.csv), no convention stated, LPS assumed)")));

        QFile file(out);
        QVERIFY(file.open(QIODevice::ReadOnly));
        const QByteArray text = file.readAll();
        const auto points = coil::parseLandmarkCsv(std::string_view(text.constData(), text.size()));
        QVERIFY(points.ok());
        QCOMPARE(points.value().size(), std::size_t(500));
    }

    void fitOptions_data()
    {
        QTest::addColumn<QStringList>("options");
        QTest::addColumn<QString>("expected");
        QTest::newRow("points") << QStringList{QStringLiteral("--points"), QStringLiteral("120")}
                                << QStringLiteral("-> 120 points");
        QTest::newRow("chord") << QStringList{QStringLiteral("--knots"), QStringLiteral("chord")}
                               << QStringLiteral("(chord knots;");
        QTest::newRow("centripetal") << QStringList{QStringLiteral("--knots=centripetal")}
                                     << QStringLiteral("(centripetal knots;");
    }
    void fitOptions()
    {
        QFETCH(QStringList, options);
        QFETCH(QString, expected);
        const Run r = run(QStringList{QStringLiteral("fit"), sample()} + options);
        QCOMPARE(r.exitCode, 0);
        QVERIFY2(r.out.contains(expected), qPrintable(r.out));
    }

    void fitPrintsTheCurvesLengthNotThePolygons()
    {
        // At 40 points the polygon through the path cuts the bends: its perimeter is shorter
        // than the curve. "perimeter" used to be the polygon's, printed as the path's length.
        const Run r = run({QStringLiteral("fit"), sample(), QStringLiteral("--points"), QStringLiteral("40")});
        QCOMPARE(r.exitCode, 0);
        QFile file(sample());
        QVERIFY(file.open(QIODevice::ReadOnly));
        const QByteArray text = file.readAll();
        const auto landmarks = coil::parseLandmarkCsv(std::string_view(text.constData(), text.size()));
        QVERIFY(landmarks.ok());
        const auto spline = coil::ClosedSpline::fit(landmarks.value());
        QVERIFY(spline.ok());
        const auto path = spline.value().resample(40);
        QVERIFY(path.ok());
        const double polygon = coil::closedPathSpacing(path.value()).perimeterMm;
        QVERIFY2(spline.value().lengthMm() - polygon > 0.05, qPrintable(QString::number(polygon)));
        const QString expected = QStringLiteral("-> 40 points, curve length %1 mm, polygon %2 mm, spacing")
                                     .arg(spline.value().lengthMm(), 0, 'f', 3)
                                     .arg(polygon, 0, 'f', 3);
        QVERIFY2(r.out.contains(expected), qPrintable(r.out + QStringLiteral(" / ") + expected));
        QVERIFY(!r.out.contains(QStringLiteral("perimeter")));
    }

    void traceReachesEveryGoal_data()
    {
        QTest::addColumn<QString>("seed");
        for (const char *seed : {"1", "7", "19"})
            QTest::newRow(seed) << QString::fromLatin1(seed);
    }
    void traceReachesEveryGoal()
    {
        // The sample annulus on the default simulated bench: every goal reached, with the
        // plant's true tip within 0.25 mm in the median and 1 mm at worst (issue 3).
        QFETCH(QString, seed);
        QTemporaryDir dir;
        const QString report = dir.filePath(QStringLiteral("trace.json"));
        const Run r = run({QStringLiteral("trace"), sample(), QStringLiteral("--seed"), seed,
                           QStringLiteral("--report"), report});
        QVERIFY2(r.exitCode == 0, qPrintable(r.err));
        QCOMPARE(r.out.count(QLatin1Char('\n')), 1);
        QFile file(report);
        QVERIFY(file.open(QIODevice::ReadOnly));
        const QJsonObject o = QJsonDocument::fromJson(file.readAll()).object();
        QCOMPARE(o.value(QStringLiteral("goals")).toInt(), 500);
        QCOMPARE(o.value(QStringLiteral("goalsReached")).toInt(), 500);
        QCOMPARE(o.value(QStringLiteral("goalsSkipped")).toInt(), 0);
        QVERIFY(o.value(QStringLiteral("finished")).toBool());
        const double median = o.value(QStringLiteral("medianErrorMm")).toDouble();
        const double p95 = o.value(QStringLiteral("p95ErrorMm")).toDouble();
        const double max = o.value(QStringLiteral("maxErrorMm")).toDouble();
        const double min = o.value(QStringLiteral("minErrorMm")).toDouble();
        QVERIFY2(median > 0.0 && median <= 0.25, qPrintable(QString::number(median)));
        QVERIFY2(max <= 1.0, qPrintable(QString::number(max)));
        QVERIFY(min <= median && median <= p95 && p95 <= max);
        QVERIFY(o.value(QStringLiteral("virtualDurationS")).toDouble() > 5.0);
        QVERIFY(o.contains(QStringLiteral("wallDurationS")));
        QCOMPARE(o.value(QStringLiteral("errorMmPerGoal")).toArray().size(), 500);
        QVERIFY(o.contains(QStringLiteral("adaptedModel"))); // the adaptation is on by default
    }

    void traceReportsTheAdaptedModelBesideTheProfiles()
    {
        // GIVEN a profile with the model's adaptation on (issue 35)
        QTemporaryDir dir;
        QFile shipped(QStringLiteral(COILPILOT_SOURCE_DIR "/resources/profiles/sim.json"));
        QVERIFY(shipped.open(QIODevice::ReadOnly));
        QByteArray json = shipped.readAll();
        const qsizetype planner = json.indexOf("\"planner\": {");
        QVERIFY(planner >= 0);
        json.insert(planner + qsizetype(std::strlen("\"planner\": {")), " \"adaptation\": {\"enabled\": true},");
        const QString profile = dir.filePath(QStringLiteral("adaptive.json"));
        QFile out(profile);
        QVERIFY(out.open(QIODevice::WriteOnly) && out.write(json) == json.size());
        out.close();
        const QString report = dir.filePath(QStringLiteral("trace.json"));
        // WHEN the sample annulus is traced
        const Run r = run({QStringLiteral("trace"), sample(), QStringLiteral("--profile"), profile,
                           QStringLiteral("--report"), report});
        QVERIFY2(r.exitCode == 0, qPrintable(r.err));
        QFile file(report);
        QVERIFY(file.open(QIODevice::ReadOnly));
        const QJsonObject o = QJsonDocument::fromJson(file.readAll()).object();
        // THEN the report has the model as the trace left it, beside the profile's, within
        // the adaptation's bounds
        const QJsonObject m = o.value(QStringLiteral("adaptedModel")).toObject();
        QVERIFY2(!m.isEmpty(), QJsonDocument(o).toJson().constData());
        const QJsonArray c = m.value(QStringLiteral("openEndCorrection")).toArray();
        const QJsonArray c0 = m.value(QStringLiteral("profileOpenEndCorrection")).toArray();
        const QJsonArray l0 = m.value(QStringLiteral("deflatedLengthMm")).toArray();
        QCOMPARE(c.size(), 3);
        QCOMPARE(c0.size(), 3);
        QCOMPARE(l0.size(), 3);
        for (int i = 0; i < 3; ++i) {
            QCOMPARE(c0.at(i).toDouble(), 0.41);
            QVERIFY2(c.at(i).toDouble() >= 0.6 * 0.41 && c.at(i).toDouble() <= 1.6 * 0.41, qPrintable(QString::number(c.at(i).toDouble())));
            QVERIFY(std::abs(l0.at(i).toDouble() - 10.0) <= 3.0 + 1e-9);
        }
        QCOMPARE(m.value(QStringLiteral("offsetMm")).toArray().size(), 3);
        QVERIFY(m.value(QStringLiteral("readings")).toDouble() > 100.0);
        QCOMPARE(o.value(QStringLiteral("goalsReached")).toInt(), 500);
    }

    void numbersSurviveAGermanOrTurkishLocale()
    {
        // Issue 28: under LANG=de_DE.UTF-8 `fit --out` wrote "14,5455000,-1,3327000,…", six
        // fields CoilPilot itself then refused. The locales are made here (localedef), so the
        // test does not depend on what the machine has generated.
        QTemporaryDir dir;
        const QString locales = dir.filePath(QStringLiteral("locales"));
        QDir().mkpath(locales);
        for (const char *name : {"de_DE", "tr_TR"}) {
            QProcess localedef;
            localedef.start(QStringLiteral("localedef"), {QStringLiteral("-i"), QString::fromLatin1(name), QStringLiteral("-f"),
                                                          QStringLiteral("UTF-8"), locales + QLatin1Char('/') + QString::fromLatin1(name)
                                                                                       + QStringLiteral(".UTF-8")});
            QVERIFY2(localedef.waitForFinished(60000) && localedef.exitCode() == 0,
                     qPrintable(QStringLiteral("localedef %1: %2").arg(QString::fromLatin1(name),
                                                                       QString::fromLocal8Bit(localedef.readAllStandardError()))));
        }
        for (const QString &lang : {QStringLiteral("de_DE.UTF-8"), QStringLiteral("tr_TR.UTF-8")}) {
            QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
            env.insert(QStringLiteral("LOCPATH"), locales);
            env.insert(QStringLiteral("LANG"), lang);
            env.insert(QStringLiteral("LC_ALL"), lang);
            const QString out = dir.filePath(QStringLiteral("path-%1.csv").arg(lang));
            const auto r = coil::clitest::runCoilpilot({QStringLiteral("fit"), sample(), QStringLiteral("--out"), out}, 60000, env);
            QVERIFY2(r.exitCode == 0, qPrintable(r.err));
            QFile f(out);
            QVERIFY(f.open(QIODevice::ReadOnly));
            const QList<QByteArray> lines = f.readAll().trimmed().split('\n');
            QCOMPARE(lines.size(), 501);
            for (const QByteArray &line : lines.mid(1))
                QVERIFY2(line.count(',') == 2 && line.contains('.'), line.constData());
            // And it reads back as it was written.
            const auto again = coil::clitest::runCoilpilot({QStringLiteral("fit"), out, QStringLiteral("--points"),
                                                            QStringLiteral("50")}, 60000, env);
            QVERIFY2(again.exitCode == 0, qPrintable(again.err));
        }
    }

    void noOutputIsEverWrittenOverAnInput()
    {
        // Issue 28: `fit L --out L` replaced the landmarks, `replay S --report S` the session,
        // `measure P --overlay P` the photo, `--report PROFILE` the bench profile; exit 0.
        QTemporaryDir dir;
        auto copy = [&](const QString &from, const QString &name) {
            const QString to = dir.filePath(name);
            QFile::remove(to);
            QFile::copy(from, to);
            QFile::setPermissions(to, QFile::ReadOwner | QFile::WriteOwner);
            return to;
        };
        const QString landmarks = copy(sample(), QStringLiteral("L.csv"));
        QVERIFY(QFile::link(landmarks, dir.filePath(QStringLiteral("link.csv"))));
        const QString profile = copy(QStringLiteral(COILPILOT_SOURCE_DIR "/resources/profiles/sim.json"),
                                     QStringLiteral("bench.json"));
        const QString photo = copy(data(QStringLiteral("photos/seed.png")), QStringLiteral("P.png"));
        const QString session = dir.filePath(QStringLiteral("S.coilsession"));
        QCOMPARE(run({QStringLiteral("trace"), landmarks, QStringLiteral("--points"), QStringLiteral("200"),
                      QStringLiteral("--session"), session}).exitCode, 0);
        struct Case {
            QStringList arguments;
            QString input;
        };
        const QString link = dir.filePath(QStringLiteral("link.csv"));
        const QString sessionReport = dir.filePath(QStringLiteral("S-report"));
        const Case cases[] = {
            {{QStringLiteral("fit"), landmarks, QStringLiteral("--out"), landmarks}, landmarks},
            {{QStringLiteral("fit"), landmarks, QStringLiteral("--out"), link}, landmarks},
            {{QStringLiteral("replay"), session, QStringLiteral("--report"), session}, session},
            {{QStringLiteral("measure"), photo, QStringLiteral("--overlay"), photo}, photo},
            {{QStringLiteral("measure"), photo, QStringLiteral("--report"), photo}, photo},
            {{QStringLiteral("probe"), profile, QStringLiteral("--report"), profile}, profile},
            {{QStringLiteral("trace"), landmarks, QStringLiteral("--profile"), profile, QStringLiteral("--report"), profile}, profile},
            {{QStringLiteral("trace"), landmarks, QStringLiteral("--report"), link}, landmarks},
            {{QStringLiteral("implant"), QStringLiteral("--profile"), profile, QStringLiteral("--report"), profile}, profile},
            {{QStringLiteral("calibrate"), QStringLiteral("actuator"), QStringLiteral("--profile"), profile,
              QStringLiteral("--out"), dir.filePath(QStringLiteral("new.json")), QStringLiteral("--report"), profile}, profile},
            {{QStringLiteral("calibrate"), QStringLiteral("tracker"), QStringLiteral("--profile"), profile,
              QStringLiteral("--out"), dir.filePath(QStringLiteral("new.json")), QStringLiteral("--report"), profile}, profile},
            {{QStringLiteral("report"), session, QStringLiteral("--out"), QString()}, session},
        };
        for (const Case &c : cases) {
            QFile f(c.input);
            QVERIFY(f.open(QIODevice::ReadOnly));
            const QByteArray before = f.readAll();
            f.close();
            const Run r = run(c.arguments);
            const QString what = c.arguments.join(QLatin1Char(' ')) + QStringLiteral(": ") + r.err;
            QVERIFY2(r.exitCode == 2, qPrintable(what));
            QVERIFY2(r.err.contains(QStringLiteral("it is the input")) || r.err.contains(QStringLiteral("--out ''")),
                     qPrintable(what));
            QVERIFY(f.open(QIODevice::ReadOnly));
            QVERIFY2(f.readAll() == before, qPrintable(QStringLiteral("written over: ") + what));
            f.close();
        }
        QVERIFY(!QFileInfo::exists(sessionReport));
        QVERIFY(!QFileInfo::exists(dir.filePath(QStringLiteral("new.json"))));
    }

    void aLateFirstPlateFrameNeverLetsATraceThroughTheTissue()
    {
        // Issue 27: with 50 ms of tracker latency the plate's first frame could come after the
        // tip's, and `trace` stopped waiting for it: 1 seed in 30 traced this path unchecked
        // (30 seeds were checked by hand; 12 here).
        QTemporaryDir dir;
        QFile in(QStringLiteral(COILPILOT_SOURCE_DIR "/resources/profiles/sim.json"));
        QVERIFY(in.open(QIODevice::ReadOnly));
        QJsonObject profile = QJsonDocument::fromJson(in.readAll()).object();
        QJsonObject sim = profile.value(QStringLiteral("sim")).toObject();
        QJsonObject tracker = sim.value(QStringLiteral("tracker")).toObject();
        tracker[QStringLiteral("latencyMs")] = 50;
        sim[QStringLiteral("tracker")] = tracker;
        profile[QStringLiteral("sim")] = sim;
        const QString path = dir.filePath(QStringLiteral("late.json"));
        QFile out(path);
        QVERIFY(out.open(QIODevice::WriteOnly));
        out.write(QJsonDocument(profile).toJson());
        out.close();
        for (int seed = 1; seed <= 12; ++seed) {
            const Run r = run({QStringLiteral("trace"), data(QStringLiteral("landmarks/through-tissue.csv")),
                               QStringLiteral("--profile"), path, QStringLiteral("--seed"), QString::number(seed)});
            QVERIFY2(r.exitCode == 2, qPrintable(QStringLiteral("seed %1: exit %2, %3").arg(seed).arg(r.exitCode).arg(r.err)));
            QVERIFY2(r.err.contains(QStringLiteral("swept volume")), qPrintable(r.err));
            QVERIFY2(!r.err.contains(QStringLiteral("no clearance check")), qPrintable(r.err));
        }
    }

    void traceRefusesAPathThroughTheTissue()
    {
        // The sample annulus raised 5 mm runs through the volume the plate's surface sweeps
        // (z 42–50 on the default bench): refused, naming where, with nothing recorded.
        QTemporaryDir dir;
        const QString session = dir.filePath(QStringLiteral("t.coilsession"));
        const QString report = dir.filePath(QStringLiteral("t.json"));
        const Run r = run({QStringLiteral("trace"), data(QStringLiteral("landmarks/through-tissue.csv")),
                           QStringLiteral("--session"), session, QStringLiteral("--report"), report});
        QCOMPARE(r.exitCode, 2);
        QVERIFY2(r.err.contains(QStringLiteral("through-tissue.csv: ")), qPrintable(r.err));
        QVERIFY2(r.err.contains(QStringLiteral("path points come closer than 2 mm to the plate's swept volume")), qPrintable(r.err));
        QVERIFY2(r.err.contains(QStringLiteral("the first is point ")), qPrintable(r.err));
        QVERIFY2(r.err.contains(QStringLiteral("the worst is point ")), qPrintable(r.err));
        QVERIFY2(r.err.contains(QStringLiteral("(nearest landmark ")), qPrintable(r.err));
        QVERIFY2(r.err.contains(QStringLiteral("--allow-contact")), qPrintable(r.err));
        QCOMPARE(r.err.count(QLatin1Char('\n')), 1);
        QVERIFY(!QFileInfo::exists(session));
        QVERIFY(!QFileInfo::exists(report));
    }

    void traceWithContactAllowedCountsTheContact()
    {
        QTemporaryDir dir;
        const QString report = dir.filePath(QStringLiteral("t.json"));
        const Run r = run({QStringLiteral("trace"), data(QStringLiteral("landmarks/through-tissue.csv")),
                           QStringLiteral("--allow-contact"), QStringLiteral("--report"), report});
        QVERIFY2(r.exitCode == 0 || r.exitCode == 1, qPrintable(r.err));
        QVERIFY2(r.err.contains(QStringLiteral("contact allowed by the operator")), qPrintable(r.err));
        QVERIFY2(r.out.contains(QStringLiteral("trace: the tip touched the plate on ")), qPrintable(r.out));
        QFile file(report);
        QVERIFY(file.open(QIODevice::ReadOnly));
        const QJsonObject o = QJsonDocument::fromJson(file.readAll()).object();
        const int contactGoals = o.value(QStringLiteral("contactGoals")).toInt();
        QVERIFY2(contactGoals > 20 && contactGoals < 500, qPrintable(QString::number(contactGoals)));
        QVERIFY(o.value(QStringLiteral("timeInContactS")).toDouble() > 0.5);
        QVERIFY(o.value(QStringLiteral("maxSensedContactForceN")).toDouble() > 0.0);
        QVERIFY(o.value(QStringLiteral("maxTrueContactForceN")).toDouble() > 0.0);
        QVERIFY(o.value(QStringLiteral("contactAllowed")).toBool());
        const QJsonArray flags = o.value(QStringLiteral("contactPerGoal")).toArray();
        QCOMPARE(flags.size(), 500);
        int flagged = 0;
        for (const auto &f : flags)
            flagged += f.toBool() ? 1 : 0;
        QCOMPARE(flagged, contactGoals);
        // Free space is the reached goals without contact.
        const QJsonArray errors = o.value(QStringLiteral("errorMmPerGoal")).toArray();
        int reachedInFreeSpace = 0;
        for (int i = 0; i < 500; ++i)
            reachedInFreeSpace += !errors[i].isNull() && !flags[i].toBool() ? 1 : 0;
        QCOMPARE(o.value(QStringLiteral("freeSpaceGoals")).toInt(), reachedInFreeSpace);
        QVERIFY(o.value(QStringLiteral("freeSpaceMaxErrorMm")).toDouble() <= o.value(QStringLiteral("maxErrorMm")).toDouble());
    }

    void traceAtAStandOffKeepsClearOfTheTissue()
    {
        QTemporaryDir dir;
        const QString report = dir.filePath(QStringLiteral("t.json"));
        const Run r = run({QStringLiteral("trace"), data(QStringLiteral("landmarks/through-tissue.csv")),
                           QStringLiteral("--standoff-mm"), QStringLiteral("3"), QStringLiteral("--report"), report});
        QVERIFY2(r.exitCode == 0, qPrintable(r.err));
        QVERIFY2(r.err.contains(QStringLiteral("along the plate's normal to stand 3 mm clear")), qPrintable(r.err));
        QFile file(report);
        QVERIFY(file.open(QIODevice::ReadOnly));
        const QJsonObject o = QJsonDocument::fromJson(file.readAll()).object();
        QVERIFY(o.value(QStringLiteral("pathShiftMm")).toDouble() > 3.0);
        QCOMPARE(o.value(QStringLiteral("contactGoals")).toInt(), 0);
        QCOMPARE(o.value(QStringLiteral("goalsReached")).toInt(), 500);
        QVERIFY(o.value(QStringLiteral("medianErrorMm")).toDouble() <= 0.25);
        QVERIFY(o.value(QStringLiteral("maxErrorMm")).toDouble() <= 1.0);
    }

    void traceRefusesABadStandOff_data()
    {
        QTest::addColumn<QString>("value");
        QTest::addColumn<QString>("says");
        for (const char *v : {"-1", "nan", "1e308", "inf", "3mm", ""})
            QTest::newRow(v) << QString::fromLatin1(v) << QStringLiteral("is not a distance from 0 to 50 mm");
        QTest::newRow("beyond the reach") << QStringLiteral("40") << QStringLiteral("beyond the robot's reach");
    }
    void traceRefusesABadStandOff()
    {
        QFETCH(QString, value);
        QFETCH(QString, says);
        const Run r = run({QStringLiteral("trace"), sample(), QStringLiteral("--standoff-mm"), value});
        QCOMPARE(r.exitCode, 2);
        QVERIFY2(r.err.contains(says), qPrintable(r.err));
        QVERIFY2(r.err.startsWith(QStringLiteral("coilpilot trace: ")), qPrintable(r.err));
    }

    void fitTakesEverySlicerFormat_data()
    {
        QTest::addColumn<QString>("file");
        QTest::addColumn<QString>("says");
        QTest::newRow("mrk.json LPS") << QStringLiteral("annulus-slicer5.mrk.json") << QStringLiteral("3D Slicer markups (.mrk.json), LPS)");
        QTest::newRow("mrk.json RAS") << QStringLiteral("annulus-slicer411-ras.mrk.json") << QStringLiteral("3D Slicer markups (.mrk.json), RAS)");
        QTest::newRow("fcsv 4") << QStringLiteral("annulus-v4.fcsv") << QStringLiteral("3D Slicer fiducials (.fcsv), RAS)");
        QTest::newRow("fcsv 5.2") << QStringLiteral("annulus-v52.fcsv") << QStringLiteral("3D Slicer fiducials (.fcsv), RAS)");
        QTest::newRow("vtk") << QStringLiteral("annulus-space-ras.vtk") << QStringLiteral("VTK legacy poly data (.vtk), RAS)");
    }
    void fitTakesEverySlicerFormat()
    {
        // Every layout encodes the sample annulus: the same path, whatever the convention.
        QFETCH(QString, file);
        QFETCH(QString, says);
        const Run r = run({QStringLiteral("fit"), data(QStringLiteral("anatomy/") + file)});
        QCOMPARE(r.exitCode, 0);
        QVERIFY2(r.out.startsWith(QStringLiteral("fit: 15 landmarks -> 500 points, curve length 75.629 mm")), qPrintable(r.out));
        QVERIFY2(r.out.contains(says), qPrintable(r.out));
    }

    void fitWarnsOfSkippedPoints()
    {
        const Run r = run({QStringLiteral("fit"), data(QStringLiteral("anatomy/annulus-skipped.mrk.json"))});
        QCOMPARE(r.exitCode, 0);
        QCOMPARE(r.err.count(QStringLiteral("warning: ")), 3);
        QVERIFY2(r.err.contains(QStringLiteral("\"skipped-missing\": its position is missing")), qPrintable(r.err));
    }

    void traceUsesTheProfilesRegistration()
    {
        // GIVEN landmarks in CT coordinates (RAS) and a profile whose ctToBase places them
        const QString ct = data(QStringLiteral("anatomy/annulus-ct-ras.mrk.json"));
        const Run registered = run({QStringLiteral("trace"), ct, QStringLiteral("--profile"),
                                    data(QStringLiteral("profiles/registered.json"))});
        // THEN the trace runs on the annulus as the robot sees it
        QCOMPARE(registered.exitCode, 0);
        QVERIFY2(registered.out.contains(QStringLiteral("500 goals, 500 reached")), qPrintable(registered.out));
        // and without the registration the same file is refused: it is far outside the workspace.
        const Run unregistered = run({QStringLiteral("trace"), ct});
        QCOMPARE(unregistered.exitCode, 2);
        QVERIFY2(unregistered.err.contains(QStringLiteral("outside the robot's workspace")), qPrintable(unregistered.err));
    }

    void consoleRefusesBadLandmarksBeforeItOpens_data()
    {
        QTest::addColumn<QString>("file");
        QTest::addColumn<QString>("message");
        QTest::newRow("bad file") << data(QStringLiteral("anatomy/bad-nan.mrk.json"))
                                  << QStringLiteral("bad-nan.mrk.json: not valid JSON: line 6");
        QTest::newRow("unregistered") << data(QStringLiteral("anatomy/annulus-ct-ras.mrk.json"))
                                      << QStringLiteral("path points are outside the robot's workspace");
    }
    void consoleRefusesBadLandmarksBeforeItOpens()
    {
        QFETCH(QString, file);
        QFETCH(QString, message);
        QProcess process;
        QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
        env.insert(QStringLiteral("QT_QPA_PLATFORM"), QStringLiteral("offscreen"));
        env.remove(QStringLiteral("DISPLAY"));
        process.setProcessEnvironment(env);
        process.start(QStringLiteral(COILPILOT_EXECUTABLE), {QStringLiteral("--landmarks"), file});
        QVERIFY(process.waitForFinished(180000));
        QCOMPARE(process.exitCode(), 2);
        const QString err = QString::fromUtf8(process.readAllStandardError());
        QVERIFY2(err.contains(message), qPrintable(err));
    }

    void theConsoleKilledPolitelyVentsAndClosesItsSession_data()
    {
        QTest::addColumn<int>("signal");
        QTest::newRow("SIGTERM") << int(SIGTERM);
        QTest::newRow("SIGHUP") << int(SIGHUP);
    }
    void theConsoleKilledPolitelyVentsAndClosesItsSession()
    {
        // Issue 28: SIGTERM killed the console with no venting and its session left open
        // (the -wal beside it).
        QFETCH(int, signal);
        QTemporaryDir dir;
        const QString session = dir.filePath(QStringLiteral("console.coilsession"));
        QProcess process;
        QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
        env.insert(QStringLiteral("QT_QPA_PLATFORM"), QStringLiteral("offscreen"));
        env.remove(QStringLiteral("DISPLAY"));
        process.setProcessEnvironment(env);
        process.start(QStringLiteral(COILPILOT_EXECUTABLE), {QStringLiteral("--session"), session});
        QVERIFY(process.waitForStarted());
        QTest::qWait(4000); // the bench connected and streaming
        QCOMPARE(process.state(), QProcess::Running);
        ::kill(pid_t(process.processId()), signal);
        QVERIFY2(process.waitForFinished(30000), "the console did not stop after the signal");
        QCOMPARE(process.exitStatus(), QProcess::NormalExit);
        QCOMPARE(process.exitCode(), 0);
        QVERIFY2(!QFileInfo::exists(session + QStringLiteral("-wal")), "the session was left open");
        auto reader = coil::devices::SessionReader::open(session);
        QVERIFY2(reader, reader ? "" : reader.error().c_str());
        bool quit = false;
        coil::Timestamp quitAt{};
        for (const auto &e : reader.value()->events())
            if (e.cause == "quit" || e.cause == "signal") {
                quit = true;
                quitAt = e.time;
            }
        QVERIFY(quit);
        // Recorded up to the stop (at rest the chambers are already vented: the stop is at once).
        QVERIFY2(reader.value()->lastTime() >= quitAt, "the session ends before the stop");
    }

    void implantRunsThePapersProtocol()
    {
        QTemporaryDir dir;
        const QString report = dir.filePath(QStringLiteral("implant.json"));
        const Run r = run({QStringLiteral("implant"), QStringLiteral("--seed"), QStringLiteral("2"),
                           QStringLiteral("--report"), report});
        QCOMPARE(r.exitCode, 0);
        QVERIFY2(r.out.startsWith(QStringLiteral("implant: 9 of 9 anchors implanted (ef30)")), qPrintable(r.out));
        QFile file(report);
        QVERIFY(file.open(QIODevice::ReadOnly));
        const QJsonObject o = QJsonDocument::fromJson(file.readAll()).object();
        QCOMPARE(o.value(QStringLiteral("anchorsImplanted")).toInt(), 9);
        QVERIFY(o.value(QStringLiteral("succeeded")).toBool());
        QVERIFY(o.value(QStringLiteral("meanErrorMm")).toDouble() <= 1.0);
        QVERIFY(o.value(QStringLiteral("maxContactForceN")).toDouble() <= 5.5);
        const QJsonArray anchors = o.value(QStringLiteral("perAnchor")).toArray();
        QCOMPARE(anchors.size(), 9);
        for (const QJsonValue &a : anchors) {
            const QJsonObject x = a.toObject();
            for (const char *field : {"errorMm", "contactForceMeanN", "contactForceMaxN", "torquePeakNmm", "releaseTimeS"})
                QVERIFY2(x.value(QLatin1String(field)).isDouble(), field);
            QVERIFY(x.value(QStringLiteral("implanted")).toBool());
        }
        QVERIFY(o.value(QStringLiteral("transitions")).toArray().size() >= 2 + 9 * 5);
    }

    void measureFindsWhatTheImplantRunDid()
    {
        // GIVEN a run of three anchors and the bench camera's photo of the plate after it
        QTemporaryDir dir;
        const QString report = dir.filePath(QStringLiteral("implant.json"));
        const QString photo = dir.filePath(QStringLiteral("plate.png"));
        const Run implant = run({QStringLiteral("implant"), QStringLiteral("--anchors"), QStringLiteral("3"),
                                 QStringLiteral("--seed"), QStringLiteral("7"), QStringLiteral("--report"), report,
                                 QStringLiteral("--photo"), photo});
        QCOMPARE(implant.exitCode, 0);
        // WHEN the photo is measured with the plan's targets
        const QString measured = dir.filePath(QStringLiteral("measure.json"));
        const QString overlay = dir.filePath(QStringLiteral("overlay.png"));
        const Run m = run({QStringLiteral("measure"), photo, QStringLiteral("--targets"),
                           dir.filePath(QStringLiteral("plate.targets.json")), QStringLiteral("--report"), measured,
                           QStringLiteral("--overlay"), overlay});
        QCOMPARE(m.exitCode, 0);
        QVERIFY2(m.out.startsWith(QStringLiteral("measure: 3 anchors, 3 targets (from the plan)")), qPrintable(m.out));
        QVERIFY(QFileInfo(overlay).size() > 10000);
        // THEN every error the photo gives is the run's true error, to 0.1 mm
        QFile a(report), b(measured);
        QVERIFY(a.open(QIODevice::ReadOnly) && b.open(QIODevice::ReadOnly));
        std::vector<double> truth, seen;
        for (const QJsonValue &x : QJsonDocument::fromJson(a.readAll()).object().value(QStringLiteral("perAnchor")).toArray())
            truth.push_back(x.toObject().value(QStringLiteral("errorMm")).toDouble());
        for (const QJsonValue &x : QJsonDocument::fromJson(b.readAll()).object().value(QStringLiteral("errors")).toArray())
            seen.push_back(x.toObject().value(QStringLiteral("errorMm")).toDouble());
        QCOMPARE(seen.size(), truth.size());
        std::sort(truth.begin(), truth.end());
        std::sort(seen.begin(), seen.end());
        for (std::size_t i = 0; i < truth.size(); ++i)
            QVERIFY2(std::abs(seen[i] - truth[i]) < 0.1, qPrintable(QStringLiteral("%1 vs %2").arg(seen[i]).arg(truth[i])));
    }

    void aPlannedAnchorMissingFromThePhotoIsSaid()
    {
        // Issue 28: "2 anchors, 3 targets, mean 0.119 mm" and no word of the missing anchor.
        QTemporaryDir dir;
        const QString photo = dir.filePath(QStringLiteral("plate.png"));
        QCOMPARE(run({QStringLiteral("implant"), QStringLiteral("--anchors"), QStringLiteral("2"), QStringLiteral("--seed"),
                      QStringLiteral("7"), QStringLiteral("--photo"), photo}).exitCode, 0);
        QFile planFile(dir.filePath(QStringLiteral("plate.targets.json")));
        QVERIFY(planFile.open(QIODevice::ReadOnly));
        QCOMPARE(QJsonDocument::fromJson(planFile.readAll()).object().value(QStringLiteral("anchorsPerTarget")).toInt(), 1);
        const QString measured = dir.filePath(QStringLiteral("measure.json"));
        const Run m = run({QStringLiteral("measure"), photo, QStringLiteral("--targets"),
                           dir.filePath(QStringLiteral("plate.targets.json")), QStringLiteral("--report"), measured});
        QCOMPARE(m.exitCode, 0);
        QVERIFY2(m.out.startsWith(QStringLiteral("measure: 2 anchors, 3 targets (from the plan)")), qPrintable(m.out));
        QVERIFY2(m.out.contains(QStringLiteral("; 1 planned targets without an anchor")), qPrintable(m.out));
        QVERIFY2(m.err.contains(QStringLiteral("warning: the photo shows 2 anchor heads, the plan 3 (3 targets x 1)")),
                 qPrintable(m.err));
        QVERIFY2(m.err.contains(QStringLiteral("warning: no anchor at planned target 3 (of 3)")), qPrintable(m.err));
    }

    void measureRefusesWhatIsNotAPlatePhoto()
    {
        QTemporaryDir dir;
        const QString text = dir.filePath(QStringLiteral("notes.png"));
        QFile f(text);
        QVERIFY(f.open(QIODevice::WriteOnly));
        f.write("these are notes, not a photo\n");
        f.close();
        const QString blank = dir.filePath(QStringLiteral("blank.png"));
        QImage image(640, 480, QImage::Format_RGB888);
        image.fill(QColor(128, 128, 128));
        QVERIFY(image.save(blank));
        const QString badTargets = dir.filePath(QStringLiteral("targets.json"));
        QFile t(badTargets);
        QVERIFY(t.open(QIODevice::WriteOnly));
        t.write(R"({"schema": "coilpilot.targets/1", "targetsMm": [[1, "two"]]})");
        t.close();
        struct Case {
            QStringList arguments;
            QString message;
        };
        for (const Case &c : {Case{{QStringLiteral("measure"), text}, QStringLiteral("notes.png: ")},
                              Case{{QStringLiteral("measure"), dir.filePath(QStringLiteral("none.png"))},
                                   QStringLiteral("none.png: ")},
                              Case{{QStringLiteral("measure"), blank}, QStringLiteral("marker")},
                              Case{{QStringLiteral("measure"), blank, QStringLiteral("--targets"), badTargets},
                                   QStringLiteral("targets.json: targetsMm[0][1]")},
                              Case{{QStringLiteral("measure"), blank, QStringLiteral("--marker-mm"), QStringLiteral("0")},
                                   QStringLiteral("--marker-mm '0'")}}) {
            const Run r = run(c.arguments);
            QCOMPARE(r.exitCode, 2);
            QVERIFY2(r.err.contains(c.message), qPrintable(r.err));
            QVERIFY2(r.out.isEmpty(), qPrintable(r.out));
            QCOMPARE(r.err.count(QLatin1Char('\n')), 1);
        }
    }

    // GIVEN the pale-plate photo (tests/data/reports), measured with its marker's size and
    //       with a wrong one (12 mm, 20 mm: at 20 mm no head is of the size)
    // WHEN `measure --debug DIR` runs
    // THEN both write the top view, the candidate map and candidates.json (every candidate
    //      with its position, size, contrast and reason); the failure exits 2 with one line
    //      that says what it found; a DIR that is a file, a FIFO, a device or in no folder
    //      is refused (exit 2, naming it) before anything is written.
    void measureDebugWritesWhatWasFound()
    {
        QTemporaryDir dir;
        const QString photo = QStringLiteral(COILPILOT_SOURCE_DIR "/tests/data/reports/pale-plate.jpg");
        const QString report = dir.filePath(QStringLiteral("r.json"));
        const QString good = dir.filePath(QStringLiteral("good"));
        Run r = run({QStringLiteral("measure"), photo, QStringLiteral("--marker-mm"), QStringLiteral("12"),
                     QStringLiteral("--report"), report, QStringLiteral("--debug"), good});
        QVERIFY2(r.exitCode == 0, qPrintable(r.err));
        auto readJson = [](const QString &path) {
            QFile f(path);
            return f.open(QIODevice::ReadOnly) ? QJsonDocument::fromJson(f.readAll()).object() : QJsonObject();
        };
        for (const char *name : {"topview.png", "candidates.png"}) {
            QImage image(good + QLatin1Char('/') + QLatin1String(name));
            QVERIFY2(!image.isNull() && image.width() > 100, name);
        }
        QJsonObject candidates = readJson(good + QStringLiteral("/candidates.json"));
        QCOMPARE(candidates.value(QStringLiteral("heads")).toObject().value(QStringLiteral("found")).toInt(), 9);
        QVERIFY(candidates.value(QStringLiteral("markerSidePx")).toDouble() > 100);
        QVERIFY(candidates.value(QStringLiteral("candidates")).toArray().size() >= 18);
        QCOMPARE(readJson(report).value(QStringLiteral("diagnostics")).toObject().value(QStringLiteral("heads")).toObject()
                     .value(QStringLiteral("found")).toInt(), 9);

        const QString bad = dir.filePath(QStringLiteral("bad"));
        r = run({QStringLiteral("measure"), photo, QStringLiteral("--marker-mm"), QStringLiteral("20"),
                 QStringLiteral("--debug"), bad});
        QCOMPARE(r.exitCode, 2);
        QVERIFY2(r.out.isEmpty(), qPrintable(r.out));
        QCOMPARE(r.err.count(QLatin1Char('\n')), 1);
        for (const char *part : {"no anchor heads found", "; found: marker ", " px, edge fit ", "heads: ", " 0 kept",
                                 "grey levels above the plate"})
            QVERIFY2(r.err.contains(QLatin1String(part)), qPrintable(r.err));
        candidates = readJson(bad + QStringLiteral("/candidates.json"));
        const QJsonArray list = candidates.value(QStringLiteral("candidates")).toArray();
        QVERIFY(!list.isEmpty());
        for (const auto &c : list) {
            const QJsonObject o = c.toObject();
            QVERIFY(!o.value(QStringLiteral("accepted")).toBool());
            QVERIFY(!o.value(QStringLiteral("reason")).toString().isEmpty());
            QCOMPARE(o.value(QStringLiteral("centrePx")).toArray().size(), 2);
            QCOMPARE(o.value(QStringLiteral("centreMm")).toArray().size(), 2);
            QVERIFY(o.contains(QStringLiteral("areaMm2")) && o.contains(QStringLiteral("contrastLevels")));
        }
        QVERIFY(QFileInfo::exists(bad + QStringLiteral("/topview.png")));
        QVERIFY(QFileInfo::exists(bad + QStringLiteral("/candidates.png")));

        const QString file = dir.filePath(QStringLiteral("a-file"));
        QFile f(file);
        QVERIFY(f.open(QIODevice::WriteOnly));
        f.close();
        const QString fifo = dir.filePath(QStringLiteral("fifo"));
        QCOMPARE(::mkfifo(QFile::encodeName(fifo).constData(), 0644), 0);
        const QString nowhere = dir.filePath(QStringLiteral("no/such/folder"));
        const QString refusedReport = dir.filePath(QStringLiteral("refused.json"));
        for (const QString &debug : {file, fifo, QStringLiteral("/dev/null"), nowhere}) {
            r = coil::clitest::runCoilpilot({QStringLiteral("measure"), photo, QStringLiteral("--marker-mm"),
                                             QStringLiteral("12"), QStringLiteral("--report"), refusedReport,
                                             QStringLiteral("--debug"), debug}, 30000);
            QCOMPARE(r.exitCode, 2);
            QVERIFY2(r.err.startsWith(QStringLiteral("coilpilot measure: ") + debug + QStringLiteral(": cannot write: ")),
                     qPrintable(r.err));
            QCOMPARE(r.err.count(QLatin1Char('\n')), 1);
            QVERIFY(!QFileInfo::exists(refusedReport));
        }
        QCOMPARE(QFileInfo(file).size(), 0);
        QVERIFY(!QFileInfo::exists(dir.filePath(QStringLiteral("no"))));
    }

    // GIVEN the pale-plate photo's nine targets (its truth) as a plan of 2 anchors per target
    // WHEN it is measured with --targets
    // THEN it measures (exit 0) and warns that the photo shows 9 heads and the plan 18
    //      (9 targets x 2); the report records plannedAnchors 18 and the warning.
    void measureWarnsOfAHeadCountOtherThanThePlans()
    {
        QTemporaryDir dir;
        QFile truthFile(QStringLiteral(COILPILOT_SOURCE_DIR "/tests/data/reports/pale-plate-truth.json"));
        QVERIFY(truthFile.open(QIODevice::ReadOnly));
        QJsonArray targets;
        for (const auto &a : QJsonDocument::fromJson(truthFile.readAll()).object().value(QStringLiteral("anchors")).toArray())
            targets.append(a.toObject().value(QStringLiteral("targetMm")));
        QCOMPARE(targets.size(), 9);
        const QString plan = dir.filePath(QStringLiteral("plan.json"));
        QFile f(plan);
        QVERIFY(f.open(QIODevice::WriteOnly));
        f.write(QJsonDocument(QJsonObject{{QStringLiteral("schema"), QStringLiteral("coilpilot.targets/1")},
                                          {QStringLiteral("targetsMm"), targets},
                                          {QStringLiteral("anchorsPerTarget"), 2}})
                    .toJson());
        f.close();
        const QString report = dir.filePath(QStringLiteral("r.json"));
        const Run r = run({QStringLiteral("measure"), QStringLiteral(COILPILOT_SOURCE_DIR "/tests/data/reports/pale-plate.jpg"),
                           QStringLiteral("--marker-mm"), QStringLiteral("12"), QStringLiteral("--targets"), plan,
                           QStringLiteral("--report"), report});
        QVERIFY2(r.exitCode == 0, qPrintable(r.err));
        QVERIFY2(r.out.startsWith(QStringLiteral("measure: 9 anchors, 9 targets (from the plan)")), qPrintable(r.out));
        const QString warning = QStringLiteral("the photo shows 9 anchor heads, the plan 18 (9 targets x 2)");
        QVERIFY2(r.err.contains(QStringLiteral("coilpilot measure: warning: ") + warning), qPrintable(r.err));
        QFile written(report);
        QVERIFY(written.open(QIODevice::ReadOnly));
        const QJsonObject o = QJsonDocument::fromJson(written.readAll()).object();
        QCOMPARE(o.value(QStringLiteral("plannedAnchors")).toInt(), 18);
        QCOMPARE(o.value(QStringLiteral("warnings")).toArray().first().toString(), warning);
    }

    void traceIsDeterministicForASeed()
    {
        QTemporaryDir dir;
        QByteArray first;
        for (int i = 0; i < 2; ++i) {
            const QString report = dir.filePath(QStringLiteral("t%1.json").arg(i));
            QCOMPARE(run({QStringLiteral("trace"), sample(), QStringLiteral("--seed"), QStringLiteral("5"),
                          QStringLiteral("--report"), report}).exitCode, 0);
            QFile file(report);
            QVERIFY(file.open(QIODevice::ReadOnly));
            QJsonObject o = QJsonDocument::fromJson(file.readAll()).object();
            o.remove(QStringLiteral("wallDurationS"));
            const QByteArray json = QJsonDocument(o).toJson();
            if (i == 0)
                first = json;
            else
                QCOMPARE(json, first);
        }
    }

    void aFullDiskIsAnErrorAndLeavesNothing()
    {
        coil::testsupport::SmallDisk disk("12k");
        if (!disk.mounted())
            QSKIP(qPrintable(QStringLiteral("SKIPPED, full disks are not tested: ") + QString::fromStdString(disk.why())));
        const QString root = QString::fromStdString(disk.path());
        // --out: a 500-point path does not fit in 12 KiB
        const QString csv = root + QStringLiteral("/path.csv");
        Run r = run({QStringLiteral("fit"), sample(), QStringLiteral("--out"), csv});
        QCOMPARE(r.exitCode, 2);
        QVERIFY2(r.err.contains(csv + QStringLiteral(": cannot write: no space left on device")), qPrintable(r.err));
        QCOMPARE(entries(root), QStringList{});
        // --report on a disk already full: an error, and no empty report
        fillDisk(disk / "filler");
        const QString report = root + QStringLiteral("/probe.json");
        r = run({QStringLiteral("probe"), QStringLiteral(COILPILOT_SOURCE_DIR "/resources/profiles/sim.json"),
                 QStringLiteral("--seconds"), QStringLiteral("0.5"), QStringLiteral("--report"), report});
        QCOMPARE(r.exitCode, 2);
        QVERIFY2(r.err.contains(report + QStringLiteral(": cannot write: no space left on device")), qPrintable(r.err));
        QCOMPARE(entries(root), QStringList{QStringLiteral("filler")});
        // --session: refused, and no empty session file left
        const QString session = root + QStringLiteral("/run.coilsession");
        r = run({QStringLiteral("trace"), sample(), QStringLiteral("--session"), session});
        QCOMPARE(r.exitCode, 2);
        QVERIFY2(r.err.contains(session), qPrintable(r.err));
        QCOMPARE(entries(root), QStringList{QStringLiteral("filler")});
    }

    void outputsNeverReplaceADeviceNodeOrAFolder()
    {
        // Private device nodes (root can make them): the old code renamed a temporary file
        // over /dev/full itself.
        QTemporaryDir dir;
        const QString full = dir.filePath(QStringLiteral("full"));
        const QString null = dir.filePath(QStringLiteral("null"));
        if (::mknod(QFile::encodeName(full).constData(), S_IFCHR | 0666, makedev(1, 7)) != 0
            || ::mknod(QFile::encodeName(null).constData(), S_IFCHR | 0666, makedev(1, 3)) != 0)
            QSKIP("SKIPPED, device nodes are not tested: mknod needs root");
        Run r = run({QStringLiteral("fit"), sample(), QStringLiteral("--out"), full});
        QCOMPARE(r.exitCode, 2);
        QVERIFY2(r.err.contains(full + QStringLiteral(": cannot write: no space left on device")), qPrintable(r.err));
        QVERIFY(isCharDevice(full));
        r = run({QStringLiteral("fit"), sample(), QStringLiteral("--out"), null});
        QCOMPARE(r.exitCode, 0); // written in place: what a user means by /dev/null
        QVERIFY(isCharDevice(null));
        // /dev/stdout into a pipe (as `| head` has it): a link to "pipe:[N]", written in place
        r = run({QStringLiteral("fit"), sample(), QStringLiteral("--out"), QStringLiteral("/dev/stdout")});
        QVERIFY2(r.exitCode == 0, qPrintable(r.err));
        QCOMPARE(r.out.count(QLatin1Char('\n')), 502); // the header, 500 rows, then the summary
        r = run({QStringLiteral("fit"), sample(), QStringLiteral("--out"), dir.path()});
        QCOMPARE(r.exitCode, 2);
        QVERIFY2(r.err.contains(dir.path() + QStringLiteral(": cannot write: is a directory")), qPrintable(r.err));
        const QString fifo = dir.filePath(QStringLiteral("fifo"));
        QCOMPARE(::mkfifo(QFile::encodeName(fifo).constData(), 0600), 0);
        r = coil::clitest::runCoilpilot({QStringLiteral("fit"), sample(), QStringLiteral("--out"), fifo}, 20000);
        QCOMPARE(r.exitCode, 2); // at once: a FIFO nobody reads is not waited on
        QVERIFY2(r.err.contains(fifo + QStringLiteral(": cannot write: is a FIFO with no reader")), qPrintable(r.err));
        QCOMPARE(entries(dir.path()), (QStringList{QStringLiteral("fifo"), QStringLiteral("full"), QStringLiteral("null")}));
    }

    void aFailedOutputLeavesNoneOfTheOthers()
    {
        QVERIFY(implantOutputs());
        QTemporaryDir dir;
        const QString none = dir.filePath(QStringLiteral("none"));
        const QString file = dir.filePath(QStringLiteral("notes.txt"));
        QFile notes(file);
        QVERIFY(notes.open(QIODevice::WriteOnly));
        notes.close();
        struct Case {
            QStringList arguments;
            QString message;
        };
        for (const Case &c : {
                 Case{{QStringLiteral("implant"), QStringLiteral("--anchors"), QStringLiteral("1"), QStringLiteral("--report"),
                       dir.filePath(QStringLiteral("implant.json")), QStringLiteral("--session"), dir.filePath(QStringLiteral("i.coilsession")),
                       QStringLiteral("--photo"), none + QStringLiteral("/p.png")},
                      none + QStringLiteral("/p.png: cannot write: the folder ") + none + QStringLiteral(" does not exist")},
                 Case{{QStringLiteral("replay"), m_session, QStringLiteral("--report"), dir.filePath(QStringLiteral("replay.json")),
                       QStringLiteral("--csv"), file},
                      file + QStringLiteral(": cannot write: is a file, not a folder")},
                 Case{{QStringLiteral("replay"), m_session, QStringLiteral("--csv"), dir.filePath(QStringLiteral("csv")),
                       QStringLiteral("--sequence"), none + QStringLiteral("/s.seq.mha")},
                      none + QStringLiteral("/s.seq.mha: cannot write: the folder")},
                 Case{{QStringLiteral("measure"), m_photo, QStringLiteral("--overlay"), dir.filePath(QStringLiteral("overlay.png")),
                       QStringLiteral("--report"), none + QStringLiteral("/m.json")},
                      none + QStringLiteral("/m.json: cannot write: the folder")},
                 Case{{QStringLiteral("trace"), sample(), QStringLiteral("--session"), dir.filePath(QStringLiteral("t.coilsession")),
                       QStringLiteral("--report"), none + QStringLiteral("/t.json")},
                      none + QStringLiteral("/t.json: cannot write: the folder")},
             }) {
            const Run r = run(c.arguments);
            QCOMPARE(entries(dir.path()), QStringList{QStringLiteral("notes.txt")}); // nothing left behind
            QCOMPARE(r.exitCode, 2);
            QVERIFY2(r.err.contains(c.message), qPrintable(r.err));
            QCOMPARE(r.err.count(QLatin1Char('\n')), 1);
        }
        // One that can write everything writes everything.
        const QString csv = dir.filePath(QStringLiteral("csv"));
        const Run r = run({QStringLiteral("replay"), m_session, QStringLiteral("--report"), dir.filePath(QStringLiteral("replay.json")),
                           QStringLiteral("--csv"), csv, QStringLiteral("--sequence"), dir.filePath(QStringLiteral("s.seq.mha"))});
        QVERIFY2(r.exitCode == 0, qPrintable(r.err));
        QCOMPARE(entries(dir.path()), (QStringList{QStringLiteral("csv"), QStringLiteral("notes.txt"), QStringLiteral("replay.json"),
                                                   QStringLiteral("s.seq.mha")}));
        QVERIFY(entries(csv).contains(QStringLiteral("samples.csv")));
        QVERIFY(QFileInfo(csv + QStringLiteral("/samples.csv")).size() > 1000);
    }

    void readersSayWhatAPathIsInsteadOfNoSuchFile()
    {
        QTemporaryDir dir;
        const QString fifo = dir.filePath(QStringLiteral("fifo"));
        QCOMPARE(::mkfifo(QFile::encodeName(fifo).constData(), 0600), 0);
        const QString fifoCsv = dir.filePath(QStringLiteral("landmarks.csv"));
        QCOMPARE(::mkfifo(QFile::encodeName(fifoCsv).constData(), 0600), 0);
        const QString loop = dir.filePath(QStringLiteral("loop.json"));
        QVERIFY(QFile::link(loop, loop));
        struct Case {
            QStringList arguments;
            QString message;
        };
        for (const Case &c : {Case{{QStringLiteral("replay"), dir.path()}, dir.path() + QStringLiteral(": is a directory")},
                              Case{{QStringLiteral("replay"), fifo}, fifo + QStringLiteral(": is a FIFO, not a file")},
                              Case{{QStringLiteral("probe"), QStringLiteral("/dev/zero")}, QStringLiteral("/dev/zero: is a device, not a file")},
                              Case{{QStringLiteral("probe"), fifo}, fifo + QStringLiteral(": is a FIFO, not a file")},
                              Case{{QStringLiteral("trace"), sample(), QStringLiteral("--profile"), loop}, loop + QStringLiteral(": symlink loop")},
                              Case{{QStringLiteral("fit"), fifoCsv}, fifoCsv + QStringLiteral(": is a FIFO, not a file")},
                              Case{{QStringLiteral("measure"), fifo}, fifo + QStringLiteral(": is a FIFO, not a file")},
                              Case{{QStringLiteral("measure"), dir.path()}, dir.path() + QStringLiteral(": is a directory")}}) {
            const Run r = coil::clitest::runCoilpilot(c.arguments, 30000); // a FIFO read would hang
            QCOMPARE(r.exitCode, 2);
            QVERIFY2(r.err.contains(c.message), qPrintable(c.arguments.join(QLatin1Char(' ')) + QStringLiteral(": ") + r.err));
            QCOMPARE(r.err.count(QLatin1Char('\n')), 1);
        }
    }

    void replayReadsASessionOnAReadOnlyDisk()
    {
        QVERIFY(implantOutputs());
        coil::testsupport::SmallDisk disk("256m"); // room for the session; only what is used takes memory
        if (!disk.mounted())
            QSKIP(qPrintable(QStringLiteral("SKIPPED, read-only disks are not tested: ") + QString::fromStdString(disk.why())));
        const QString session = QString::fromStdString(disk / "run.coilsession");
        QVERIFY(QFile::copy(m_session, session));
        QVERIFY(disk.remountReadOnly()); // read-only for root too, unlike chmod
        const Run r = run({QStringLiteral("replay"), session});
        QVERIFY2(r.exitCode == 0, qPrintable(r.err));
        QVERIFY2(r.out.startsWith(QStringLiteral("replay: implant session")), qPrintable(r.out));
        QCOMPARE(entries(QString::fromStdString(disk.path())), QStringList{QStringLiteral("run.coilsession")});
    }

    void badInput_data()
    {
        QTest::addColumn<QStringList>("arguments");
        QTest::addColumn<QString>("message");
        const QString fit = QStringLiteral("fit");
        QTest::newRow("bad number") << QStringList{fit, data(QStringLiteral("landmarks/bad-number.csv"))}
                                    << QStringLiteral("bad-number.csv: line 3: y is 'abc', not a number");
        QTest::newRow("nan") << QStringList{fit, data(QStringLiteral("landmarks/nan.csv"))}
                             << QStringLiteral("nan.csv: line 3: z is 'nan', not a finite number");
        QTest::newRow("two points") << QStringList{fit, data(QStringLiteral("landmarks/two-points.csv"))}
                                    << QStringLiteral("two-points.csv: has 2 points; at least 3 are needed");
        QTest::newRow("repeated") << QStringList{fit, data(QStringLiteral("landmarks/repeated.csv"))}
                                  << QStringLiteral("repeated.csv: landmarks 2 and 3 are at the same place");
        QTest::newRow("missing") << QStringList{fit, data(QStringLiteral("landmarks/none.csv"))}
                                 << QStringLiteral("none.csv: no such file");
        QTest::newRow("binary") << QStringList{fit, data(QStringLiteral("landmarks/not-text.csv"))}
                                << QStringLiteral("not-text.csv: is a binary file, not x,y,z text");
        QTest::newRow("points word") << QStringList{fit, sample(), QStringLiteral("--points"), QStringLiteral("many")}
                                     << QStringLiteral("--points 'many' is not a whole number");
        QTest::newRow("points two") << QStringList{fit, sample(), QStringLiteral("--points"), QStringLiteral("2")}
                                    << QStringLiteral("--points '2'");
        QTest::newRow("probe seconds nan")
            << QStringList{QStringLiteral("probe"), QStringLiteral(COILPILOT_SOURCE_DIR "/resources/profiles/sim.json"),
                           QStringLiteral("--seconds"), QStringLiteral("nan")}
            << QStringLiteral("--seconds 'nan' is not a number from 0.5 to 60");
        QTest::newRow("file like options")
            << QStringList{QStringLiteral("replay"), QStringLiteral("-x.coilsession")}
            << QStringLiteral("-x.coilsession is read as options; a file whose name starts with '-' is given as "
                              "./-x.coilsession");
        QTest::newRow("knots") << QStringList{fit, sample(), QStringLiteral("--knots"), QStringLiteral("bezier")}
                               << QStringLiteral("knot spacing 'bezier' is not one of");
        QTest::newRow("option") << QStringList{fit, sample(), QStringLiteral("--speed")}
                                << QStringLiteral("Unknown option 'speed'");
        QTest::newRow("no file") << QStringList{fit} << QStringLiteral("expected one LANDMARKS file");
        QTest::newRow("command") << QStringList{QStringLiteral("fly")}
                                 << QStringLiteral("'fly' is not a command");
        const QString trace = QStringLiteral("trace");
        QTest::newRow("trace unreachable") << QStringList{trace, data(QStringLiteral("landmarks/out-of-reach.csv"))}
                                           << QStringLiteral("out-of-reach.csv: landmarks outside the robot's workspace: 1 (10.0, 0.0, 70.0), 2 (9.1, 4.1, 70.0)");
        QTest::newRow("trace bad profile") << QStringList{trace, sample(), QStringLiteral("--profile"), data(QStringLiteral("profiles/bad-ceiling.json"))}
                                           << QStringLiteral("bad-ceiling.json: limits.maxPressureKPa must be a number from 1 to 100, got 250");
        QTest::newRow("trace real pump") << QStringList{trace, sample(), QStringLiteral("--profile"), data(QStringLiteral("profiles/serial-pump.json"))}
                                         << QStringLiteral("trace runs on the simulated bench, but devices.pressure is \"serial\"");
        QTest::newRow("trace no profile") << QStringList{trace, sample(), QStringLiteral("--profile"), data(QStringLiteral("profiles/none.json"))}
                                          << QStringLiteral("none.json: no such file");
        QTest::newRow("trace seed") << QStringList{trace, sample(), QStringLiteral("--seed"), QStringLiteral("-3")}
                                    << QStringLiteral("--seed '-3' is not a whole number");
        QTest::newRow("trace bad landmarks") << QStringList{trace, data(QStringLiteral("landmarks/bad-number.csv"))}
                                             << QStringLiteral("bad-number.csv: line 3: y is 'abc', not a number");
        const QString implant = QStringLiteral("implant");
        QTest::newRow("implant out of reach") << QStringList{implant, QStringLiteral("--circle-radius-mm"), QStringLiteral("25")}
                                              << QStringLiteral("targets beyond the robot's reach at the plate: 1 (25.0, 0.0) mm");
        QTest::newRow("implant medium") << QStringList{implant, QStringLiteral("--medium"), QStringLiteral("steel")}
                                        << QStringLiteral("--medium: ");
        QTest::newRow("implant anchors") << QStringList{implant, QStringLiteral("--anchors"), QStringLiteral("0")}
                                         << QStringLiteral("--anchors '0' is not a whole number from 1 to 64");
        QTest::newRow("mrk.json NaN") << QStringList{fit, data(QStringLiteral("anatomy/bad-nan.mrk.json"))}
                                      << QStringLiteral("bad-nan.mrk.json: not valid JSON: line 6, column 36: markups[0].controlPoints[3].position[0]: expected a value, found 'NaN'");
        QTest::newRow("fcsv letters") << QStringList{fit, data(QStringLiteral("anatomy/bad-letters.fcsv"))}
                                      << QStringLiteral("bad-letters.fcsv: line 5: y is 'twelve', not a number");
        QTest::newRow("unknown format") << QStringList{fit, data(QStringLiteral("anatomy/make_fixtures.py"))}
                                        << QStringLiteral("'.py' is not a landmark format");
        QTest::newRow("out dir") << QStringList{fit, sample(), QStringLiteral("--out"), QStringLiteral("/nonexistent/dir/p.csv")}
                                 << QStringLiteral("/nonexistent/dir/p.csv: cannot write");
    }
    void badInput()
    {
        QFETCH(QStringList, arguments);
        QFETCH(QString, message);
        const Run r = run(arguments);
        QCOMPARE(r.exitCode, 2);
        QVERIFY2(r.err.contains(message), qPrintable(r.err));
        QVERIFY2(r.out.isEmpty(), qPrintable(r.out));
        QCOMPARE(r.err.count(QLatin1Char('\n')), 1); // one line
    }
};

QTEST_GUILESS_MAIN(TestCli)
#include "tst_cli.moc"
