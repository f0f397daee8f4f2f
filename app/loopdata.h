// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "devices/devicetypes.h"

#include <Eigen/Core>

#include <QMetaType>

#include <cstddef>
#include <string>

namespace coil::app {

/// What the control loop is doing. E-stop is left only by the operator's reset.
enum class LoopMode {
    Idle,     ///< connected, not moving by itself
    Auto,     ///< tracing the path closed-loop
    Hold,     ///< automatic motion paused (operator, or stale tracker data); set points held
    SafeHold, ///< a device was lost or misbehaved: nothing moves until the operator acts
    EStop,    ///< pumps stopped and latched
};
const char *toString(LoopMode mode);

enum class Severity { Info, Warning, Error };
const char *toString(Severity severity);

/// One entry of the single operator message channel: safety events, warnings, status.
struct LoopMessage {
    devices::Timestamp time{};
    Severity severity = Severity::Info;
    std::string cause; ///< a stable key: "estop", "tracker-stale", "device-lost", …
    std::string text;  ///< for a person
};

/// Everything the loop knows after one tick, in {B} and kPa. A value type: copied to the
/// GUI (coalesced) and to the sample sink (every tick).
struct LoopSample {
    devices::Timestamp time{};
    LoopMode mode = LoopMode::Idle;
    devices::PumpState pumpState = devices::PumpState::Idle;
    Eigen::Vector3d setpointKPa = Eigen::Vector3d::Zero();   ///< sent to the controller
    Eigen::Vector3d measuredKPa = Eigen::Vector3d::Zero();
    Eigen::Vector3d volumeUl = Eigen::Vector3d::Zero();
    bool tipValid = false;
    Eigen::Vector3d tipMm = Eigen::Vector3d::Zero();          ///< newest valid reading
    Eigen::Vector3d estimatedTipMm = Eigen::Vector3d::Zero(); ///< the planner's estimate
    double trackerAgeMs = 0.0;
    std::size_t goalIndex = 0;
    std::size_t goalCount = 0;
    Eigen::Vector3d goalMm = Eigen::Vector3d::Zero();
    double errorMm = 0.0;        ///< |goal − estimate|
    long reachedGoal = -1;       ///< the goal reached in this tick, or −1
    long skippedGoal = -1;       ///< the goal skipped (timed out) in this tick, or −1
    double tickMicros = 0.0;     ///< how long this tick's work took
};

} // namespace coil::app

Q_DECLARE_METATYPE(coil::app::LoopSample)
Q_DECLARE_METATYPE(coil::app::LoopMessage)
