// SPDX-License-Identifier: BSD-3-Clause
// The real console — main window, controller, control thread, simulated bench — under
// QT_QPA_PLATFORM=offscreen, where there is no OpenGL: driven by actions and key events
// as an operator would.
#include "app/console.h"
#include "app/runtime/sessionrecorder.h"
#include "devices/benchprofile.h"
#include "ui/scene/camerarig.h"
#include "ui/scene/glprobe.h"
#include "ui/language.h"
#include "ui/panels/guideviewer.h"
#include "ui/panels/mainwindow.h"
#include "ui/panels/messagelog.h"
#include "ui/panels/sessionsdialog.h"
#include "ui/scene/sceneview.h"
#include "ui/panels/stripchart.h"

#include <QAbstractItemModelTester>
#include <QAction>
#include <QGraphicsSimpleTextItem>
#include <QGraphicsTextItem>
#include <QGraphicsView>
#include <QLabel>
#include <QPushButton>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QDockWidget>
#include <QElapsedTimer>
#include <QtTest>
#include <QMenu>
#include <QMessageBox>
#include <QTimer>

#include <cmath>

using namespace coil;

namespace {

/// The console as main() builds it, with the last snapshot kept for the test.
struct Console {
    ui::MainWindow window{ui::probeOpenGl()};
    std::unique_ptr<app::ConsoleController> controller;
    LoopSample last;
    int snapshots = 0;
    QObject context;

    Console()
    {
        auto profile = devices::loadBenchProfile(QString::fromLatin1(devices::kDefaultProfilePath));
        controller = app::ConsoleController::create(profile.value(), 1, window).value();
        controller->setPath(app::loadSampleAnnulus().value());
        // The controller reads each snapshot for the window; this reads the newest alongside.
        QObject::connect(controller->loop(), &app::ControlLoop::snapshotReady, &context, [this] {
            last = controller->loop()->latestSnapshot();
            ++snapshots;
        }, Qt::QueuedConnection);
        controller->start();
        window.resize(1280, 800);
        window.show();
    }
    QAction *action(const char *name) { return window.findChild<QAction *>(QLatin1String(name)); }
    QString modeText() { return window.findChild<QLabel *>(QStringLiteral("modeIndicator"))->text(); }
};

} // namespace

class TestMainWindow : public QObject {
    Q_OBJECT
private slots:
    void initTestCase()
    {
        QCOMPARE(QGuiApplication::platformName(), QStringLiteral("offscreen"));
        app::registerLoopMetaTypes();
    }

    void probeReportsNoOpenGlOnOffscreen()
    {
        const ui::GlProbe probe = ui::probeOpenGl();
        QVERIFY(!probe.available);
        QVERIFY2(probe.reason().contains(QStringLiteral("offscreen")), qPrintable(probe.reason()));
    }

    void windowShowsWhyThe3dViewIsMissingAndStillWorks()
    {
        Console c;
        QVERIFY(QTest::qWaitForWindowExposed(&c.window));
        auto *panel = c.window.findChild<QLabel *>(QStringLiteral("sceneUnavailable"));
        QVERIFY(panel && panel->isVisible());
        QVERIFY(panel->text().contains(QStringLiteral("3D view unavailable")));
        QVERIFY(panel->text().contains(QStringLiteral("offscreen")));
        QTRY_VERIFY_WITH_TIMEOUT(c.snapshots > 5, 5000);
        QCOMPARE(c.modeText(), QStringLiteral("IDLE"));
        auto *estop = c.window.findChild<QPushButton *>(QStringLiteral("emergencyStop"));
        QVERIFY(estop && estop->isVisible() && estop->width() >= 150 && estop->height() >= 150);
        QVERIFY(c.window.findChild<QLabel *>(QStringLiteral("benchLabel"))->text().contains(QStringLiteral("Simulated")));
    }

