// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// Value types of the running console: what the control loop publishes and the views
// render. Plain data: no Qt, no clock (times are given), no devices.

#include "core/path/tissue.h"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <chrono>
#include <cstddef>
#include <string>
#include <vector>

namespace coil {

/// Time since the session started, on a steady clock owned by the session (virtual in
/// simulation).
using Timestamp = std::chrono::nanoseconds;

constexpr double seconds(Timestamp t)
{
    return std::chrono::duration<double>(t).count();
}

/// The pump controller's own state (protocols/pump-controller.md: IDLE, RUN, FAULT).
enum class PumpState { Idle, Run, Fault };
const char *toString(PumpState state);

/// What the control loop is doing. E-stop is left only by the operator's reset.
enum class LoopMode {
    Idle,     ///< connected, not moving by itself
    Auto,     ///< closed loop toward the path or a target
    Manual,   ///< the operator jogs the tip (or, in expert mode, single chambers)
    Hold,     ///< automatic motion paused (operator, or stale tracker data); set points held
    SafeHold, ///< a device was lost or misbehaved: nothing moves until the operator acts
    EStop,    ///< pumps stopped and latched
};
const char *toString(LoopMode mode);

enum class Severity { Info, Warning, Error };
const char *toString(Severity severity);

/// One entry of the single operator message channel: safety events, warnings, status.
struct LoopMessage {
    Timestamp time{};
    Severity severity = Severity::Info;
    std::string cause; ///< a stable key: "estop", "tracker-stale", "device-lost", …
    std::string text;  ///< for a person
};

/// The anchor procedure's states (core/procedure/procedure.h has the machine).
enum class ProcedureState {
    Idle,     ///< nothing checked yet
    Ready,    ///< devices connected, chambers at zero
    Planned,  ///< path and anchor targets in place
    Load,     ///< an anchor is being loaded into the driver, to its preload
    Navigate, ///< the closed loop drives to the anchor's projected target
    Contact,  ///< the operator closes the last millimetres by keyboard
    Implant,  ///< the anchor is driven; torque watched until the self-release
    Verify,   ///< the anchor is in; the operator retracts and checks
    Done,     ///< every anchor implanted
    SafeHold, ///< aborted or a safety rule tripped: nothing moves until reset
};

const char *toString(ProcedureState state);
/// An anchor is in the driver's hands: loaded, on its way, in contact, being driven or
/// being checked.
constexpr bool anchorInWork(ProcedureState s)
{
    return s == ProcedureState::Load || s == ProcedureState::Navigate || s == ProcedureState::Contact
           || s == ProcedureState::Implant || s == ProcedureState::Verify;
}

/// What resume (F6) would go back to: the run and the mode that were paused, or nothing.
enum class ResumeKind {
    None,   ///< nothing paused (an E-stop or reset discarded it, or it ended)
    Trace,  ///< the trace, at the goal it was paused at
    Target, ///< closing on the projected target it was paused on
    Manual, ///< manual control, where it was held
};

/// How one device is doing, for the devices panel.
struct DeviceStatus {
    std::string role;  ///< "pressure", "tracker", "torque", "stage"
    std::string name;
    std::string state; ///< "streaming", "fault", …
    std::string detail;
};

/// Everything the loop knows after one tick, in the base frame {B}, kPa and mm. Copied
/// to the GUI (coalesced) and to the sample sink (every tick).
struct LoopSample {
    Timestamp time{};
    LoopMode mode = LoopMode::Idle;
    bool expertChambers = false; ///< in Manual: keys drive single chambers
    PumpState pumpState = PumpState::Idle;
    Eigen::Vector3d setpointKPa = Eigen::Vector3d::Zero(); ///< sent to the controller
    Eigen::Vector3d measuredKPa = Eigen::Vector3d::Zero();
    Eigen::Vector3d volumeUl = Eigen::Vector3d::Zero();
    bool tipValid = false;
    Eigen::Vector3d tipMm = Eigen::Vector3d::Zero();          ///< newest valid reading
    Eigen::Vector3d estimatedTipMm = Eigen::Vector3d::Zero(); ///< the planner's estimate
    double trackerAgeMs = 0.0;
    double trackerRateHz = 0.0;  ///< fresh tip frames per second, over the last second
    std::size_t goalIndex = 0;
    std::size_t goalCount = 0;
    bool haveGoal = false;
    Eigen::Vector3d goalMm = Eigen::Vector3d::Zero(); ///< what the loop is closing on now
    double errorMm = 0.0;        ///< |goal − estimate|
    long reachedGoal = -1;       ///< the path goal reached in this tick, or −1
    long skippedGoal = -1;       ///< the path goal skipped (timed out) in this tick, or −1
    int target = -1;             ///< the projected target being approached, or −1
    /// In Hold: what resume() would do now (None also while the procedure forbids it).
    ResumeKind resumable = ResumeKind::None;
    int resumeTarget = -1;       ///< the target a ResumeKind::Target goes back to
    /// A jog key held: the tip moves at jogSpeedMmPerS until it is released.
    bool jogHeld = false;
    double jogSpeedMmPerS = 0.0;
    bool plateValid = false;
    Eigen::Isometry3d plateToBase = Eigen::Isometry3d::Identity(); ///< the plate now
    std::vector<Eigen::Vector3d> targetsMm;          ///< anchor targets on the plate, now
    std::vector<Eigen::Vector3d> projectedTargetsMm; ///< goals backed off the mean plate
    /// The measured tip's distance from the plate surface along its normal (negative:
    /// pressed in), when the plate is tracked.
    double plateGapMm = 0.0;
    bool inContact = false;
    /// Contact force sensed through the SBA's compliance (deflection × stiffness), N.
    double contactForceEstimateN = 0.0;
    /// The one contact decision the panel and Implant share: in contact at some time over
    /// the last beat (the plate moves), the closest gap and the largest force over it.
    bool contactHeld = false;
    double beatMinGapMm = 0.0;
    double beatPeakForceN = 0.0;
    /// The plate's surface over the motion the tracker has shown (valid once it has been
    /// watched long enough), and the clearance automatic motion keeps from it.
    SweptSurface tissue;
    double tissueMarginMm = 0.0;
    /// How far the traced path stands moved from the drawn one (a stand-off), in {B}.
    Eigen::Vector3d pathShiftMm = Eigen::Vector3d::Zero();
    // The anchor procedure.
    ProcedureState procedureState = ProcedureState::Idle;
    int anchor = -1;         ///< the anchor in work, 0-based; −1 before the first
    int anchorsPlanned = 0;
    int anchorTarget = -1;   ///< the plate target the anchor goes to
    double torqueNmm = 0.0;  ///< the handle, newest sample
    double preloadNmm = 0.0;      ///< the medium's loading target
    double expectedPeakNmm = 0.0; ///< the medium's deployment peak
    bool preloadReached = false;
    bool handleTurning = false; ///< the simulated operator's hands (sim only)
    std::vector<Eigen::Vector3d> anchorsMm; ///< implanted anchors, where they are now in {B}
    double tickMicros = 0.0;     ///< how long this tick's work took
    /// The controller's model as its online adaptation (planner.adaptation) has learnt it,
    /// once it has taken a reading: per chamber the stroke gain (the open-end correction c
    /// over the profile's) and the shift of the deflated length ℓ0 from the profile's, and
    /// the tip offset, mm. Not adapted: the profile's model.
    bool modelAdapted = false;
    Eigen::Vector3d modelGain = Eigen::Vector3d::Ones();
    Eigen::Vector3d modelShiftMm = Eigen::Vector3d::Zero();
    Eigen::Vector3d modelOffsetMm = Eigen::Vector3d::Zero();
};

/// An anchor target on the plate and the goal the planner aims for: the target on the
/// plate's mean pose, backed off along the plate's normal (its z, toward the robot) by the
/// stand-off, so that the tip points at the target before the operator closes contact.
Eigen::Vector3d projectedTargetMm(const Eigen::Isometry3d &meanPlateToBase,
                                  const Eigen::Vector3d &targetInPlateMm, double standOffMm);

} // namespace coil
