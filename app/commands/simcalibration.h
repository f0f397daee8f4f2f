// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// What `coilpilot calibrate actuator` and `calibrate tracker` share: the run on the
// simulated bench in virtual time, recorded as a session, with Ctrl-C as the E-stop.

#include "app/calibration/calibrationrun.h"
#include "simrun.h"

#include <QString>

#include <functional>

#include <string>
#include <vector>

class QCommandLineOption;
class QTextStream;

namespace coil::app {

struct SimCalibration {
    std::vector<BenchObservation> observations;
    std::vector<PlannedHold> plan;     ///< as run
    std::vector<std::string> notes;    ///< sweeps shortened by the tissue
    bool clearanceChecked = false;
    double benchTimeS = 0.0;
    double wallS = 0.0;
};

/// Runs the calibration of `setup` on the bench of `input` (every device simulated) in virtual time, the chambers
/// vented at the end; with --session the run is recorded. SIGINT, SIGTERM and SIGHUP
/// press the E-stop. `afterTick` is called after every tick (tests press buttons there). The error
/// says why the run ended without its holds (an E-stop, a tracker
/// outage, …); the session, if any, is then kept and readable.
Result<SimCalibration> runCalibrationOnSim(const SimRunInput &input, const QCommandLineParser &parser,
                                           const SimRunOptions &options, const char *command,
                                           const CalibrationSetup &setup, QTextStream &err,
                                           const std::function<void(const CalibrationRun &)> &afterTick = {});

/// --out NEW.json: required, and never the input profile, by any spelling of its path (the
/// input is never overwritten).
Result<QString> newProfilePath(const QCommandLineParser &parser, const QCommandLineOption &out,
                               const QString &profileSource);

} // namespace coil::app