    void startTracingAndSeeThePressuresRise()
    {
        Console c;
        QTRY_VERIFY_WITH_TIMEOUT(c.last.tipValid, 5000);
        QVERIFY(c.action("startTrace")->isEnabled());
        c.action("startTrace")->trigger();
        QTRY_COMPARE_WITH_TIMEOUT(c.modeText(), QStringLiteral("AUTO"), 3000);
        // The chart shows set points and measured pressures climbing toward the path.
        QTRY_VERIFY_WITH_TIMEOUT(c.window.pressureChart()->lastValue(3) > 10.0, 8000);
        QVERIFY(c.window.pressureChart()->lastValue(0) > 10.0);
        QVERIFY(c.window.findChild<QLabel *>(QStringLiteral("stepLabel"))->text().startsWith(QStringLiteral("Tracing goal")));
        QVERIFY(!c.action("startTrace")->isEnabled());
        QVERIFY(c.action("pause")->isEnabled());
        c.action("pause")->trigger();
        QTRY_COMPARE_WITH_TIMEOUT(c.modeText(), QStringLiteral("HOLD"), 3000);
        QVERIFY(c.action("resume")->isEnabled());
    }

    void manualJogMovesTheTipTheWayTheArrowPoints()
    {
        // GIVEN the console in manual contact mode, the robot raised off its stops
        Console c;
        QTRY_VERIFY_WITH_TIMEOUT(c.last.tipValid, 5000);
        c.action("manual")->trigger();
        QTRY_COMPARE_WITH_TIMEOUT(c.modeText(), QStringLiteral("MANUAL"), 3000);
        QVERIFY(c.window.findChild<QLabel *>(QStringLiteral("manualBanner"))->isVisible());
        QTest::qWait(600);
        const Eigen::Vector3d before = c.last.goalMm;

        // WHEN the operator holds → for two seconds (the key auto-repeats meanwhile)
        QElapsedTimer held;
        held.start();
        QTest::keyPress(&c.window, Qt::Key_Right);
        for (int i = 0; i < 60; ++i) {
            QKeyEvent repeat(QEvent::KeyPress, Qt::Key_Right, Qt::NoModifier, QString(), true);
            QApplication::sendEvent(&c.window, &repeat);
            QTest::qWait(33);
        }
        const Eigen::Vector3d moved = c.last.goalMm - before;
        // (one step of 0.2 mm, then 0.4 mm/s after the dwell, for as long as the key was
        // really held: a busy machine stretches the two seconds; the 60 repeats added nothing)
        const double heldS = double(held.elapsed()) / 1000.0;
        QVERIFY2(moved.norm() < 0.2 + 0.4 * heldS + 0.3,
                 qPrintable(QStringLiteral("%1 mm in %2 s").arg(moved.norm()).arg(heldS)));

        // THEN the commanded tip moved to the right of the view, across the tool
        const ui::CameraRig &rig = c.window.sceneView()->rig();
        const Eigen::Vector3d right(rig.viewRight().x(), rig.viewRight().y(), rig.viewRight().z());
        QVERIFY2(moved.norm() > 0.5, qPrintable(QString::number(moved.norm())));
        QVERIFY2(moved.normalized().dot(right.normalized()) > 0.9,
                 qPrintable(QStringLiteral("%1 %2 %3").arg(moved.x()).arg(moved.y()).arg(moved.z())));
        const Eigen::Vector3d expected = c.window.jogForKey(Qt::Key_Right);
        QVERIFY(expected.normalized().dot(moved.normalized()) > 0.95);

        // AND releasing the key stops it where the tip is
        QSignalSpy stopped(&c.window, &ui::MainWindow::jogStopped);
        QTest::keyRelease(&c.window, Qt::Key_Right);
        QCOMPARE(stopped.count(), 1);
        QTest::qWait(200);
        QVERIFY((c.last.goalMm - c.last.estimatedTipMm).norm() < 0.5);

        // AND Page Up goes along the tool, + doubles the step
        QTest::keyClick(&c.window, Qt::Key_Plus);
        QCOMPARE(c.window.jogStepMm(), 0.5);
        const Eigen::Vector3d along = c.window.jogForKey(Qt::Key_PageUp);
        QVERIFY(std::abs(along.norm() - 0.5) < 1e-9);
        const Eigen::Vector3d toolAxis = c.controller->robotFor(c.last).shape.toolTip.rotation.col(2);
        QVERIFY(along.normalized().dot(toolAxis.normalized()) > 0.99);
    }

