// SPDX-License-Identifier: BSD-3-Clause
#include "controlengine.h"

#include "core/format.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace coil::app {

using devices::DeviceState;
using devices::PumpState;
using devices::Timestamp;

const char *toString(LoopMode mode)
{
    switch (mode) {
    case LoopMode::Idle: return "IDLE";
    case LoopMode::Auto: return "AUTO";
    case LoopMode::Hold: return "HOLD";
    case LoopMode::SafeHold: return "SAFE HOLD";
    case LoopMode::EStop: return "E-STOP";
    }
    return "?";
}

const char *toString(Severity severity)
{
    switch (severity) {
    case Severity::Info: return "info";
    case Severity::Warning: return "warning";
    case Severity::Error: return "error";
    }
    return "?";
}

Result<std::unique_ptr<ControlEngine>> ControlEngine::create(devices::Bench bench,
                                                            const devices::BenchProfile &profile,
                                                            MessageSink messages, SampleSink samples)
{
    if (!bench.pressure || !bench.tracker)
        return Error{"the bench needs a pressure controller and a tracker"};
    auto balloon = BalloonModel::create(profile.balloon);
    if (!balloon)
        return Error{"balloon: " + balloon.error()};
    auto kinematics = Kinematics::create(profile.geometry);
    if (!kinematics)
        return Error{"geometry: " + kinematics.error()};
    auto planner = PathPlanner::create(balloon.value(), kinematics.value(), profile.planner);
    if (!planner)
        return Error{planner.error()};
    return std::unique_ptr<ControlEngine>(new ControlEngine(std::move(bench), profile, planner.value(),
                                                            balloon.value(), std::move(messages),
                                                            std::move(samples)));
}

ControlEngine::ControlEngine(devices::Bench bench, const devices::BenchProfile &profile,
                             PathPlanner planner, BalloonModel balloon, MessageSink messages,
                             SampleSink samples)
    : m_bench(std::move(bench))
    , m_profile(profile)
    , m_planner(std::move(planner))
    , m_balloon(std::move(balloon))
    , m_messages(std::move(messages))
    , m_samples(std::move(samples))
{
}

ControlEngine::~ControlEngine() = default;

void ControlEngine::post(Severity severity, const char *cause, std::string text)
{
    if (m_messages)
        m_messages(LoopMessage{m_now, severity, cause, std::move(text)});
}

void ControlEngine::enterMode(LoopMode mode, Severity severity, const char *cause, std::string text)
{
    if (m_mode == mode)
        return;
    if (mode != LoopMode::Hold)
        m_staleHold = false;
    m_mode = mode;
    post(severity, cause, std::move(text));
}

Status ControlEngine::connect(Timestamp now)
{
    m_now = now;
    for (devices::Device *d : m_bench.all()) {
        if (Status s = d->connect(); !s) {
            for (devices::Device *e : m_bench.all())
                e->disconnect();
            post(Severity::Error, "connect", s.error());
            return s;
        }
    }
    std::string names;
    for (devices::Device *d : m_bench.all()) {
        d->start();
        names += (names.empty() ? "" : ", ") + d->name();
    }
    m_lastHeartbeat = now;
    m_lastSend = now;
    m_goalStarted = now;
    post(Severity::Info, "connected", "bench \"" + m_profile.name + "\" connected: " + names);
    return {};
}

void ControlEngine::shutdown()
{
    if (m_bench.pressure && m_bench.pressure->state() == DeviceState::Streaming)
        m_bench.pressure->vent();
    for (devices::Device *d : m_bench.all()) {
        d->stop();
        d->disconnect();
    }
}

Status ControlEngine::setPath(std::vector<Eigen::Vector3d> goalsMm)
{
    if (m_mode == LoopMode::Auto)
        return Error{"pause the trace before changing the path"};
    if (goalsMm.empty())
        return Error{"the path has no points"};
    m_path = std::move(goalsMm);
    m_plannerState = {};
    m_traceFinished = false;
    m_goalsReached = m_goalsSkipped = 0;
    return {};
}

