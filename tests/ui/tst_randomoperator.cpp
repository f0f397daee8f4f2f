// SPDX-License-Identifier: BSD-3-Clause
// A random operator at the real console (main window, controller, control thread, the
// simulated bench, the session recorder), offscreen: keys, buttons, menus, dialogs opened
// and left open (File → Sessions…, Export report's folder dialog, the wizards), Esc in any of
// them, E-stop, reset, F6 at once after a reset, resume, pause, the anchor procedure's steps,
// calibration started and cancelled, and at last Quit, half the time in the middle of a
// trace the operator has just started (the model still learning). Seeded: a failure prints the
// seed and the actions, and COILPILOT_OPERATOR_SEED=N COILPILOT_OPERATOR_ACTIONS=M replays
// it. Invariants are checked on every snapshot the window gets and, afterwards, on every
// control tick the session recorded:
// - the E-stop latches on the first control tick after Esc, whichever window had it;
// - no automatic motion that the operator did not start or resume, and a resume only goes
//   back to the run that the Hold paused (never one an E-stop or reset ended);
// - no automatic motion while the procedure is in Contact or Implant;
// - set points within the ceiling, measured pressures within its margin;
// - in automatic motion the true tip never touches the plate (contact is never allowed here);
// - every change of mode is in the session, at the tick it happened;
// - after Quit: no motion that was not already running, and the chambers vented (unless an
//   E-stop holds them), said in the session.
#include "app/console.h"
#include "app/runtime/sessionrecorder.h"

#include "devices/benchprofile.h"
#include "devices/session/sessionfile.h"
#include "ui/panels/mainwindow.h"
#include "ui/scene/glprobe.h"

#include <QAction>
#include <QApplication>
#include <QFileDialog>
#include <QKeyEvent>
#include <QMenu>
#include <QMessageBox>
#include <QPushButton>
#include <QTemporaryDir>
#include <QTest>
#include <QTimer>

#include <random>

using namespace coil;

namespace {

struct EscapePress {
    devices::Timestamp at{};
    QString window;
};

/// Whether the operator quits in the middle of a trace they have just started.
enum class MidTrace { Sometimes, Always };

class Operator {
public:
    Operator(std::uint64_t seed, int actions, MidTrace midTrace = MidTrace::Sometimes)
        : m_seed(seed)
        , m_actions(actions)
        , m_midTrace(midTrace)
        , m_rng(seed)
    {
    }