    void escapeInEveryWindowIsTheEStopAndNoBoxCoversIt()
    {
        Console c;
        QTRY_VERIFY_WITH_TIMEOUT(c.last.tipValid, 5000);
        QSignalSpy stops(&c.window, &ui::MainWindow::emergencyStopRequested);
        const QRect estop = c.window.emergencyStopRect();
        QVERIFY(!estop.isEmpty());
        // Help → Keyboard: not modal, clear of the E-STOP, and its Esc is the E-stop.
        c.window.findChild<QAction *>(QStringLiteral("keyboardHelpAction"))->trigger();
        auto *box = c.window.findChild<QMessageBox *>(QStringLiteral("keyboardHelp"));
        QVERIFY(box && box->isVisible());
        QVERIFY2(!box->frameGeometry().intersects(estop), "the keyboard box covers the E-STOP");
        QTest::keyClick(box, Qt::Key_Escape);
        QCOMPARE(stops.count(), 1);
        QVERIFY(box->isVisible()); // Esc stops the robot; it does not dismiss the box
        // Help → User guide (F1): a large window, placed clear of the E-STOP; Esc in it is
        // the E-stop too, and leaves the guide open.
        QWidget *guide = c.window.showUserGuide();
        QTRY_VERIFY(guide->isVisible());
        QVERIFY2(!guide->frameGeometry().intersects(estop), "the guide covers the E-STOP");
        QTest::keyClick(guide, Qt::Key_Escape);
        QCOMPARE(stops.count(), 2);
        QVERIFY(guide->isVisible());
        guide->close();
        // A file dialog (File → Export report's folder): the same.
        bool sawDialog = false, covers = true, stillOpen = false;
        int stopsInDialog = 0;
        QTimer::singleShot(500, [&] {
            auto *modal = qobject_cast<QDialog *>(QApplication::activeModalWidget());
            if (!modal)
                return;
            sawDialog = true;
            covers = modal->frameGeometry().intersects(estop);
            QTest::keyClick(modal->focusWidget() ? modal->focusWidget() : modal, Qt::Key_Escape);
            stopsInDialog = int(stops.count());
            stillOpen = modal->isVisible();
            modal->reject();
        });
        c.window.findChild<QAction *>(QStringLiteral("exportReport"))->setEnabled(true);
        c.window.findChild<QAction *>(QStringLiteral("exportReport"))->trigger();
        QVERIFY(sawDialog);
        QVERIFY2(!covers, "the file dialog covers the E-STOP");
        QCOMPARE(stopsInDialog, 3);
        QVERIFY(stillOpen);
        // File → Sessions… (window-modal, left open while the operator looks): clear of the
        // E-STOP, its Esc the E-stop, and it stays open.
        c.window.findChild<QAction *>(QStringLiteral("sessions"))->setEnabled(true);
        c.window.findChild<QAction *>(QStringLiteral("sessions"))->trigger();
        ui::SessionsDialog *sessions = nullptr;
        QTRY_VERIFY((sessions = c.window.findChild<ui::SessionsDialog *>()) && sessions->isVisible());
        QVERIFY2(!sessions->frameGeometry().intersects(estop), "the sessions dialog covers the E-STOP");
        QTest::keyClick(sessions->focusWidget() ? sessions->focusWidget() : sessions, Qt::Key_Escape);
        QCOMPARE(stops.count(), 4);
        QVERIFY(sessions->isVisible());
        sessions->close();
        // The calibration wizard is larger than the space beside the E-STOP: it has its own.
        ui::ActuatorWizard *wizard = c.controller->openActuatorCalibration();
        auto *own = wizard->findChild<QPushButton *>(QStringLiteral("emergencyStop"));
        QVERIFY(own && own->isVisible());
        QTest::mousePress(own, Qt::LeftButton);
        QTRY_COMPARE_WITH_TIMEOUT(c.modeText(), QStringLiteral("E-STOP"), 2000);
        QTest::keyClick(wizard, Qt::Key_Escape);
        QCOMPARE(stops.count(), 5);
        // The wizard says before Start why it cannot start now (not over an empty plot after it).
        QTRY_VERIFY_WITH_TIMEOUT(wizard->startBlockedText().contains(QStringLiteral("reset first")), 2000);
        QVERIFY(!wizard->findChild<QPushButton *>(QStringLiteral("startCalibration"))->isEnabled());
        c.window.findChild<QPushButton *>(QStringLiteral("resetEmergencyStop"))->click();
        QTRY_VERIFY_WITH_TIMEOUT(wizard->startBlockedText().isEmpty(), 3000);
        QVERIFY(wizard->findChild<QPushButton *>(QStringLiteral("startCalibration"))->isEnabled());
        wizard->close();
    }

