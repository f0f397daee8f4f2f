// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <QStringList>

class QTextStream;

namespace coil::app {

struct CommandSpec;
/// The command's name, arguments, summary and options, declared once.
CommandSpec measureSpec();

/// `coilpilot measure IMAGE [--marker-mm M] [--targets T.json] [--calibration C.json]
/// [--report R.json] [--overlay OUT.png] [--debug DIR]`: each anchor's implant error from a top-view photo
/// of the plate (core/vision/README.md, photo conventions). One summary line; exit 0 done,
/// 2 bad input (an unreadable or non-image file, no marker, no anchors: never a made-up number).
int runMeasureCommand(const QStringList &arguments, QTextStream &out, QTextStream &err);

} // namespace coil::app