    /// Runs the whole session; the failure (empty: none) names the seed and the actions.
    QString run()
    {
        QTemporaryDir dir;
        const QString file = dir.filePath(QStringLiteral("operator.coilsession"));
        auto profile = devices::loadBenchProfile(QString::fromLatin1(devices::kDefaultProfilePath));
        if (!profile)
            return QString::fromStdString(profile.error());
        m_profile = profile.value();
        auto recorder = app::SessionRecorder::start(
            file, app::sessionInfo(m_profile, QString::fromLatin1(devices::kDefaultProfilePath), "console", false,
                                   m_seed, 40.0));
        if (!recorder)
            return QString::fromStdString(recorder.error());
        {
            ui::MainWindow window{ui::probeOpenGl()};
            auto controller = app::ConsoleController::create(m_profile, m_seed, window, recorder.value().get());
            if (!controller)
                return QString::fromStdString(controller.error());
            m_window = &window;
            m_controller = controller.value().get();
            QObject context;
            QObject::connect(m_controller->loop(), &app::ControlLoop::snapshotReady, &context,
                             [this] { check(m_controller->loop()->latestSnapshot()); }, Qt::QueuedConnection);
            m_controller->setPath(app::loadSampleAnnulus().value());
            m_controller->start();
            window.resize(1280, 800);
            window.show();
            QTest::qWait(2500); // connected, the plate watched
            for (int i = 0; i < m_actions && m_failure.isEmpty(); ++i)
                act();
            // Quit with the bench live: asked, then stopped and vented with the window up. Half
            // the time in the middle of a trace just started, while the model learns.
            releaseAll();
            if (m_midTrace == MidTrace::Always || (m_midTrace == MidTrace::Sometimes && pick(2) == 0)) {
                // The dialogs closed, the procedure aborted and the E-stop reset, so that the
                // trace can start.
                say(QStringLiteral("close the dialogs, abort, reset, F5, and quit mid-trace"));
                for (QWidget *w : windows())
                    if (w != m_window)
                        w->close();
                click("procedureAbort");
                click("resetEmergencyStop");
                m_window->activateWindow(); // clicked on, as the operator would, for its F5
                if (!QTest::qWaitForWindowActive(m_window))
                    fail(QStringLiteral("the console did not become the active window"));
                QTest::qWait(300);
                key(m_window, Qt::Key_F5, true);
                key(m_window, Qt::Key_F5, false);
                QTest::qWait(1000 + pick(1500));
            }
            say(QStringLiteral("quit"));
            window.close(); // File → Quit and the window's close button alike
            auto *box = window.findChild<QMessageBox *>(QStringLiteral("quitConfirmation"));
            if (!box)
                fail(QStringLiteral("Quit with the bench live did not ask"));
            else
                box->button(QMessageBox::Yes)->click();
            if (!QTest::qWaitFor([&] { return !window.isVisible(); }, 20000))
                fail(QStringLiteral("the window did not close after the bench stopped"));
            m_window = nullptr;
        }
        if (Status s = recorder.value()->flush(); !s)
            fail(QString::fromStdString(s.error()));
        recorder.value().reset();
        if (m_failure.isEmpty())
            checkSession(file);
        if (m_failure.isEmpty())
            return {};
        QStringList last = m_log.mid(std::max<qsizetype>(0, m_log.size() - 40));
        return QStringLiteral("seed %1 (COILPILOT_OPERATOR_SEED=%1 COILPILOT_OPERATOR_ACTIONS=%2): %3\nlast actions: %4")
            .arg(m_seed)
            .arg(m_actions)
            .arg(m_failure, last.join(QStringLiteral(", ")));
    }

    int escapes() const { return int(m_escapes.size()); }
    LoopMode quitMode() const { return m_quitMode; }

private:
    void say(const QString &what) { m_log << what; }
    void fail(const QString &why)
    {
        if (m_failure.isEmpty())
            m_failure = why;
    }

    int pick(int n) { return std::uniform_int_distribution<int>(0, n - 1)(m_rng); }

    /// The windows the operator could type into: the console and every dialog open.
    QList<QWidget *> windows() const
    {
        QList<QWidget *> out;
        for (QWidget *w : QApplication::topLevelWidgets())
            if (w->isVisible() && (w == m_window || w->isWindow()))
                out << w;
        return out;
    }

    /// A key as the platform delivers it (shortcuts first); an auto-repeat as the key
    /// held down repeats it.
    void key(QWidget *w, int k, bool press, bool autoRepeat = false)
    {
        if (autoRepeat) {
            QKeyEvent e(QEvent::KeyPress, k, Qt::NoModifier, QString(), true);
            QApplication::sendEvent(w, &e);
        } else if (press) {
            QTest::keyPress(w, Qt::Key(k));
        } else {
            QTest::keyRelease(w, Qt::Key(k));
        }
    }

    void click(const char *name)
    {
        auto *b = m_window->findChild<QPushButton *>(QLatin1String(name));
        if (b && b->isVisible() && b->isEnabled())
            b->click();
    }

    void trigger(const char *name)
    {
        auto *a = m_window->findChild<QAction *>(QLatin1String(name));
        if (a && a->isEnabled())
            a->trigger();
    }

    void releaseAll()
    {
        if (m_heldKey) {
            key(m_window, m_heldKey, false);
            m_heldKey = 0;
        }
        auto *turn = m_window->findChild<QPushButton *>(QStringLiteral("turnHandle"));
        if (turn && turn->isDown()) {
            turn->setDown(false);
            emit turn->released();
        }
    }

