// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <QStringList>

class QTextStream;

namespace coil::app {

struct CommandSpec;
/// The command's name, arguments, summary and options, declared once.
CommandSpec fitSpec();

/// `coilpilot fit LANDMARKS [--points N] [--knots uniform|chord|centripetal] [--out PATH.csv]`:
/// fits the closed spline, resamples it, prints one summary line and optionally writes the
/// path as x,y,z rows. `arguments` are those after "fit". Returns the exit status: 0 done,
/// 2 bad input (one line on `err` naming the file and what is wrong).
int runFitCommand(const QStringList &arguments, QTextStream &out, QTextStream &err);

} // namespace coil::app
