// SPDX-License-Identifier: BSD-3-Clause
// Frames per second of the whole console at 1280×800 while it traces the sample annulus
// on the simulated bench (README, Performance). Run under Xvfb with Mesa's llvmpipe:
//   xvfb-run -a -s "-screen 0 1280x1024x24" build/release/tests/benchmarks/bench_console
#include "app/console.h"
#include "devices/benchprofile.h"
#include "ui/glprobe.h"
#include "ui/mainwindow.h"
#include "ui/sceneview.h"
#include "ui/theme.h"

#include <QApplication>
#include <QElapsedTimer>
#include <QMetaObject>
#include <QTimer>

#include <algorithm>
#include <cstdio>
#include <vector>

int main(int argc, char **argv)
{
    QApplication app(argc, argv);
    const coil::ui::GlProbe probe = coil::ui::probeOpenGl();
    if (!probe.available) {
        std::fprintf(stderr, "bench_console: no OpenGL: %s\n", qPrintable(probe.reason()));
        return 2;
    }
    coil::ui::applyConsoleTheme(app);
    auto profile = coil::devices::loadBenchProfile(QString::fromLatin1(coil::devices::kDefaultProfilePath));
    coil::ui::MainWindow window(probe);
    auto console = coil::app::ConsoleController::create(profile.value(), 1, window);
    console.value()->setPath(coil::app::loadSampleAnnulus().value());
    console.value()->start();
    window.resize(1280, 800);
    window.show();

    const int warmupS = 3, measureS = argc > 1 ? std::atoi(argv[1]) : 15;
    std::vector<int> fps;
    QTimer second;
    int elapsed = 0;
    QObject::connect(&second, &QTimer::timeout, [&] {
        ++elapsed;
        if (elapsed == warmupS)
            QMetaObject::invokeMethod(console.value()->loop(), &coil::app::ControlLoop::startTrace, Qt::QueuedConnection);
        if (elapsed > warmupS + 1)
            fps.push_back(window.sceneView()->framesPerSecond());
        if (elapsed >= warmupS + 1 + measureS)
            app.quit();
    });
    second.start(1000);
    app.exec();
    std::sort(fps.begin(), fps.end());
    std::printf("console at 1280x800, tracing: frames per second over %zu s: min %d, median %d, max %d\n",
                fps.size(), fps.front(), fps[fps.size() / 2], fps.back());
    return 0;
}