    void escape()
    {
        const QList<QWidget *> open = windows();
        QWidget *w = open.at(pick(int(open.size())));
        QWidget *target = w->focusWidget() ? w->focusWidget() : w;
        say(QStringLiteral("Esc in %1").arg(w->objectName().isEmpty() ? QString::fromLatin1(w->metaObject()->className())
                                                                      : w->objectName()));
        QTest::keyClick(target, Qt::Key_Escape);
        // The E-stop was asked for before this returned: every tick that starts later latches it.
        m_escapes.push_back({m_controller->loop()->clockNow(), w->objectName()});
    }

    void act()
    {
        static const int jogKeys[] = {Qt::Key_Left, Qt::Key_Right, Qt::Key_Up, Qt::Key_Down, Qt::Key_PageUp,
                                      Qt::Key_PageDown};
        switch (pick(25)) {
        case 0: case 1: say(QStringLiteral("F5")); key(m_window, Qt::Key_F5, true); key(m_window, Qt::Key_F5, false); break;
        case 2: say(QStringLiteral("Space")); key(m_window, Qt::Key_Space, true); key(m_window, Qt::Key_Space, false); break;
        case 3: case 4: say(QStringLiteral("F6")); key(m_window, Qt::Key_F6, true); key(m_window, Qt::Key_F6, false); break;
        case 5: case 6: escape(); break;
        case 7: say(QStringLiteral("reset")); click("resetEmergencyStop"); break;
        case 8: say(QStringLiteral("M")); key(m_window, Qt::Key_M, true); key(m_window, Qt::Key_M, false); break;
        case 9: case 10: {
            // A jog key: pressed, auto-repeated while held, released later (or by another action).
            if (m_heldKey) {
                say(QStringLiteral("release jog"));
                key(m_window, m_heldKey, false);
                m_heldKey = 0;
                break;
            }
            m_heldKey = jogKeys[pick(6)];
            say(QStringLiteral("hold jog %1").arg(m_heldKey));
            key(m_window, m_heldKey, true);
            for (int i = 0; i < pick(8); ++i) {
                QTest::qWait(30);
                key(m_window, m_heldKey, true, true);
            }
            break;
        }
        case 11: say(QStringLiteral("procedure next")); click("procedureNext"); break;
        case 12: say(QStringLiteral("abort")); click("procedureAbort"); break;
        case 13: say(QStringLiteral("vent")); trigger("vent"); break;
        case 14: say(QStringLiteral("target 1")); click("goToTarget1"); break;
        case 15: {
            auto *turn = m_window->findChild<QPushButton *>(QStringLiteral("turnHandle"));
            if (!turn || !turn->isEnabled())
                break;
            const bool down = !turn->isDown();
            say(down ? QStringLiteral("turn handle") : QStringLiteral("let go of the handle"));
            turn->setDown(down);
            if (down)
                emit turn->pressed();
            else
                emit turn->released();
            break;
        }
        case 16: say(QStringLiteral("open keyboard help")); m_window->findChild<QMenu *>(QStringLiteral("helpMenu"))->actions().front()->trigger(); break;
        case 17: say(QStringLiteral("open actuator wizard")); m_controller->openActuatorCalibration(); break;
        case 18: {
            // A wizard's Start or Cancel, if one is open.
            for (QPushButton *b : m_window->findChildren<QPushButton *>()) {
                if ((b->objectName() == QStringLiteral("startCalibration") || b->objectName() == QStringLiteral("cancelCalibration"))
                    && b->isVisible() && b->isEnabled() && pick(2) == 0) {
                    say(b->objectName());
                    b->click();
                    break;
                }
            }
            break;
        }
        case 19: {
            // Close one of the open dialogs (or leave them all open).
            for (QWidget *w : windows()) {
                if (w != m_window && pick(2) == 0) {
                    say(QStringLiteral("close %1").arg(w->objectName()));
                    w->close();
                    break;
                }
            }
            break;
        }
        case 20: say(QStringLiteral("+/-")); key(m_window, pick(2) ? Qt::Key_Plus : Qt::Key_Minus, true); break;
        case 22: say(QStringLiteral("File → Sessions…")); trigger("sessions"); break;
        case 23: {
            // Export report's folder dialog is modal: the operator presses Esc in it, or not,
            // and then cancels it (the E-stop takes the Esc; the dialog stays open until then).
            auto *a = m_window->findChild<QAction *>(QStringLiteral("exportReport"));
            if (!a || !a->isEnabled())
                break;
            say(QStringLiteral("Export report…"));
            const bool escape = pick(2) == 0;
            const int after = 100 + pick(400);
            QTimer::singleShot(after, m_window, [this, escape] { inFolderDialog(escape); });
            a->trigger();
            break;
        }
        case 24:
            say(QStringLiteral("reset, F6 at once"));
            click("resetEmergencyStop");
            key(m_window, Qt::Key_F6, true);
            key(m_window, Qt::Key_F6, false);
            break;
        case 21: {
            say(QStringLiteral("E-STOP button"));
            auto *b = m_window->findChild<QPushButton *>(QStringLiteral("emergencyStop"));
            QTest::mousePress(b, Qt::LeftButton);
            m_escapes.push_back({m_controller->loop()->clockNow(), QStringLiteral("the E-STOP button")});
            QTest::mouseRelease(b, Qt::LeftButton);
            break;
        }
        }
        QTest::qWait(20 + pick(250));
    }

