// SPDX-License-Identifier: BSD-3-Clause
// One anchor through the console, offscreen and in real time, as an operator does it: the
// procedure panel's one next step at a time, the simulated handle turned by its button,
// the last millimetres by Page Up, the torque plot, and the "anchor implanted" event.
#include "app/console.h"
#include "devices/benchprofile.h"
#include "ui/scene/glprobe.h"
#include "ui/panels/mainwindow.h"

#include "keyboardcontact.h"
#include "ui/panels/messagelog.h"
#include "ui/panels/stripchart.h"

#include <QLabel>
#include <QPushButton>
#include <QtTest>

using namespace coil;

class TestProcedurePanel : public QObject {
    Q_OBJECT
private slots:
    void initTestCase() { app::registerLoopMetaTypes(); }

    void oneAnchorStepByStep()
    {
        ui::MainWindow window{ui::probeOpenGl()};
        auto profile = devices::loadBenchProfile(QString::fromLatin1(devices::kDefaultProfilePath));
#if defined(__SANITIZE_THREAD__)
        // Under ThreadSanitizer, on a loaded machine, the process can stall for longer than the
        // simulated pump's 500 ms watchdog: the pump latches FAULT and the bench goes to SAFE
        // HOLD, right for a stalled bench but not what this test is about (the watchdog has its
        // own tests: SimBench, Engine). The steps, timeouts and checks stay as they are.
        profile.value().sim.pump.watchdogMs = 5000.0;
#endif
        auto controller = app::ConsoleController::create(profile.value(), 3, window).value();
        controller->setPath(app::loadSampleAnnulus().value());
        LoopSample last;
        double maxTorqueNmm = 0.0;
        QObject context;
        QObject::connect(controller->loop(), &app::ControlLoop::snapshotReady, &context, [&] {
            last = controller->loop()->latestSnapshot();
            maxTorqueNmm = std::max(maxTorqueNmm, last.torqueNmm);
        }, Qt::QueuedConnection);
        controller->start();
        window.resize(1280, 800);
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        auto *next = window.findChild<QPushButton *>(QStringLiteral("procedureNext"));
        auto *turn = window.findChild<QPushButton *>(QStringLiteral("turnHandle"));
        auto *abort = window.findChild<QPushButton *>(QStringLiteral("procedureAbort"));
        auto *step = window.findChild<QLabel *>(QStringLiteral("anchorStep"));
        QVERIFY(next && turn && abort && step);
        QTRY_VERIFY_WITH_TIMEOUT(last.tipValid && last.plateValid, 5000);

        // Only the step the state allows is offered.
        QCOMPARE(next->text(), QStringLiteral("Check bench"));
        QVERIFY(!turn->isEnabled());
        QVERIFY(!abort->isEnabled());
        next->click();
        QTRY_COMPARE_WITH_TIMEOUT(last.procedureState, ProcedureState::Ready, 2000);
        QTRY_COMPARE_WITH_TIMEOUT(next->text(), QStringLiteral("Plan anchors"), 2000);
        next->click();
        QTRY_COMPARE_WITH_TIMEOUT(next->text(), QStringLiteral("Load anchor 1"), 2000);
        next->click();
        QTRY_COMPARE_WITH_TIMEOUT(last.procedureState, ProcedureState::Load, 2000);
        QVERIFY(abort->isEnabled());
        QVERIFY(!next->isEnabled()); // Navigate waits for the preload

        // Load: the handle turns while the button is held, until the preload, as the panel says.
        QVERIFY(turn->isEnabled());
        QTest::mousePress(turn, Qt::LeftButton);
        QTRY_VERIFY_WITH_TIMEOUT(last.handleTurning, 2000);
        QTRY_VERIFY_WITH_TIMEOUT(last.preloadReached, 15000);
        QTest::mouseRelease(turn, Qt::LeftButton);
        QTRY_VERIFY_WITH_TIMEOUT(!last.handleTurning, 2000);
        QVERIFY(maxTorqueNmm > 2.0);                             // the preload, seen live
        QCOMPARE(window.torqueChart()->lastValue(1), 2.5);       // and its dashed line (EF30)
        QVERIFY(window.torqueChart()->pointCount(0) > 5);
        QTRY_VERIFY_WITH_TIMEOUT(next->isEnabled(), 2000);
        QCOMPARE(next->text(), QStringLiteral("Navigate"));
        next->click();
        QTRY_COMPARE_WITH_TIMEOUT(last.procedureState, ProcedureState::Contact, 15000);
        QCOMPARE(last.mode, LoopMode::Manual);
        QCOMPARE(next->text(), QStringLiteral("Implant"));
        QVERIFY(!next->isEnabled()); // not in contact yet

        // Contact: as the operator watches the tip and the target, arrows across the tool to
        // stay over the target, Page Up (auto-repeat) along it until the plate holds the tip.
        QTest::keyClick(&window, Qt::Key_Plus); // a 0.5 mm step
        coil::uitest::closeContactByKeyboard(window, last);
        QVERIFY2(last.inContact, qPrintable(QString::number(last.plateGapMm)));
        QTRY_VERIFY_WITH_TIMEOUT(next->isEnabled(), 3000);
        next->click();
        QTRY_COMPARE_WITH_TIMEOUT(last.procedureState, ProcedureState::Implant, 2000);

        // Implant: turn (held) until the self-release; the console says so plainly.
        QTest::mousePress(turn, Qt::LeftButton);
        auto *banner = window.findChild<QLabel *>(QStringLiteral("implantedBanner"));
        QTRY_VERIFY_WITH_TIMEOUT(banner->isVisible(), 20000);
        QTest::mouseRelease(turn, Qt::LeftButton);
        QCOMPARE(banner->text(), QStringLiteral("ANCHOR 1 IMPLANTED"));
        QTRY_COMPARE_WITH_TIMEOUT(last.procedureState, ProcedureState::Verify, 2000);
        QCOMPARE(last.anchorsMm.size(), std::size_t(1));
        QVERIFY(window.torqueChart()->pointCount(0) > 20);
        bool logged = false;
        for (int i = 0; i < window.messages()->rowCount(); ++i)
            logged = logged || window.messages()->message(i).cause == "anchor-implanted";
        QVERIFY(logged);
        QCOMPARE(next->text(), QStringLiteral("Load anchor 2"));

        // Abort: SafeHold, and the panel offers only the check again.
        abort->click();
        QTRY_COMPARE_WITH_TIMEOUT(last.procedureState, ProcedureState::SafeHold, 2000);
        QTRY_COMPARE_WITH_TIMEOUT(next->text(), QStringLiteral("Check bench"), 2000);
        QVERIFY(!abort->isEnabled());
        QVERIFY(!turn->isEnabled());
        QDir().mkpath(QStringLiteral(COILPILOT_ARTIFACT_DIR));
        window.grab().save(QStringLiteral(COILPILOT_ARTIFACT_DIR "/procedure-panel.png"));
    }
};

QTEST_MAIN(TestProcedurePanel)
#include "tst_procedurepanel.moc"
