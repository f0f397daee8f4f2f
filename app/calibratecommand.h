// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <QStringList>

class QTextStream;

namespace coil::app {

/// `coilpilot calibrate actuator|tracker|torque ... --out NEW.json`: the bench calibrations,
/// one file each; this picks the one named first.
int runCalibrateCommand(const QStringList &arguments, QTextStream &out, QTextStream &err);

} // namespace coil::app
