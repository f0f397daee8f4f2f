// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "core/loopstate.h"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <chrono>
#include <cstdint>
#include <string>

namespace coil::devices {

/// Devices never read a clock themselves: they are told the session time in poll().
using coil::Timestamp;
using coil::seconds;
using coil::PumpState;

/// Where a device is in its lifecycle. Fault means the link or the device failed and it
/// must be disconnected and connected again.
enum class DeviceState { Disconnected, Connected, Streaming, Fault };
const char *toString(DeviceState state);


struct ChamberReading {
    double measuredKPa = 0.0;
    double setpointKPa = 0.0; ///< the set point the controller is holding
    double volumeUl = 0.0;    ///< saline displaced by the syringe
};

/// One telemetry frame of the three-channel pump controller.
struct PressureTelemetry {
    Timestamp time{};
    std::array<ChamberReading, 3> chambers{};
    PumpState state = PumpState::Idle;
    std::uint64_t sequence = 0; ///< increases with every new frame
};

/// Tracking status of one tool, as the NDI Combined API reports it.
enum class PoseStatus { Valid, Missing, OutOfVolume, Disabled };
const char *toString(PoseStatus status);

/// A 6-DoF pose of one tool in the tracker frame {T}.
struct ToolPose {
    Timestamp time{};                ///< when the tracker measured it
    Eigen::Vector3d positionMm = Eigen::Vector3d::Zero();
    Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
    double rmsErrorMm = 0.0;         ///< the tracker's own quality figure
    PoseStatus status = PoseStatus::Missing;
    std::uint32_t frame = 0;         ///< the tracker's frame number

    bool valid() const { return status == PoseStatus::Valid; }
};

/// One sample of the anchor-delivery handle.
struct TorqueSample {
    Timestamp time{};
    double torqueNmm = 0.0;
    int hallCounts = 0;
    std::uint32_t sequence = 0;
};

/// The motile plate's pose in {T}: origin at its centre, z along its normal.
struct StagePose {
    Timestamp time{};
    Eigen::Isometry3d plateToTracker = Eigen::Isometry3d::Identity();
    bool valid = false;
};

} // namespace coil::devices
