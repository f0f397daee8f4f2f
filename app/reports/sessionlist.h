// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// The sessions on disk, for File → Sessions…, and the warning before a recording fills its disk.

#include "ui/panels/sessionsdialog.h"

#include <QString>

#include <optional>
#include <string>
#include <vector>

namespace coil::app {

/// What a session takes on disk per hour of recording while the loop traces, as measured
/// (resources/guide/performance.md, "Sessions on disk", schema 2: 0.59 GB/h tracing, 0.49 GB/h
/// idle): the estimate before a recording has run long enough to measure its own.
inline constexpr double kConsoleSessionBytesPerHour = 0.59e9;

/// The sessions (*.coilsession) in `folder`: each one's start, runs begun, length and size
/// from its header and events (quick: no sample is read); one that does not read says why.
/// `recording` is the console's own, which the list marks.
std::vector<ui::SessionListEntry> listSessions(const QString &folder, const QString &recording);

/// A recording that will fill its disk within this long is warned of.
inline constexpr double kDiskWarningMinutes = 30.0;

/// The operator's warning when `freeBytes` left on the disk of `folder` last less than
/// kDiskWarningMinutes at `bytesPerS`; none otherwise.
std::optional<std::string> diskSpaceWarning(const QString &folder, double freeBytes, double bytesPerS);

} // namespace coil::app
