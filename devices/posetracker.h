// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "device.h"

#include <string>
#include <vector>

namespace coil::devices {

/// A 6-DoF tracker (NDI Aurora, PLUS over OpenIGTLink, or the simulator) reporting poses of
/// named tools in its own frame {T}. Threads: control thread.
class PoseTracker : public Device {
public:
    /// The tools this tracker reports, by the names the bench profile gives them.
    virtual std::vector<std::string> tools() const = 0;
    /// The newest pose of `tool`, whatever its status; status Missing with frame 0 before
    /// the first frame. Stale or missing poses are never reported as Valid.
    virtual ToolPose latest(const std::string &tool) const = 0;
    /// Frames per second the tracker is set up to deliver.
    virtual double nominalRateHz() const = 0;

protected:
    using Device::Device;
};

} // namespace coil::devices
