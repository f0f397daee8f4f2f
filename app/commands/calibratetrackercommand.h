// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <QStringList>

class QTextStream;

namespace coil::app {

struct CommandSpec;
/// The command's name, arguments, summary and options, declared once.
CommandSpec calibrateTrackerSpec();

/// `coilpilot calibrate tracker [--profile P] [--seed S] [--poses N] [--session OUT]
/// [--report R.json] --out NEW.json`: moves the robot on the simulated bench through N poses
/// (default 20) spread over the workspace and clear of the tissue, pairs the model's tip with
/// the tracked tip (the mean of at least 80 frames per pose, HoldTiming::tracker()) and registers them into
/// `trackerToBase`, jointly with the actuator's constants so that their error does not bias
/// the mounting (core/model/benchfit.h). Reports per-pose residuals, FRE and leave-one-out TRE, and
/// writes a new profile with the mounting. Exit 0 done, 2 bad input or a refused registration
/// (fewer than 6 usable poses, nearly coplanar poses, a tracker that dropped out); no profile
/// then.
int runCalibrateTrackerCommand(const QStringList &arguments, QTextStream &out, QTextStream &err);

} // namespace coil::app