    void afterAResetF6HasNothingToResume()
    {
        Console c;
        QTRY_VERIFY_WITH_TIMEOUT(c.last.tipValid, 5000);
        QTest::qWait(2200); // the plate watched
        c.action("startTrace")->trigger();
        QTRY_COMPARE_WITH_TIMEOUT(c.modeText(), QStringLiteral("AUTO"), 8000);
        c.action("pause")->trigger();
        QTRY_COMPARE_WITH_TIMEOUT(c.modeText(), QStringLiteral("HOLD"), 3000);
        auto *next = c.window.findChild<QLabel *>(QStringLiteral("nextLabel"));
        QTRY_VERIFY_WITH_TIMEOUT(next->text().startsWith(QStringLiteral("Resume (F6): tracing from goal")), 2000);
        QTest::keyClick(&c.window, Qt::Key_Escape);
        QTRY_COMPARE_WITH_TIMEOUT(c.modeText(), QStringLiteral("E-STOP"), 2000);
        c.window.findChild<QPushButton *>(QStringLiteral("resetEmergencyStop"))->click();
        QTRY_COMPARE_WITH_TIMEOUT(c.modeText(), QStringLiteral("IDLE"), 3000);
        QVERIFY(!c.action("resume")->isEnabled());
        QTest::keyClick(&c.window, Qt::Key_F6);
        QTest::qWait(500);
        QCOMPARE(c.modeText(), QStringLiteral("IDLE"));
    }

    void focusLossStopsTheJog()
    {
        Console c;
        QTRY_VERIFY_WITH_TIMEOUT(c.last.tipValid, 5000);
        c.action("manual")->trigger();
        QTRY_COMPARE_WITH_TIMEOUT(c.modeText(), QStringLiteral("MANUAL"), 3000);
        QSignalSpy stopped(&c.window, &ui::MainWindow::jogStopped);
        QTest::keyPress(&c.window, Qt::Key_Up);
        QWidget other;
        other.show();
        other.activateWindow();
        QApplication::setActiveWindow(&other);
        QTRY_COMPARE_WITH_TIMEOUT(stopped.count(), 1, 2000);
    }

