// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "core/model/balloon.h"
#include "core/model/kinematics.h"
#include "core/result.h"
#include "devices/session/sessionfile.h"

#include <QElapsedTimer>
#include <QObject>
#include <QTimer>

#include <memory>
#include <vector>

namespace coil::ui {
class MainWindow;
class ReplayBar;
} // namespace coil::ui

namespace coil::app {

/// A recorded session in a console window: the window shows the recorded loop's snapshots
/// through the same showSample() the live loop uses, so what the operator saw is what the
/// replay shows. Play, pause, speed (0.25× to 16× of the session's own time), scrubbing and
/// jumps to events come from the window's ReplayBar. Samples are looked up by time in the
/// file, so a long session opens at once and scrubs at display rate. GUI thread.
class ReplayController : public QObject {
    Q_OBJECT
public:
    /// Opens `path` into `window` (which becomes a replay window). The error names the file.
    static Result<ReplayController *> open(const QString &path, ui::MainWindow &window);

    void play(bool on);
    void setSpeed(double speed);
    /// Shows the session at `t` (clamped to the recording).
    void seek(Timestamp t);
    Timestamp position() const { return m_position; }
    bool playing() const { return m_playing; }
    double speed() const { return m_speed; }
    ui::ReplayBar *bar() const { return m_bar; }
    const devices::SessionReader &session() const { return *m_session; }

private:
    ReplayController(std::unique_ptr<devices::SessionReader> session, ui::MainWindow &window, BalloonModel balloon,
                     Kinematics kinematics);
    void frame();
    void show(bool jumped);

    std::unique_ptr<devices::SessionReader> m_session;
    ui::MainWindow &m_window;
    ui::ReplayBar *m_bar;
    BalloonModel m_balloon;
    Kinematics m_kinematics;
    QTimer m_timer;
    QElapsedTimer m_wall;
    double m_speed = 1.0;
    bool m_playing = false;
    Timestamp m_position{};
    Timestamp m_shownUpTo{};
    int m_pathShown = -1;
    std::vector<std::size_t> m_pathEvents;     ///< indices into the events, in time order
    std::vector<std::size_t> m_landmarkEvents;
    std::vector<std::size_t> m_modelEvents;
    bool m_failed = false;
};

} // namespace coil::app
