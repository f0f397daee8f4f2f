// SPDX-License-Identifier: BSD-3-Clause
#include "loopstate.h"

namespace coil {

const char *toString(PumpState state)
{
    switch (state) {
    case PumpState::Idle: return "IDLE";
    case PumpState::Run: return "RUN";
    case PumpState::Fault: return "FAULT";
    }
    return "?";
}

const char *toString(LoopMode mode)
{
    switch (mode) {
    case LoopMode::Idle: return "IDLE";
    case LoopMode::Auto: return "AUTO";
    case LoopMode::Manual: return "MANUAL";
    case LoopMode::Hold: return "HOLD";
    case LoopMode::SafeHold: return "SAFE HOLD";
    case LoopMode::EStop: return "E-STOP";
    }
    return "?";
}

const char *toString(Severity severity)
{
    switch (severity) {
    case Severity::Info: return "info";
    case Severity::Warning: return "warning";
    case Severity::Error: return "error";
    }
    return "?";
}

Eigen::Vector3d projectedTargetMm(const Eigen::Isometry3d &meanPlateToBase,
                                  const Eigen::Vector3d &targetInPlateMm, double standOffMm)
{
    return meanPlateToBase * (targetInPlateMm + Eigen::Vector3d(0.0, 0.0, standOffMm));
}

} // namespace coil