    void expertKeysDriveSingleChambers()
    {
        Console c;
        QTRY_VERIFY_WITH_TIMEOUT(c.last.tipValid, 5000);
        c.action("manual")->trigger();
        QTRY_COMPARE_WITH_TIMEOUT(c.modeText(), QStringLiteral("MANUAL"), 3000);
        c.action("expert")->trigger();
        QTRY_VERIFY_WITH_TIMEOUT(c.modeText().contains(QStringLiteral("EXPERT")), 3000);
        QTest::qWait(100);
        const Eigen::Vector3d before = c.last.setpointKPa;
        for (int i = 0; i < 8; ++i)
            QTest::keyClick(&c.window, Qt::Key_W); // chamber 2 up
        QTRY_VERIFY_WITH_TIMEOUT(std::abs(c.last.setpointKPa(1) - before(1) - 8 * ui::MainWindow::kChamberStepKPa) < 1e-6,
                                 3000);
        QCOMPARE(c.last.setpointKPa(0), before(0));
        QCOMPARE(c.last.setpointKPa(2), before(2));
    }

    void escapeStopsEverythingAndNothingMovesAfter()
    {
        Console c;
        QTRY_VERIFY_WITH_TIMEOUT(c.last.tipValid, 5000);
        c.action("startTrace")->trigger();
        QTRY_VERIFY_WITH_TIMEOUT(c.last.setpointKPa.minCoeff() > 5.0, 8000);
        QTest::keyClick(&c.window, Qt::Key_Escape);
        QTRY_COMPARE_WITH_TIMEOUT(c.modeText(), QStringLiteral("E-STOP"), 2000);
        QVERIFY(c.window.findChild<QLabel *>(QStringLiteral("estopBanner"))->isVisible());
        QTRY_COMPARE_WITH_TIMEOUT(c.last.pumpState, PumpState::Fault, 2000);
        const Eigen::Vector3d sent = c.last.setpointKPa;
        // Every motion intent is refused now.
        c.action("startTrace")->trigger();
        QTest::keyPress(&c.window, Qt::Key_Right);
        QTest::qWait(700);
        QCOMPARE(c.modeText(), QStringLiteral("E-STOP"));
        QCOMPARE(c.last.setpointKPa, sent);
        QVERIFY(!c.action("startTrace")->isEnabled());
        auto *reset = c.window.findChild<QPushButton *>(QStringLiteral("resetEmergencyStop"));
        QVERIFY(reset->isEnabled());
        // The button works as well as the key, and a second press changes nothing.
        auto *estop = c.window.findChild<QPushButton *>(QStringLiteral("emergencyStop"));
        QTest::mousePress(estop, Qt::LeftButton);
        QTest::mouseRelease(estop, Qt::LeftButton);
        QTest::qWait(200);
        QCOMPARE(c.modeText(), QStringLiteral("E-STOP"));
        // The operator's reset is the only way out.
        reset->click();
        QTRY_COMPARE_WITH_TIMEOUT(c.modeText(), QStringLiteral("IDLE"), 3000);
    }

    void thePathLineShowsTheCurvesLengthNotThePolygons()
    {
        // A 12-point path on a circle of radius 10: the curve is 62.8 mm long, the polygon
        // through the points 62.1 mm. The panel used to show the polygon's.
        ui::MainWindow window{ui::probeOpenGl()};
        std::vector<Eigen::Vector3d> path, landmarks;
        for (int i = 0; i < 12; ++i) {
            const double a = 2 * M_PI * i / 12;
            path.emplace_back(10 * std::cos(a), 10 * std::sin(a), 40);
        }
        landmarks = {path[0], path[4], path[8]};
        auto *summary = window.findChild<QLabel *>(QStringLiteral("pathSummary"));
        QVERIFY(summary);
        window.setPath(path, landmarks, 2 * M_PI * 10);
        QCOMPARE(summary->text(), QStringLiteral("3 landmarks, 12 points, 62.8 mm"));
        // A recorded path (no curve given): the spline through its own points, not the polygon.
        window.setPath(path, landmarks);
        QCOMPARE(summary->text(), QStringLiteral("3 landmarks, 12 points, 62.8 mm"));
    }

