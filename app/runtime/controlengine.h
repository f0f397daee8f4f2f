// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "app/runtime/anchorprocedure.h"
#include "app/runtime/loopdata.h"

#include "core/model/planner.h"
#include "core/path/tissue.h"
#include "devices/benchprofile.h"
#include "devices/deviceregistry.h"
#include "devices/session/sessiondata.h"

#include <atomic>
#include <deque>
#include <limits>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

namespace coil::app {

class SessionRecorder;

/// Whether automatic motion may come closer to the tissue than limits.minTissueClearanceMm.
enum class ContactPolicy {
    KeepClear,    ///< refuse a path or target within the margin of the plate's swept volume
    AllowContact, ///< the operator has seen the clearance and goes on anyway
};

/// The closed loop, one tick at a time: polls the devices, enforces the safety rules,
/// runs the planner on every new tracker frame, slews and sends the set points, feeds the
/// pump controller's heartbeat, and reports a LoopSample. No thread and no clock of its own:
/// ControlLoop drives it on the control thread in real time, `coilpilot trace` in virtual
/// time. All members on the driving thread, except requestEmergencyStop().
///
/// Safety rules, each with a test (resources/guide/hazards.md):
/// - set points clamped to the ceiling and slewed at the rate limit, per chamber;
/// - a measured pressure above ceiling + margin: SafeHold and vent;
/// - tip data older than the tracker timeout: automatic motion stops (Hold); after a
///   short outage it resumes once the tip data has been fresh for 50 ms (three frames at
///   40 Hz), after a long one the operator decides;
/// - a device in Fault or gone, or the pump controller in FAULT: SafeHold;
/// - the pump controller's heartbeat at the profile's period;
/// - E-stop from every mode, idempotent, left only by resetEmergencyStop();
/// - in Manual, motion only while a jog is held: a press moves one step, a key held on
///   moves at jogSpeedMmPerS(step); the goal never leads the tip by more than
///   kMaxJogLeadMm, and stopJog() (key release, focus lost) stops it where it is;
/// - resume() goes back only to the run and the mode that were paused (never to a run an
///   E-stop or reset discarded), and never into automatic motion while the procedure is in
///   Contact or Implant;
/// - a touch of the plate in automatic motion that was to keep clear is a Hold, whatever
///   the tuning or the plant made the tip stray;
/// - a loop that falls behind (no tick for a heartbeat period, or more than
///   kMaxMissedTicksPerS of its 1 ms ticks missed within a second): automatic motion and
///   jogging stop (Hold); the operator resumes;
/// - kMaxSkippedInARow goals skipped one after another are a Hold: the robot is not
///   following the model, and a trace that goes on only times out goal after goal;
/// - with the model's adaptation on, a skipped goal that the model as learnt cannot reach
///   (the plant is weaker than the profile's model) is a Hold at once, naming the goals
///   ahead that are beyond it too, instead of a trace that skips them one by one;
/// - the tip more than kMaxTrackingErrorMm from the goal it traces for kOffPathS (time off
///   less time back on) is a Hold: on a plant far off its model the loop, chasing a goal it
///   cannot reach, drove the tip 12 mm off the path before the skips stopped it;
/// - with the plate tracked, no automatic motion starts until its swept volume is known:
///   a trace or target waits up to kTissueWaitS and is then refused, unless contact is allowed;
/// - in contact with the plate, the deflection is not fed back as model error, and above
///   the contact force limit the goal backs off (Manual), the chambers hold (expert) or the
///   loop holds (Auto), and jogs toward the plate are refused;
/// - while an anchor is driven (procedure in Implant) nothing moves the robot but a jog
///   straight away from the plate; Abort puts the loop in SafeHold.
class ControlEngine {
public:
    using MessageSink = std::function<void(const LoopMessage &)>;
    using SampleSink = std::function<void(const LoopSample &)>;

    /// Takes the bench. Messages and samples are delivered on the driving thread.
    static Result<std::unique_ptr<ControlEngine>> create(devices::Bench bench,
                                                         const devices::BenchProfile &profile,
                                                         MessageSink messages, SampleSink samples);
    ~ControlEngine();