    /// In Export report's folder dialog (modal: its own event loop runs meanwhile): Esc in it
    /// or not, then Cancel.
    void inFolderDialog(bool escape)
    {
        QFileDialog *dialog = nullptr;
        for (QWidget *w : QApplication::topLevelWidgets())
            if (auto *d = qobject_cast<QFileDialog *>(w); d && d->isVisible())
                dialog = d;
        if (!dialog) {
            fail(QStringLiteral("Export report opened no folder dialog"));
            return;
        }
        if (escape) {
            say(QStringLiteral("Esc in the folder dialog"));
            QWidget *target = dialog->focusWidget() ? dialog->focusWidget() : dialog;
            QTest::keyClick(target, Qt::Key_Escape);
            m_escapes.push_back({m_controller->loop()->clockNow(), QStringLiteral("the folder dialog")});
        }
        QTest::qWait(50 + pick(200));
        say(QStringLiteral("cancel the folder dialog"));
        dialog->reject();
    }

    /// On every snapshot the window shows.
    void check(const LoopSample &s)
    {
        const double ceiling = m_profile.limits.maxPressureKPa;
        if (s.setpointKPa.maxCoeff() > ceiling + 1e-9)
            fail(QStringLiteral("set point %1 kPa above the ceiling").arg(s.setpointKPa.maxCoeff()));
        if (s.mode == LoopMode::Auto
            && (s.procedureState == ProcedureState::Contact || s.procedureState == ProcedureState::Implant))
            fail(QStringLiteral("automatic motion in the procedure's %1").arg(QString::fromLatin1(toString(s.procedureState))));
    }

