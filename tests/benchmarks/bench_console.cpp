// SPDX-License-Identifier: BSD-3-Clause
// Frames per second of the whole console at 1280×800 on the simulated bench, at rest and
// while it traces the sample annulus, with no anatomy or with a CT-sized anatomy mesh
// around the robot (resources/guide/performance.md). Run under Xvfb with Mesa's llvmpipe:
//   xvfb-run -a -s "-screen 0 1280x1024x24" build/dev/tests/benchmarks/bench_console [--mesh none|150k|640k]
//       [--full-detail] [SECONDS]
// --full-detail draws every triangle (View → Anatomy in full detail) instead of the display
// budget: what that costs.
// The mesh is made here, as 3D Slicer exports a segmentation: a closed surface (a sphere of
// 45 mm about the workspace) in a binary STL whose header says SPACE=RAS, imported through
// File → Import anatomy's own path (off the GUI thread, reduced for display).
#include "app/console.h"
#include "app/runtime/controlloop.h"
#include "devices/benchprofile.h"
#include "ui/scene/glprobe.h"
#include "ui/panels/mainwindow.h"
#include "ui/scene/scenecontroller.h"
#include "ui/scene/sceneview.h"
#include "ui/theme.h"

#include <QApplication>
#include <QElapsedTimer>
#include <QMetaObject>
#include <QTemporaryDir>
#include <QTimer>

#include <vtkNew.h>
#include <vtkSTLWriter.h>
#include <vtkSphereSource.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

namespace {

/// A closed mesh of 2·θ·(φ − 2) triangles as Slicer writes one: binary STL, RAS.
bool writeMesh(const QString &path, int theta, int phi)
{
    vtkNew<vtkSphereSource> sphere;
    sphere->SetRadius(45.0);
    sphere->SetCenter(0.0, 0.0, 30.0);
    sphere->SetThetaResolution(theta);
    sphere->SetPhiResolution(phi);
    vtkNew<vtkSTLWriter> writer;
    writer->SetInputConnection(sphere->GetOutputPort());
    writer->SetFileName(path.toLocal8Bit().constData());
    writer->SetFileTypeToBinary();
    writer->SetHeader("CoilPilot bench_console heart-sized surface SPACE=RAS");
    return writer->Write() == 1;
}

struct Figures {
    int min = 0, median = 0;
};

Figures figures(std::vector<int> fps)
{
    if (fps.empty())
        return {};
    std::sort(fps.begin(), fps.end());
    return {fps.front(), fps[fps.size() / 2]};
}

} // namespace

int main(int argc, char **argv)
{
    QApplication app(argc, argv);
    std::string mesh = "none";
    int measureS = 15;
    bool fullDetail = false;
    for (int i = 1; i < argc; ++i) {
        if (std::strcmp(argv[i], "--mesh") == 0 && i + 1 < argc)
            mesh = argv[++i];
        else if (std::strcmp(argv[i], "--full-detail") == 0)
            fullDetail = true;
        else
            measureS = std::max(1, std::atoi(argv[i]));
    }
    int theta = 0, phi = 0;
    if (mesh == "150k") {
        theta = 300;
        phi = 252;
    } else if (mesh == "640k") {
        theta = 800;
        phi = 402;
    } else if (mesh != "none") {
        std::fprintf(stderr, "bench_console: --mesh %s is not none, 150k or 640k\n", mesh.c_str());
        return 2;
    }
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

    QTemporaryDir dir;
    const QString stl = dir.filePath(QStringLiteral("heart.stl"));
    if (theta > 0) {
        if (!writeMesh(stl, theta, phi)) {
            std::fprintf(stderr, "bench_console: cannot write %s\n", qPrintable(stl));
            return 2;
        }
        if (fullDetail)
            emit window.anatomyDetailRequested(true); // as View → Anatomy in full detail does
        console.value()->importAnatomy(stl);
    }
    coil::ui::SceneController *scene = window.sceneView()->scene();

    // Phases, a second each step: wait for the mesh, warm up 3 s, at rest, then tracing.
    enum class Phase { Loading, Warming, Rest, Tracing } phase = theta > 0 ? Phase::Loading : Phase::Warming;
    std::vector<int> rest, tracing;
    // The control loop beside the GUI while tracing: the worst second's rate and lateness.
    double loopRate = 1e9, lateP99 = 0.0, lateMax = 0.0;
    std::uint64_t missed = 0;
    std::string scheduling;
    int inPhase = 0;
    QTimer second;
    QObject::connect(&second, &QTimer::timeout, [&] {
        ++inPhase;
        const int fps = window.sceneView()->framesPerSecond();
        switch (phase) {
        case Phase::Loading:
            if (scene->hasAnatomy() || inPhase > 120) {
                phase = Phase::Warming;
                inPhase = 0;
            }
            break;
        case Phase::Warming:
            if (inPhase >= 3) {
                phase = Phase::Rest;
                inPhase = 0;
            }
            break;
        case Phase::Rest:
            rest.push_back(fps);
            if (inPhase >= measureS) {
                QMetaObject::invokeMethod(console.value()->loop(), &coil::app::ControlLoop::startTrace,
                                          Qt::QueuedConnection);
                phase = Phase::Tracing;
                inPhase = 0;
            }
            break;
        case Phase::Tracing:
            if (inPhase > 1) { // the first second is the change
                tracing.push_back(fps);
                const coil::app::LoopTiming t = console.value()->loop()->timing();
                loopRate = std::min(loopRate, t.rateHz);
                lateP99 = std::max(lateP99, t.deadlines.lateP99Us);
                lateMax = std::max(lateMax, t.deadlines.lateMaxUs);
                missed = t.deadlines.missedTotal;
                scheduling = t.realtime.describe();
            }
            if (inPhase > measureS) // as a signal quits it: the robot stopped and vented first
                console.value()->quitNow(QStringLiteral("bench_console: measured"));
            break;
        }
    });
    second.start(1000);
    app.exec();
    if (theta > 0 && !scene->hasAnatomy()) {
        std::fprintf(stderr, "bench_console: the mesh did not load\n");
        return 1;
    }
    const Figures r = figures(rest), t = figures(tracing);
    std::printf("console at 1280x800, anatomy %s (%d triangles shown): frames per second over %d s: "
                "at rest median %d, min %d; tracing median %d, min %d\n",
                mesh.c_str(), scene ? scene->anatomyTriangles() : 0, measureS, r.median, r.min, t.median, t.min);
    std::printf("control loop while tracing: worst second %.0f Hz, ticks late p99 %.3f ms, max %.3f ms, %llu missed "
                "since start; %s\n",
                loopRate, lateP99 / 1000.0, lateMax / 1000.0, static_cast<unsigned long long>(missed),
                scheduling.c_str());
    return 0;
}