    /// Connects and starts every device. On failure, nothing is left connected.
    Status connect(devices::Timestamp now);
    /// Starts venting every chamber at the controller's safe rate (not in E-stop, where the
    /// pumps hold), a trace or a jog under way first stopped in a Hold with nothing to resume.
    /// Keep ticking — the heartbeat must go on — until ventDone().
    void startVent();
    /// The operator's vent (Idle or Hold, no anchor engaged): every chamber to zero at the
    /// controller's safe rate; the next motion command sends set points again.
    Status ventChambers();
    /// Every chamber below 1 kPa, or venting impossible (E-stop, controller lost).
    bool ventDone() const;
    /// Stops and disconnects every device. Vent first (startVent) unless in E-stop.
    void shutdown();

    /// The path to trace, in {B}, and the landmarks it was fitted through (they name where
    /// a path comes too close; may be empty); refused while tracing.
    Status setPath(std::vector<Eigen::Vector3d> goalsMm, std::vector<Eigen::Vector3d> landmarksMm = {});
    /// Trace at a stand-off: at the start the path moves along the plate's normal until
    /// every point is `mm` clear of the swept volume (never toward the tissue). 0: as drawn.
    Status setStandOffMm(double mm);
    double standOffMm() const { return m_standOffMm; }
    /// The drawn path moved to the stand-off (as drawn at 0); the error says why it cannot be
    /// (no swept volume yet, points beyond the reach).
    Result<std::vector<Eigen::Vector3d>> pathAtStandOff() const;
    /// Starts tracing from the first goal (Idle or Hold). With the plate tracked, a path
    /// closer than limits.minTissueClearanceMm to its swept volume is refused (a
    /// "clearance" message says where) unless `policy` allows contact; without a tracked
    /// plate a "clearance-unchecked" warning says no check was possible. Asked before the
    /// plate has been watched kMinTissueObservationS, the trace waits for it ("trace-waiting").
    Status startTrace(ContactPolicy policy = ContactPolicy::KeepClear);
    /// Operator pause: Auto → Hold.
    void pause();
    /// Hold → the run and mode that were paused (Auto on the trace or target, or Manual),
    /// when the tracker is fresh again; refused when nothing paused is left.
    Status resume();
    /// What resume() would do now.
    ResumeKind resumable() const;
    /// Chamber set points by hand (Idle, Hold or Manual), through the same ceiling and rate limit.
    Status requestSetpoints(const Eigen::Vector3d &pressuresKPa);