Status ControlEngine::startTrace()
{
    if (m_path.empty())
        return Error{"no path to trace: load landmarks first"};
    if (m_mode != LoopMode::Idle && m_mode != LoopMode::Hold)
        return Error{format("cannot start tracing in {}", toString(m_mode))};
    if (!m_sample.tipValid)
        return Error{"no fresh tip data from the tracker: check that the tip sensor is seen"};
    m_plannerState = {};
    m_traceFinished = false;
    m_goalsReached = m_goalsSkipped = 0;
    m_goalStarted = m_now;
    m_targetKPa = m_sentKPa;
    enterMode(LoopMode::Auto, Severity::Info, "trace-start",
              format("tracing {} path points", m_path.size()));
    return {};
}

void ControlEngine::pause()
{
    m_staleHold = false;
    if (m_mode == LoopMode::Auto)
        enterMode(LoopMode::Hold, Severity::Info, "pause", "paused by the operator");
}

Status ControlEngine::resume()
{
    if (m_mode != LoopMode::Hold)
        return Error{format("nothing to resume in {}", toString(m_mode))};
    if (m_path.empty() || m_traceFinished)
        return Error{"no trace to resume"};
    const double ageMs = m_haveTip ? devices::seconds(m_now - m_tipTime) * 1000.0
                                   : std::numeric_limits<double>::infinity();
    if (ageMs > m_profile.limits.trackerTimeoutMs)
        return Error{format("tip data is {} ms old (limit {} ms): check the tracker", ageMs,
                            m_profile.limits.trackerTimeoutMs)};
    m_goalStarted = m_now;
    m_targetKPa = m_sentKPa;
    enterMode(LoopMode::Auto, Severity::Info, "resume",
              format("resumed at goal {}", m_plannerState.goalIndex + 1));
    return {};
}

Status ControlEngine::requestSetpoints(const Eigen::Vector3d &pressuresKPa)
{
    if (m_mode != LoopMode::Idle && m_mode != LoopMode::Hold)
        return Error{format("set points by hand are refused in {}", toString(m_mode))};
    Eigen::Vector3d wanted = pressuresKPa;
    const double ceiling = m_profile.limits.maxPressureKPa;
    for (int i = 0; i < 3; ++i) {
        if (!std::isfinite(wanted(i)) || wanted(i) < 0.0)
            return Error{format("chamber {} set point {} kPa is not a pressure", i + 1, wanted(i))};
        if (wanted(i) > ceiling) {
            post(Severity::Warning, "ceiling",
                 format("chamber {} set point {} kPa is above the {} kPa ceiling: clamped", i + 1,
                        wanted(i), ceiling));
            wanted(i) = ceiling;
        }
    }
    m_targetKPa = wanted;
    return {};
}

void ControlEngine::requestEmergencyStop()
{
    // Straight to the controller, from whichever thread: it must not wait for a tick.
    if (m_bench.pressure)
        m_bench.pressure->emergencyStop();
    m_estopRequested.store(true);
}

Status ControlEngine::resetEmergencyStop()
{
    if (m_mode != LoopMode::EStop && m_mode != LoopMode::SafeHold)
        return Error{format("nothing to reset in {}", toString(m_mode))};
    for (devices::Device *d : m_bench.all()) {
        if (d->state() == DeviceState::Fault || d->state() == DeviceState::Disconnected) {
            d->disconnect();
            if (Status s = d->connect(); !s)
                return Error{"still lost: " + s.error()};
            d->start();
        }
    }
    m_bench.pressure->clearFault();
    m_faultClearedAt = m_now;
    const devices::PressureTelemetry t = m_bench.pressure->telemetry();
    for (int i = 0; i < 3; ++i)
        m_targetKPa(i) = std::clamp(t.chambers[i].measuredKPa, 0.0, m_profile.limits.maxPressureKPa);
    m_sentKPa = m_targetKPa;
    m_lastHeartbeat = m_now;
    m_mode = LoopMode::Idle;
    post(Severity::Info, "reset", "reset by the operator: holding the present pressures");
    return {};
}

