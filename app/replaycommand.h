// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "core/result.h"

#include <QJsonObject>
#include <QStringList>

class QTextStream;

namespace coil::devices {
class SessionReader;
}

namespace coil::app {

/// The run's figures recomputed from a session file alone: the trace metrics (the tip's
/// error at every goal reached, from the simulation's ground truth when there is one, the
/// tracker otherwise), the implant metrics (anchors, their errors, the contact force) and
/// the safety events. Field names as `coilpilot trace` and `implant` report them.
Result<QJsonObject> sessionReport(devices::SessionReader &session);

/// One CSV file per table of the session in `dir` (made if missing).
Status writeSessionCsv(devices::SessionReader &session, const QString &dir);

/// A PLUS-style sequence file of the tracker's frames (TipToTracker, PlateToTracker, with
/// their status) and, per frame, TrackerToBase and GoalToBase, that 3D Slicer opens:
/// NRRD for `.nrrd` names (SlicerIGSIO's layout, `sizes: 0 0 N`), MetaImage for `.mha`.
Status writeSessionSequence(devices::SessionReader &session, const QString &path);

/// `coilpilot replay SESSION [--report R.json] [--csv DIR] [--sequence OUT.seq.nrrd]`.
/// Exit 0 done, 2 bad input (the file named, what is wrong).
int runReplayCommand(const QStringList &arguments, QTextStream &out, QTextStream &err);

} // namespace coil::app
