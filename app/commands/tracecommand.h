// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <QStringList>

class QTextStream;

namespace coil::app {

struct CommandSpec;
/// The command's name, arguments, summary and options, declared once.
CommandSpec traceSpec();

/// `coilpilot trace LANDMARKS [--points N] [--allow-contact] [--standoff-mm S] [--profile P]
/// [--seed S] [--report R.json] [--session OUT.coilsession]`:
/// fits the path (landmarks in {B}), starts deflated, and runs the closed loop on the
/// simulated bench in virtual time over the whole path. Reports the ground-truth tip
/// error (the plant's true tip, not the tracker's reading) at each goal. Exit 0 when every
/// goal was reached, 1 when the run did not finish or skipped goals, 2 on bad input.
int runTraceCommand(const QStringList &arguments, QTextStream &out, QTextStream &err);

} // namespace coil::app
