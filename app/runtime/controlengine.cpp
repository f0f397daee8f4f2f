// SPDX-License-Identifier: BSD-3-Clause
#include "app/runtime/controlengine.h"

#include "devices/sim/simbench.h"
#include "app/runtime/sessionjson.h"
#include "app/runtime/sessionrecorder.h"

#include "core/format.h"
#include "core/model/workspace.h"

#include <QJsonDocument>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <array>
#include <limits>

namespace coil::app {

using devices::DeviceState;

namespace {

constexpr double kPlateWindowS = 2.0;       // averages out beats down to 30 per minute
constexpr double kMaxTickS = 0.005;         // a stall does not buy a bigger slew step
constexpr double kTelemetryTimeoutMs = 250; // the controller reports at 100 Hz
// Within this of the plate surface the tip counts as in contact: the tracker's noise
// (0.3 mm) and latency would otherwise flicker the decision at first touch.
constexpr double kContactGapMm = 1.0;
// Automatic motion closes on its first goal (the path's first point, a projected target)
// along a straight line at this speed, not in one jump: from rest, the chambers' lag
// through the stiction band would otherwise be learnt as model error and the tip overshoot
// by 6 mm, into the plate's swept volume.
constexpr double kApproachSpeedMmPerS = 10.0;
// After a short tracker outage, tracing resumes once the tip data has been fresh this long:
// three frames at the Aurora's 40 Hz, two at 20 Hz (a time, not a count of frames).
constexpr double kFreshBeforeResumeS = 0.05;
// The adapted model goes into the session this often while it learns.
constexpr Timestamp kModelRecordInterval = std::chrono::seconds(2);
// A skipped goal is checked against the adapted model with this many goals after it (each an
// inverse kinematics solve from the one before: 23 µs for the 21 when they are reachable, 411 µs
// when they are beyond it, bench_core's BM_AdaptedReachCheck: within the 1 ms tick, once per
// goal skipped), and is beyond its reach when the tip stays this far from it.
constexpr std::size_t kReachLookahead = 20;
constexpr double kBeyondReachMm = 0.25;

} // namespace

Result<std::unique_ptr<ControlEngine>> ControlEngine::create(devices::Bench bench,
                                                            const devices::BenchProfile &profile,
                                                            MessageSink messages, SampleSink samples)
{
    if (!bench.pressure || !bench.tracker)
        return Error{"the bench needs a pressure controller and a tracker"};
    auto model = devices::nominalModel(profile);
    if (!model)
        return Error{model.error()};
    auto planner = PathPlanner::create(model.value().balloon, model.value().kinematics, profile.planner);
    if (!planner)
        return Error{planner.error()};
    return std::unique_ptr<ControlEngine>(new ControlEngine(std::move(bench), profile, planner.value(),
                                                            model.value().balloon, model.value().kinematics,
                                                            std::move(messages), std::move(samples)));
}

ControlEngine::ControlEngine(devices::Bench bench, const devices::BenchProfile &profile,
                             PathPlanner planner, BalloonModel balloon, Kinematics kinematics,
                             MessageSink messages, SampleSink samples)
    : m_bench(std::move(bench))
    , m_profile(profile)
    , m_planner(std::move(planner))
    , m_balloon(std::move(balloon))
    , m_kinematics(std::move(kinematics))
    , m_messages(std::move(messages))
    , m_samples(std::move(samples))
    , m_procedure(AnchorMedium::EF30, 9,
                  [this](Severity severity, const char *cause, std::string text) { post(severity, cause, std::move(text)); })
{
    m_procedure.setSimulation(m_bench.sim.get());
    // The profile's pairs were checked when it was read.
    if (!m_profile.torqueCalibration.pairs.empty())
        if (auto fitted = TorqueCalibration::fit(m_profile.torqueCalibration.pairs, m_profile.torqueCalibration.degree))
            m_procedure.setCalibration(std::move(fitted).value());
}

ControlEngine::~ControlEngine() = default;

void ControlEngine::post(Severity severity, const char *cause, std::string text)
{
    if (m_recorder)
        m_recorder->event({m_now, "message", severity, cause, text, {}});
    if (m_messages)
        m_messages(LoopMessage{m_now, severity, cause, std::move(text)});
}

void ControlEngine::note(devices::SessionEvent event)
{
    if (!m_recorder)
        return;
    event.time = m_now;
    m_recorder->event(std::move(event));
}

void ControlEngine::recordCommand(const char *command, std::string detail)
{
    if (m_recorder)
        m_recorder->event({m_now, "command", Severity::Info, command, std::move(detail), {}});
}

void ControlEngine::recordProcedure()
{
    if (!m_recorder)
        return;
    const auto &history = m_procedure.machine().history();
    for (; m_recordedTransitions < history.size(); ++m_recordedTransitions) {
        const ProcedureTransition &t = history[m_recordedTransitions];
        m_recorder->event({t.time, "transition", Severity::Info, toString(t.to),
                           format("{} → {}{}: {}", toString(t.from), toString(t.to),
                                  t.anchor >= 0 ? format(" (anchor {})", t.anchor + 1) : std::string(), t.cause),
                           std::string(R"({"from":")") + toString(t.from) + R"(","to":")" + toString(t.to)
                               + R"(","anchor":)" + std::to_string(t.anchor) + "}"});
    }
    const auto &anchors = m_procedure.anchors();
    for (; m_recordedAnchors < anchors.size(); ++m_recordedAnchors) {
        const AnchorRecord &a = anchors[m_recordedAnchors];
        m_recorder->event({a.implantedAt, "anchor", Severity::Info, "implanted",
                           format("anchor {} implanted at target {}", a.anchor + 1, a.target + 1), anchorJson(a)});
    }
}

void ControlEngine::recordTick()
{
    devices::TickRecord r;
    r.sample = m_sample;
    devices::DeviceReadings &d = r.readings;
    const std::pair<const char *, devices::Device *> roles[] = {
        {"pressure", m_bench.pressure.get()}, {"tracker", m_bench.tracker.get()},
        {"torque", m_bench.torque.get()}, {"stage", m_bench.stage.get()}};
    for (const auto &[role, device] : roles)
        if (device)
            d.states.push_back({role, {device->state(), device->faultReason()}});
    if (m_bench.pressure)
        d.telemetry = m_bench.pressure->telemetry();
    if (m_bench.tracker)
        for (const std::string *tool : {&m_profile.tipTool, &m_profile.referenceTool})
            d.poses.emplace_back(*tool, m_bench.tracker->latest(*tool));
    d.torque = m_torqueSamples;
    if (m_bench.torque)
        d.batteryPercent = m_bench.torque->batteryPercent();
    if (m_bench.sim)
        r.truth = devices::GroundTruth{m_bench.sim->trueToolTipBaseMm(), m_bench.sim->contactForceN()};
    m_recorder->record(std::move(r));
}

void ControlEngine::enterMode(LoopMode mode, Severity severity, const char *cause, std::string text)
{
    // A new cause is always recorded; the same cause again, in the same mode, is not.
    if (m_mode == mode && m_modeCause == cause)
        return;
    if (mode != LoopMode::Hold)
        m_staleHold = false;
    m_pending.reset(); // any change of mode overrides a run still waiting for the plate
    m_offPathS = 0.0;
    if (mode == LoopMode::Manual && m_mode != LoopMode::Manual)
        m_manualBandWarned = false;
    // A Hold keeps what it paused; every other mode discards it (an E-stop, a reset, a new run).
    if (mode == LoopMode::Hold && !m_paused && (m_mode == LoopMode::Auto || m_mode == LoopMode::Manual))
        m_paused = PausedRun{m_mode, m_mode == LoopMode::Auto ? m_target : -1};
    else if (mode != LoopMode::Hold)
        m_paused.reset();
    if (mode != LoopMode::Manual)
        m_jogHold.reset();
    if (mode == LoopMode::Auto && m_approaching) {
        // (Re)starting the approach: from where the tip is now, not from where it was.
        m_approachGoalMm = m_tipMm;
        m_approachUpdated = m_now;
    } else if (mode != LoopMode::Hold) {
        m_approaching = false;
    }
    if (mode == LoopMode::Hold || mode == LoopMode::SafeHold)
        freezeSetpoints();
    m_mode = mode;
    m_modeCause = cause;
    m_modeText = text;
    post(severity, cause, std::move(text));
}

std::string ControlEngine::whyNoTip() const
{
    const std::string prefix = "no fresh tip data from the tracker: ";
    devices::Device &tracker = *m_bench.tracker;
    if (tracker.state() != DeviceState::Streaming)
        return prefix + "the tracker is " + toString(tracker.state())
               + (tracker.faultReason().empty() ? std::string() : " (" + tracker.faultReason() + ")");
    const devices::ToolPose pose = m_bench.tracker->latest(m_profile.tipTool);
    const std::string tool = "the tip sensor \"" + m_profile.tipTool + "\"";
    switch (pose.status) {
    case devices::PoseStatus::Missing: return prefix + tool + " is not seen (out of view, or its cable is unplugged)";
    case devices::PoseStatus::OutOfVolume: return prefix + tool + " is outside the tracker's measurement volume";
    case devices::PoseStatus::Disabled: return prefix + tool + " is not reported by the tracker (check the profile's tipTool)";
    case devices::PoseStatus::Valid: break;
    }
    if (!pose.positionMm.allFinite())
        return prefix + tool + " is reported at a position that is not a number";
    if (!m_haveTip)
        return prefix + tool + " has given no pose yet";
    return prefix + format("the last pose of {} is {} ms old (the limit is {} ms)", tool,
                           std::lround(seconds(m_now - m_tipTime) * 1000.0), m_profile.limits.trackerTimeoutMs);
}

void ControlEngine::freezeSetpoints()
{
    // Holding means holding what was sent: nothing left to slew toward.
    m_targetKPa = m_sentKPa;
}

void ControlEngine::safetyEvent(const char *cause, std::string text)
{
    if (m_mode == LoopMode::EStop) {
        if (m_modeCause.find(cause) == std::string::npos) {
            m_modeCause += std::string(" ") + cause;
            post(Severity::Error, cause, std::move(text) + " (in E-STOP)");
        }
        return;
    }
    enterMode(LoopMode::SafeHold, Severity::Error, cause, std::move(text));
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

void ControlEngine::startVent()
{
    if (m_mode == LoopMode::EStop || m_bench.pressure->state() != DeviceState::Streaming)
        return;
    // A trace or a jog under way is stopped first, with nothing left to resume. Left in Auto, a
    // quit in the middle of a trace went on stepping the planner as the robot sagged: the
    // session ended on a false off-path error ("the robot is not following its model"), the
    // model learnt from the sag (a shift moved 0.07 mm in the 1.6 s of the vent), and the
    // Hold it ended in offered a resume.
    if (m_mode == LoopMode::Auto || m_mode == LoopMode::Manual) {
        enterMode(LoopMode::Hold, Severity::Warning, "vent-stop",
                  std::string(m_mode == LoopMode::Auto ? "automatic motion" : "manual control")
                      + " stopped to vent the chambers before the bench is let go");
        m_paused.reset();
    }
    m_bench.pressure->vent();
    m_venting = true;
    m_targetKPa.setZero();
    m_sentKPa.setZero();
}

Status ControlEngine::ventChambers()
{
    recordCommand("vent");
    if (m_mode != LoopMode::Idle && m_mode != LoopMode::Hold)
        return Error{format("venting is for a robot at rest (Idle or Hold), not in {}", toString(m_mode))};
    if (auto engaged = anchorEngaged(); !engaged)
        return engaged;
    if (m_bench.pressure->state() != DeviceState::Streaming)
        return Error{"the pump controller is not streaming"};
    m_staleHold = false;
    startVent();
    post(Severity::Info, "vent", "venting every chamber at the controller's safe rate");
    return {};
}

bool ControlEngine::ventDone() const
{
    if (m_mode == LoopMode::EStop || m_bench.pressure->state() != DeviceState::Streaming
        || m_bench.pressure->telemetry().state == PumpState::Fault)
        return true;
    const devices::PressureTelemetry t = m_bench.pressure->telemetry();
    for (const auto &chamber : t.chambers) {
        if (!(chamber.measuredKPa < 1.0))
            return false;
    }
    return true;
}

void ControlEngine::shutdown()
{
    for (devices::Device *d : m_bench.all()) {
        d->stop();
        d->disconnect();
    }
}

Status ControlEngine::setPath(std::vector<Eigen::Vector3d> goalsMm, std::vector<Eigen::Vector3d> landmarksMm)
{
    if (m_recorder)
        m_recorder->event({m_now, "path", Severity::Info, "path", format("{} goals", goalsMm.size()), pointsJson(goalsMm)});
    if (m_mode == LoopMode::Auto)
        return Error{"pause the trace before changing the path"};
    if (goalsMm.empty())
        return Error{"the path has no points"};
    m_pending.reset();
    m_paused.reset(); // a new path: nothing of the old trace is resumed
    m_drawnPath = std::move(goalsMm);
    m_path = m_drawnPath;
    m_landmarks = std::move(landmarksMm);
    m_pathShiftMm.setZero();
    m_staleHold = false;
    m_plannerState = freshPlannerState();
    m_traceFinished = false;
    m_goalsReached = m_goalsSkipped = m_skippedInARow = 0;
    return {};
}

PlannerState ControlEngine::freshPlannerState() const
{
    // A new goal restarts the goal test, not the estimate: the offset is the model error
    // learnt in free space. Restarting it from a reading taken while the plate holds the
    // tip back would read the deflection as model error, and the contact force as zero.
    PlannerState s = m_planner.initialState();
    if (m_freeModel)
        s.model = *m_freeModel;
    return s;
}

Status ControlEngine::anchorEngaged() const
{
    if (m_procedure.state() == ProcedureState::Implant)
        return Error{"an anchor is being driven: the robot holds until the self-release"};
    return {};
}

Status ControlEngine::setStandOffMm(double mm)
{
    recordCommand("stand-off", format("{} mm", mm));
    if (m_mode == LoopMode::Auto && m_target < 0)
        return Error{"pause the trace before changing the stand-off"};
    if (!std::isfinite(mm) || mm < 0.0 || mm > 50.0)
        return Error{format("stand-off {} mm: give a distance from 0 to 50 mm", mm)};
    m_standOffMm = mm;
    return {};
}

Result<std::vector<Eigen::Vector3d>> ControlEngine::pathAtStandOff() const
{
    std::vector<Eigen::Vector3d> path = m_drawnPath;
    if (m_standOffMm <= 0.0)
        return path;
    if (!m_tissue.valid)
        return Error{format("a stand-off of {} mm needs the plate's swept volume, and {}", m_standOffMm,
                            m_plateValid ? "the plate has not been watched long enough yet"
                                         : "the plate's reference sensor is not tracked")};
    const Eigen::Vector3d shift = m_tissue.normal * standOffShiftMm(m_tissue, path, m_standOffMm);
    for (auto &p : path)
        p += shift;
    const auto unreachable = unreachablePoints(m_kinematics, m_balloon, path);
    if (!unreachable.empty())
        return Error{format("at a stand-off of {} mm (the path moved {} mm), {} of {} path points are beyond the "
                            "robot's reach, the first point {}",
                            m_standOffMm, fixed(shift.norm(), 2), unreachable.size(), path.size(),
                            unreachable.front() + 1)};
    return path;
}

PathClearance ControlEngine::pathClearance() const
{
    auto path = pathAtStandOff();
    return checkPathClearance(m_tissue, path ? path.value() : m_drawnPath, m_landmarks,
                              m_profile.limits.minTissueClearanceMm);
}

Status ControlEngine::checkTissue(std::span<const Eigen::Vector3d> pointsMm, ContactPolicy policy,
                                  const std::string &what)
{
    if (!m_tissue.valid) {
        // Unknown tissue: automatic motion only where the profile tracks no plate, or where
        // the operator has allowed contact.
        if (tracksPlate() && policy != ContactPolicy::AllowContact)
            return Error{tissueUnknown() + ": refused (allow contact to go on anyway)"};
        post(Severity::Warning, "clearance-unchecked",
             format("no clearance check was possible: {}{}", tissueUnknown(),
                    policy == ContactPolicy::AllowContact ? "; contact allowed by the operator" : ""));
        return {};
    }
    const PathClearance c = checkPathClearance(m_tissue, pointsMm, m_landmarks, m_profile.limits.minTissueClearanceMm);
    if (c.clear())
        return {};
    const std::string facts = pointsMm.size() == 1
                                  ? format("{} is {} mm from the plate's swept volume, closer than {} mm", what,
                                           fixed(c.minClearanceMm, 2), c.marginMm)
                                  : describe(c, pointsMm.size());
    if (policy == ContactPolicy::AllowContact) {
        post(Severity::Warning, "contact-allowed", facts + ": contact allowed by the operator");
        return {};
    }
    m_refusedForClearance = true;
    const std::string refusal = facts + ": refused (allow contact to go on anyway)";
    post(Severity::Warning, "clearance", refusal);
    return Error{refusal};
}

Status ControlEngine::preparePath(ContactPolicy policy)
{
    auto path = pathAtStandOff();
    if (!path)
        return Error{path.error()};
    if (Status s = checkTissue(path.value(), policy, "the path"); !s)
        return s;
    const Eigen::Vector3d shift = m_drawnPath.empty() ? Eigen::Vector3d::Zero()
                                                      : Eigen::Vector3d(path.value().front() - m_drawnPath.front());
    if (m_standOffMm > 0.0)
        post(Severity::Info, "stand-off",
             shift.norm() > 0.0 ? format("path moved {} mm along the plate's normal to stand {} mm clear of its "
                                         "swept volume",
                                         fixed(shift.norm(), 2), m_standOffMm)
                                : format("the path already stands {} mm or more clear of the plate's swept volume: "
                                         "not moved",
                                         m_standOffMm));
    m_path = std::move(path).value();
    m_pathShiftMm = shift;
    warnOfStictionBand();
    // The path as traced is the one the session's figures are taken against.
    if (m_recorder && shift.norm() > 0.0)
        m_recorder->event({m_now, "path", Severity::Info, "stand-off",
                           format("{} goals at a stand-off of {} mm", m_path.size(), m_standOffMm), pointsJson(m_path)});
    return {};
}

void ControlEngine::warnOfStictionBand()
{
    // Said before the trace: where the path needs a chamber in the films' stiction band, the
    // stacks stick and slip and the model is least sure (issue 35; resources/guide/performance.md).
    // The band as the adaptation judges it: the wider of the model's and the profile's.
    const std::vector<BandStretch> stretches =
        stictionBandStretches(m_kinematics, m_balloon, m_path, m_profile.planner.adaptation.stictionBelowKPa);
    if (stretches.empty())
        return;
    std::string where;
    std::size_t points = 0;
    for (std::size_t i = 0; i < stretches.size(); ++i) {
        const BandStretch &b = stretches[i];
        points += b.last - b.first + 1;
        if (i < 3)
            where += format("{}goals {}–{} need chamber {} at {} kPa, below its band at {} kPa", i == 0 ? "" : "; ",
                            b.first + 1, b.last + 1, b.chamber + 1, fixed(b.lowestKPa, 1), fixed(b.bandKPa, 1));
    }
    if (stretches.size() > 3)
        where += format("; and {} more stretches", stretches.size() - 3);
    // What to expect there, as bench_tracking measured it on annuli low in the workspace
    // (resources/guide/performance.md): with the band in the model, maxima of 0.3–1.4 mm;
    // without it, 2–2.5 mm and goals skipped.
    const bool noBand = m_balloon.params().stictionBelowKPa == std::array<double, 3>{0.0, 0.0, 0.0};
    post(Severity::Warning, "path-in-band",
         format("{} ({} goal{} in all): the films stick there; expect {} at those goals", where, points,
                points == 1 ? "" : "s",
                noBand ? "errors of 1 to 2.5 mm, and goals skipped (the profile's model has no band: `calibrate "
                         "actuator` measures it)"
                       : "errors of up to about 1.5 mm"));
}

std::string ControlEngine::tissueUnknown() const
{
    if (!tracksPlate())
        return "the profile tracks no plate";
    if (!plateIsFresh())
        return format("the plate's swept volume is not known: its reference sensor \"{}\" is not tracked",
                      m_profile.referenceTool);
    return format("the plate's swept volume is not known: its motion has been watched for {} s of the {} s "
                  "it needs",
                  fixedSeconds(m_tissue.observedS), kMinTissueObservationS);
}

Status ControlEngine::startTrace(ContactPolicy policy)
{
    recordCommand("start-trace", policy == ContactPolicy::AllowContact ? "contact allowed" : "");
    m_refusedForClearance = false;
    m_pending.reset();
    if (m_path.empty())
        return Error{"no path to trace: load landmarks first"};
    if (m_mode != LoopMode::Idle && m_mode != LoopMode::Hold && m_mode != LoopMode::Manual)
        return Error{format("cannot start tracing in {}{}", toString(m_mode),
                            m_modeText.empty() ? std::string() : ": " + m_modeText)};
    if (auto engaged = anchorEngaged(); !engaged)
        return engaged;
    m_target = -1;
    if (!m_sample.tipValid)
        return Error{whyNoTip()};
    if (m_sample.contactHeld && policy != ContactPolicy::AllowContact)
        return Error{"the tip is in contact with the plate: back it off (Page Down) before automatic motion"};
    if (tracksPlate() && !m_tissue.valid) {
        // The trace starts once the plate's motion is known, or is refused at the deadline.
        m_pending = PendingRun{-1, policy, m_now + std::chrono::duration_cast<Timestamp>(
                                                          std::chrono::duration<double>(kTissueWaitS))};
        post(Severity::Info, "trace-waiting",
             format("watching the plate's motion before tracing: its swept volume needs {} s of it (waiting up "
                    "to {} s)",
                    kMinTissueObservationS, kTissueWaitS));
        return {};
    }
    return beginTrace(policy);
}

void ControlEngine::startPending()
{
    const PendingRun run = *m_pending;
    m_pending.reset();
    const char *what = run.target < 0 ? "start" : "go to target";
    if (!m_tissue.valid && run.policy != ContactPolicy::AllowContact) {
        post(Severity::Warning, "tissue-unknown",
             format("{}: {} after waiting {} s: refused (allow contact to go on anyway)", what, tissueUnknown(),
                    kTissueWaitS));
        return;
    }
    const bool tipFresh = m_haveTip && seconds(m_now - m_tipTime) * 1000.0 <= m_profile.limits.trackerTimeoutMs;
    const Status begun = !tipFresh ? Status(Error{whyNoTip()})
                         : run.target < 0 ? beginTrace(run.policy)
                                          : beginTarget(run.target, run.policy);
    if (!begun && !m_refusedForClearance)
        post(Severity::Warning, "refused", std::string(what) + ": " + begun.error());
}

Status ControlEngine::beginTrace(ContactPolicy policy)
{
    if (Status s = preparePath(policy); !s)
        return s;
    m_plannerState = freshPlannerState();
    startApproach();
    m_runPolicy = policy;
    m_venting = false;
    m_traceFinished = false;
    m_traceContact = false;
    m_goalsReached = m_goalsSkipped = m_skippedInARow = 0;
    m_goalStarted = m_now;
    m_targetKPa = m_sentKPa;
    enterMode(LoopMode::Auto, Severity::Info, "trace-start",
              format("tracing {} path points", m_path.size()));
    return {};
}

void ControlEngine::pause()
{
    recordCommand("pause");
    m_staleHold = false;
    m_pending.reset();
    if (m_mode == LoopMode::Auto)
        enterMode(LoopMode::Hold, Severity::Info, "pause", "paused by the operator");
}

Status ControlEngine::resume()
{
    recordCommand("resume");
    if (m_mode != LoopMode::Hold)
        return Error{format("nothing to resume in {}", toString(m_mode))};
    if (!m_paused)
        return Error{"nothing paused to resume: the run was ended (an E-stop, a reset or a new command); "
                     "start it again"};
    const ProcedureState procedure = m_procedure.state();
    if (m_paused->mode == LoopMode::Auto
        && (procedure == ProcedureState::Contact || procedure == ProcedureState::Implant))
        return Error{format("the anchor procedure is in {}: automatic motion does not resume there",
                            toString(procedure))};
    if (m_paused->mode == LoopMode::Auto && m_paused->target < 0 && (m_path.empty() || m_traceFinished))
        return Error{"no trace to resume"};
    const double ageMs = m_haveTip ? seconds(m_now - m_tipTime) * 1000.0
                                   : std::numeric_limits<double>::infinity();
    if (ageMs > m_profile.limits.trackerTimeoutMs)
        return Error{format("tip data is {} ms old (limit {} ms): check the tracker", fixed(ageMs, 0),
                            m_profile.limits.trackerTimeoutMs)};
    const PausedRun paused = *m_paused;
    m_targetKPa = m_sentKPa;
    if (paused.mode == LoopMode::Manual) {
        if (tracksPlate() && !plateIsFresh())
            return Error{format("the plate's reference sensor \"{}\" is not tracked: manual contact needs it",
                                m_profile.referenceTool)};
        m_manualGoalMm = estimatedTipMm();
        m_expertChambers = false;
        m_target = -1;
        enterMode(LoopMode::Manual, Severity::Info, "resume", "manual control resumed");
        return {};
    }
    m_target = paused.target;
    m_goalStarted = m_now;
    enterMode(LoopMode::Auto, Severity::Info, "resume",
              paused.target >= 0 ? format("resumed closing on projected target {}", paused.target + 1)
                                 : format("resumed at goal {}", m_plannerState.goalIndex + 1));
    return {};
}

ResumeKind ControlEngine::resumable() const
{
    if (m_mode != LoopMode::Hold || !m_paused)
        return ResumeKind::None;
    if (m_paused->mode == LoopMode::Manual)
        return ResumeKind::Manual;
    const ProcedureState procedure = m_procedure.state();
    if (procedure == ProcedureState::Contact || procedure == ProcedureState::Implant)
        return ResumeKind::None;
    if (m_paused->target >= 0)
        return ResumeKind::Target;
    return m_path.empty() || m_traceFinished ? ResumeKind::None : ResumeKind::Trace;
}

Status ControlEngine::requestSetpoints(const Eigen::Vector3d &pressuresKPa)
{
    recordCommand("set-points", format("{} {} {} kPa", pressuresKPa(0), pressuresKPa(1), pressuresKPa(2)));
    if (auto engaged = anchorEngaged(); !engaged)
        return engaged;
    if (m_mode != LoopMode::Idle && m_mode != LoopMode::Hold && m_mode != LoopMode::Manual)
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
    m_staleHold = false;
    m_venting = false;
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
    recordCommand("reset");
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
    for (int i = 0; i < 3; ++i) {
        const double p = t.chambers[i].measuredKPa;
        m_targetKPa(i) = std::isfinite(p) ? std::clamp(p, 0.0, m_profile.limits.maxPressureKPa) : 0.0;
    }
    if (m_overPressureVent)
        m_targetKPa.setZero(); // an over-pressure is not held: venting goes on
    m_sentKPa = m_targetKPa;
    m_lastHeartbeat = m_now;
    m_overPressureVent = false;
    m_staleHold = false;
    // The reset discards whatever the E-stop interrupted: nothing resumes from here.
    m_paused.reset();
    m_pending.reset();
    m_jogHold.reset();
    m_target = -1;
    m_modeCause.clear();
    m_mode = LoopMode::Idle;
    post(Severity::Info, "reset", m_targetKPa.isZero() ? "reset by the operator: venting"
                                                       : "reset by the operator: holding the present pressures");
    return {};
}

Eigen::Vector3d ControlEngine::estimatedTipMm() const
{
    // The planner's estimate once it has one (the model through the stacks' play, plus the
    // filtered offset: after a reversal the set points jump the play, the tip does not, and
    // a jog's goal and its stop are reckoned from the tip); the newest reading before that.
    const PlannerState &s = m_target >= 0 || m_mode == LoopMode::Manual ? m_singleGoalState : m_plannerState;
    if (!s.model.primed)
        return m_tipMm;
    return m_planner.estimatedTipMm(s, m_sentKPa);
}

void ControlEngine::updateTargets()
{
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto &p : m_plateWindow)
        mean += p.originMm;
    mean /= double(m_plateWindow.size());
    Eigen::Isometry3d meanPlate = m_plateToBase;
    meanPlate.translation() = mean;
    m_targetsNowMm.clear();
    m_projectedMm.clear();
    for (const auto &t : m_profile.plate.targetsMm) {
        m_targetsNowMm.push_back(m_plateToBase * t);
        m_projectedMm.push_back(projectedTargetMm(meanPlate, t, m_profile.plate.standOffMm));
    }
}

Status ControlEngine::goToTarget(int n, ContactPolicy policy)
{
    recordCommand("go-to-target", format("target {}", n + 1));
    m_refusedForClearance = false;
    m_pending.reset();
    if (m_mode != LoopMode::Idle && m_mode != LoopMode::Hold && m_mode != LoopMode::Manual)
        return Error{format("cannot go to a target in {}", toString(m_mode))};
    if (m_projectedMm.empty())
        return Error{"no plate pose yet: the plate's reference sensor is not seen"};
    if (n < 0 || n >= int(m_projectedMm.size()))
        return Error{format("there is no target {} (the plate has {})", n + 1, m_projectedMm.size())};
    if (!m_sample.tipValid)
        return Error{whyNoTip()};
    if (auto engaged = anchorEngaged(); !engaged)
        return engaged;
    if (m_sample.contactHeld && policy != ContactPolicy::AllowContact)
        return Error{"the tip is in contact with the plate: back it off (Page Down) before automatic motion"};
    if (tracksPlate() && !m_tissue.valid) {
        m_pending = PendingRun{n, policy, m_now + std::chrono::duration_cast<Timestamp>(
                                                         std::chrono::duration<double>(kTissueWaitS))};
        post(Severity::Info, "target-waiting",
             format("watching the plate's motion before going to target {}: its swept volume needs {} s of it",
                    n + 1, kMinTissueObservationS));
        return {};
    }
    return beginTarget(n, policy);
}

Status ControlEngine::beginTarget(int n, ContactPolicy policy)
{
    const std::array<Eigen::Vector3d, 1> goal{m_projectedMm[std::size_t(n)]};
    if (Status s = checkTissue(goal, policy, format("projected target {}", n + 1)); !s)
        return s;
    m_target = n;
    m_runPolicy = policy;
    m_venting = false;
    m_arrivedAtTarget = false;
    m_singleGoalState = freshPlannerState();
    startApproach();
    m_goalStarted = m_now;
    m_targetKPa = m_sentKPa;
    enterMode(LoopMode::Auto, Severity::Info, "target-go", format("closing on projected target {}", n + 1));
    return {};
}

Status ControlEngine::enterManual()
{
    recordCommand("manual");
    if (m_mode == LoopMode::Auto)
        m_staleHold = false;
    if (m_mode != LoopMode::Idle && m_mode != LoopMode::Hold && m_mode != LoopMode::Auto)
        return Error{format("manual control is refused in {}", toString(m_mode))};
    if (!m_sample.tipValid)
        return Error{"no fresh tip data: manual jogging needs the tracker"};
    if (m_mode != LoopMode::Auto || m_target < 0)
        m_singleGoalState = freshPlannerState();
    m_targetKPa = m_sentKPa;
    m_venting = false;
    m_manualGoalMm = estimatedTipMm();
    m_expertChambers = false;
    m_target = -1;
    enterMode(LoopMode::Manual, Severity::Info, "manual", "MANUAL: the keyboard drives the tip");
    return {};
}

void ControlEngine::leaveManual()
{
    recordCommand("leave-manual");
    if (m_mode != LoopMode::Manual)
        return;
    m_targetKPa = m_sentKPa;
    m_expertChambers = false;
    enterMode(LoopMode::Idle, Severity::Info, "manual-end", "manual control ended: holding");
}

Status ControlEngine::jogAllowed(const Eigen::Vector3d &deltaMm) const
{
    if (m_mode != LoopMode::Manual || m_expertChambers)
        return Error{"jogging needs manual mode"};
    if (!deltaMm.allFinite() || deltaMm.norm() > kMaxJogLeadMm)
        return Error{format("a jog of {} mm is not a small step", deltaMm.norm())};
    if (m_procedure.state() == ProcedureState::Implant
        && deltaMm.dot(m_plateToBase.linear().col(2)) < 0.8 * deltaMm.norm())
        return Error{"an anchor is being driven: only straight away from the plate"};
    if (m_forceLimited && deltaMm.dot(m_plateToBase.linear().col(2)) < 0.0)
        return Error{format("contact force about {} N, at the limit ({} N): jog away from the plate",
                            fixed(m_contactForceN, 2), m_profile.limits.maxContactForceN)};
    return {};
}

void ControlEngine::warnOfManualInBand()
{
    if (m_manualBandWarned)
        return;
    int chamber = -1;
    double band = 0.0;
    for (int i = 0; i < 3; ++i) {
        const double b = m_balloon.stictionBandKPa(i, m_profile.planner.adaptation.stictionBelowKPa);
        if (m_sentKPa(i) < b && (chamber < 0 || m_sentKPa(i) / b < m_sentKPa(chamber) / band)) {
            chamber = i;
            band = b;
        }
    }
    if (chamber < 0)
        return;
    m_manualBandWarned = true;
    double playMm = 0.0;
    for (int i = 0; i < 3; ++i)
        playMm = std::max(playMm, m_balloon.playMm(i, m_sentKPa(i)));
    post(Severity::Warning, "manual-in-band",
         format("chamber {} at {} kPa is in the films' stiction band (below {} kPa): the stacks stick and slip "
                "there, and the tip may move on by up to {} mm after a key is released; raise the tip out of the "
                "band for fine control",
                chamber + 1, fixed(m_sentKPa(chamber), 1), fixed(band, 1), fixed(playMm, 1)));
}

void ControlEngine::moveManualGoal(const Eigen::Vector3d &deltaMm)
{
    const Eigen::Vector3d tip = estimatedTipMm();
    Eigen::Vector3d goal = m_manualGoalMm + deltaMm;
    const Eigen::Vector3d lead = goal - tip;
    if (lead.norm() > kMaxJogLeadMm)
        goal = tip + lead.normalized() * kMaxJogLeadMm;
    m_manualGoalMm = goal;
}

Status ControlEngine::jog(const Eigen::Vector3d &deltaMm)
{
    recordCommand("jog", format("{} {} {} mm", deltaMm.x(), deltaMm.y(), deltaMm.z()));
    if (Status s = jogAllowed(deltaMm); !s)
        return s;
    m_jogHold.reset();
    warnOfManualInBand();
    moveManualGoal(deltaMm);
    return {};
}

double ControlEngine::jogSpeedMmPerS(double stepMm)
{
    return std::min(2.0 * stepMm, kMaxJogSpeedMmPerS);
}

Status ControlEngine::startJog(const Eigen::Vector3d &stepMm)
{
    recordCommand("jog-hold", format("{} {} {} mm", stepMm.x(), stepMm.y(), stepMm.z()));
    if (Status s = jogAllowed(stepMm); !s)
        return s;
    if (stepMm.norm() <= 0.0)
        return Error{"a jog needs a direction"};
    warnOfManualInBand();
    moveManualGoal(stepMm);
    m_jogHold = JogHold{stepMm, m_now};
    return {};
}

void ControlEngine::advanceHeldJog(double dt)
{
    if (seconds(m_now - m_jogHold->since) < kJogDwellS)
        return; // a tap's one step; the motion goes on only for a key held past the dwell
    const double stepMm = m_jogHold->stepMm.norm();
    const Eigen::Vector3d delta = m_jogHold->stepMm / stepMm * jogSpeedMmPerS(stepMm) * dt;
    if (!jogAllowed(delta)) {
        // The force limit or the procedure forbids this direction now: stop where the tip is.
        m_jogHold.reset();
        m_manualGoalMm = estimatedTipMm();
        return;
    }
    moveManualGoal(delta);
}

void ControlEngine::stopJog()
{
    recordCommand("stop-jog");
    const bool tap = m_jogHold && seconds(m_now - m_jogHold->since) < kJogDwellS;
    m_jogHold.reset();
    if (m_mode == LoopMode::Manual && !tap)
        m_manualGoalMm = estimatedTipMm();
}

Status ControlEngine::setExpertChambers(bool on)
{
    recordCommand("expert-chambers", on ? "on" : "off");
    if (auto engaged = anchorEngaged(); on && !engaged)
        return engaged;
    if (m_mode != LoopMode::Manual)
        return Error{"expert chamber control needs manual mode"};
    m_expertChambers = on;
    m_targetKPa = m_sentKPa;
    if (!on)
        m_manualGoalMm = estimatedTipMm();
    post(Severity::Info, "expert", on ? "EXPERT: keys drive single chambers" : "keys drive the tip again");
    return {};
}

Status ControlEngine::stepChamber(int chamber, double deltaKPa)
{
    recordCommand("step-chamber", format("chamber {} by {} kPa", chamber + 1, deltaKPa));
    if (m_mode != LoopMode::Manual || !m_expertChambers)
        return Error{"single chambers are driven in manual expert mode only"};
    if (chamber < 0 || chamber > 2 || !std::isfinite(deltaKPa) || std::abs(deltaKPa) > 10.0)
        return Error{format("chamber {} by {} kPa is not a step", chamber + 1, deltaKPa)};
    if (auto engaged = anchorEngaged(); !engaged)
        return engaged;
    if (m_forceLimited && deltaKPa > 0.0)
        return Error{format("contact force about {} N, at the limit ({} N): only deflating steps",
                            fixed(m_contactForceN, 2), m_profile.limits.maxContactForceN)};
    Eigen::Vector3d wanted = m_targetKPa;
    wanted(chamber) = std::clamp(wanted(chamber) + deltaKPa, 0.0, m_profile.limits.maxPressureKPa);
    m_targetKPa = wanted;
    return {};
}

std::vector<DeviceStatus> ControlEngine::deviceStatuses() const
{
    std::vector<DeviceStatus> out;
    const std::pair<const char *, const devices::Device *> roles[] = {
        {"pressure", m_bench.pressure.get()}, {"tracker", m_bench.tracker.get()},
        {"torque", m_bench.torque.get()}, {"stage", m_bench.stage.get()}};
    for (const auto &[role, device] : roles) {
        if (!device)
            continue;
        std::string detail = device->faultReason();
        if (detail.empty() && std::string(role) == "pressure")
            detail = std::string("controller ") + toString(m_bench.pressure->telemetry().state);
        if (detail.empty() && std::string(role) == "tracker") {
            // While the tip is not seen, why: the sender marks it invalid, a name not mapped, a
            // message that is not tracking data.
            detail = format("{} Hz", std::lround(m_sample.trackerRateHz));
            const devices::LinkHealth health = device->linkHealth();
            if (!m_bench.tracker->latest(m_profile.tipTool).valid() && !health.lastProblem.empty())
                detail += "; " + health.lastProblem;
        }
        if (detail.empty() && std::string(role) == "torque")
            detail = format("battery {} %", std::lround(m_bench.torque->batteryPercent()));
        out.push_back({role, device->name(), devices::toString(device->state()), detail});
    }
    return out;
}

void ControlEngine::readPlate()
{
    if (m_bench.tracker->state() != DeviceState::Streaming)
        return;
    const devices::ToolPose pose = m_bench.tracker->latest(m_profile.referenceTool);
    if (!pose.valid() || pose.frame == m_lastPlateFrame || !pose.positionMm.allFinite())
        return;
    m_lastPlateFrame = pose.frame;
    Eigen::Isometry3d plateToTracker = Eigen::Isometry3d::Identity();
    plateToTracker.linear() = pose.orientation.normalized().toRotationMatrix();
    plateToTracker.translation() = pose.positionMm;
    m_plateToBase = m_profile.trackerToBase * plateToTracker;
    m_plateValid = true;
    m_plateTime = pose.time;
    m_plateWindow.push_back({seconds(pose.time), m_plateToBase.translation(), m_plateToBase.linear().col(2)});
    const auto keep = std::max<std::size_t>(std::size_t(kPlateWindowS * m_bench.tracker->nominalRateHz()), 1);
    if (m_plateWindow.size() > keep)
        m_plateWindow.erase(m_plateWindow.begin(), m_plateWindow.end() - std::ptrdiff_t(keep));
    m_tissue = sweptSurface(m_plateWindow);
    m_tissue.valid = m_tissue.valid && m_tissue.observedS >= kMinTissueObservationS;
    updateTargets();
}

bool ControlEngine::plateIsFresh() const
{
    return m_plateValid && seconds(m_now - m_plateTime) * 1000.0 <= m_profile.limits.trackerTimeoutMs;
}

void ControlEngine::updateContact()
{
    const bool plateFresh = plateIsFresh();
    if (!plateFresh || !m_haveTip) {
        // Without a fresh plate pose there is no telling where the beating plate is or how
        // hard the tip presses: manual jogging stops; nothing counts as in contact, or as
        // clear of the plate.
        if (m_plateWasFresh && !plateFresh && m_mode == LoopMode::Manual)
            enterMode(LoopMode::Hold, Severity::Warning, "plate-stale",
                      "the plate's pose is not fresh: manual jogging stopped");
        m_plateWasFresh = plateFresh;
        m_inContact = false;
        m_contactForceN = 0.0;
        m_forceLimited = false;
        m_sample.inContact = false;
        m_sample.contactForceEstimateN = 0.0;
        m_sample.plateGapMm = std::nan("");
        m_contactWindow.clear();
        m_sample.contactHeld = false;
        m_sample.beatMinGapMm = std::nan("");
        m_sample.beatPeakForceN = 0.0;
        reportTraceContact();
        return;
    }
    m_plateWasFresh = true;
    // The plate's z points at the robot: the gap is positive while the tip is clear.
    const Eigen::Vector3d normal = m_plateToBase.linear().col(2);
    m_sample.plateGapMm = (m_tipMm - m_plateToBase.translation()).dot(normal);
    m_inContact = m_sample.plateGapMm < kContactGapMm;
    if (m_inContact && m_mode == LoopMode::Auto && m_runPolicy == ContactPolicy::KeepClear)
        enterMode(LoopMode::Hold, Severity::Warning, "unplanned-contact",
                  format("the tip touched the plate ({} mm from its surface) in automatic motion that was to keep "
                         "clear: holding; back it off, or allow contact",
                         fixed(m_sample.plateGapMm, 2)));
    // With the offset held in contact, the estimate (the model at the sent set points plus
    // the free-space offset) is where the tip would be without the plate; the reading is
    // where the plate holds it. Their difference along the normal is the SBA's deflection.
    const Eigen::Vector3d estimate = estimatedTipMm();
    const double deflectionMm = m_inContact ? (m_tipMm - estimate).dot(normal) : 0.0;
    m_contactForceN = m_profile.limits.contactStiffnessNPerMm * std::max(0.0, deflectionMm);
    const double limitN = m_profile.limits.maxContactForceN;
    const bool wasLimited = m_forceLimited;
    m_forceLimited = m_contactForceN > limitN;
    if (m_forceLimited) {
        const double excessMm = (m_contactForceN - limitN) / m_profile.limits.contactStiffnessNPerMm;
        if (m_mode == LoopMode::Manual && !m_expertChambers) {
            // The goal backs off to the unloaded tip less the excess: it does not add up
            // from frame to frame while the chambers are still easing.
            m_manualGoalMm = estimate + normal * excessMm;
        } else if (m_mode == LoopMode::Manual) {
            m_targetKPa = m_sentKPa; // expert chambers: hold, and only deflating steps
        } else if (m_mode == LoopMode::Auto) {
            enterMode(LoopMode::Hold, Severity::Warning, "contact-force",
                      format("contact force about {} N, above the limit {} N: holding", fixed(m_contactForceN, 2),
                             limitN));
        }
        if (!wasLimited && m_mode == LoopMode::Manual)
            post(Severity::Warning, "contact-force",
                 format("contact force about {} N, above the limit {} N: backing off", fixed(m_contactForceN, 2),
                        limitN));
    }
    m_sample.inContact = m_inContact;
    m_sample.contactForceEstimateN = m_contactForceN;
    // The plate beats under the tip: contact is judged over the last beat, one way for the
    // panel and for Implant.
    m_contactWindow.push_back({m_now, m_sample.plateGapMm, m_contactForceN});
    while (!m_contactWindow.empty() && seconds(m_now - m_contactWindow.front().time) > kContactWindowS)
        m_contactWindow.pop_front();
    double minGap = std::numeric_limits<double>::infinity();
    double peakForce = 0.0;
    for (const ContactReading &r : m_contactWindow) {
        minGap = std::min(minGap, r.gapMm);
        peakForce = std::max(peakForce, r.forceN);
    }
    m_sample.beatMinGapMm = minGap;
    m_sample.beatPeakForceN = peakForce;
    m_sample.contactHeld = minGap < kContactGapMm;
    reportTraceContact();
}

void ControlEngine::reportTraceContact()
{
    // The gap is read through the tracker's noise: at the threshold the contact flag
    // flickers within one touch. A touch ends for the log once the tip has been off the
    // plate for kContactEndHoldS (or the trace stops); it lasted until the tip was last on.
    const bool tracing = m_mode == LoopMode::Auto && m_target < 0 && !m_path.empty();
    if (m_inContact && tracing)
        m_traceContactSeen = m_now;
    if (m_inContact && !m_traceContact && tracing) {
        m_traceContact = true;
        m_traceContactSince = m_now;
        // At the first touch the sensed force is mostly still below what can be told from noise.
        post(Severity::Warning, "contact-start",
             format("the tip touches the plate at goal {}", m_plannerState.goalIndex + 1)
                 + (m_contactForceN >= 0.05 ? format(" (about {} N sensed)", fixed(m_contactForceN, 2))
                                            : std::string()));
    } else if (m_traceContact
               && (!tracing || (!m_inContact && seconds(m_now - m_traceContactSeen) >= kContactEndHoldS))) {
        m_traceContact = false;
        post(Severity::Info, "contact-end",
             format("the tip is off the plate again after {} s, at goal {}",
                    fixedSeconds(std::max(seconds(m_traceContactSeen - m_traceContactSince), 0.01)),
                    std::min(m_plannerState.goalIndex + 1, m_path.size())));
    }
}

void ControlEngine::checkDevices()
{
    for (devices::Device *d : m_bench.all()) {
        if (d->state() == DeviceState::Fault || d->state() == DeviceState::Disconnected) {
            safetyEvent("device-lost",
                        d->name() + " lost (" + (d->faultReason().empty() ? devices::toString(d->state())
                                                                         : d->faultReason())
                            + "): holding");
            return;
        }
    }
    const devices::PressureTelemetry t = m_bench.pressure->telemetry();
    // A FAULT from before the operator's reset is an old frame, not a new fault.
    // In E-stop the FAULT is ours and expected; the checks below still run.
    if (t.state == PumpState::Fault && t.time > m_faultClearedAt && m_mode != LoopMode::EStop) {
        safetyEvent("pump-fault", "the pump controller latched FAULT (watchdog, refusal or its own E-stop): holding");
        return;
    }
    const double telemetryAgeMs = seconds(m_now - t.time) * 1000.0;
    if (m_ticked && seconds(m_now) * 1000.0 > kTelemetryTimeoutMs && telemetryAgeMs > kTelemetryTimeoutMs) {
        safetyEvent("pump-silent", format("no telemetry from the pump controller for {} ms: holding",
                                          std::lround(telemetryAgeMs)));
        return;
    }
    const double limit = m_profile.limits.maxPressureKPa + m_profile.limits.overPressureMarginKPa;
    for (int i = 0; i < 3; ++i) {
        const double p = t.chambers[i].measuredKPa;
        if (!std::isfinite(p)) {
            safetyEvent("pump-telemetry", format("chamber {} pressure reading is not a number: holding", i + 1));
            return;
        }
        if (p > limit) {
            if (m_mode != LoopMode::EStop) {
                m_bench.pressure->vent();
                m_overPressureVent = true;
            }
            safetyEvent("over-pressure", format("chamber {} measures {} kPa, above {} kPa: {}", i + 1, fixed(p, 1),
                                                limit, m_mode == LoopMode::EStop ? "pumps stopped" : "venting"));
            m_targetKPa.setZero();
            m_sentKPa.setZero();
            return;
        }
    }
}

void ControlEngine::recordPressures()
{
    const devices::PressureTelemetry t = m_bench.pressure->telemetry();
    if (t.sequence == m_lastTelemetrySequence || t.sequence == 0)
        return;
    m_lastTelemetrySequence = t.sequence;
    const Eigen::Vector3d p(t.chambers[0].measuredKPa, t.chambers[1].measuredKPa, t.chambers[2].measuredKPa);
    if (p.allFinite())
        m_pressureHistory.emplace_back(t.time, p);
    while (!m_pressureHistory.empty() && t.time - m_pressureHistory.front().first > std::chrono::seconds(1))
        m_pressureHistory.pop_front();
}

Eigen::Vector3d ControlEngine::measuredPressuresAt(Timestamp t) const
{
    // The mean of the readings within 25 ms of t, five telemetry frames at 100 Hz (the
    // sensors' noise, 0.15 kPa, is large next to the low pressures' stroke: deep in the
    // stiction band it moves a chamber by a fifth of a millimetre; within 10 ms, the loop
    // could not settle on the first goal of the lowest annuli); the nearest if none is that
    // close.
    constexpr auto kWindow = std::chrono::milliseconds(25);
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int count = 0;
    const std::pair<Timestamp, Eigen::Vector3d> *nearest = nullptr;
    for (const auto &entry : m_pressureHistory) {
        const auto distance = entry.first > t ? entry.first - t : t - entry.first;
        if (distance <= kWindow) {
            sum += entry.second;
            ++count;
        }
        if (!nearest || distance < (nearest->first > t ? nearest->first - t : t - nearest->first))
            nearest = &entry;
    }
    if (count > 0)
        return sum / count;
    if (nearest && (nearest->first > t ? nearest->first - t : t - nearest->first) < std::chrono::milliseconds(100))
        return nearest->second;
    return Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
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
        // The planner's dt: the time since the frame before, at most the tracker timeout
        // (older data stops the loop); for the first frame, the tracker's nominal period.
        const double nominalHz = m_bench.tracker->nominalRateHz();
        const double timeoutS = m_profile.limits.trackerTimeoutMs * 1e-3;
        m_frameDtS = m_haveTip ? std::clamp(seconds(m_now - m_frameArrived), 1e-3, timeoutS)
                               : std::min(nominalHz > 0.0 ? 1.0 / nominalHz : timeoutS, timeoutS);
        m_frameArrived = m_now;
        m_haveTip = true;
        m_tipTime = pose.time;
        m_tipMm = m_profile.trackerToBase * pose.positionMm;
        m_tipRmsMm = pose.rmsErrorMm > 0.0 ? pose.rmsErrorMm : std::numeric_limits<double>::quiet_NaN();
        m_frameTimes.push_back(m_now);
    }
    while (!m_frameTimes.empty() && m_now - m_frameTimes.front() > std::chrono::seconds(1))
        m_frameTimes.pop_front();
    readPlate();
}

