// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// The loop's value types live in core (core/loopstate.h) so that the views can render
// them; here they are declared to Qt's meta-type system for queued connections.

#include "core/loopstate.h"

#include <QMetaType>

#include <vector>

namespace coil::app {
using coil::DeviceStatus;
using coil::LoopMessage;
using coil::LoopMode;
using coil::LoopSample;
using coil::Severity;
} // namespace coil::app

Q_DECLARE_METATYPE(coil::LoopSample)
Q_DECLARE_METATYPE(coil::LoopMessage)
Q_DECLARE_METATYPE(std::vector<coil::DeviceStatus>)