    void messageLogIsAWellBehavedModel()
    {
        ui::MessageLogModel model;
        QAbstractItemModelTester tester(&model, QAbstractItemModelTester::FailureReportingMode::QtTest);
        for (int i = 0; i < ui::MessageLogModel::kMaxRows + 20; ++i)
            model.append({std::chrono::milliseconds(i), i % 3 == 0 ? Severity::Error : Severity::Info, "test",
                          "message " + std::to_string(i)});
        QCOMPARE(model.rowCount(), ui::MessageLogModel::kMaxRows);
        QCOMPARE(model.data(model.index(0, ui::MessageLogModel::TextColumn)).toString(), QStringLiteral("message 20"));
        QCOMPARE(model.data(model.index(0, ui::MessageLogModel::TimeColumn)).toString(), QStringLiteral("00:00.020"));
    }

    void chartLegendsAndTitlesAreNotCutShort()
    {
        // At 1280×800 in each language, no legend entry or axis title of the strip charts is
        // elided ("cham…" was: six names in the pressure dock).
        Console c;
        QVERIFY(QTest::qWaitForWindowExposed(&c.window));
        int charts = 0;
        for (const char *code : {"en", "de", "es"}) {
            QVERIFY(ui::applyLanguage(QString::fromLatin1(code)));
            QTest::qWait(200);
            for (const char *chart : {"pressureChart", "errorChart", "torqueChart"}) {
                auto *view = c.window.findChild<QWidget *>(QLatin1String(chart))->findChild<QGraphicsView *>();
                QVERIFY(view);
                auto *dock = qobject_cast<QDockWidget *>(c.window.findChild<QWidget *>(QLatin1String(chart))->parentWidget());
                if (!view->isVisible() || (dock && !c.window.tabifiedDockWidgets(dock).isEmpty()
                                           && dock->visibleRegion().isEmpty()))
                    continue; // a dock behind another's tab (laid out off the window)
                view->viewport()->repaint();
                int texts = 0;
                for (QGraphicsItem *item : view->scene()->items()) {
                    QString text;
                    if (auto *t = dynamic_cast<QGraphicsSimpleTextItem *>(item))
                        text = t->text();
                    else if (auto *t = dynamic_cast<QGraphicsTextItem *>(item))
                        text = t->toPlainText();
                    if (text.isEmpty() || !item->isVisible())
                        continue;
                    ++texts;
                    QVERIFY2(!text.contains(QChar(0x2026)) && !text.contains(QStringLiteral("...")),
                             qPrintable(QStringLiteral("%1 in %2: '%3' is cut short").arg(QLatin1String(chart),
                                                                                          QLatin1String(code), text)));
                }
                QVERIFY(texts > 0);
                ++charts;
            }
        }
        QVERIFY(charts >= 6); // the pressure and the error chart at least, in each language
        QVERIFY(ui::applyLanguage(QStringLiteral("en")));
    }