void ControlEngine::startApproach()
{
    m_approaching = true;
    m_approachGoalMm = m_tipMm;
    m_approachUpdated = m_now;
}

void ControlEngine::checkTracking()
{
    // Not before a goal has been reached (on the way to the path, the approach's goal runs
    // ahead of a slow plant, and the first goal has its own settling and timeout), nor in
    // contact (the plate holds the tip back), nor closing on a projected target.
    if (m_mode != LoopMode::Auto || m_target >= 0 || m_approaching || m_inContact || m_goalsReached == 0
        || m_plannerState.goalIndex >= m_path.size()) {
        m_offPathS = 0.0;
        return;
    }
    const std::size_t goal = m_plannerState.goalIndex;
    const double offMm = (m_tipMm - m_path[goal]).norm();
    // Time off the path counts up and time back on it counts down, not to 0 at once: a tip
    // swinging ever wider across the path is off it for part of every swing.
    m_offPathS = offMm > kMaxTrackingErrorMm ? m_offPathS + m_frameDtS : std::max(0.0, m_offPathS - m_frameDtS);
    if (m_offPathS < kOffPathS)
        return;
    m_offPathS = 0.0;
    m_targetKPa = m_sentKPa;
    enterMode(LoopMode::Hold, Severity::Warning, "off-path",
              format("the tip is {} mm from goal {} (limit {} mm) and has been off the path for {} s: the robot is "
                     "not following its model; automatic motion stopped (calibrate the actuator, or check the "
                     "pumps and the profile's balloon model)",
                     fixed(offMm, 1), goal + 1, fixed(kMaxTrackingErrorMm, 1), fixedSeconds(kOffPathS)));
}