    /// On every tick the session holds.
    void checkSession(const QString &file)
    {
        auto reader = devices::SessionReader::open(file);
        if (!reader) {
            fail(QString::fromStdString(reader.error()));
            return;
        }
        const auto &events = reader.value()->events();
        auto eventIn = [&](Timestamp from, Timestamp to, const std::vector<std::string> &causes) {
            for (const auto &e : events)
                if (e.time >= from && e.time <= to && e.kind == "message"
                    && (causes.empty() || std::find(causes.begin(), causes.end(), e.cause) != causes.end()))
                    return true;
            return false;
        };
        const double ceiling = m_profile.limits.maxPressureKPa;
        std::size_t escape = 0;
        LoopSample previous;
        bool first = true;
        LoopMode beforeHold = LoopMode::Idle;
        int ticks = 0;
        Status walked = reader.value()->forEachSample([&](const LoopSample &s, const std::optional<devices::GroundTruth> &truth) {
            ++ticks;
            auto at = [&](const QString &what) {
                fail(QStringLiteral("at %1 s: %2").arg(seconds(s.time), 0, 'f', 3).arg(what));
                return false;
            };
            // The E-stop: latched on the first tick after the press.
            while (escape < m_escapes.size() && m_escapes[escape].at < s.time) {
                if (s.mode != LoopMode::EStop)
                    return at(QStringLiteral("Esc in %1 at %2 s, and the next tick is in %3")
                                  .arg(m_escapes[escape].window)
                                  .arg(seconds(m_escapes[escape].at), 0, 'f', 4)
                                  .arg(QString::fromLatin1(toString(s.mode))));
                ++escape;
            }
            if (s.setpointKPa.maxCoeff() > ceiling + 1e-9)
                return at(QStringLiteral("set point above the ceiling"));
            if (s.measuredKPa.maxCoeff() > ceiling + m_profile.limits.overPressureMarginKPa + 1.0)
                return at(QStringLiteral("measured %1 kPa").arg(s.measuredKPa.maxCoeff()));
            if (s.mode == LoopMode::Auto
                && (s.procedureState == ProcedureState::Contact || s.procedureState == ProcedureState::Implant))
                return at(QStringLiteral("automatic motion in Contact or Implant"));
            if (s.mode == LoopMode::Auto && truth && truth->contactForceN > 1e-6)
                return at(QStringLiteral("automatic motion pressing the plate (%1 N)").arg(truth->contactForceN));
            if (!first && s.mode != previous.mode) {
                if (!eventIn(previous.time, s.time, {}))
                    return at(QStringLiteral("%1 → %2 with nothing in the session")
                                  .arg(QString::fromLatin1(toString(previous.mode)), QString::fromLatin1(toString(s.mode))));
                if (s.mode == LoopMode::Hold)
                    beforeHold = previous.mode;
                if (s.mode == LoopMode::Auto) {
                    // Started by the operator, or a resume of the run the Hold paused.
                    const bool started = eventIn(previous.time, s.time, {"trace-start", "target-go"});
                    const bool resumed = eventIn(previous.time, s.time, {"resume", "tracker-back"});
                    if (!started && !(resumed && previous.mode == LoopMode::Hold && beforeHold == LoopMode::Auto))
                        return at(QStringLiteral("automatic motion from %1 that nobody started")
                                      .arg(QString::fromLatin1(toString(previous.mode))));
                }
            }
            previous = s;
            first = false;
            return true;
        });
        if (!walked)
            fail(QString::fromStdString(walked.error()));
        if (m_failure.isEmpty() && ticks < 1000)
            fail(QStringLiteral("only %1 ticks recorded").arg(ticks));
        const auto quit = std::find_if(events.begin(), events.end(), [](const auto &e) { return e.cause == "quit"; });
        if (m_failure.isEmpty() && quit == events.end())
            fail(QStringLiteral("the quit is not in the session"));
        if (m_failure.isEmpty()) {
            const bool stopped = std::any_of(quit, events.end(), [](const auto &e) { return e.cause == "vent-stop"; });
            checkQuit(*reader.value(), quit->time, stopped);
        }
    }

