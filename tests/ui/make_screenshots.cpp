// SPDX-License-Identifier: BSD-3-Clause
// The README's screenshots: the real console on the simulated bench, driven through its
// widgets as an operator would, the screen grabbed at each step. Run by
// packaging/screenshots.sh under Xvfb (Mesa's llvmpipe draws the 3D view).
//   make_screenshots OUTPUT_DIR
#include "app/console.h"
#include "devices/benchprofile.h"
#include "ui/glprobe.h"
#include "ui/mainwindow.h"

#include "keyboardcontact.h"
#include "ui/theme.h"

#include <QAction>
#include <QApplication>
#include <QDir>
#include <QDockWidget>
#include <QElapsedTimer>
#include <QLabel>
#include <QPushButton>
#include <QScreen>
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
        const bool saved = window.screen()->grabWindow(0, 0, 0, 1280, 800).save(file);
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
    click("turnHandle");
    ok = waitFor([&] { return last.preloadReached; }, 20000) && ok;
    click("turnHandle");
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
    click("turnHandle");
    ok = waitFor([&] { return window.findChild<QLabel *>(QStringLiteral("implantedBanner"))->isVisible(); }, 30000) && ok;
    ok = shoot("procedure-implanted.png") && ok;
    return ok ? 0 : 1;
}