Eigen::Vector3d ControlEngine::approach(const Eigen::Vector3d &goalMm)
{
    if (!m_approaching)
        return goalMm;
    const double stepMm = kApproachSpeedMmPerS * seconds(m_now - m_approachUpdated);
    m_approachUpdated = m_now;
    const Eigen::Vector3d left = goalMm - m_approachGoalMm;
    if (left.norm() > stepMm) {
        m_approachGoalMm += left.normalized() * stepMm;
        return m_approachGoalMm;
    }
    // There: the goal's own test and its timeout start now.
    m_approaching = false;
    m_goalStarted = m_now;
    m_plannerState.within = m_singleGoalState.within = false;
    m_plannerState.withinS = m_singleGoalState.withinS = 0.0;
    return goalMm;
}

std::optional<PlannerStep> ControlEngine::plannerStep(std::span<const Eigen::Vector3d> goalsMm,
                                                     const PlannerState &state)
{
    PlannerInput input{goalsMm, m_tipMm, m_sentKPa, state};
    if (m_profile.planner.adaptation.enabled) // only the adaptation compares with them
        input.capturePressuresKPa = measuredPressuresAt(m_tipTime);
    input.readingNoiseMm = m_tipRmsMm;
    input.readingAgeS = seconds(m_now - m_tipTime);
    input.holdOffset = m_inContact;
    input.freezeModel = m_mode == LoopMode::Manual;
    input.dtS = m_frameDtS;
    auto step = m_planner.step(input);
    if (!step) {
        enterMode(LoopMode::Hold, Severity::Error, "planner", "planner refused to step: " + step.error());
        return std::nullopt;
    }
    const PlannerStep &s = step.value();
    if (s.adaptation == UpdateOutcome::Lost) {
        m_targetKPa = m_sentKPa;
        enterMode(LoopMode::Hold, Severity::Error, "model-lost",
                  format("the tip has been {} mm from where the model puts it for {} s: the robot no longer "
                         "follows its model (a kinked line, a leak, a loose sensor?); automatic motion stopped",
                         fixed(s.state.model.biasMm.norm(), 2), fixedSeconds(s.state.model.largeS)));
        m_freeModel.reset(); // the estimate that lost the robot is not carried on
        m_sample.modelAdapted = false;
        return std::nullopt;
    }
    m_targetKPa = s.pressureSetpointsKPa;
    m_sample.estimatedTipMm = s.estimatedTipMm;
    m_sample.errorMm = s.filteredErrorMm;
    if (!m_inContact)
        m_freeModel = s.state.model;
    publishModel();
    return std::move(step).value();
}

