// SPDX-License-Identifier: BSD-3-Clause
#include "calibratecommand.h"

#include "calibrateactuatorcommand.h"
#include "calibratetorquecommand.h"
#include "calibratetrackercommand.h"
#include "commandline.h"

#include <QTextStream>

#include <utility>

namespace coil::app {

int runCalibrateCommand(const QStringList &arguments, QTextStream &out, QTextStream &err)
{
    using Command = int (*)(const QStringList &, QTextStream &, QTextStream &);
    // One row per kind; each kind's command lives in its own calibrate*command.cpp.
    static const std::pair<const char *, Command> kinds[] = {
        {"actuator", runCalibrateActuatorCommand},
        {"tracker", runCalibrateTrackerCommand},
        {"torque", runCalibrateTorqueCommand},
    };
    const QString kind = arguments.value(0);
    for (const auto &[name, run] : kinds) {
        if (kind == QLatin1String(name))
            return run(arguments.mid(1), out, err);
    }
    if (kind.isEmpty())
        err << "coilpilot calibrate: expected the kind of calibration first: actuator, tracker or torque" << Qt::endl;
    else
        err << "coilpilot calibrate: " << quotedOption(kind)
            << " is not a kind of calibration (actuator, tracker or torque; it comes first)" << Qt::endl;
    return 2;
}

} // namespace coil::app