    /// Closed loop to projected target n (Idle, Hold or Manual); on arrival the loop hands
    /// over to Manual for the operator to close contact.
    Status goToTarget(int n, ContactPolicy policy = ContactPolicy::KeepClear);
    /// The plate's surface over the motion observed so far (valid once watched for
    /// kMinTissueObservationS), and the path (as it would be traced now) against it.
    const SweptSurface &tissue() const { return m_tissue; }
    PathClearance pathClearance() const;
    /// The last startTrace() or goToTarget() was refused for the tissue's clearance, and a
    /// "clearance" message has said so (the console asks whether to go on anyway).
    bool refusedForClearance() const { return m_refusedForClearance; }
    /// A swept volume needs this long a look at the plate: two beats at 60 per minute.
    static constexpr double kMinTissueObservationS = 1.8;
    /// How long a trace or target asked for waits for the swept volume before it is
    /// refused: the observation and two more beats.
    static constexpr double kTissueWaitS = kMinTissueObservationS + 2.0;
    /// The profile names a plate sensor: automatic motion needs its swept volume.
    bool tracksPlate() const { return !m_profile.referenceTool.empty(); }
    /// Keyboard control (Idle, Hold or Auto): the tip goal moves with jog().
    Status enterManual();
    /// Manual → Idle, holding where it is.
    void leaveManual();
    /// Moves the manual goal by deltaMm in {B}; the goal leads the tip by at most
    /// kMaxJogLeadMm, so a held key cannot run ahead of the robot.
    Status jog(const Eigen::Vector3d &deltaMm);
    /// A jog key pressed (Manual): one step of stepMm at once; held past kJogDwellS, the
    /// goal moves on along it at jogSpeedMmPerS(|stepMm|) until stopJog().
    Status startJog(const Eigen::Vector3d &stepMm);
    /// Stops a jog: the goal becomes where the tip is now; a tap (released within
    /// kJogDwellS of its press) keeps its one step.
    void stopJog();
    static constexpr double kJogDwellS = 0.4;
    /// A held jog's speed: two steps a second, at most kMaxJogSpeedMmPerS.
    static double jogSpeedMmPerS(double stepMm);
    static constexpr double kMaxJogSpeedMmPerS = 2.0;
    /// Goals skipped one after another before automatic motion stops (a Hold).
    static constexpr std::size_t kMaxSkippedInARow = 10;
    /// How far the measured tip may be from the path goal it traces, and for how long,
    /// before automatic motion stops (a Hold). A loop that follows its model keeps within
    /// about 1 mm (2.7 mm at worst over 40 random benches); the readings' noise is 0.6 mm.
    static constexpr double kMaxTrackingErrorMm = 5.0;
    static constexpr double kOffPathS = 0.1;
    /// The loop's period, and how far behind it may fall before motion stops: no tick for
    /// a whole heartbeat period (limits.heartbeatPeriodMs: the heartbeat, the set points and
    /// every safety check came a period late), or half of its ticks missed within a second
    /// (a loop that no longer keeps its time: the next stall is near).
    static constexpr std::int64_t kTickPeriodNs = 1'000'000;
    static constexpr std::uint64_t kMaxMissedTicksPerS = 500;
    double maxTickGapMs() const { return m_profile.limits.heartbeatPeriodMs; }
    /// Ticks missed (1 ms deadlines that passed with no tick) in the last second, and in all.
    std::uint64_t missedTicksInLastSecond() const { return m_missedInLastS; }
    std::uint64_t missedTicks() const { return m_missedTicksTotal; }
    /// The contact decision looks back one beat at 60 per minute.
    static constexpr double kContactWindowS = 1.0;
    /// In Manual: keys drive single chambers instead of the tip.
    Status setExpertChambers(bool on);
    /// In Manual with expert chambers: one chamber's set point by deltaKPa.
    Status stepChamber(int chamber, double deltaKPa);

    /// Devices and their state, for the devices panel.
    std::vector<DeviceStatus> deviceStatuses() const;

    static constexpr double kMaxJogLeadMm = 2.0;
    /// Thread-safe, idempotent: stops the pumps now and latches E-stop on the next tick.
    void requestEmergencyStop();
    /// The operator's reset: EStop or SafeHold → Idle, lost devices reconnected. The
    /// present pressures are held, except after an over-pressure, when venting goes on.
    Status resetEmergencyStop();

    void tick(Timestamp now);

    /// Records every tick (sample, device readings, the simulation's ground truth) and every
    /// message, command, procedure transition and implanted anchor to `recorder` (not owned;
    /// null stops recording). Set between ticks.
    void setRecorder(SessionRecorder *recorder) { m_recorder = recorder; }
    /// An event from outside the loop (the console's imports, a run's start and end) into
    /// the session, with the loop's present time.
    void note(devices::SessionEvent event);

    /// The anchor procedure: the operator's request for its next state (the error says why
    /// not), and Abort (SafeHold, motion stopped).
    Status requestProcedure(ProcedureState to);
    void abortProcedure(const std::string &cause);
    AnchorProcedure &procedure() { return m_procedure; }
    const AnchorProcedure &procedure() const { return m_procedure; }
    /// The procedure's Abort: the loop to SafeHold (set points frozen, any pending resume or
    /// target dropped); the operator's reset is needed before anything moves again.
    void holdForProcedure(const std::string &cause);
    /// The tip reached the projected target it was sent to (and the loop handed over).
    bool arrivedAtTarget() const { return m_arrivedAtTarget; }
    /// The simulated operator's hands on the handle (sim only): turning or not.
    Status turnSimulatedHandle(bool turning);
    bool hasTorqueHandle() const { return m_bench.torque != nullptr; }
    /// The torque handle's samples of the last tick (empty unless it streams): its raw
    /// counts, for a calibration's hold capture.
    const std::vector<devices::TorqueSample> &torqueSamples() const { return m_torqueSamples; }
    /// The anchor targets in the plate's frame {S}, from the profile.
    const std::vector<Eigen::Vector3d> &plateTargetsMm() const { return m_profile.plate.targetsMm; }
    /// The simulated bench, when there is one: ground truth for reports.
    devices::SimBench *simulation() const { return m_bench.sim.get(); }