std::vector<std::size_t> ControlEngine::goalsBeyondAdaptedReach(std::size_t goal) const
{
    if (!m_profile.planner.adaptation.enabled || !m_freeModel || !m_freeModel->primed || goal >= m_path.size())
        return {};
    const AdaptedModel &model = m_planner.model();
    const ModelEstimate &e = *m_freeModel;
    std::vector<Eigen::Vector3d> points;
    for (std::size_t k = goal; k < m_path.size() && k <= goal + kReachLookahead; ++k)
        points.push_back(m_path[k] - e.offsetMm()); // the kinematics' tip, without the learnt offset
    std::vector<std::size_t> beyond =
        unreachablePoints(m_kinematics, model.minLengthsMm(e), model.maxLengthsMm(e), points, kBeyondReachMm);
    for (auto &k : beyond)
        k += goal;
    return beyond;
}

void ControlEngine::publishModel()
{
    const bool adapted = m_profile.planner.adaptation.enabled && m_freeModel && m_freeModel->primed;
    m_sample.modelAdapted = adapted;
    if (!adapted)
        return;
    const ModelEstimate &e = *m_freeModel;
    for (int i = 0; i < 3; ++i) {
        m_sample.modelGain[i] = e.gain(i);
        m_sample.modelShiftMm[i] = e.shiftMm(i);
    }
    m_sample.modelOffsetMm = e.offsetMm();
    // The session has the estimate as it goes (a replay shows it, a report reads it), not
    // every tick's: the gains and shifts move over tens of seconds.
    if (!m_recorder || (m_modelRecordedAt && m_now - *m_modelRecordedAt < kModelRecordInterval))
        return;
    m_modelRecordedAt = m_now;
    const BalloonParams &profile = m_balloon.params();
    std::string text = "c";
    for (int i = 0; i < 3; ++i)
        text += format(" {}", fixed(profile.openEndCorrection[std::size_t(i)] * e.gain(i), 3));
    text += " (profile";
    for (int i = 0; i < 3; ++i)
        text += format(" {}", fixed(profile.openEndCorrection[std::size_t(i)], 3));
    text += "), l0 shifts";
    for (int i = 0; i < 3; ++i)
        text += format(" {}", fixed(e.shiftMm(i), 2));
    text += format(" mm, offset {} mm", fixed(e.offsetMm().norm(), 2));
    m_recorder->event({m_now, "model", Severity::Info, "estimate", std::move(text),
                       QJsonDocument(adaptedModelJson(e, profile)).toJson(QJsonDocument::Compact).toStdString()});
}

