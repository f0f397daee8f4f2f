// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "controlloop.h"
#include "landmarkfile.h"

#include "core/balloon.h"
#include "core/kinematics.h"
#include "core/result.h"
#include "devices/benchprofile.h"

#include <QObject>

#include <memory>

namespace coil::ui {
class MainWindow;
struct RobotView;
} // namespace coil::ui

namespace coil::app {

/// The sample annulus shipped in resources/ (15 landmarks 5 mm apart), fitted to 500 points.
Result<FittedPath> loadSampleAnnulus();

/// The console's glue: owns the control thread, passes the window's intents to the loop
/// (queued, thread-bridging; the E-stop directly, as it is thread-safe) and the loop's
/// snapshots, messages and device states back to the window. GUI thread.
class ConsoleController : public QObject {
    Q_OBJECT
public:
    /// Checks the profile's model (the error names the field) before anything starts.
    static Result<std::unique_ptr<ConsoleController>> create(const devices::BenchProfile &profile,
                                                             std::uint64_t seed, ui::MainWindow &window);
    ~ConsoleController() override;

    /// Starts the control thread and, on it, the bench.
    void start();
    /// The path to trace, in {B}: to the window and the loop.
    void setPath(const FittedPath &path);

    ControlLoop *loop() const { return m_control.loop(); }
    /// The robot as the core draws it from a snapshot: the nominal model at the set points.
    ui::RobotView robotFor(const LoopSample &sample) const;

private:
    ConsoleController(const devices::BenchProfile &profile, std::uint64_t seed, ui::MainWindow &window,
                      BalloonModel balloon, Kinematics kinematics);
    void onSnapshot(const LoopSample &sample);

    ui::MainWindow &m_window;
    BalloonModel m_balloon;
    Kinematics m_kinematics;
    ControlThread m_control;
};

} // namespace coil::app
