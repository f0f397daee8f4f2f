// SPDX-License-Identifier: BSD-3-Clause
// The console's replay of a recorded session, driven through its widgets offscreen:
// opening, scrubbing, playing at speed, jumping to events, and the live E-stop beside it.
#include "app/replaycontroller.h"

#include "devices/session/sessionfile.h"
#include "ui/scene/glprobe.h"
#include "ui/panels/mainwindow.h"
#include "ui/panels/messagelog.h"
#include "ui/panels/replaybar.h"

#include <QAction>
#include <QComboBox>
#include <QElapsedTimer>
#include <QLabel>
#include <QProcess>
#include <QPushButton>
#include <QSignalSpy>
#include <QSlider>
#include <QTableView>
#include <QTemporaryDir>
#include <QMenu>
#include <QtTest>

using namespace coil;

class TestReplayWindow : public QObject {
    Q_OBJECT

    QTemporaryDir m_dir;
    QString m_session;

    static QString modeText(ui::MainWindow &w) { return w.findChild<QLabel *>(QStringLiteral("modeIndicator"))->text(); }
    const devices::SessionEvent &event(const app::ReplayController &r, const char *kind, const char *cause)
    {
        for (const auto &e : r.session().events())
            if (e.kind == kind && e.cause == cause)
                return e;
        qFatal("no %s/%s event in the session", kind, cause);
    }

private slots:
    void initTestCase()
    {
        // A short trace on the simulated bench, recorded as `coilpilot trace --session` does.
        m_session = m_dir.filePath(QStringLiteral("trace.coilsession"));
        QProcess trace;
        trace.start(QStringLiteral(COILPILOT_EXECUTABLE),
                    {QStringLiteral("trace"), QStringLiteral(COILPILOT_SOURCE_DIR "/resources/landmarks/sample-annulus.csv"),
                     QStringLiteral("--points"), QStringLiteral("200"), QStringLiteral("--session"), m_session});
        QVERIFY(trace.waitForFinished(120000));
        QCOMPARE(trace.exitCode(), 0);
    }

    void opensAsAReplayThatCommandsNothing()
    {
        ui::MainWindow w(ui::probeOpenGl());
        auto replay = app::ReplayController::open(m_session, w);
        QVERIFY2(replay, replay ? "" : replay.error().c_str());
        w.show();
        QVERIFY(w.isReplay());
        QVERIFY(w.windowTitle().contains(QStringLiteral("replay")));
        QVERIFY(w.findChild<QLabel *>(QStringLiteral("replayBanner"))->isVisible());
        QVERIFY(!w.findChild<QPushButton *>(QStringLiteral("emergencyStop"))->isVisible());
        for (const char *name : {"startTrace", "manual", "vent", "importLandmarks"})
            QVERIFY2(!w.findChild<QAction *>(QLatin1String(name))->isEnabled(), name);
        // Its menus offer only what a replay can do: no imports, no calibration, no control, and
        // File → Close replay closes the replay (the console's Quit is the console's).
        for (const char *name : {"importLandmarks", "importAnatomy", "measureImplants", "deviceSetup", "startTrace"})
            QVERIFY2(!w.findChild<QAction *>(QLatin1String(name))->isVisible(), name);
        QVERIFY(!w.findChild<QMenu *>(QStringLiteral("calibrateMenu"))->menuAction()->isVisible());
        QVERIFY(!w.findChild<QMenu *>(QStringLiteral("controlMenu"))->menuAction()->isVisible());
        bool closeReplay = false;
        for (QAction *a : w.findChild<QMenu *>(QStringLiteral("fileMenu"))->actions())
            closeReplay = closeReplay || (a->isVisible() && a->text() == QStringLiteral("&Close replay"));
        QVERIFY(closeReplay);
        QVERIFY(!w.findChild<QPushButton *>(QStringLiteral("procedureNext"))->isEnabled());
        auto *timeline = w.findChild<QSlider *>(QStringLiteral("replayTimeline"));
        QCOMPARE(timeline->maximum(),
                 int((replay.value()->session().lastTime() - replay.value()->session().firstTime()).count() / 1'000'000));
        QVERIFY(timeline->maximum() > 5000);
        QVERIFY(w.findChild<QComboBox *>(QStringLiteral("replayEvents"))->count() >= 3); // path, run start, run end
    }