void ControlEngine::runPlanner()
{
    if (m_mode == LoopMode::Manual || m_target >= 0) {
        // One goal: the jogged goal, or the projected target on the mean plate.
        std::array<Eigen::Vector3d, 1> goal{m_manualGoalMm};
        if (m_target >= 0) {
            if (m_target >= int(m_projectedMm.size()))
                return;
            goal[0] = approach(m_projectedMm[std::size_t(m_target)]);
        }
        const auto step = plannerStep(goal, m_singleGoalState);
        if (!step)
            return;
        m_singleGoalState = step->state;
        m_singleGoalState.goalIndex = 0; // the single goal is held, not passed
        if (m_target >= 0 && step->goalReached && !m_approaching) {
            const int reached = m_target;
            m_target = -1;
            m_arrivedAtTarget = true;
            m_manualGoalMm = step->estimatedTipMm;
            m_expertChambers = false;
            enterMode(LoopMode::Manual, Severity::Info, "target-reached",
                      format("projected target {} reached: MANUAL, close the contact by keyboard", reached + 1));
        }
        return;
    }
    if (m_approaching) {
        // On the way to the path's first point: one goal, moving; the estimate carries on.
        const std::array<Eigen::Vector3d, 1> goal{approach(m_path.front())};
        PlannerState state = m_plannerState;
        state.goalIndex = 0;
        if (const auto step = plannerStep(goal, state)) {
            m_plannerState.model = step->state.model;
        }
        return;
    }
    const auto step = plannerStep(m_path, m_plannerState);
    if (!step)
        return;
    if (step->goalReached) {
        m_sample.reachedGoal = long(m_plannerState.goalIndex);
        ++m_goalsReached;
        m_skippedInARow = 0;
        m_goalStarted = m_now;
    }
    m_plannerState = step->state;
    if (step->finished) {
        m_traceFinished = true;
        enterMode(LoopMode::Idle, Severity::Info, "trace-done",
                  format("trace done: {} goals reached, {} skipped", m_goalsReached, m_goalsSkipped));
    }
}