    /// The tracker's nominal frame rate (0 without a tracker).
    double trackerRateHz() const { return m_bench.tracker ? m_bench.tracker->nominalRateHz() : 0.0; }
    LoopMode mode() const { return m_mode; }
    const LoopSample &sample() const { return m_sample; }
    bool traceFinished() const { return m_traceFinished; }
    /// The model's estimate as learnt out of contact (planner.adaptation), if the loop has
    /// one: its gains, shifts and offset.
    const std::optional<ModelEstimate> &adaptedModel() const { return m_freeModel; }
    /// Held for a tracker outage that may still resume by itself.
    bool awaitingTracker() const { return m_mode == LoopMode::Hold && m_staleHold; }
    std::size_t goalsReached() const { return m_goalsReached; }
    std::size_t goalsSkipped() const { return m_goalsSkipped; }

private:
    ControlEngine(devices::Bench bench, const devices::BenchProfile &profile, PathPlanner planner,
                  BalloonModel balloon, Kinematics kinematics, MessageSink messages, SampleSink samples);

    void post(Severity severity, const char *cause, std::string text);
    void recordCommand(const char *command, std::string detail = {});
    void recordTick();
    void recordProcedure();
    /// The adapted model into the sample, and into the session every kModelRecordS.
    void publishModel();
    /// With the adaptation on: of goal `goal` and the kReachLookahead goals after it, those
    /// beyond the model's reach as learnt (its stacks' adapted length range, its tip offset).
    std::vector<std::size_t> goalsBeyondAdaptedReach(std::size_t goal) const;
    /// A safety event: SafeHold with its cause, or, in E-stop, the cause recorded once.
    void safetyEvent(const char *cause, std::string text);
    void freezeSetpoints();
    void enterMode(LoopMode mode, Severity severity, const char *cause, std::string text);
    /// In Auto on the path: the tip too far from its goal for too long is a Hold.
    void checkTracking();
    void checkDevices();
    void readTracker();
    void runPlanner();
    /// One planner step from the tip now: the set points, the estimate and the free-space
    /// offset taken; a refusal holds the loop and gives nothing.
    std::optional<PlannerStep> plannerStep(std::span<const Eigen::Vector3d> goalsMm, const PlannerState &state);
    void readPlate();
    Eigen::Vector3d estimatedTipMm() const;
    void updateTargets();
    void sendSetpoints(double dt);

    devices::Bench m_bench;
    devices::BenchProfile m_profile;
    PathPlanner m_planner;
    BalloonModel m_balloon;
    Kinematics m_kinematics;
    MessageSink m_messages;
    SampleSink m_samples;

    LoopMode m_mode = LoopMode::Idle;
    std::string m_modeCause;         ///< the cause of the present mode, for de-duplication
    std::string m_modeText;          ///< and what was said when the loop entered it
    bool m_venting = false;
    bool m_overPressureVent = false; ///< SafeHold for over-pressure: a reset keeps venting
    Timestamp m_now{};
    Timestamp m_lastTick{};
    bool m_ticked = false;
    std::deque<std::pair<Timestamp, std::uint64_t>> m_missedWindow; ///< the last second's gaps, as missed ticks
    std::uint64_t m_missedInLastS = 0;
    std::uint64_t m_missedTicksTotal = 0;
    /// Counts the deadlines missed before this tick and stops motion when the loop is too late.
    void checkLoopTiming(Timestamp now);
    std::atomic<bool> m_estopRequested{false};

