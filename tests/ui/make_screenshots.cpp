// SPDX-License-Identifier: BSD-3-Clause
// The README's screenshots: the real console on the simulated bench, driven through its
// widgets as an operator would, the screen grabbed at each step. Run by
// packaging/screenshots.sh under Xvfb (Mesa's llvmpipe draws the 3D view).
//   make_screenshots OUTPUT_DIR             the console, tracing and in the procedure
//   make_screenshots OUTPUT_DIR calibrate [actuator|tracker|torque]
//                                           File → Calibrate: the wizards (all three, or one)
#include "app/console.h"
#include "devices/benchprofile.h"
#include "ui/wizards/actuatorwizard.h"
#include "ui/scene/glprobe.h"
#include "ui/panels/mainwindow.h"
#include "ui/wizards/torquewizard.h"
#include "ui/wizards/trackerwizard.h"

#include "keyboardcontact.h"
#include "ui/theme.h"

#include <QAction>
#include <QApplication>
#include <QDir>
#include <QDockWidget>
#include <QElapsedTimer>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLabel>
#include <QPushButton>
#include <QScreen>
#include <QTableWidget>
#include <QTest>

#include <cstdio>

using namespace coil;

namespace {

bool waitFor(const std::function<bool()> &condition, int ms)
{
    QElapsedTimer t;
    t.start();
    while (!condition() && t.elapsed() < ms)
        QTest::qWait(50);
    return condition();
}

/// The wizards' result pages after real runs: the actuator swept to 30 kPa, the tracker on
/// 12 poses, the torque handle on 8 holds through the simulated fixture from 0 to 7 N·mm.
/// The simulated plate is raised out of reach (z 80 mm) so that no tracker pose is cut
/// short by it. `only`: one of the three, or empty for all.
int calibrationScreenshots(QApplication &app, const QString &out, const QString &only)
{
    auto profile = devices::loadBenchProfile(QString::fromLatin1(devices::kDefaultProfilePath)).value();
    QJsonObject root = QJsonDocument::fromJson(profile.sourceJson).object();
    QJsonObject sim = root.value(QStringLiteral("sim")).toObject();
    QJsonObject plate = sim.value(QStringLiteral("plate")).toObject();
    plate.insert(QStringLiteral("centreMm"), QJsonArray{0.0, 0.0, 80.0});
    sim.insert(QStringLiteral("plate"), plate);
    root.insert(QStringLiteral("sim"), sim);
    profile = devices::parseBenchProfile(QJsonDocument(root).toJson(), "the screenshots' profile").value();
    ui::MainWindow window(ui::probeOpenGl());
    auto controller = app::ConsoleController::create(profile, 3, window).value();
    LoopSample last;
    QObject::connect(controller->loop(), &app::ControlLoop::snapshotReady, &app,
                     [&] { last = controller->loop()->latestSnapshot(); }, Qt::QueuedConnection);
    controller->start();
    window.resize(1280, 800);
    window.move(0, 0);
    window.show();
    bool ok = waitFor([&] { return last.tipValid; }, 10000);
    auto shoot = [&](QWidget *w, const char *name) {
        QTest::qWait(300);
        const QString file = out + QLatin1Char('/') + QLatin1String(name);
        const bool saved = w->grab().save(file);
        std::printf("%s %s\n", saved ? "wrote" : "FAILED", qPrintable(file));
        return saved;
    };
    auto wanted = [&](const char *kind) { return only.isEmpty() || only == QLatin1String(kind); };
    if (wanted("actuator")) {
        auto *actuator = controller->openActuatorCalibration();
        actuator->move(60, 40);
        actuator->setMaxKPa(30.0);
        actuator->findChild<QPushButton *>(QStringLiteral("startCalibration"))->click();
        ok = waitFor([&] { return actuator->page() == ui::CalibrationWizard::Page::Result; }, 120000) && ok;
        ok = shoot(actuator, "calibrate-actuator.png") && ok;
        actuator->close();
        QTest::qWait(300);
    }
    if (wanted("tracker")) {
        auto *tracker = controller->openTrackerCalibration();
        tracker->move(60, 40);
        tracker->setPoses(12);
        tracker->findChild<QPushButton *>(QStringLiteral("startCalibration"))->click();
        ok = waitFor([&] { return tracker->page() == ui::CalibrationWizard::Page::Result; }, 120000) && ok;
        tracker->setPoseExcluded(4, true);
        ok = shoot(tracker, "calibrate-tracker.png") && ok;
        tracker->close();
        QTest::qWait(300);
    }
    if (wanted("torque")) {
        auto *torque = controller->openTorqueCalibration();
        torque->move(60, 40);
        torque->setReference(ui::TorqueCaptureIntent::Reference::Simulated);
        for (double nmm : {0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0}) {
            torque->setFixtureNmm(nmm);
            torque->capture();
            ok = waitFor([&] { return !torque->captureActive(); }, 5000) && ok;
        }
        torque->pairsTable()->selectRow(4);
        ok = shoot(torque, "calibrate-torque.png") && ok;
    }
    return ok ? 0 : 1;
}

} // namespace

