// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "app/calibration/benchcalibration.h"
#include "app/runtime/anchorprocedure.h"
#include "app/reports/sessionruns.h"
#include "app/runtime/loopdata.h"

#include "core/result.h"
#include "devices/session/sessiondata.h"

#include <QJsonObject>

#include <functional>
#include <optional>
#include <vector>

namespace coil::devices {
class SessionReader;
}

namespace coil::app {

/// The session's figures recomputed from its file alone: its runs (sessionRuns), each with
/// its own figures — a trace's metrics (the tip's error at every goal reached, from the
/// simulation's ground truth when there is one, the tracker otherwise), a go-to-target's
/// final error, an implant run's (anchors, their errors, the contact force), a recorded
/// calibration's (sessionCalibrationJson), a measurement's — under "runs"; and the whole
/// session's modes and safety events. "trace", "implant" and "calibration" at the top are
/// the last run of their kind's, as `coilpilot trace` and `implant` report them: a session
/// of one run reports what it always did. A headless command's session ends at its "run
/// end"; the console's covers everything recorded, whatever ended or did not.
///
/// `extras`, when given, rides along the one walk over the samples (`visit` sees each
/// sample the report counts, with the fields the report reads: mode, set points and
/// pressures, the tracked and the true tip, goals, contact and force, the procedure's anchor
/// and torque; sessionreport.cpp lists them; and the run it belongs to, or −1) and
/// receives the runs (before the walk), each trace's path, each implant run's anchors and
/// the calibrations as worked out.
struct SessionReportExtras {
    std::function<void(const LoopSample &, const std::optional<devices::GroundTruth> &, int run)> visit;
    std::vector<SessionRun> runs;
    std::vector<std::vector<Eigen::Vector3d>> paths;             ///< per run: a trace's path, in {B}
    std::vector<std::vector<AnchorRecord>> anchors;              ///< per run: an implant run's anchors
    std::vector<std::optional<SessionCalibration>> calibrations; ///< per run
    std::optional<SessionCalibration> calibration;               ///< the last
};
Result<QJsonObject> sessionReport(devices::SessionReader &session, SessionReportExtras *extras = nullptr);


} // namespace coil::app