void ControlEngine::sendSetpoints(double dt)
{
    if (m_mode == LoopMode::EStop || m_mode == LoopMode::SafeHold || m_venting)
        return; // the controller holds (or vents) what it has; nothing new is sent
    const double ceiling = m_profile.limits.maxPressureKPa;
    const double maxDelta = m_profile.limits.maxPressureRateKPaPerS * dt;
    const Eigen::Vector3d before = m_sentKPa;
    for (int i = 0; i < 3; ++i) {
        const double wanted = std::clamp(m_targetKPa(i), 0.0, ceiling);
        m_sentKPa(i) += std::clamp(wanted - m_sentKPa(i), -maxDelta, maxDelta);
    }
    // Send on change, and at the heartbeat period anyway so the controller's view is fresh.
    const bool changed = (m_sentKPa - before).cwiseAbs().maxCoeff() > 1e-9;
    if (changed || seconds(m_now - m_lastSend) * 1000.0 >= m_profile.limits.heartbeatPeriodMs) {
        m_bench.pressure->setSetpoints(m_sentKPa);
        m_lastSend = m_now;
    }
}

double ControlEngine::goalTimeoutS() const
{
    // limits.goalTimeoutS is for a goal that cannot be reached. The first goal is also
    // approached from rest, which does not count against it: at most the longest pressure
    // ramp (0 to the ceiling at the rate limit) and the longest chamber stroke at the
    // planner's chamber speed, then five of the estimator's time constants at this
    // tracker's rate for the offset, far off after the stiction band, to come within ε,
    // and the settling time.
    if (m_plannerState.goalIndex != 0)
        return m_profile.limits.goalTimeoutS;
    const PlannerConfig &planner = m_profile.planner;
    const double rampS = m_profile.limits.maxPressureKPa / m_profile.limits.maxPressureRateKPaPerS;
    const double strokeS = m_balloon.maxStrokeMm() / planner.maxChamberSpeedMmPerS;
    const double rateHz = m_bench.tracker->nominalRateHz();
    const double filterS = planner.tipFilterTimeConstantS
                           * (rateHz > 0.0 ? std::sqrt(kNominalTrackerRateHz / rateHz) : 1.0);
    return m_profile.limits.goalTimeoutS + rampS + strokeS + 5.0 * filterS + planner.firstGoalSettleS;
}