int main(int argc, char **argv)
{
    QApplication app(argc, argv);
    if (argc < 2) {
        std::fprintf(stderr, "usage: make_screenshots OUTPUT_DIR\n");
        return 2;
    }
    const QString out = QString::fromLocal8Bit(argv[1]);
    QDir().mkpath(out);
    app::registerLoopMetaTypes();
    ui::applyConsoleTheme(app);
    if (argc > 2 && QLatin1String(argv[2]) == QLatin1String("calibrate"))
        return calibrationScreenshots(app, out, argc > 3 ? QString::fromLocal8Bit(argv[3]) : QString());
    ui::MainWindow window(ui::probeOpenGl());
    auto profile = devices::loadBenchProfile(QString::fromLatin1(devices::kDefaultProfilePath));
    auto controller = app::ConsoleController::create(profile.value(), 3, window).value();
    controller->setPath(app::loadSampleAnnulus().value());
    LoopSample last;
    QObject::connect(controller->loop(), &app::ControlLoop::snapshotReady, &app,
                     [&] { last = controller->loop()->latestSnapshot(); }, Qt::QueuedConnection);
    controller->start();
    window.resize(1280, 800);
    window.move(0, 0);
    window.show();
    auto shoot = [&](const char *name) {
        QTest::qWait(600); // a few frames for the 3D view
        const QString file = out + QLatin1Char('/') + QLatin1String(name);
        const bool saved = window.screen()->grabWindow(0, 0, 0, window.width(), window.height()).save(file);
        std::printf("%s %s\n", saved ? "wrote" : "FAILED", qPrintable(file));
        return saved;
    };
    auto click = [&](const char *name) {
        if (auto *b = window.findChild<QPushButton *>(QLatin1String(name)))
            b->click();
    };
    bool ok = waitFor([&] { return last.tipValid && last.plateValid; }, 10000);

    ok = shoot("console-idle.png") && ok;
    window.findChild<QAction *>(QStringLiteral("startTrace"))->trigger();
    QTest::qWait(9000);
    ok = shoot("console-tracing.png") && ok;
    // The same moment in German, switched from View → Language as an operator would.
    window.findChild<QAction *>(QStringLiteral("language_de"))->trigger();
    ok = shoot("console-tracing-de.png") && ok;
    // And in Spanish on the smallest screen the console is made for, 1024 × 768.
    window.findChild<QAction *>(QStringLiteral("language_es"))->trigger();
    window.resize(1024, 768);
    window.findChild<QAction *>(QStringLiteral("resetLayout"))->trigger();
    ok = shoot("console-tracing-es-1024.png") && ok;
    window.resize(1280, 800);
    window.findChild<QAction *>(QStringLiteral("resetLayout"))->trigger();
    window.findChild<QAction *>(QStringLiteral("language_en"))->trigger();
    window.findChild<QAction *>(QStringLiteral("pause"))->trigger();
    QTest::qWait(500);
    // The procedure starts vented (Control → Vent chambers).
    window.findChild<QAction *>(QStringLiteral("vent"))->trigger();
    ok = waitFor([&] { return last.measuredKPa.maxCoeff() < 0.8; }, 20000) && ok;

    // One anchor: the procedure panel's steps, the simulated handle, the keyboard contact.
    click("procedureNext"); // Check bench
    QTest::qWait(500);
    click("procedureNext"); // Plan anchors
    QTest::qWait(500);
    click("procedureNext"); // Load anchor 1
    QTest::qWait(500);
    auto *turn = window.findChild<QPushButton *>(QStringLiteral("turnHandle"));
    QTest::mousePress(turn, Qt::LeftButton); // the handle turns while held
    ok = waitFor([&] { return last.preloadReached; }, 20000) && ok;
    QTest::mouseRelease(turn, Qt::LeftButton);
    QTest::qWait(500);
    click("procedureNext"); // Navigate
    ok = waitFor([&] { return last.procedureState == ProcedureState::Contact; }, 20000) && ok;
    window.activateWindow();
    // As the operator does: arrows across the tool toward the target, Page Up held along it,
    // until the plate holds the tip over a whole beat.
    QTest::keyClick(&window, Qt::Key_Plus);
    coil::uitest::closeContactByKeyboard(window, last);
    ok = shoot("procedure-contact.png") && ok;
    waitFor([&] { return window.findChild<QPushButton *>(QStringLiteral("procedureNext"))->isEnabled(); }, 5000);
    click("procedureNext"); // Implant
    QTest::qWait(500);
    QTest::mousePress(turn, Qt::LeftButton);
    ok = waitFor([&] { return window.findChild<QLabel *>(QStringLiteral("implantedBanner"))->isVisible(); }, 30000) && ok;
    QTest::mouseRelease(turn, Qt::LeftButton);
    ok = shoot("procedure-implanted.png") && ok;
    return ok ? 0 : 1;
}
