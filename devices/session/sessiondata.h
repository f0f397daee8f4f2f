// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// What a session file holds, as plain values: the loop's samples, what the devices
// reported, the simulated bench's ground truth, and events. Written by the recorder,
// read by replay.

#include "devices/devicetypes.h"

#include "core/loopstate.h"

#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace coil::devices {

/// What the control loop read from its devices in one tick, exactly as it read it: the
/// replay devices give the same values back at the same ticks.
struct DeviceReadings {
    std::optional<PressureTelemetry> telemetry;               ///< none without a controller
    std::vector<std::pair<std::string, ToolPose>> poses;      ///< every tool the loop read
    std::vector<TorqueSample> torque;                         ///< the samples taken this tick
    double batteryPercent = 0.0;
    /// Each device's lifecycle state and fault reason, by role.
    std::vector<std::pair<std::string, std::pair<DeviceState, std::string>>> states;
};

/// The simulated bench's ground truth in one tick (absent on a real bench).
struct GroundTruth {
    Eigen::Vector3d tipMm = Eigen::Vector3d::Zero(); ///< the plant's true tool tip in {B}
    double contactForceN = 0.0;                       ///< the true contact force
};

/// One tick as recorded.
struct TickRecord {
    LoopSample sample;
    DeviceReadings readings;
    std::optional<GroundTruth> truth;
};

/// Something that happened, with its session time. Kinds: "message" (the operator
/// channel), "transition" (procedure), "command" (an operator or script command), "anchor"
/// (an anchor implanted, `data` its record), "measurement", "landmarks", "path",
/// "registration", "device" (a lifecycle change), "run" (a headless run's start and end),
/// "calibration" (a bench calibration's notes and holds), "timing" (the loop's scheduling
/// and timing), "quit" (a quit and why).
struct SessionEvent {
    Timestamp time{};
    std::string kind;
    Severity severity = Severity::Info;
    std::string cause; ///< a stable key, as LoopMessage's
    std::string text;  ///< for a person
    std::string data;  ///< JSON, or empty
};

} // namespace coil::devices