void ControlEngine::checkLoopTiming(Timestamp now)
{
    if (!m_ticked)
        return;
    const std::int64_t gapNs = std::chrono::duration_cast<std::chrono::nanoseconds>(now - m_lastTick).count();
    // A tick is due every period: a gap of k periods (to the nearest) missed k − 1 deadlines.
    const std::int64_t periods = (gapNs + kTickPeriodNs / 2) / kTickPeriodNs;
    if (periods > 1) {
        const auto missed = std::uint64_t(periods - 1);
        m_missedWindow.emplace_back(now, missed);
        m_missedInLastS += missed;
        m_missedTicksTotal += missed;
    }
    while (!m_missedWindow.empty() && now - m_missedWindow.front().first > std::chrono::seconds(1)) {
        m_missedInLastS -= m_missedWindow.front().second;
        m_missedWindow.pop_front();
    }
    if (m_mode != LoopMode::Auto && m_mode != LoopMode::Manual)
        return;
    const double gapMs = double(gapNs) * 1e-6;
    if (gapMs <= maxTickGapMs() && m_missedInLastS <= kMaxMissedTicksPerS)
        return;
    const std::string what
        = gapMs > maxTickGapMs()
              ? format("{} ms without a tick (limit {} ms, the heartbeat's period)", std::round(gapMs * 10.0) / 10.0,
                       maxTickGapMs())
              : format("{} of its 1 ms ticks missed in the last second (limit {})", m_missedInLastS,
                       kMaxMissedTicksPerS);
    enterMode(LoopMode::Hold, Severity::Warning, "loop-late",
              format("the control loop fell behind: {}; {} stopped. The computer is too busy: close other "
                     "programs or allow real-time scheduling (guide: Real time), then resume",
                     what, m_mode == LoopMode::Auto ? "automatic motion" : "jogging"));
}

