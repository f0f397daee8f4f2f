// SPDX-License-Identifier: BSD-3-Clause
// File → Sessions… (issue 30, item 6): the recorded sessions listed with their date, runs,
// length and size; the chosen ones deleted with their -wal and -shm after a confirmation,
// never the one being recorded, a damaged one listed and deletable; and the warning before a
// recording fills its disk.

#include "app/reports/sessionlist.h"
#include "app/runtime/sessionrecorder.h"
#include "devices/benchprofile.h"
#include "devices/session/sessionfile.h"
#include "ui/panels/sessionsdialog.h"

#include <QFile>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QtTest>

using namespace coil;

namespace {

/// A session of `seconds` of samples at 1 kHz in Auto, with `traces` trace commands.
QString writeSession(const QString &path, int seconds, int traces, std::int64_t startUtcMs)
{
    devices::SessionInfo info;
    info.command = "console";
    info.startUtcMs = startUtcMs;
    auto writer = devices::SessionWriter::create(path, info);
    if (!writer)
        qFatal("%s", writer.error().c_str());
    std::vector<devices::TickRecord> ticks;
    for (int n = 0; n < seconds * 1000; ++n) {
        devices::TickRecord r;
        r.sample.time = devices::Timestamp(std::int64_t(n) * 1'000'000);
        r.sample.mode = LoopMode::Auto;
        ticks.push_back(r);
    }
    std::vector<devices::SessionEvent> events;
    for (int k = 0; k < traces; ++k)
        events.push_back({devices::Timestamp(std::int64_t(k) * 1'000'000), "command", Severity::Info, "start-trace", "", ""});
    if (Status s = writer.value()->append(ticks, events); !s)
        qFatal("%s", s.error().c_str());
    return path;
}

} // namespace

class TestSessions : public QObject {
    Q_OBJECT
private slots:
    void theListSaysWhatEachSessionIs()
    {
        QTemporaryDir dir;
        writeSession(dir.filePath(QStringLiteral("a.coilsession")), 3, 2, 1'700'000'000'000);
        writeSession(dir.filePath(QStringLiteral("b.coilsession")), 1, 0, 1'700'000'100'000);
        QFile broken(dir.filePath(QStringLiteral("c.coilsession")));
        QVERIFY(broken.open(QIODevice::WriteOnly));
        broken.write("not a session at all");
        broken.close();
        QFile other(dir.filePath(QStringLiteral("notes.txt")));
        QVERIFY(other.open(QIODevice::WriteOnly));
        other.close();

        const auto entries = app::listSessions(dir.path(), dir.filePath(QStringLiteral("b.coilsession")));
        QCOMPARE(entries.size(), std::size_t(3));
        std::map<QString, ui::SessionListEntry> byName;
        for (const auto &e : entries)
            byName[QFileInfo(e.path).fileName()] = e;
        QCOMPARE(byName[QStringLiteral("a.coilsession")].runs, 2);
        QCOMPARE(byName[QStringLiteral("a.coilsession")].lengthS, 2.999);
        QVERIFY(byName[QStringLiteral("a.coilsession")].bytes > byName[QStringLiteral("b.coilsession")].bytes);
        QCOMPARE(byName[QStringLiteral("a.coilsession")].started.toMSecsSinceEpoch(), qint64(1'700'000'000'000));
        QVERIFY(byName[QStringLiteral("b.coilsession")].recording);
        QVERIFY(!byName[QStringLiteral("a.coilsession")].recording);
        QVERIFY2(byName[QStringLiteral("c.coilsession")].problem.contains(QStringLiteral("c.coilsession")),
                 qPrintable(byName[QStringLiteral("c.coilsession")].problem));
        // To look at it as a user would: SESSIONS_SCREENSHOT=FILE.png.
        if (const QString shot = qEnvironmentVariable("SESSIONS_SCREENSHOT"); !shot.isEmpty()) {
            ui::SessionsDialog dialog(dir.path(), entries);
            dialog.show();
            QTest::qWait(300);
            dialog.grab().save(shot);
        }
    }

    void theChosenGoWithTheirSidecarsAndTheRecordingStays()
    {
        QTemporaryDir dir;
        const QString a = writeSession(dir.filePath(QStringLiteral("a.coilsession")), 1, 1, 1'700'000'000'000);
        const QString b = writeSession(dir.filePath(QStringLiteral("b.coilsession")), 1, 1, 1'700'000'100'000);
        const QString c = writeSession(dir.filePath(QStringLiteral("c.coilsession")), 1, 1, 1'700'000'200'000);
        QFile wal(a + QStringLiteral("-wal")); // as a killed recorder leaves it
        QVERIFY(wal.open(QIODevice::WriteOnly));
        wal.close();
        ui::SessionsDialog dialog(dir.path(), app::listSessions(dir.path(), c));
        auto *table = dialog.findChild<QTableWidget *>(QStringLiteral("sessionsTable"));
        auto *remove = dialog.findChild<QPushButton *>(QStringLiteral("deleteSessions"));
        QVERIFY(table && remove);
        QCOMPARE(table->rowCount(), 3);
        QVERIFY(!remove->isEnabled());
        // Newest first: c (recording, not selectable), b, a.
        QVERIFY(table->item(0, 0)->text().contains(QStringLiteral("recording")));
        QVERIFY(!(table->item(0, 0)->flags() & Qt::ItemIsSelectable));
        int asked = 0, lastCount = 0;
        qint64 lastBytes = 0;
        bool answer = false;
        dialog.setConfirm([&](int count, qint64 bytes) {
            ++asked;
            lastCount = count;
            lastBytes = bytes;
            return answer;
        });
        table->selectAll();
        QVERIFY(remove->isEnabled());
        // Cancelled: nothing goes.
        QVERIFY(dialog.deleteChosen().isEmpty());
        QCOMPARE(asked, 1);
        QCOMPARE(lastCount, 2);
        QVERIFY(lastBytes > 0);
        QVERIFY(QFile::exists(a) && QFile::exists(b));
        // Confirmed: a and b go, a's -wal with it; c, being recorded, stays.
        answer = true;
        table->selectAll();
        QVERIFY(dialog.deleteChosen().isEmpty());
        QVERIFY(!QFile::exists(a) && !QFile::exists(a + QStringLiteral("-wal")) && !QFile::exists(b));
        QVERIFY(QFile::exists(c));
        QCOMPARE(table->rowCount(), 1);
        QVERIFY(dialog.findChild<QLabel *>(QStringLiteral("sessionsOutcome"))->text().contains(QStringLiteral("2 sessions")));
    }

    void aDiskThatFillsWithinHalfAnHourIsWarnedOf()
    {
        const double rate = app::kConsoleSessionBytesPerHour / 3600.0;
        QVERIFY(!app::diskSpaceWarning(QStringLiteral("/data"), rate * 3600.0, rate));
        QVERIFY(!app::diskSpaceWarning(QStringLiteral("/data"), rate * 60.0 * 31.0, rate));
        const auto soon = app::diskSpaceWarning(QStringLiteral("/data"), rate * 60.0 * 12.5, rate);
        QVERIFY(soon);
        QVERIFY2(QString::fromStdString(*soon).contains(QStringLiteral("/data")) && QString::fromStdString(*soon).contains(QStringLiteral("12 min")),
                 soon->c_str());
        QVERIFY(app::diskSpaceWarning(QStringLiteral("/data"), 0.0, rate));
        QVERIFY(!app::diskSpaceWarning(QStringLiteral("/data"), 1e6, 0.0)); // nothing recorded: nothing fills
    }
};

QTEST_MAIN(TestSessions)
#include "tst_sessions.moc"