    void scrubbingShowsTheLoopAsItWas()
    {
        ui::MainWindow w(ui::probeOpenGl());
        auto replay = app::ReplayController::open(m_session, w);
        QVERIFY(replay);
        w.show();
        const Timestamp start = event(*replay.value(), "command", "start-trace").time;
        const Timestamp end = event(*replay.value(), "run", "end").time;
        // GIVEN the timeline dragged to the middle of the trace
        auto *timeline = w.findChild<QSlider *>(QStringLiteral("replayTimeline"));
        timeline->setValue(int(((start + end) / 2 - replay.value()->session().firstTime()).count() / 1'000'000));
        // THEN the loop is tracing there, and the log holds what was said up to then
        QCOMPARE(modeText(w), QStringLiteral("AUTO"));
        const int rows = w.messages()->rowCount();
        QVERIFY(rows >= 1);
        QVERIFY(w.messages()->message(rows - 1).time <= replay.value()->position());
        // WHEN dragged back before the start: idle again, and the later messages are gone
        timeline->setValue(0);
        QCOMPARE(modeText(w), QStringLiteral("IDLE"));
        QVERIFY(w.messages()->rowCount() < rows || rows == 1);
        QCOMPARE(replay.value()->position(), replay.value()->session().firstTime());
    }

    void playsAtTheChosenSpeed()
    {
        ui::MainWindow w(ui::probeOpenGl());
        auto replay = app::ReplayController::open(m_session, w);
        QVERIFY(replay);
        w.show();
        w.findChild<QComboBox *>(QStringLiteral("replaySpeed"))->setCurrentIndex(6); // 16×
        QCOMPARE(replay.value()->speed(), 16.0);
        const Timestamp before = replay.value()->position();
        QElapsedTimer wall;
        wall.start();
        QTest::mouseClick(w.findChild<QPushButton *>(QStringLiteral("replayPlay")), Qt::LeftButton);
        QVERIFY(replay.value()->playing());
        QTest::qWait(500);
        const double playedS = seconds(replay.value()->position() - before);
        const double wallS = double(wall.nsecsElapsed()) * 1e-9;
        QVERIFY2(playedS <= 16.0 * wallS + 1e-3, qPrintable(QStringLiteral("%1 s in %2 s").arg(playedS).arg(wallS)));
        // At least half of it: a busy machine may hold a frame back, never push one ahead.
        QVERIFY2(playedS >= 0.5 * 16.0 * 0.5, qPrintable(QStringLiteral("%1 s in %2 s").arg(playedS).arg(wallS)));
        QTest::mouseClick(w.findChild<QPushButton *>(QStringLiteral("replayPlay")), Qt::LeftButton);
        QVERIFY(!replay.value()->playing());
        const Timestamp paused = replay.value()->position();
        QTest::qWait(100);
        QCOMPARE(replay.value()->position(), paused);
    }

    void jumpsToEvents()
    {
        ui::MainWindow w(ui::probeOpenGl());
        auto replay = app::ReplayController::open(m_session, w);
        QVERIFY(replay);
        w.show();
        auto *bar = replay.value()->bar();
        const auto &marks = bar->marks();
        QVERIFY(marks.size() >= 3);
        auto *next = w.findChild<QPushButton *>(QStringLiteral("replayNextEvent"));
        // Next event, until there is none after: each press lands on a later event.
        Timestamp last = replay.value()->position();
        int moves = 0;
        for (;; ++moves) {
            QTest::mouseClick(next, Qt::LeftButton);
            if (replay.value()->position() == last)
                break;
            QVERIFY(replay.value()->position() > last);
            QVERIFY(std::any_of(marks.begin(), marks.end(), [&](const ui::ReplayMark &m) { return m.time == replay.value()->position(); }));
            last = replay.value()->position();
        }
        QVERIFY(moves >= 1);
        QCOMPARE(last, marks.back().time);
        const Timestamp end = event(*replay.value(), "run", "end").time;
        auto *list = w.findChild<QComboBox *>(QStringLiteral("replayEvents"));
        for (int i = 0; i < list->count(); ++i)
            if (marks[std::size_t(i)].time == end && list->itemText(i).contains(QStringLiteral("run")))
                list->activated(i);
        QCOMPARE(replay.value()->position(), end);
        QTest::mouseClick(w.findChild<QPushButton *>(QStringLiteral("replayPreviousEvent")), Qt::LeftButton);
        QVERIFY(replay.value()->position() < end);
    }

