// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <QStringList>

class QTextStream;

namespace coil::app {

struct CommandSpec;
/// The command's name, arguments, summary and options, declared once.
CommandSpec probeSpec();

/// `coilpilot probe PROFILE [--seconds S] [--report R.json]`: connects every device the
/// bench profile names, streams for S seconds (3; the pump controller's watchdog fed, no
/// set point sent), and reports each device's state, data rate, corrupt and lost frames,
/// refusals and its last problem. Exit 0 when every device streamed and the polling loop kept
/// the control loop's time, 1 when not (the line says why), 2 on bad input.
int runProbeCommand(const QStringList &arguments, QTextStream &out, QTextStream &err);

} // namespace coil::app
