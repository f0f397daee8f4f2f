// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "app/calibration/benchcalibration.h"
#include "app/runtime/loopdata.h"

#include "core/result.h"
#include "devices/session/sessiondata.h"

#include <QJsonObject>

#include <functional>
#include <optional>

namespace coil::devices {
class SessionReader;
}

namespace coil::app {

/// The run's figures recomputed from a session file alone: the trace metrics (the tip's
/// error at every goal reached, from the simulation's ground truth when there is one, the
/// tracker otherwise), the implant metrics (anchors, their errors, the contact force) and
/// the safety events. Field names as `coilpilot trace` and `implant` report them.
/// A recorded calibration (CalibrationRun's "holds" event) adds its figures under
/// "calibration" (sessionCalibrationJson).
///
/// `extras`, when given, rides along the one walk over the samples (`visit` sees each
/// sample the report counts, with the fields the report reads: mode, set points and
/// pressures, the tracked and the true tip, goals, contact and force, the procedure's anchor
/// and torque; sessionreport.cpp lists them) and receives the calibration as worked out.
struct SessionReportExtras {
    std::function<void(const LoopSample &, const std::optional<devices::GroundTruth> &)> visit;
    std::optional<SessionCalibration> calibration;
};
Result<QJsonObject> sessionReport(devices::SessionReader &session, SessionReportExtras *extras = nullptr);


} // namespace coil::app
