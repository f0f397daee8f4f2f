// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// What the real drivers' tests share: real time, and how long a poll may take.

#include "core/loopstate.h"

#include <chrono>

namespace coil::test {

/// The steady clock as the control loop hands it to devices.
inline Timestamp now()
{
    return std::chrono::duration_cast<Timestamp>(std::chrono::steady_clock::now().time_since_epoch());
}

/// A poll that waited for the wire would take hundreds of milliseconds (a line's end, a
/// timeout); one that reads what is there takes microseconds. The bound between is loose
/// enough for a loaded machine.
constexpr auto kStall = std::chrono::milliseconds(50);

} // namespace coil::test
