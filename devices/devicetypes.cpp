// SPDX-License-Identifier: BSD-3-Clause
#include "devicetypes.h"

namespace coil::devices {

const char *toString(DeviceState state)
{
    switch (state) {
    case DeviceState::Disconnected: return "disconnected";
    case DeviceState::Connected: return "connected";
    case DeviceState::Streaming: return "streaming";
    case DeviceState::Fault: return "fault";
    }
    return "?";
}

const char *toString(PoseStatus status)
{
    switch (status) {
    case PoseStatus::Valid: return "valid";
    case PoseStatus::Missing: return "MISSING";
    case PoseStatus::OutOfVolume: return "out of volume";
    case PoseStatus::Disabled: return "disabled";
    }
    return "?";
}

} // namespace coil::devices
