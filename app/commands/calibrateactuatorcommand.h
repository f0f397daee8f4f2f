// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <QStringList>

class QTextStream;

namespace coil::app {

struct CommandSpec;
/// The command's name, arguments, summary and options, declared once.
CommandSpec calibrateActuatorSpec();

/// `coilpilot calibrate actuator [--profile P] [--seed S] [--max-kpa K] [--session OUT]
/// [--report R.json] [--plot OUT.png|.svg] --out NEW.json`: sweeps the chambers on the
/// simulated bench in virtual time (all together up and down, then each alone), fits each
/// chamber's open-end correction c_i and deflated length ℓ0,i and the chamber offset d
/// (the tracker's mounting alongside, as a nuisance), reports the paper's Fig. 3c figures
/// before and after, and writes a new profile with the fitted constants. Exit 0 done, 1 the
/// fit failed, 2 bad input or a run stopped (E-stop, tracker outage); no profile then.
int runCalibrateActuatorCommand(const QStringList &arguments, QTextStream &out, QTextStream &err);

} // namespace coil::app
