// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "device.h"

#include <vector>

namespace coil::devices {

/// The anchor-delivery handle with its Hall-effect torque sensor (Bluetooth LE, or the
/// serial fallback, or the simulator). Threads: control thread.
class TorqueHandle : public Device {
public:
    /// Samples that arrived since the last call, oldest first.
    virtual std::vector<TorqueSample> takeSamples() = 0;
    /// Battery charge, 0–100 %.
    virtual double batteryPercent() const = 0;
    /// Samples the handle sent that never arrived (sequence gaps).
    virtual std::uint64_t lostSamples() const = 0;

protected:
    using Device::Device;
};

} // namespace coil::devices