    /// After Quit: nothing starts, a trace or jog under way is stopped first (`stopped`: the
    /// session says so), and the chambers are vented (or the E-stop holds them).
    void checkQuit(devices::SessionReader &reader, Timestamp quitAt, bool stopped)
    {
        LoopSample atQuit, last;
        bool seen = false;
        Status walked = reader.forEachSample([&](const LoopSample &s, const std::optional<devices::GroundTruth> &) {
            if (s.time <= quitAt) { // the quit is stamped with the tick before it
                atQuit = s;
                return true;
            }
            if (seen && s.mode != last.mode && (s.mode == LoopMode::Auto || s.mode == LoopMode::Manual)) {
                fail(QStringLiteral("%1 after the quit, at %2 s").arg(QString::fromLatin1(toString(s.mode))).arg(seconds(s.time), 0, 'f', 3));
                return false;
            }
            if (s.setpointKPa.maxCoeff() > atQuit.setpointKPa.maxCoeff() + 1e-9) {
                fail(QStringLiteral("a set point raised after the quit (%1 kPa)").arg(s.setpointKPa.maxCoeff()));
                return false;
            }
            last = s;
            seen = true;
            return true;
        });
        if (!walked) {
            fail(QString::fromStdString(walked.error()));
            return;
        }
        m_quitMode = atQuit.mode;
        // In E-stop the pumps hold, and the loop stops at once (there may be no tick after).
        if (!m_failure.isEmpty() || (seen ? last.mode : atQuit.mode) == LoopMode::EStop)
            return;
        const bool moving = atQuit.mode == LoopMode::Auto || atQuit.mode == LoopMode::Manual;
        if (moving && (!stopped || last.mode != LoopMode::Hold))
            fail(QStringLiteral("quit in %1: %2")
                     .arg(QString::fromLatin1(toString(atQuit.mode)),
                          stopped ? QStringLiteral("ended in %1, not Hold").arg(QString::fromLatin1(toString(last.mode)))
                                  : QStringLiteral("the motion was not stopped before the vent")));
        if (!seen)
            fail(QStringLiteral("no tick recorded after the quit"));
        else if (last.measuredKPa.maxCoeff() > 1.5)
            fail(QStringLiteral("quit in %1, and the chambers were left at %2 kPa")
                     .arg(QString::fromLatin1(toString(atQuit.mode)))
                     .arg(last.measuredKPa.maxCoeff()));
    }

    std::uint64_t m_seed;
    int m_actions;
    MidTrace m_midTrace;
    std::mt19937_64 m_rng;
    devices::BenchProfile m_profile;
    ui::MainWindow *m_window = nullptr;
    app::ConsoleController *m_controller = nullptr;
    int m_heldKey = 0;
    LoopMode m_quitMode = LoopMode::Idle;
    std::vector<EscapePress> m_escapes;
    QStringList m_log;
    QString m_failure;
};

} // namespace

class TestRandomOperator : public QObject {
    Q_OBJECT
private slots:
    void initTestCase() { app::registerLoopMetaTypes(); }

    void theConsoleStaysSafeWhateverTheOperatorDoes_data()
    {
        QTest::addColumn<quint64>("seed");
        QTest::addColumn<int>("actions");
        bool ok = false;
        const quint64 seed = qEnvironmentVariable("COILPILOT_OPERATOR_SEED").toULongLong(&ok);
        const int actions = qEnvironmentVariableIntValue("COILPILOT_OPERATOR_ACTIONS");
        if (ok) {
            QTest::newRow("from the environment") << seed << (actions > 0 ? actions : 500);
            return;
        }
        // Seeds that found defects are kept here, as regression cases.
        for (quint64 s : {1ull, 2ull, 3ull})
            QTest::newRow(qPrintable(QStringLiteral("seed %1").arg(s))) << s << 400;
    }

    void theConsoleStaysSafeWhateverTheOperatorDoes()
    {
        QFETCH(quint64, seed);
        QFETCH(int, actions);
        Operator op(seed, actions);
        const QString failure = op.run();
        QVERIFY2(failure.isEmpty(), qPrintable(failure));
        QVERIFY(op.escapes() > 0);
        qInfo("quit in %s", toString(op.quitMode()));
    }

    // Quit in the middle of a trace, the model still learning (a few actions before): asked,
    // then the trace stopped and the chambers vented, nothing started after, all in the session.
    void quitInTheMiddleOfATraceVentsAndStartsNothing()
    {
        Operator op(7, 12, MidTrace::Always);
        const QString failure = op.run();
        QVERIFY2(failure.isEmpty(), qPrintable(failure));
        QVERIFY2(op.quitMode() == LoopMode::Auto, toString(op.quitMode()));
    }
};

QTEST_MAIN(TestRandomOperator)
#include "tst_randomoperator.moc"