void ControlEngine::checkDevices()
{
    if (m_mode == LoopMode::EStop)
        return;
    for (devices::Device *d : m_bench.all()) {
        if (d->state() == DeviceState::Fault || d->state() == DeviceState::Disconnected) {
            enterMode(LoopMode::SafeHold, Severity::Error, "device-lost",
                      d->name() + " lost (" + (d->faultReason().empty() ? devices::toString(d->state())
                                                                         : d->faultReason())
                          + "): holding");
            return;
        }
    }
    const devices::PressureTelemetry t = m_bench.pressure->telemetry();
    // A FAULT from before the operator's reset is an old frame, not a new fault.
    if (t.state == PumpState::Fault && t.time > m_faultClearedAt) {
        enterMode(LoopMode::SafeHold, Severity::Error, "pump-fault",
                  "the pump controller latched FAULT (watchdog, refusal or its own E-stop): holding");
        return;
    }
    const double limit = m_profile.limits.maxPressureKPa + m_profile.limits.overPressureMarginKPa;
    for (int i = 0; i < 3; ++i) {
        if (t.chambers[i].measuredKPa > limit) {
            m_bench.pressure->vent();
            m_targetKPa.setZero();
            m_sentKPa.setZero();
            enterMode(LoopMode::SafeHold, Severity::Error, "over-pressure",
                      format("chamber {} measures {} kPa, above {} kPa: venting", i + 1,
                             t.chambers[i].measuredKPa, limit));
            return;
        }
    }
}

void ControlEngine::readTracker()
{
    m_newFrame = false;
    if (m_bench.tracker->state() != DeviceState::Streaming)
        return;
    const devices::ToolPose pose = m_bench.tracker->latest(m_profile.tipTool);
    if (pose.valid() && pose.frame != m_lastFrame && pose.positionMm.allFinite()) {
        m_lastFrame = pose.frame;
        m_newFrame = true;
        m_haveTip = true;
        m_tipTime = pose.time;
        m_tipMm = m_profile.trackerToBase * pose.positionMm;
    }
}

void ControlEngine::runPlanner()
{
    const auto step = m_planner.step({m_path, m_tipMm, m_targetKPa, m_plannerState});
    if (!step) {
        enterMode(LoopMode::Hold, Severity::Error, "planner", "planner refused to step: " + step.error());
        return;
    }
    const PlannerStep &s = step.value();
    m_targetKPa = s.pressureSetpointsKPa;
    m_sample.estimatedTipMm = s.estimatedTipMm;
    m_sample.errorMm = s.filteredErrorMm;
    if (s.goalReached) {
        m_sample.reachedGoal = long(m_plannerState.goalIndex);
        ++m_goalsReached;
        m_goalStarted = m_now;
    }
    m_plannerState = s.state;
    if (s.finished) {
        m_traceFinished = true;
        enterMode(LoopMode::Idle, Severity::Info, "trace-done",
                  format("trace done: {} goals reached, {} skipped", m_goalsReached, m_goalsSkipped));
    }
}

void ControlEngine::sendSetpoints(double dt)
{
    if (m_mode == LoopMode::EStop || m_mode == LoopMode::SafeHold)
        return; // the controller holds what it has; nothing new is sent
    const double ceiling = m_profile.limits.maxPressureKPa;
    const double maxDelta = m_profile.limits.maxPressureRateKPaPerS * dt;
    const Eigen::Vector3d before = m_sentKPa;
    for (int i = 0; i < 3; ++i) {
        const double wanted = std::clamp(m_targetKPa(i), 0.0, ceiling);
        m_sentKPa(i) += std::clamp(wanted - m_sentKPa(i), -maxDelta, maxDelta);
    }
    // Send on change, and at the heartbeat period anyway so the controller's view is fresh.
    const bool changed = (m_sentKPa - before).cwiseAbs().maxCoeff() > 1e-9;
    if (changed || devices::seconds(m_now - m_lastSend) * 1000.0 >= m_profile.limits.heartbeatPeriodMs) {
        m_bench.pressure->setSetpoints(m_sentKPa);
        m_lastSend = m_now;
    }
}