void ControlEngine::tick(Timestamp now)
{
    const auto workStart = std::chrono::steady_clock::now();
    const double dt = m_ticked ? std::clamp(seconds(now - m_lastTick), 0.0, kMaxTickS) : 0.0;
    checkLoopTiming(now);
    m_ticked = true;
    m_lastTick = now;
    m_now = now;
    m_sample.reachedGoal = -1;
    m_sample.skippedGoal = -1;

    if (m_estopRequested.exchange(false) && m_mode != LoopMode::EStop) {
        m_bench.pressure->emergencyStop();
        enterMode(LoopMode::EStop, Severity::Error, "estop",
                  "E-STOP: pumps stopped and latched; reset to go on");
    }
    for (devices::Device *d : m_bench.all())
        d->poll(now);
    checkDevices();
    recordPressures();

    if (m_bench.pressure->state() == DeviceState::Streaming
        && seconds(now - m_lastHeartbeat) * 1000.0 >= m_profile.limits.heartbeatPeriodMs) {
        m_bench.pressure->sendHeartbeat(++m_heartbeatSequence);
        m_lastHeartbeat = now;
    }

    readTracker();
    if (m_newFrame)
        updateContact();
    if (m_pending && (m_tissue.valid || now >= m_pending->deadline))
        startPending();
    const double ageMs = m_haveTip ? seconds(now - m_tipTime) * 1000.0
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
            checkTracking();
        }
    } else if (m_mode == LoopMode::Manual) {
        if (ageMs > m_profile.limits.trackerTimeoutMs && !m_expertChambers) {
            enterMode(LoopMode::Hold, Severity::Warning, "tracker-stale",
                      format("tip data {} ms old (limit {} ms): manual jogging stopped", std::lround(ageMs),
                             m_profile.limits.trackerTimeoutMs));
        } else if (m_newFrame && !m_expertChambers) {
            runPlanner();
        }
    } else if (m_mode == LoopMode::Hold && m_staleHold && m_newFrame
               && ageMs <= m_profile.limits.trackerTimeoutMs) {
        const double outageMs = seconds(now - m_staleSince) * 1000.0;
        if (outageMs > m_profile.limits.trackerAutoResumeMs) {
            m_staleHold = false;
            post(Severity::Warning, "tracker-back",
                 format("tip data is back after {} ms: resume by hand when it is safe", std::lround(outageMs)));
        } else if (m_freshFrames++ == 0) {
            m_freshSince = now;
        } else if (seconds(now - m_freshSince) >= kFreshBeforeResumeS - 1e-9 && resumable() == ResumeKind::None) {
            m_staleHold = false; // what was paused is gone: the operator decides
        } else if (seconds(now - m_freshSince) >= kFreshBeforeResumeS - 1e-9) {
            m_staleHold = false;
            m_goalStarted = now;
            m_targetKPa = m_sentKPa;
            enterMode(LoopMode::Auto, Severity::Info, "tracker-back",
                      format("tip data back after a {} ms outage: tracing resumed", std::lround(outageMs)));
        }
    }
    if (m_mode == LoopMode::Auto && m_target < 0 && !m_approaching && seconds(now - m_goalStarted) > goalTimeoutS()) {
        post(Severity::Warning, "goal-skipped",
             format("goal {} not reached within {} s: skipped", m_plannerState.goalIndex + 1,
                    fixedSeconds(goalTimeoutS())));
        const std::size_t skipped = m_plannerState.goalIndex;
        m_sample.skippedGoal = long(skipped);
        ++m_goalsSkipped;
        ++m_plannerState.goalIndex;
        m_goalStarted = now;
        const std::vector<std::size_t> beyond = goalsBeyondAdaptedReach(skipped);
        if (m_plannerState.goalIndex >= m_path.size()) {
            m_traceFinished = true;
            enterMode(LoopMode::Idle, Severity::Info, "trace-done",
                      format("trace done: {} goals reached, {} skipped", m_goalsReached, m_goalsSkipped));
        } else if (!beyond.empty() && beyond.front() == skipped) {
            m_skippedInARow = 0;
            const Eigen::Vector3d &g = m_path[skipped];
            const std::size_t after = std::min(kReachLookahead, m_path.size() - skipped - 1);
            enterMode(LoopMode::Hold, Severity::Warning, "goal-beyond-model",
                      format("goal {} of {} ({}, {}, {}) mm is beyond the robot's reach as its model has learnt it "
                             "(c x{} x{} x{} of the profile's), {}: the path needs more than this bench's pressure "
                             "ceiling; automatic motion stopped (move the path, or calibrate the actuator)",
                             skipped + 1, m_path.size(), fixed(g.x(), 1), fixed(g.y(), 1), fixed(g.z(), 1),
                             fixed(m_sample.modelGain.x(), 2), fixed(m_sample.modelGain.y(), 2),
                             fixed(m_sample.modelGain.z(), 2),
                             beyond.size() > 1 ? format("and so are {} of the {} goals after it (up to goal {})",
                                                        beyond.size() - 1, after, beyond.back() + 1)
                                               : format("the {} goals after it within reach", after)));
        } else if (++m_skippedInARow >= kMaxSkippedInARow) {
            m_skippedInARow = 0;
            enterMode(LoopMode::Hold, Severity::Warning, "goals-failing",
                      format("{} goals in a row not reached in time: the robot is not following its model; "
                             "automatic motion stopped (calibrate the actuator, or check the pumps and the "
                             "profile's balloon model)",
                             kMaxSkippedInARow));
        }
    }
    if (m_mode == LoopMode::Manual && m_jogHold)
        advanceHeldJog(dt);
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
    m_sample.trackerRateHz = double(m_frameTimes.size());
    m_sample.expertChambers = m_expertChambers;
    m_sample.goalCount = m_path.size();
    m_sample.goalIndex = std::min(m_plannerState.goalIndex, m_path.empty() ? 0 : m_path.size() - 1);
    m_sample.target = m_target;
    m_sample.resumable = resumable();
    m_sample.resumeTarget = m_paused ? m_paused->target : -1;
    m_sample.jogHeld = m_jogHold.has_value();
    m_sample.jogSpeedMmPerS = m_jogHold ? jogSpeedMmPerS(m_jogHold->stepMm.norm()) : 0.0;
    m_sample.projectedTargetsMm = m_projectedMm; // assignment reuses the sample's storage
    m_sample.plateValid = m_plateValid;
    m_sample.plateToBase = m_plateToBase;
    m_sample.tissue = m_tissue;
    m_sample.tissueMarginMm = m_profile.limits.minTissueClearanceMm;
    m_sample.pathShiftMm = m_pathShiftMm;
    m_sample.targetsMm = m_targetsNowMm;
    if (m_mode == LoopMode::Manual && !m_expertChambers) {
        m_sample.haveGoal = true;
        m_sample.goalMm = m_manualGoalMm;
    } else if (m_approaching && m_mode == LoopMode::Auto) {
        m_sample.haveGoal = true;
        m_sample.goalMm = m_approachGoalMm;
    } else if (m_target >= 0 && m_target < int(m_sample.projectedTargetsMm.size())) {
        m_sample.haveGoal = true;
        m_sample.goalMm = m_sample.projectedTargetsMm[std::size_t(m_target)];
    } else {
        m_sample.haveGoal = m_mode == LoopMode::Auto && !m_path.empty();
        m_sample.goalMm = m_path.empty() ? Eigen::Vector3d::Zero() : m_path[m_sample.goalIndex];
    }
    // The anchor procedure, after the loop: the torque handle's samples, its confirmations.
    m_torqueSamples.clear();
    if (m_bench.torque && m_bench.torque->state() == DeviceState::Streaming)
        m_torqueSamples = m_bench.torque->takeSamples();
    m_procedure.tick(*this, now, m_torqueSamples, m_bench.sim.get());
    m_procedure.describe(m_sample, m_plateToBase);

    m_sample.tickMicros = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now()
                                                                    - workStart).count();
    if (m_recorder) {
        recordProcedure();
        recordTick();
    }
    if (m_samples)
        m_samples(m_sample);
}

Status ControlEngine::requestProcedure(ProcedureState to)
{
    recordCommand("procedure", toString(to));
    return m_procedure.request(to, *this, m_now);
}

void ControlEngine::holdForProcedure(const std::string &cause)
{
    m_target = -1;
    safetyEvent("procedure-abort", "procedure aborted (" + cause + "): SAFE HOLD, reset to go on");
}

void ControlEngine::abortProcedure(const std::string &cause)
{
    recordCommand("abort", cause);
    m_procedure.abort(*this, m_now, cause);
}

Status ControlEngine::turnSimulatedHandle(bool turning)
{
    recordCommand("turn-handle", turning ? "on" : "off");
    if (!m_bench.sim || !m_bench.torque)
        return Error{"the handle is turned by hand on a real bench"};
    if (turning)
        m_bench.sim->handle().startTurning();
    else
        m_bench.sim->handle().stopTurning();
    return {};
}

} // namespace coil::app
