// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <QStringList>

class QTextStream;

namespace coil::app {

struct CommandSpec;
/// The command's name, arguments, summary and options, declared once.
CommandSpec calibrateTorqueSpec();

/// `coilpilot calibrate torque PAIRS.csv [--profile P] [--degree D] [--report R.json] --out NEW.json`,
/// or with two time-stamped logs `COUNTS_LOG.csv REFERENCE_LOG.csv` in place of PAIRS.csv:
/// fits the handle's counts-to-torque map (app/calibration/torquecalibrate.h), prints one summary line
/// and writes a new profile with only `torqueCalibration` replaced, and the report.
/// `arguments` are those after "torque". Returns 0 done, 2 bad input or a refused fit (one
/// line on `err` naming the file, line and value; nothing is written).
int runCalibrateTorqueCommand(const QStringList &arguments, QTextStream &out, QTextStream &err);

} // namespace coil::app
