// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "device.h"

#include <Eigen/Core>

#include <cstdint>

namespace coil::devices {

/// The three-channel pump controller: a pressure PID per chamber on the controller's side,
/// set points from the host (protocols/pump-controller.md).
///
/// Threads: control thread, except emergencyStop(), which any thread may call at any time.
/// The controller latches FAULT when its heartbeat stops for 500 ms (its own watchdog),
/// when it is E-stopped, or when it refuses an over-pressure set point; clearFault() is
/// the only way out.
class PressureController : public Device {
public:
    /// Set points for chambers 1–3, kPa. The controller refuses values above its ceiling.
    virtual void setSetpoints(const Eigen::Vector3d &pressuresKPa) = 0;
    /// Keeps the controller's watchdog fed; send at least every 100 ms.
    virtual void sendHeartbeat(std::uint32_t sequence) = 0;
    /// Drives every chamber to 0 kPa at the controller's safe rate.
    virtual void vent() = 0;
    /// Leaves FAULT (after an E-stop or a watchdog trip) with every set point at the
    /// pressure the chamber holds now, so that clearing moves nothing.
    virtual void clearFault() = 0;
    /// Stops every pump motor now and latches FAULT. Thread-safe and idempotent.
    virtual void emergencyStop() = 0;

    /// The newest telemetry frame.
    virtual PressureTelemetry telemetry() const = 0;

protected:
    using Device::Device;
};

} // namespace coil::devices
