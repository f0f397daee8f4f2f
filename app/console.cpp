// SPDX-License-Identifier: BSD-3-Clause
#include "console.h"

#include "ui/mainwindow.h"

#include <QMetaObject>

namespace coil::app {

namespace {

constexpr int kPathPoints = 500;
constexpr int kBackboneSamples = 161; // 8 per balloon of a 20-balloon stack, and the ends

} // namespace

Result<FittedPath> loadSampleAnnulus()
{
    return fitLandmarkFile(QStringLiteral(":/landmarks/sample-annulus.csv"), kPathPoints);
}

Result<std::unique_ptr<ConsoleController>> ConsoleController::create(const devices::BenchProfile &profile,
                                                                     std::uint64_t seed, ui::MainWindow &window)
{
    auto model = devices::nominalModel(profile);
    if (!model)
        return Error{model.error()};
    return std::unique_ptr<ConsoleController>(
        new ConsoleController(profile, seed, window, model.value().balloon, model.value().kinematics));
}

ConsoleController::ConsoleController(const devices::BenchProfile &profile, std::uint64_t seed,
                                     ui::MainWindow &window, BalloonModel balloon, Kinematics kinematics)
    : m_window(window), m_balloon(std::move(balloon)), m_kinematics(std::move(kinematics)), m_control(profile, seed)
{
    ControlLoop *loop = m_control.loop();
    using ui::MainWindow;
    // Intents, GUI → control thread (thread-bridging: queued calls carrying values).
    auto queued = [loop](auto slot) {
        return [loop, slot] { QMetaObject::invokeMethod(loop, slot, Qt::QueuedConnection); };
    };
    connect(&window, &MainWindow::startTraceRequested, this, queued(&ControlLoop::startTrace));
    connect(&window, &MainWindow::pauseRequested, this, queued(&ControlLoop::pause));
    connect(&window, &MainWindow::resumeRequested, this, queued(&ControlLoop::resume));
    connect(&window, &MainWindow::resetRequested, this, queued(&ControlLoop::resetEmergencyStop));
    connect(&window, &MainWindow::jogStopped, this, queued(&ControlLoop::stopJog));
    connect(&window, &MainWindow::manualRequested, this, [loop](bool on) {
        QMetaObject::invokeMethod(loop, on ? &ControlLoop::enterManual : &ControlLoop::leaveManual,
                                  Qt::QueuedConnection);
    });
    connect(&window, &MainWindow::expertRequested, this, [loop](bool on) {
        QMetaObject::invokeMethod(loop, [loop, on] { loop->setExpertChambers(on); }, Qt::QueuedConnection);
    });
    connect(&window, &MainWindow::jogRequested, this, [loop](const Eigen::Vector3d &delta) {
        QMetaObject::invokeMethod(loop, [loop, delta] { loop->jog(delta); }, Qt::QueuedConnection);
    });
    connect(&window, &MainWindow::chamberStepRequested, this, [loop](int chamber, double kPa) {
        QMetaObject::invokeMethod(loop, [loop, chamber, kPa] { loop->stepChamber(chamber, kPa); },
                                  Qt::QueuedConnection);
    });
    connect(&window, &MainWindow::goToTargetRequested, this, [loop](int n) {
        QMetaObject::invokeMethod(loop, [loop, n] { loop->goToTarget(n); }, Qt::QueuedConnection);
    });
    // The E-stop does not queue behind anything: a direct, thread-safe call.
    connect(&window, &MainWindow::emergencyStopRequested, this, [loop] { loop->emergencyStop(); });

    // State, control thread → GUI (thread-bridging: queued signals carrying values).
    connect(loop, &ControlLoop::snapshotReady, this, [this] { onSnapshot(m_control.loop()->latestSnapshot()); },
            Qt::QueuedConnection);
    connect(loop, &ControlLoop::messagesReady, this, [this] {
        for (const LoopMessage &m : m_control.loop()->takeMessages())
            m_window.appendMessage(m);
    }, Qt::QueuedConnection);
    connect(loop, &ControlLoop::devicesReady, this, [this] { m_window.setDevices(m_control.loop()->latestDevices()); },
            Qt::QueuedConnection);
    connect(loop, &ControlLoop::startFailed, this, [this](const QString &reason) {
        m_window.appendMessage(LoopMessage{{}, Severity::Error, "start", reason.toStdString()});
    }, Qt::QueuedConnection);
    window.setBenchDescription(QString::fromStdString(profile.name));
}

ConsoleController::~ConsoleController() = default;

void ConsoleController::start()
{
    m_control.start();
}

void ConsoleController::setPath(const FittedPath &path)
{
    m_window.setPath(path.pathMm, path.landmarksMm);
    QMetaObject::invokeMethod(m_control.loop(), "setPath", Qt::QueuedConnection,
                              Q_ARG(std::vector<Eigen::Vector3d>, path.pathMm));
}

ui::RobotView ConsoleController::robotFor(const LoopSample &sample) const
{
    // Drawn at the set points, not the measured pressures: near 0 kPa the model's cube
    // root turns 0.15 kPa of sensor noise into millimetres of imaginary bending.
    Eigen::Vector3d lengths;
    for (int i = 0; i < 3; ++i)
        lengths(i) = m_balloon.lengthMmClamped(sample.setpointKPa(i));
    return {m_kinematics.shape(lengths, kBackboneSamples), m_balloon.params().maxPressureKPa,
            m_balloon.params().balloonsPerStack};
}

void ConsoleController::onSnapshot(const LoopSample &sample)
{
    m_window.showSample(sample, robotFor(sample));
    m_window.setLoopRateHz(m_control.loop()->timing().rateHz);
}

} // namespace coil::app
