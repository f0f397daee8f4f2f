// SPDX-License-Identifier: BSD-3-Clause
#include "replaycontroller.h"

#include "console.h"
#include "app/reports/experimentreport.h"
#include "app/runtime/sessionjson.h"

#include "devices/benchprofile.h"
#include "ui/panels/mainwindow.h"
#include "ui/panels/replaybar.h"

#include <algorithm>
#include <map>

namespace coil::app {

namespace {

constexpr int kFrameMs = 16;         // the display's rate
constexpr std::size_t kMessagesAfterJump = 200;

/// The events a person jumps to: not every jog or status line.
bool isMark(const devices::SessionEvent &e)
{
    return e.kind == "transition" || e.kind == "anchor" || e.kind == "run" || e.kind == "landmarks"
           || e.kind == "measurement" || e.kind == "registration" || e.kind == "path"
           || (e.kind == "message" && e.severity != Severity::Info);
}

/// What the message log shows: the operator channel as it was, and the procedure's steps
/// (not the commands, nor the adapted model, which the console shows where it shows it live).
bool isShown(const devices::SessionEvent &e)
{
    return e.kind != "command" && e.kind != "model";
}

LoopMessage toMessage(const devices::SessionEvent &e)
{
    return LoopMessage{e.time, e.severity, e.cause, e.kind == "message" ? e.text : e.kind + ": " + e.text};
}

} // namespace

Result<ReplayController *> ReplayController::open(const QString &path, ui::MainWindow &window)
{
    auto session = devices::SessionReader::open(path);
    if (!session)
        return Error{session.error()};
    auto profile = devices::parseBenchProfile(QByteArray::fromStdString(session.value()->info().profileJson),
                                              path.toStdString() + ": meta.profile");
    if (!profile)
        return Error{profile.error()};
    auto model = devices::nominalModel(profile.value());
    if (!model)
        return Error{path.toStdString() + ": meta.profile: " + model.error()};
    if (session.value()->lastTime() <= session.value()->firstTime() && !session.value()->sampleAt({}))
        return Error{path.toStdString() + ": the session has no samples to replay"};
    auto *replay = new ReplayController(std::move(session).value(), window, model.value().balloon,
                                        model.value().kinematics);
    window.setBenchDescription(QString::fromStdString(profile.value().name)); // shown as recorded
    replay->show(true);
    return replay;
}

ReplayController::ReplayController(std::unique_ptr<devices::SessionReader> session, ui::MainWindow &window,
                                   BalloonModel balloon, Kinematics kinematics)
    : QObject(&window), m_session(std::move(session)), m_window(window), m_bar(new ui::ReplayBar(&window)),
      m_balloon(std::move(balloon)), m_kinematics(std::move(kinematics)), m_position(m_session->firstTime())
{
    window.setReplayMode(m_bar, m_session->path());
    m_bar->setSpan(m_session->firstTime(), m_session->lastTime());
    std::vector<ui::ReplayMark> marks;
    const auto &events = m_session->events();
    for (std::size_t i = 0; i < events.size(); ++i) {
        const auto &e = events[i];
        if (isMark(e))
            marks.push_back({e.time, QString::fromStdString(e.kind == "message" ? e.text : e.kind + ": " + e.text)});
        if (e.kind == "path")
            m_pathEvents.push_back(i);
        else if (e.kind == "landmarks")
            m_landmarkEvents.push_back(i);
        else if (e.kind == "model")
            m_modelEvents.push_back(i);
    }
    m_bar->setMarks(std::move(marks));
    connect(m_bar, &ui::ReplayBar::playRequested, this, &ReplayController::play);
    connect(m_bar, &ui::ReplayBar::seekRequested, this, &ReplayController::seek);
    connect(m_bar, &ui::ReplayBar::speedChanged, this, &ReplayController::setSpeed);
    m_timer.setInterval(kFrameMs);
    connect(&m_timer, &QTimer::timeout, this, &ReplayController::frame);
    window.setExportReportEnabled(true);
    connect(&window, &ui::MainWindow::exportReportRequested, this,
            [this](const QString &folder) { exportReportFromWindow(m_window, m_session->path(), folder); });
}

void ReplayController::play(bool on)
{
    if (on && m_position >= m_session->lastTime())
        seek(m_session->firstTime()); // from the start again
    m_playing = on && !m_failed;
    m_bar->setPlaying(m_playing);
    if (m_playing) {
        m_wall.start();
        m_timer.start();
    } else {
        m_timer.stop();
    }
}

void ReplayController::setSpeed(double speed)
{
    m_speed = std::clamp(speed, ui::ReplayBar::kSpeeds[0], ui::ReplayBar::kSpeeds[std::size(ui::ReplayBar::kSpeeds) - 1]);
}

void ReplayController::seek(Timestamp t)
{
    m_position = std::clamp(t, m_session->firstTime(), m_session->lastTime());
    if (m_playing)
        m_wall.restart();
    show(true);
}

void ReplayController::frame()
{
    // The session's time runs at the chosen rate of the wall clock, whatever the frame rate.
    const qint64 elapsedNs = m_wall.nsecsElapsed();
    m_wall.restart();
    m_position += Timestamp(qint64(double(elapsedNs) * m_speed));
    if (m_position >= m_session->lastTime()) {
        m_position = m_session->lastTime();
        show(false);
        play(false);
        return;
    }
    show(false);
}

void ReplayController::show(bool jumped)
{
    auto tick = m_session->sampleAt(m_position);
    if (!tick) {
        if (!m_failed)
            m_window.appendMessage(LoopMessage{m_position, Severity::Error, "replay", tick.error()});
        m_failed = true;
        play(false);
        return;
    }
    const auto &events = m_session->events();
    // Events are in time order: the ones up to now end at `upTo`.
    auto after = [&](Timestamp t) {
        return std::upper_bound(events.begin(), events.end(), t,
                                [](Timestamp time, const devices::SessionEvent &e) { return time < e.time; });
    };
    const auto upTo = after(m_position);
    // The path and landmarks in force at this time.
    auto lastOf = [&](const std::vector<std::size_t> &indices) {
        const auto it = std::lower_bound(indices.begin(), indices.end(), std::size_t(upTo - events.begin()));
        return it == indices.begin() ? -1 : int(*std::prev(it));
    };
    const int pathAt = lastOf(m_pathEvents);
    const int landmarksAt = lastOf(m_landmarkEvents);
    if (pathAt != m_pathShown && pathAt >= 0) {
        m_pathShown = pathAt;
        m_window.setPath(pointsFromJson(events[std::size_t(pathAt)].data),
                         landmarksAt >= 0 ? pointsFromJson(events[std::size_t(landmarksAt)].data)
                                          : std::vector<Eigen::Vector3d>{});
    }
    if (jumped) {
        // A jump: the log as it stood then, its newest messages.
        m_window.timeJumped();
        std::vector<const devices::SessionEvent *> recent;
        for (auto it = upTo; it != events.begin() && recent.size() < kMessagesAfterJump;)
            if (const auto &e = *--it; isShown(e))
                recent.push_back(&e);
        for (auto it = recent.rbegin(); it != recent.rend(); ++it)
            m_window.appendMessage(toMessage(**it));
    } else {
        for (auto it = after(m_shownUpTo); it < upTo; ++it)
            if (isShown(*it))
                m_window.appendMessage(toMessage(*it));
    }
    m_shownUpTo = m_position;

    // The devices as they were.
    std::map<std::string, const devices::DeviceChange *> states;
    for (const auto &c : m_session->deviceChanges()) {
        if (c.time > m_position)
            break;
        states[c.role] = &c;
    }
    std::vector<DeviceStatus> devices;
    for (const auto &[role, change] : states)
        devices.push_back({role, "recorded " + role, devices::toString(change->state), change->reason});
    m_window.setDevices(devices);

    // The adapted model as it was last recorded (the samples do not carry it).
    devices::TickRecord shown = std::move(tick).value();
    if (const int modelAt = lastOf(m_modelEvents); modelAt >= 0)
        shown.sample.modelAdapted = adaptedModelFromJson(events[std::size_t(modelAt)].data, shown.sample.modelGain,
                                                         shown.sample.modelShiftMm, shown.sample.modelOffsetMm);
    m_window.showSample(shown.sample, robotView(shown.sample, m_balloon, m_kinematics));
    m_bar->setPosition(m_position);
}

} // namespace coil::app
