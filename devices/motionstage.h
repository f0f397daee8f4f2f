// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "device.h"

namespace coil::devices {

/// The motile simulator: a plate moving along its normal like the annulus in a beating
/// heart, with a reference sensor on it. Optional in a bench. Threads: control thread.
class MotionStage : public Device {
public:
    /// The newest pose of the plate in {T}.
    virtual StagePose latest() const = 0;

protected:
    using Device::Device;
};

} // namespace coil::devices