    std::vector<Eigen::Vector3d> m_path;      ///< as traced: the drawn path + m_pathShiftMm
    std::vector<Eigen::Vector3d> m_drawnPath; ///< as given to setPath
    std::vector<Eigen::Vector3d> m_landmarks;
    double m_standOffMm = 0.0;
    Eigen::Vector3d m_pathShiftMm = Eigen::Vector3d::Zero();
    /// Checks the drawn path at the stand-off against the swept volume and, when it may
    /// go, sets m_path. The refusal names the points.
    Status preparePath(ContactPolicy policy);
    Status beginTrace(ContactPolicy policy);
    /// A trace (target −1) or target asked for before the plate's swept volume was known:
    /// it begins (or is refused) as soon as it is, or is refused at the deadline unless
    /// contact is allowed; any other command cancels it.
    struct PendingRun {
        int target = -1;
        ContactPolicy policy = ContactPolicy::KeepClear;
        Timestamp deadline{};
    };
    std::optional<PendingRun> m_pending;
    void startPending();
    std::string tissueUnknown() const;
    Status beginTarget(int n, ContactPolicy policy);
    /// What a Hold paused: the mode it came from and the target (−1: the trace). Cleared
    /// by every mode but Hold, so an E-stop or reset discards it.
    struct PausedRun {
        LoopMode mode = LoopMode::Auto;
        int target = -1;
    };
    std::optional<PausedRun> m_paused;
    /// The contact policy of the automatic motion under way: keeping clear, a touch holds.
    ContactPolicy m_runPolicy = ContactPolicy::KeepClear;
    /// A jog key held: its step, and when it was pressed.
    struct JogHold {
        Eigen::Vector3d stepMm = Eigen::Vector3d::Zero();
        Timestamp since{};
    };
    std::optional<JogHold> m_jogHold;
    Status jogAllowed(const Eigen::Vector3d &deltaMm) const;
    void moveManualGoal(const Eigen::Vector3d &deltaMm);
    /// Said once per spell of Manual, at the first jog with a chamber in the films' stiction
    /// band ("manual-in-band"): the stacks stick and slip there, and a released key can leave
    /// the tip moving on by up to the play.
    void warnOfManualInBand();
    bool m_manualBandWarned = false;
    void advanceHeldJog(double dt);
    /// In-contact readings over the last kContactWindowS: time, gap, force.
    struct ContactReading {
        Timestamp time{};
        double gapMm = 0.0;
        double forceN = 0.0;
    };
    std::deque<ContactReading> m_contactWindow;
    bool m_refusedForClearance = false;
    Status checkTissue(std::span<const Eigen::Vector3d> pointsMm, ContactPolicy policy, const std::string &what);
    /// Why there is no fresh tip pose: the tracker's state, the tip tool's status or its age.
    std::string whyNoTip() const;
    /// During a trace: a message when contact with the plate starts and when it ends.
    void reportTraceContact();
    PlannerState m_plannerState;
    Timestamp m_goalStarted{};
    bool m_traceFinished = false;
    std::size_t m_goalsReached = 0;
    std::size_t m_goalsSkipped = 0;
    std::size_t m_skippedInARow = 0;
    double m_offPathS = 0.0; ///< time the tip was too far from its goal, less time back

    Eigen::Vector3d m_targetKPa = Eigen::Vector3d::Zero(); ///< what the planner or operator asks
    Eigen::Vector3d m_sentKPa = Eigen::Vector3d::Zero();   ///< after ceiling and slew
    Timestamp m_lastSend{};
    Timestamp m_lastHeartbeat{};
    Timestamp m_faultClearedAt{-1};
    std::uint32_t m_heartbeatSequence = 0;

