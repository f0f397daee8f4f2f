// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <QStringList>

class QTextStream;

namespace coil::app {

/// `coilpilot calibrate KIND ...`: the bench's calibrations, one command per kind (the first
/// argument): actuator, tracker, torque. `arguments` are those after "calibrate". Returns
/// the kind's exit status; a missing or unknown kind is 2, with a line naming the kinds.
int runCalibrateCommand(const QStringList &arguments, QTextStream &out, QTextStream &err);

} // namespace coil::app