    void escapeInAReplayWindowStillStopsTheLiveConsole()
    {
        // GIVEN a live console and a replay window beside it, the replay in front
        ui::MainWindow live(ui::probeOpenGl());
        QSignalSpy estop(&live, &ui::MainWindow::emergencyStopRequested);
        live.show();
        ui::MainWindow w(ui::probeOpenGl());
        auto replay = app::ReplayController::open(m_session, w);
        QVERIFY(replay);
        w.show();
        w.activateWindow();
        QVERIFY(QTest::qWaitForWindowActive(&w));
        // WHEN the operator hits Esc
        QTest::keyClick(&w, Qt::Key_Escape);
        // THEN the live console's E-stop fires (once: the replay's own Esc is off, not ambiguous)
        QTRY_COMPARE_WITH_TIMEOUT(estop.count(), 1, 2000);
    }

    static QString lastReportMessage(ui::MainWindow &w)
    {
        const auto *log = qobject_cast<const ui::MessageLogModel *>(
            w.findChild<QTableView *>(QStringLiteral("messageLog"))->model());
        for (int row = log->rowCount() - 1; row >= 0; --row)
            if (log->message(row).cause == "report")
                return QString::fromStdString(log->message(row).text);
        return {};
    }

    void exportsTheReportOfTheReplayedSession()
    {
        ui::MainWindow w(ui::probeOpenGl());
        auto replay = app::ReplayController::open(m_session, w);
        QVERIFY2(replay, replay ? "" : replay.error().c_str());
        w.show();
        auto *action = w.findChild<QAction *>(QStringLiteral("exportReport"));
        QVERIFY(action->isEnabled());
        // File → Export report, the folder chosen: made off the GUI thread, told in the log.
        QTemporaryDir parent;
        emit w.exportReportRequested(parent.path());
        QVERIFY(!action->isEnabled());
        QElapsedTimer responsive;
        responsive.start();
        QTest::qWait(20); // the window keeps painting and taking input meanwhile
        QVERIFY(responsive.elapsed() < 1000);
        QTRY_VERIFY_WITH_TIMEOUT(action->isEnabled(), 60000);
        const QString folder = parent.filePath(QStringLiteral("trace-report"));
        QVERIFY2(lastReportMessage(w).startsWith(QStringLiteral("report written: 4 figures in ") + folder),
                 qPrintable(lastReportMessage(w)));
        for (const char *file : {"report.html", "report.json", "trace-path.png", "trace-path.svg"})
            QVERIFY2(QFileInfo::exists(folder + QLatin1Char('/') + QLatin1String(file)), file);

        // A folder that cannot be written: said so, nothing made.
        emit w.exportReportRequested(QStringLiteral("/proc"));
        QTRY_VERIFY_WITH_TIMEOUT(action->isEnabled(), 60000);
        QVERIFY2(lastReportMessage(w).startsWith(QStringLiteral("no report written: /proc/trace-report")),
                 qPrintable(lastReportMessage(w)));
    }

    void damagedSessionIsRefusedWithItsName()
    {
        const QString bad = m_dir.filePath(QStringLiteral("bad.coilsession"));
        QFile f(bad);
        QVERIFY(f.open(QIODevice::WriteOnly));
        f.write(QByteArray(8192, 'z'));
        f.close();
        ui::MainWindow w(ui::probeOpenGl());
        auto replay = app::ReplayController::open(bad, w);
        QVERIFY(!replay);
        QVERIFY(QString::fromStdString(replay.error()).startsWith(bad));
        QVERIFY(!w.isReplay());
    }
};

QTEST_MAIN(TestReplayWindow)
#include "tst_replaywindow.moc"