    std::uint32_t m_lastFrame = 0;
    bool m_haveTip = false;
    Timestamp m_tipTime{};
    double m_tipRmsMm = std::numeric_limits<double>::quiet_NaN(); ///< the tracker's RMS for the reading
    Eigen::Vector3d m_tipMm = Eigen::Vector3d::Zero();
    bool m_newFrame = false;
    bool m_staleHold = false;           ///< Hold because the tracker went stale
    Timestamp m_staleSince{};  ///< when the data went stale
    int m_freshFrames = 0;              ///< fresh frames since then
    Timestamp m_freshSince{};           ///< the first of them
    Timestamp m_frameArrived{};         ///< when the newest tip frame came
    double m_frameDtS = 0.0;            ///< the time between it and the one before (planner's dt)

    /// A plate pose no older than the tracker timeout.
    bool plateIsFresh() const;
    void updateContact();
    /// Automatic motion starts by closing on its first goal at a bounded speed: the goal
    /// the planner sees moves from the tip to it (kApproachSpeedMmPerS).
    void startApproach();
    Eigen::Vector3d approach(const Eigen::Vector3d &goalMm);
    bool m_approaching = false;
    Eigen::Vector3d m_approachGoalMm = Eigen::Vector3d::Zero();
    Timestamp m_approachUpdated{};
    /// How long the current goal may take before it is skipped.
    double goalTimeoutS() const;
    PlannerState freshPlannerState() const;
    /// While an anchor is driven nothing may move the robot but a retreat from the plate.
    Status anchorEngaged() const;

    Eigen::Vector3d m_manualGoalMm = Eigen::Vector3d::Zero();
    bool m_inContact = false;
    double m_contactForceN = 0.0;
    bool m_forceLimited = false; ///< at the contact force limit: no jog toward the plate
    Timestamp m_plateTime{};
    bool m_plateWasFresh = false;
    std::optional<ModelEstimate> m_freeModel; ///< the model's error as learnt out of contact
    std::optional<Timestamp> m_modelRecordedAt; ///< when the session last had the estimate
    /// The measured pressures of the last second (telemetry), to compare a reading with the
    /// pressures of its capture time.
    std::deque<std::pair<Timestamp, Eigen::Vector3d>> m_pressureHistory;
    std::uint64_t m_lastTelemetrySequence = 0;
    void recordPressures();
    /// Warns ("path-in-band") of the stretches of the path to trace that need a chamber in
    /// its stiction band.
    void warnOfStictionBand();
    Eigen::Vector3d measuredPressuresAt(Timestamp t) const;
public:
    /// The last second of the pump controller's telemetry, every frame (time, measured
    /// pressures), oldest first: what a reader that ticks late has missed.
    const std::deque<std::pair<Timestamp, Eigen::Vector3d>> &pressureHistory() const { return m_pressureHistory; }
private:
    bool m_arrivedAtTarget = false;
    bool m_expertChambers = false;
    int m_target = -1; ///< the projected target being approached in Auto, or −1
    PlannerState m_singleGoalState;

    std::vector<PlateObservation> m_plateWindow; ///< the plate over the last 2 s, in {B}
    SweptSurface m_tissue;
    bool m_traceContact = false;  ///< in contact during a trace, for its start and end messages
    Timestamp m_traceContactSince{};
    Timestamp m_traceContactSeen{}; ///< the last tick in contact during the touch being reported
    /// Off the plate this long before a touch's end is reported: the contact flag flickers
    /// with the tracker's noise at the threshold.
    static constexpr double kContactEndHoldS = 0.3;
    std::uint32_t m_lastPlateFrame = 0;
    bool m_plateValid = false;
    Eigen::Isometry3d m_plateToBase = Eigen::Isometry3d::Identity();
    /// The plate's targets now and their projections on the mean plate, recomputed when a
    /// plate frame arrives (40 Hz), not on every tick.
    std::vector<Eigen::Vector3d> m_targetsNowMm;
    std::vector<Eigen::Vector3d> m_projectedMm;
    std::deque<Timestamp> m_frameTimes; ///< fresh tip frames in the last second

    AnchorProcedure m_procedure;
    std::vector<devices::TorqueSample> m_torqueSamples;

    LoopSample m_sample;

    SessionRecorder *m_recorder = nullptr;
    std::size_t m_recordedTransitions = 0;
    std::size_t m_recordedAnchors = 0;
};

} // namespace coil::app