void ControlEngine::tick(Timestamp now)
{
    const auto workStart = std::chrono::steady_clock::now();
    const double dt = m_ticked ? std::max(0.0, devices::seconds(now - m_lastTick)) : 0.0;
    m_ticked = true;
    m_lastTick = now;
    m_now = now;
    m_sample.reachedGoal = -1;
    m_sample.skippedGoal = -1;

    if (m_estopRequested.exchange(false)) {
        m_bench.pressure->emergencyStop();
        enterMode(LoopMode::EStop, Severity::Error, "estop",
                  "E-STOP: pumps stopped and latched; reset to go on");
    }
    for (devices::Device *d : m_bench.all())
        d->poll(now);
    checkDevices();

    if (m_bench.pressure->state() == DeviceState::Streaming
        && devices::seconds(now - m_lastHeartbeat) * 1000.0 >= m_profile.limits.heartbeatPeriodMs) {
        m_bench.pressure->sendHeartbeat(++m_heartbeatSequence);
        m_lastHeartbeat = now;
    }

    readTracker();
    const double ageMs = m_haveTip ? devices::seconds(now - m_tipTime) * 1000.0
                                   : std::numeric_limits<double>::infinity();
    if (m_mode == LoopMode::Auto) {
        if (ageMs > m_profile.limits.trackerTimeoutMs) {
            enterMode(LoopMode::Hold, Severity::Warning, "tracker-stale",
                      m_haveTip ? format("tip data {} ms old (limit {} ms): automatic motion stopped",
                                         std::lround(ageMs), m_profile.limits.trackerTimeoutMs)
                                : std::string("no tip data from the tracker: automatic motion stopped"));
            m_staleHold = true;
            m_staleSince = now;
            m_freshFrames = 0;
        } else if (m_newFrame) {
            runPlanner();
        }
    } else if (m_mode == LoopMode::Hold && m_staleHold && m_newFrame) {
        const double outageMs = devices::seconds(now - m_staleSince) * 1000.0;
        if (outageMs > m_profile.limits.trackerAutoResumeMs) {
            m_staleHold = false;
            post(Severity::Warning, "tracker-back",
                 format("tip data is back after {} ms: resume by hand when it is safe", std::lround(outageMs)));
        } else if (++m_freshFrames >= 3) {
            m_staleHold = false;
            m_goalStarted = now;
            m_targetKPa = m_sentKPa;
            enterMode(LoopMode::Auto, Severity::Info, "tracker-back",
                      format("tip data back after a {} ms outage: tracing resumed", std::lround(outageMs)));
        }
    }
    if (m_mode == LoopMode::Auto && devices::seconds(now - m_goalStarted) > m_profile.limits.goalTimeoutS) {
        post(Severity::Warning, "goal-skipped",
             format("goal {} not reached within {} s: skipped", m_plannerState.goalIndex + 1,
                    m_profile.limits.goalTimeoutS));
        m_sample.skippedGoal = long(m_plannerState.goalIndex);
        ++m_goalsSkipped;
        ++m_plannerState.goalIndex;
        m_goalStarted = now;
        if (m_plannerState.goalIndex >= m_path.size()) {
            m_traceFinished = true;
            enterMode(LoopMode::Idle, Severity::Info, "trace-done",
                      format("trace done: {} goals reached, {} skipped", m_goalsReached, m_goalsSkipped));
        }
    }
    sendSetpoints(dt);

    const devices::PressureTelemetry t = m_bench.pressure->telemetry();
    m_sample.time = now;
    m_sample.mode = m_mode;
    m_sample.pumpState = t.state;
    m_sample.setpointKPa = m_sentKPa;
    for (int i = 0; i < 3; ++i) {
        m_sample.measuredKPa(i) = t.chambers[i].measuredKPa;
        m_sample.volumeUl(i) = t.chambers[i].volumeUl;
    }
    m_sample.tipValid = m_haveTip && ageMs <= m_profile.limits.trackerTimeoutMs;
    m_sample.tipMm = m_tipMm;
    m_sample.trackerAgeMs = std::isfinite(ageMs) ? ageMs : -1.0;
    m_sample.goalCount = m_path.size();
    m_sample.goalIndex = std::min(m_plannerState.goalIndex, m_path.empty() ? 0 : m_path.size() - 1);
    m_sample.goalMm = m_path.empty() ? Eigen::Vector3d::Zero() : m_path[m_sample.goalIndex];
    m_sample.tickMicros = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now()
                                                                    - workStart).count();
    if (m_samples)
        m_samples(m_sample);
}

} // namespace coil::app
