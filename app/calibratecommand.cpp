// SPDX-License-Identifier: BSD-3-Clause
#include "calibratecommand.h"

#include "calibrateactuatorcommand.h"
#include "calibratetrackercommand.h"
#include "optiontext.h"

#include <QTextStream>

namespace coil::app {

int runCalibrateCommand(const QStringList &arguments, QTextStream &out, QTextStream &err)
{
    const QString kind = arguments.isEmpty() ? QString() : arguments.front();
    if (kind == QLatin1String("actuator"))
        return runCalibrateActuatorCommand(arguments.mid(1), out, err);
    if (kind == QLatin1String("tracker"))
        return runCalibrateTrackerCommand(arguments.mid(1), out, err);
    err << "coilpilot calibrate: "
        << (kind.isEmpty() ? QStringLiteral("which calibration?") : quotedOption(kind) + QStringLiteral(" is not one"))
        << " (actuator, tracker or torque)" << Qt::endl;
    return 2;
}

} // namespace coil::app