    void exportsTheReportOfTheSessionSoFar()
    {
        // GIVEN a console recording its session, tracing for a moment
        QTemporaryDir dir;
        const auto profile = devices::loadBenchProfile(QString::fromLatin1(devices::kDefaultProfilePath));
        auto recorder = app::SessionRecorder::start(
            dir.filePath(QStringLiteral("live.coilsession")),
            app::sessionInfo(profile.value(), QString::fromLatin1(devices::kDefaultProfilePath), "console", false, 1, 0.0));
        QVERIFY2(recorder, recorder ? "" : recorder.error().c_str());
        ui::MainWindow window{ui::probeOpenGl()};
        auto controller = app::ConsoleController::create(profile.value(), 1, window, recorder.value().get()).value();
        controller->setPath(app::loadSampleAnnulus().value());
        controller->start();
        window.show();
        auto *exportReport = window.findChild<QAction *>(QStringLiteral("exportReport"));
        QVERIFY(exportReport->isEnabled());
        window.findChild<QAction *>(QStringLiteral("startTrace"))->trigger();
        QTest::qWait(1500);
        // WHEN File → Export report is chosen in a German console, which switches to Spanish
        // while the report is made
        struct BackToEnglish {
            ~BackToEnglish() { ui::applyLanguage(QStringLiteral("en")); }
        } backToEnglish;
        QVERIFY(ui::applyLanguage(QStringLiteral("de")));
        emit window.exportReportRequested(dir.path());
        QVERIFY(ui::applyLanguage(QStringLiteral("es")));
        // THEN the report of the session so far is made while the console goes on, wholly in
        // the language it was asked in
        QVERIFY(!exportReport->isEnabled());
        QTRY_VERIFY_WITH_TIMEOUT(exportReport->isEnabled(), 60000);
        const QString folder = dir.filePath(QStringLiteral("live-report"));
        QFile page(folder + QStringLiteral("/report.html"));
        QVERIFY(page.open(QIODevice::ReadOnly));
        const QString html = QString::fromUtf8(page.readAll());
        QVERIFY(html.contains(QStringLiteral("lang=\"de\"")));
        QVERIFY(html.contains(QStringLiteral("CoilPilot-Versuchsbericht")));
        QVERIFY(!html.contains(QStringLiteral("Informe")));
        QFile json(folder + QStringLiteral("/report.json"));
        QVERIFY2(json.open(QIODevice::ReadOnly), qPrintable(folder));
        const QJsonObject report = QJsonDocument::fromJson(json.readAll()).object();
        const QJsonObject session = report.value(QStringLiteral("sessions")).toArray()[0].toObject();
        QCOMPARE(session.value(QStringLiteral("header")).toObject().value(QStringLiteral("command")).toString(),
                 QStringLiteral("console"));
        QVERIFY(session.value(QStringLiteral("report")).toObject().value(QStringLiteral("samples")).toInteger() > 1000);
        QVERIFY(QFileInfo::exists(folder + QStringLiteral("/timeline.png")));
        controller.reset();

        // A console that records nothing has nothing to report.
        ui::MainWindow unrecorded{ui::probeOpenGl()};
        auto quiet = app::ConsoleController::create(profile.value(), 1, unrecorded).value();
        QVERIFY(!unrecorded.findChild<QAction *>(QStringLiteral("exportReport"))->isEnabled());
    }

    void cameraPresetsGiveAnOrthonormalViewFrame()
    {
        ui::CameraRig rig;
        for (auto preset : {ui::CameraRig::Preset::Front, ui::CameraRig::Preset::Top, ui::CameraRig::Preset::AlongTool}) {
            rig.setPreset(preset, {0, 0, 30}, 30.0f, QVector3D(0.3f, 0.1f, 0.95f).normalized());
            QVERIFY(std::abs(rig.viewRight().length() - 1.0f) < 1e-5f);
            QVERIFY(std::abs(QVector3D::dotProduct(rig.viewRight(), rig.viewUp())) < 1e-5f);
        }
        rig.setPreset(ui::CameraRig::Preset::AlongTool, {0, 0, 30}, 30.0f, QVector3D(0, 0, 1));
        QVERIFY(QVector3D::dotProduct((rig.viewCenter() - rig.position()).normalized(), QVector3D(0, 0, 1)) > 0.999f);
        rig.setPreset(ui::CameraRig::Preset::Front, {0, 0, 30}, 30.0f);
        const float distance = (rig.position() - rig.viewCenter()).length();
        rig.orbit(40.0f, 10.0f);
        QVERIFY(std::abs((rig.position() - rig.viewCenter()).length() - distance) < 1e-3f);
        rig.zoom(0.5f);
        QVERIFY(std::abs((rig.position() - rig.viewCenter()).length() - distance / 2) < 1e-3f);
        const QVector3D centre = rig.viewCenter();
        rig.pan(0.1f, 0.0f);
        QVERIFY(QVector3D::dotProduct(rig.viewCenter() - centre, rig.viewRight()) > 0.0f);
    }
};

QTEST_MAIN(TestMainWindow)
#include "tst_mainwindow.moc"
