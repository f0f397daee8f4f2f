// SPDX-License-Identifier: BSD-3-Clause
#include "app/runtime/controlloop.h"

#include "app/runtime/sessionrecorder.h"

#include "app/calibration/torquecalibrate.h"

#include "core/format.h"
#include "core/procedure/torquepairs.h"
#include "devices/deviceregistry.h"
#include "devices/sim/simbench.h"

#include <QDateTime>

#include <QMetaObject>
#include <QTimer>

#include <algorithm>
#include <cmath>
#include <limits>

namespace coil::app {

namespace {

constexpr qint64 kSnapshotPeriodNs = 16'000'000; // ~60 Hz to the GUI
constexpr qint64 kTickNs = 1'000'000;            // 1 kHz
constexpr qint64 kDevicesPeriodNs = 500'000'000; // the devices panel, twice a second
constexpr qint64 kRenotifyNs = 250'000'000;       // an unread announcement is repeated after this
constexpr qint64 kTimingNotePeriodNs = 60'000'000'000; // the loop's timing into the session, once a minute
constexpr qint64 kCalibrationPeriodNs = 100'000'000; // a run's bench time, ten times a second
constexpr int kMaxTrackerPoses = 200;
constexpr double kVentedKPa = 1.0;             // as the anchor procedure judges a vented robot
// A steady hold: the handle's counts (ADC noise about 0.5 counts rms, one count 0.07 N·mm)
// may spread this much; readings this far beyond 8 robust SDs are spikes (a radio burst),
// as in alignTorqueLogs. The reference's: torquecalibrate.h.
constexpr double kMaxHoldCountsSpread = 4.0;
constexpr double kMinCountsOutlier = 3.0;

const char *calibrationName(CalibrationRequest::Kind kind)
{
    return kind == CalibrationRequest::Kind::Actuator ? "actuator calibration" : "tracker calibration";
}

} // namespace

std::string describeTiming(const LoopTiming &t)
{
    const DeadlineFigures &d = t.deadlines;
    return format("loop {} Hz, ticks late by p50 {} / p99 {} / max {} ms, {} missed in the last minute "
                  "({} in all); {}",
                  std::round(d.rateHz), std::round(d.lateP50Us / 10.0) / 100.0, std::round(d.lateP99Us / 10.0) / 100.0,
                  std::round(d.lateMaxUs / 10.0) / 100.0, d.missedPerMinute, d.missedTotal, t.realtime.describe());
}

void registerLoopMetaTypes()
{
    qRegisterMetaType<LoopSample>();
    qRegisterMetaType<LoopMessage>();
    qRegisterMetaType<std::vector<Eigen::Vector3d>>();
    qRegisterMetaType<Eigen::Vector3d>();
    qRegisterMetaType<std::vector<DeviceStatus>>();
    qRegisterMetaType<CalibrationRequest>();
    qRegisterMetaType<TorqueCaptureRequest>();
}

ControlLoop::ControlLoop(devices::BenchProfile profile, std::uint64_t seed)
    : m_profile(std::move(profile)), m_seed(seed)
{
    m_workMicros.reserve(1200);
}

ControlLoop::~ControlLoop()
{
    // Under the same lock stop() let go of the engine with, so that the hand-over from the
    // control thread is visible to every checker.
    QMutexLocker lock(&m_engineMutex);
    if (m_engine) // stop() normally has; then this only reads
        m_engine.reset();
}

LoopSample ControlLoop::latestSnapshot() const
{
    std::lock_guard lock(m_mailboxMutex);
    const_cast<ControlLoop *>(this)->m_snapshotNotified.store(false);
    return m_snapshot;
}

std::vector<LoopMessage> ControlLoop::takeMessages()
{
    std::lock_guard lock(m_mailboxMutex);
    m_messagesNotified.store(false);
    std::vector<LoopMessage> out;
    out.swap(m_messages);
    return out;
}

std::vector<DeviceStatus> ControlLoop::latestDevices() const
{
    std::lock_guard lock(m_mailboxMutex);
    const_cast<ControlLoop *>(this)->m_devicesNotified.store(false);
    return m_devices;
}

CalibrationProgress ControlLoop::latestCalibration() const
{
    std::lock_guard lock(m_mailboxMutex);
    const_cast<ControlLoop *>(this)->m_calibrationNotified.store(false);
    return m_calibration;
}

TorqueCapture ControlLoop::latestTorqueCapture() const
{
    std::lock_guard lock(m_mailboxMutex);
    const_cast<ControlLoop *>(this)->m_captureNotified.store(false);
    return m_capture;
}

void ControlLoop::post(const LoopMessage &message)
{
    {
        std::lock_guard lock(m_mailboxMutex);
        m_messages.push_back(message);
    }
    const qint64 now = m_clock.isValid() ? m_clock.nsecsElapsed() : 0;
    if (!m_messagesNotified.exchange(true) || now - m_messagesNotifiedNs > kRenotifyNs) {
        m_messagesNotifiedNs = now;
        emit messagesReady();
    }
}

void ControlLoop::emergencyStop()
{
    QMutexLocker lock(&m_engineMutex);
    if (m_engine)
        m_engine->requestEmergencyStop();
    else
        m_estopBeforeStart.store(true);
}

LoopTiming ControlLoop::timing() const
{
    std::lock_guard lock(m_timingMutex);
    return m_timing;
}

void ControlLoop::start()
{
    if (m_engine)
        return;
    auto bench = devices::DeviceRegistry::instance().create(m_profile, m_seed);
    if (!bench) {
        emit startFailed(QString::fromStdString(bench.error()));
        return;
    }
    // Messages and samples come from the engine on this thread; the signals queue them
    // across to the GUI thread (thread-bridging).
    auto engine = ControlEngine::create(
        std::move(bench).value(), m_profile,
        [this](const LoopMessage &m) { post(m); },
        [this](const LoopSample &s) {
            if (m_sink)
                m_sink(s);
        });
    if (!engine) {
        emit startFailed(QString::fromStdString(engine.error()));
        return;
    }
    if (m_recorder) {
        engine.value()->setRecorder(m_recorder);
        m_recorder->setMeta("start_utc_ms", std::to_string(QDateTime::currentMSecsSinceEpoch()));
        if (engine.value()->trackerRateHz() > 0.0)
            m_recorder->setMeta("tracker_rate_hz", number(engine.value()->trackerRateHz()));
    }
    // On this thread, before anything runs on it: the loop's scheduling and memory.
    m_realtime = requestRealtime();
    {
        std::lock_guard lock(m_timingMutex);
        m_timing.realtime = m_realtime;
    }
    m_clock.start();
    m_clockBaseNs = monotonicNs() - m_clock.nsecsElapsed();
    if (Status s = engine.value()->connect(devices::Timestamp(m_clock.nsecsElapsed())); !s) {
        emit startFailed(QString::fromStdString(s.error()));
        return;
    }
    {
        QMutexLocker lock(&m_engineMutex);
        m_engine = std::move(engine).value();
        if (m_estopBeforeStart.exchange(false))
            m_engine->requestEmergencyStop();
    }
    if (!m_pendingPath.empty()) {
        refuse("path", m_engine->setPath(std::move(m_pendingPath), std::move(m_pendingLandmarks)));
        m_pendingPath.clear();
        m_pendingLandmarks.clear();
    }
    if (m_pendingStandOffMm != 0.0)
        refuse("stand-off", m_engine->setStandOffMm(m_pendingStandOffMm));
    const bool granted = m_realtime.fifo && m_realtime.memoryLocked;
    const std::string scheduling = "control loop: " + m_realtime.describe();
    if (m_recorder)
        m_recorder->setMeta("realtime", m_realtime.describe());
    m_engine->note({{}, "timing", granted ? Severity::Info : Severity::Warning, "realtime", scheduling, {}});
    post(LoopMessage{devices::Timestamp(m_clock.nsecsElapsed()), granted ? Severity::Info : Severity::Warning,
                     "realtime", scheduling});
    // A zero-interval timer runs whenever this thread's queue is empty; tick() sleeps to
    // the next 1 ms deadline by the absolute clock (never more than a tick, so queued calls
    // wait less than one) and then ticks. Deadlines advance by exactly 1 ms: the rate is
    // 1 kHz, not 1 kHz less whatever a relative sleep loses to rounding and work.
    m_timer = new QTimer(this);
    m_timer->setInterval(0);
    connect(m_timer, &QTimer::timeout, this, &ControlLoop::tick);
    m_timer->start();
    m_nextTickNs = m_clock.nsecsElapsed() + kTickNs;
    emit started();
}

void ControlLoop::stop()
{
    if (m_timer) {
        m_timer->stop();
        delete m_timer;
        m_timer = nullptr;
    }
    m_calibrationRun.reset();
    if (!m_engine)
        return;
    if (const LoopTiming t = timing(); t.measured)
        noteTiming(t); // the session's last word on the loop's time
    // Vent before letting go: the heartbeat must go on meanwhile, or the controller's
    // watchdog would halt and hold the chambers half-full. The E-stop stays reachable.
    m_engine->startVent();
    constexpr qint64 kVentLimitNs = 10'000'000'000;
    const qint64 started = m_clock.nsecsElapsed();
    while (!m_engine->ventDone() && m_clock.nsecsElapsed() - started < kVentLimitNs) {
        QThread::usleep(1000);
        const qint64 now = m_clock.nsecsElapsed();
        m_engine->tick(devices::Timestamp(now));
        publishSnapshot(now, m_engine->sample()); // the vent in the window, as it goes
    }
    if (!m_engine->ventDone())
        post(LoopMessage{devices::Timestamp(m_clock.nsecsElapsed()), Severity::Error, "vent",
                         "the chambers did not vent within 10 s: check the pumps"});
    m_engine->shutdown();
    {
        QMutexLocker lock(&m_engineMutex);
        m_engine.reset();
    }
    emit stopped();
}

void ControlLoop::tick()
{
    qint64 now = m_clock.nsecsElapsed();
    if (now < m_nextTickNs) {
        sleepUntilNs(m_clockBaseNs + std::min(m_nextTickNs, now + kTickNs));
        now = m_clock.nsecsElapsed();
        if (now < m_nextTickNs)
            return;
    }
    // Deadlines that passed with no tick are missed, not made up in a burst: the next is
    // the first one still ahead, in phase with those before.
    const qint64 deadline = m_nextTickNs;
    const qint64 missed = (now - deadline) / kTickNs;
    m_nextTickNs = deadline + (missed + 1) * kTickNs;
    m_engine->tick(devices::Timestamp(now));
    tickCalibration(now);
    tickTorqueCapture(now);
    const LoopSample &sample = m_engine->sample();
    m_workMicros.push_back(sample.tickMicros);
    if (m_deadlines.record(m_clockBaseNs + deadline, m_clockBaseNs + now, std::uint64_t(missed))) {
        LoopTiming t;
        t.deadlines = m_deadlines.figures();
        t.rateHz = t.deadlines.rateHz;
        t.p50WorkMicros = percentile(m_workMicros, 0.5);
        t.p99WorkMicros = percentile(m_workMicros, 0.99);
        t.maxWorkMicros = *std::max_element(m_workMicros.begin(), m_workMicros.end());
        t.ticks = t.deadlines.ticks;
        t.realtime = m_realtime;
        t.measured = true;
        {
            std::lock_guard lock(m_timingMutex);
            m_timing = t;
        }
        m_workMicros.clear();
        if (now - m_timingNotedNs >= kTimingNotePeriodNs) {
            m_timingNotedNs = now;
            noteTiming(t);
        }
    }
    if (now - m_lastDevicesNs >= kDevicesPeriodNs) {
        m_lastDevicesNs = now;
        if (m_recorder)
            if (auto error = m_recorder->takeError())
                post(LoopMessage{devices::Timestamp(now), Severity::Error, "recording", *error});
        std::vector<DeviceStatus> devices = m_engine->deviceStatuses();
        {
            std::lock_guard lock(m_mailboxMutex);
            m_devices = std::move(devices);
        }
        if (!m_devicesNotified.exchange(true) || now - m_devicesNotifiedNs > kRenotifyNs) {
            m_devicesNotifiedNs = now;
            emit devicesReady();
        }
    }
    publishSnapshot(now, sample);
}

void ControlLoop::noteTiming(const LoopTiming &t)
{
    const DeadlineFigures &d = t.deadlines;
    const std::string json = format("{{\"rateHz\": {}, \"lateP50Us\": {}, \"lateP99Us\": {}, \"lateMaxUs\": {}, "
                                    "\"missed\": {}, \"missedPerMinute\": {}, \"missedTotal\": {}, \"ticks\": {}, "
                                    "\"workP99Us\": {}}}",
                                    d.rateHz, d.lateP50Us, d.lateP99Us, d.lateMaxUs, d.missed, d.missedPerMinute,
                                    d.missedTotal, d.ticks, t.p99WorkMicros);
    m_engine->note({{}, "timing", Severity::Info, "loop", describeTiming(t), json});
}

void ControlLoop::publishSnapshot(qint64 now, const LoopSample &sample)
{
    if (now - m_lastSnapshotNs < kSnapshotPeriodNs)
        return;
    m_lastSnapshotNs = now;
    {
        std::lock_guard lock(m_mailboxMutex);
        m_snapshot = sample;
    }
    // Announce again when the last announcement has gone unread for a while: a reader
    // that connected late must still hear of new snapshots. At most 4 a second then.
    if (!m_snapshotNotified.exchange(true) || now - m_snapshotNotifiedNs > kRenotifyNs) {
        m_snapshotNotifiedNs = now;
        emit snapshotReady();
    }
}

void ControlLoop::refuse(const char *what, const Status &status)
{
    if (status)
        return;
    const LoopMessage m{devices::Timestamp(m_clock.nsecsElapsed()), Severity::Warning, "refused",
                        std::string(what) + ": " + status.error()};
    if (m_engine)
        m_engine->note({{}, "message", m.severity, m.cause, m.text, {}});
    post(m);
}

void ControlLoop::setPath(const std::vector<Eigen::Vector3d> &goalsMm)
{
    setPathAndLandmarks(goalsMm, {});
}

void ControlLoop::setPathAndLandmarks(const std::vector<Eigen::Vector3d> &goalsMm,
                                      const std::vector<Eigen::Vector3d> &landmarksMm)
{
    if (m_engine) {
        refuse("path", m_engine->setPath(goalsMm, landmarksMm));
    } else { // kept for start(): a path loaded before the bench is up
        m_pendingPath = goalsMm;
        m_pendingLandmarks = landmarksMm;
    }
}

void ControlLoop::setStandOffMm(double mm)
{
    if (m_engine)
        refuse("stand-off", m_engine->setStandOffMm(mm));
    else
        m_pendingStandOffMm = mm;
}

void ControlLoop::traceWith(ContactPolicy policy)
{
    if (!m_engine || refusedForCalibration("start"))
        return;
    const Status s = m_engine->startTrace(policy);
    if (!m_engine->refusedForClearance()) // that refusal has its own message
        refuse("start", s);
}

void ControlLoop::startTrace()
{
    traceWith(ContactPolicy::KeepClear);
}

void ControlLoop::startTraceAllowingContact()
{
    traceWith(ContactPolicy::AllowContact);
}

void ControlLoop::pause()
{
    if (m_engine)
        m_engine->pause();
}

void ControlLoop::resume()
{
    if (m_engine && !refusedForCalibration("resume"))
        refuse("resume", m_engine->resume());
}

void ControlLoop::requestSetpoints(const Eigen::Vector3d &pressuresKPa)
{
    if (m_engine && !refusedForCalibration("set points"))
        refuse("set points", m_engine->requestSetpoints(pressuresKPa));
}

void ControlLoop::resetEmergencyStop()
{
    if (m_engine)
        refuse("reset", m_engine->resetEmergencyStop());
}

void ControlLoop::goToTargetWith(int n, ContactPolicy policy)
{
    if (!m_engine || refusedForCalibration("go to target"))
        return;
    const Status s = m_engine->goToTarget(n, policy);
    if (!m_engine->refusedForClearance())
        refuse("go to target", s);
}

void ControlLoop::goToTarget(int n)
{
    goToTargetWith(n, ContactPolicy::KeepClear);
}

void ControlLoop::goToTargetAllowingContact(int n)
{
    goToTargetWith(n, ContactPolicy::AllowContact);
}

void ControlLoop::requestProcedure(ProcedureState to)
{
    if (m_engine && !refusedForCalibration("procedure"))
        refuse("procedure", m_engine->requestProcedure(to));
}

void ControlLoop::ventChambers()
{
    if (m_engine && !refusedForCalibration("vent"))
        refuse("vent", m_engine->ventChambers());
}

void ControlLoop::abortProcedure()
{
    if (m_engine)
        m_engine->abortProcedure("operator abort");
}

void ControlLoop::turnSimulatedHandle(bool turning)
{
    if (m_engine)
        refuse("handle", m_engine->turnSimulatedHandle(turning));
}

void ControlLoop::enterManual()
{
    if (m_engine && !refusedForCalibration("manual"))
        refuse("manual", m_engine->enterManual());
}

void ControlLoop::leaveManual()
{
    if (m_engine)
        m_engine->leaveManual();
}

void ControlLoop::jog(const Eigen::Vector3d &deltaMm)
{
    if (m_engine && !refusedForCalibration("jog"))
        refuse("jog", m_engine->jog(deltaMm));
}

void ControlLoop::startJog(const Eigen::Vector3d &stepMm)
{
    if (m_engine && !refusedForCalibration("jog"))
        refuse("jog", m_engine->startJog(stepMm));
}

void ControlLoop::stopForQuit()
{
    if (m_engine)
        m_engine->note({{}, "quit", Severity::Warning, "quit",
                        format("quit with the bench live, in {}: stopping and venting before closing",
                               toString(m_engine->mode())),
                        {}});
    stop();
}

void ControlLoop::stopJog()
{
    if (m_engine)
        m_engine->stopJog();
}

void ControlLoop::setExpertChambers(bool on)
{
    if (m_engine && !refusedForCalibration("expert"))
        refuse("expert", m_engine->setExpertChambers(on));
}

void ControlLoop::stepChamber(int chamber, double deltaKPa)
{
    if (m_engine && !refusedForCalibration("chamber"))
        refuse("chamber", m_engine->stepChamber(chamber, deltaKPa));
}

bool ControlLoop::refusedForCalibration(const char *what)
{
    if (!m_calibrationRun)
        return false;
    refuse(what, Error{format("refused while the {} runs (cancel it in its window first)",
                              calibrationName(m_calibrationState.request.kind))});
    return true;
}

std::string calibrationRefusal(LoopMode mode, ProcedureState procedure, double maxMeasuredKPa)
{
    switch (mode) {
    case LoopMode::Auto: return "a trace or a target is under way: let it finish first";
    case LoopMode::Hold: return "a trace or a target is paused (Hold): let it finish, or E-stop and reset, first";
    case LoopMode::Manual: return "manual control is on: leave it first";
    case LoopMode::EStop:
    case LoopMode::SafeHold: return format("the loop is in {}: make the bench safe and reset first", toString(mode));
    case LoopMode::Idle: break;
    }
    // Between anchors (or after an Abort, once reset) the robot is free; during one it is not.
    switch (procedure) {
    case ProcedureState::Idle:
    case ProcedureState::Ready:
    case ProcedureState::Planned:
    case ProcedureState::Verify:
    case ProcedureState::Done: return {};
    case ProcedureState::SafeHold:
        // After an Abort the tip may still be on the plate, an anchor in it: vented first.
        if (maxMeasuredKPa > kVentedKPa)
            return format("the anchor procedure was aborted with the chambers at up to {} kPa: vent them (Vent) "
                          "first",
                          fixed(maxMeasuredKPa, 1));
        return {};
    default: return format("the anchor procedure is in {}: finish this anchor or abort it first", toString(procedure));
    }
}

void ControlLoop::startCalibration(const CalibrationRequest &request)
{
    // A refusal is a run that failed at once (the wizard says why), unless one is under way.
    auto refused = [this, &request](const std::string &why) {
        refuse("calibration", Error{why});
        if (m_calibrationRun)
            return;
        const std::uint64_t id = m_calibrationState.id + 1;
        m_calibrationState = {};
        m_calibrationState.id = id;
        m_calibrationState.request = request;
        m_calibrationState.state = CalibrationProgress::State::Failed;
        m_calibrationState.failure = "refused: " + why;
        publishCalibration(m_clock.nsecsElapsed());
    };
    if (!m_engine)
        return refused("the bench is not running");
    if (m_calibrationRun)
        return refused(format("the {} is already running", calibrationName(m_calibrationState.request.kind)));
    if (const std::string why = calibrationRefusal(m_engine->mode(), m_engine->procedure().state(),
                                                   m_engine->sample().measuredKPa.maxCoeff()); !why.empty())
        return refused(why);
    const double ceiling = m_profile.limits.maxPressureKPa;
    CalibrationSetup setup;
    std::string what;
    if (request.kind == CalibrationRequest::Kind::Actuator) {
        if (!std::isfinite(request.maxKPa) || request.maxKPa > ceiling || request.maxKPa < kMinActuatorSweepKPa)
            return refused(format("a sweep to {} kPa: it must be from {} kPa up to the ceiling, {} kPa",
                                  request.maxKPa, kMinActuatorSweepKPa, ceiling));
        setup = actuatorCalibrationSetup(request.maxKPa);
        what = format("actuator calibration: all chambers together, then each alone and in pairs, up to {} kPa",
                      request.maxKPa);
    } else {
        if (request.poses < kMinTrackerPoses || request.poses > kMaxTrackerPoses)
            return refused(format("{} poses: a registration takes {} to {}", request.poses, kMinTrackerPoses,
                                  kMaxTrackerPoses));
        setup = trackerCalibrationSetup(m_profile, request.poses);
        what = format("tracker calibration: {} poses", request.poses);
    }
    m_calibrationRun = std::make_unique<CalibrationRun>(setup.plan, m_profile, setup.timing, setup.enough, setup.kind);
    const std::uint64_t id = m_calibrationState.id + 1;
    m_calibrationState = {};
    m_calibrationState.id = id;
    m_calibrationState.request = request;
    m_calibrationState.state = CalibrationProgress::State::Watching;
    m_calibrationPublishedHolds = 0;
    m_engine->note({{}, "run", Severity::Info, "start", what, {}});
    post(LoopMessage{devices::Timestamp(m_clock.nsecsElapsed()), Severity::Info, "calibration",
                     what + ": watching the plate first"});
    publishCalibration(m_clock.nsecsElapsed());
}

void ControlLoop::cancelCalibration()
{
    if (!m_calibrationRun)
        return;
    const CalibrationRun &run = *m_calibrationRun;
    m_calibrationState.state = CalibrationProgress::State::Cancelled;
    m_calibrationState.failure = run.plan().empty()
                                     ? std::string("cancelled before the first hold")
                                     : format("cancelled at hold {} of {}", run.holdIndex() + 1, run.plan().size());
    const std::string text = format("{}: {}; the chambers hold their pressures (Control → Vent chambers lets them "
                                    "down); nothing was written",
                                    calibrationName(m_calibrationState.request.kind), m_calibrationState.failure);
    m_engine->note({{}, "run", Severity::Info, "end", text, {}});
    post(LoopMessage{devices::Timestamp(m_clock.nsecsElapsed()), Severity::Info, "calibration", text});
    m_calibrationRun.reset();
    publishCalibration(m_clock.nsecsElapsed());
}

void ControlLoop::tickCalibration(qint64 now)
{
    if (!m_calibrationRun)
        return;
    CalibrationRun &run = *m_calibrationRun;
    run.tick(*m_engine, devices::Timestamp(now));
    using State = CalibrationProgress::State;
    CalibrationProgress &p = m_calibrationState;
    const State was = p.state;
    p.state = run.done() ? State::Done : run.failed() ? State::Failed : run.plan().empty() ? State::Watching
                                                                                           : State::Running;
    p.holdIndex = run.holdIndex();
    p.holdCount = run.plan().size();
    p.benchTimeS = run.benchTimeS();
    const bool changed = p.state != was || run.observations().size() != m_calibrationPublishedHolds
                         || run.notes().size() != p.notes.size() || run.plan().size() != p.plan.size();
    if (!changed && !run.finished() && now - m_calibrationPublishedNs < kCalibrationPeriodNs)
        return;
    p.observations = run.observations();
    p.plan = run.plan();
    p.notes = run.notes();
    p.clearanceChecked = run.clearanceChecked();
    m_calibrationPublishedHolds = p.observations.size();
    if (run.finished()) {
        const char *name = calibrationName(p.request.kind);
        std::string text;
        if (run.done()) {
            text = format("{} done: {} holds in {} s of bench time; the chambers vent", name, p.observations.size(),
                          fixedSeconds(p.benchTimeS));
        } else {
            p.stoppedByEStop = m_engine->mode() == LoopMode::EStop;
            p.failure = run.failure();
            text = format("{} {}: {}; nothing was written", name, p.stoppedByEStop ? "stopped" : "failed", p.failure);
        }
        m_engine->note({{}, "run", Severity::Info, "end", text, {}});
        post(LoopMessage{devices::Timestamp(now), run.done() ? Severity::Info : Severity::Warning, "calibration", text});
        m_calibrationRun.reset();
        if (p.state == State::Done)
            refuse("vent", m_engine->ventChambers());
    }
    publishCalibration(now);
}

void ControlLoop::publishCalibration(qint64 now)
{
    m_calibrationPublishedNs = now;
    {
        std::lock_guard lock(m_mailboxMutex);
        m_calibration = m_calibrationState;
    }
    // As the snapshots: announced once until read, again if unread for a while.
    if (!m_calibrationNotified.exchange(true) || now - m_calibrationNotifiedNs > kRenotifyNs) {
        m_calibrationNotifiedNs = now;
        emit calibrationReady();
    }
}

void ControlLoop::captureTorqueHold(const TorqueCaptureRequest &request)
{
    const qint64 now = m_clock.isValid() ? m_clock.nsecsElapsed() : 0;
    auto refused = [this, &request, now](const std::string &why) {
        refuse("torque capture", Error{why});
        if (m_captureState.state == TorqueCapture::State::Capturing)
            return; // that capture goes on
        const std::uint64_t id = m_captureState.id + 1;
        m_captureState = {};
        m_captureState.id = id;
        m_captureState.request = request;
        m_captureState.state = TorqueCapture::State::Failed;
        m_captureState.failure = "refused: " + why;
        publishTorqueCapture(now);
    };
    if (!m_engine)
        return refused("the bench is not running");
    if (m_captureState.state == TorqueCapture::State::Capturing)
        return refused("a hold is already being captured: wait for it");
    if (!m_engine->hasTorqueHandle())
        return refused("the bench has no torque handle");
    if (m_calibrationRun)
        return refused(format("the {} is running: wait for it or cancel it", calibrationName(m_calibrationState.request.kind)));
    // The handle drives an anchor from its loading until it is in; between anchors, after
    // the last and after an Abort it is free for the fixture.
    if (const ProcedureState p = m_engine->procedure().state(); anchorInWork(p))
        return refused(format("the anchor procedure is in {}: the handle is in use (finish this anchor or abort "
                              "it first)",
                              toString(p)));
    devices::SimBench *sim = m_engine->simulation();
    if (request.applyFixture) {
        if (!sim)
            return refused("a fixture torque is set by hand on a real bench: give the reference typed or from a file");
        if (!std::isfinite(request.fixtureNmm) || std::abs(request.fixtureNmm) > kMaxFixtureTorqueNmm)
            return refused(format("a fixture torque of {} N·mm: it must be within ±{} N·mm", request.fixtureNmm,
                                  kMaxFixtureTorqueNmm));
        sim->handle().applyFixtureTorque(request.fixtureNmm);
    }
    if (sim)
        sim->handle().takeReferenceSamples(); // what came before the hold is not of it
    const std::uint64_t id = m_captureState.id + 1;
    m_captureState = {};
    m_captureState.id = id;
    m_captureState.request = request;
    m_captureState.state = TorqueCapture::State::Capturing;
    m_captureStartNs = now;
    m_captureCounts.clear();
    m_captureReference.clear();
    m_engine->note({{}, "command", Severity::Info, "torque-capture",
                    request.applyFixture ? format("fixture at {} N·mm", request.fixtureNmm) : std::string("hold"), {}});
    publishTorqueCapture(now);
}

void ControlLoop::releaseTorqueFixture()
{
    if (!m_engine)
        return;
    const qint64 now = m_clock.nsecsElapsed();
    if (m_captureState.state == TorqueCapture::State::Capturing)
        finishTorqueCapture(now, "the handle was taken out of the fixture");
    if (devices::SimBench *sim = m_engine->simulation(); sim && sim->handle().inFixture()) {
        sim->handle().releaseFixture();
        sim->handle().takeReferenceSamples();
    }
}

void ControlLoop::tickTorqueCapture(qint64 now)
{
    devices::SimBench *sim = m_engine->simulation();
    std::vector<devices::ReferenceTorqueSample> reference;
    if (sim && sim->handle().inFixture())
        reference = sim->handle().takeReferenceSamples(); // drained on every tick: bounded
    if (m_captureState.state != TorqueCapture::State::Capturing)
        return;
    const qint64 settleNs = qint64(kTorqueCaptureSettleS * 1e9);
    const qint64 endNs = settleNs + qint64(kTorqueCaptureHoldS * 1e9);
    if (now - m_captureStartNs < settleNs)
        return;
    for (const devices::TorqueSample &s : m_engine->torqueSamples())
        m_captureCounts.push_back(double(s.hallCounts));
    for (const devices::ReferenceTorqueSample &r : reference)
        m_captureReference.push_back(r.torqueNmm);
    if (now - m_captureStartNs >= endNs)
        finishTorqueCapture(now);
}

void ControlLoop::finishTorqueCapture(qint64 now, std::string failure)
{
    TorqueCapture &c = m_captureState;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    c.referenceNmm = c.referenceSpreadNmm = nan;
    if (failure.empty()) {
        if (auto counts = steadyHold(m_captureCounts, kMaxHoldCountsSpread, kMinCountsOutlier); !counts) {
            failure = "the handle's counts: " + counts.error();
        } else {
            c.countsMean = counts.value().mean;
            c.countsSpread = counts.value().stdDev;
            c.countsReadings = counts.value().readings;
            c.countsOutliers = counts.value().outliers;
        }
    }
    if (failure.empty() && m_engine->simulation() && m_engine->simulation()->handle().inFixture()) {
        if (auto ref = steadyHold(m_captureReference, kMaxReferenceHoldSpreadNmm, kMinReferenceOutlierNmm); !ref) {
            failure = "the reference sensor: " + ref.error();
        } else {
            c.referenceNmm = ref.value().mean;
            c.referenceSpreadNmm = ref.value().stdDev;
            c.referenceReadings = ref.value().readings;
        }
    }
    c.state = failure.empty() ? TorqueCapture::State::Done : TorqueCapture::State::Failed;
    c.failure = failure;
    const std::string text
        = failure.empty()
              ? format("torque hold captured: {} ± {} counts ({} readings, {} spikes left out){}",
                       fixed(c.countsMean, 1), fixed(c.countsSpread, 1), c.countsReadings, c.countsOutliers,
                       std::isnan(c.referenceNmm) ? std::string()
                                                  : format(", reference {} ± {} N·mm", fixed(c.referenceNmm, 2),
                                                           fixed(c.referenceSpreadNmm, 2)))
              : "torque hold not captured: " + failure;
    m_engine->note({{}, "run", Severity::Info, "torque-capture", text, {}});
    post(LoopMessage{devices::Timestamp(now), failure.empty() ? Severity::Info : Severity::Warning, "calibration", text});
    m_captureCounts.clear();
    m_captureReference.clear();
    publishTorqueCapture(now);
}

void ControlLoop::publishTorqueCapture(qint64 now)
{
    {
        std::lock_guard lock(m_mailboxMutex);
        m_capture = m_captureState;
    }
    if (!m_captureNotified.exchange(true) || now - m_captureNotifiedNs > kRenotifyNs) {
        m_captureNotifiedNs = now;
        emit torqueCaptureReady();
    }
}

ControlThread::ControlThread(devices::BenchProfile profile, std::uint64_t seed)
    : m_loop(new ControlLoop(std::move(profile), seed))
{
    registerLoopMetaTypes();
    m_thread.setObjectName(QStringLiteral("coilpilot-control"));
    m_loop->moveToThread(&m_thread);
}

void ControlThread::start()
{
    m_thread.start(QThread::TimeCriticalPriority);
    QMetaObject::invokeMethod(m_loop, &ControlLoop::start, Qt::QueuedConnection);
}

ControlThread::~ControlThread()
{
    if (m_thread.isRunning()) {
        QMetaObject::invokeMethod(m_loop, &ControlLoop::stop, Qt::BlockingQueuedConnection);
        m_thread.quit();
        m_thread.wait();
    }
    delete m_loop; // its thread has ended: nothing else can touch it now
}

} // namespace coil::app
