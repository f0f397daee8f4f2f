// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "core/files/outputbatch.h"
#include "core/result.h"

#include <QJsonObject>
#include <QStringList>

#include <vector>

class QTextStream;

namespace coil::devices {
class SessionReader;
}

namespace coil::app {

/// The CSV files of a session, one per table, as outputs of a batch.
struct SessionCsvOutputs {
    std::vector<files::OutputBatch::Id> files; ///< in SessionReader::tableNames() order
};
/// One CSV file per table in `dir` (made if missing, at commit), checked now: the error
/// names the folder or the file.
Result<SessionCsvOutputs> addSessionCsv(files::OutputBatch &batch, const QString &dir);
/// Writes the tables into the outputs of addSessionCsv (put in place by the batch's commit).
Status writeSessionCsv(devices::SessionReader &session, files::OutputBatch &batch, const SessionCsvOutputs &csv);

/// A sequence file `path` (.seq.nrrd, .igs.nrrd, .seq.mha) checked as an output of `batch`.
Result<files::OutputBatch::Id> addSessionSequence(files::OutputBatch &batch, const QString &path);
/// A PLUS-style sequence file of the tracker's frames (TipToTracker, PlateToTracker, with
/// their status) and, per frame, TrackerToBase and GoalToBase, that 3D Slicer opens:
/// NRRD for `.nrrd` names (SlicerIGSIO's layout, `sizes: 0 0 N`), MetaImage for `.mha`.
/// Written into the output of addSessionSequence.
Status writeSessionSequence(devices::SessionReader &session, files::OutputBatch &batch,
                            files::OutputBatch::Id sequence);

struct CommandSpec;
/// The command's name, arguments, summary and options, declared once.
CommandSpec replaySpec();

/// `coilpilot replay SESSION [--report R.json] [--csv DIR] [--sequence OUT.seq.nrrd]`.
/// Exit 0 done, 2 bad input (the file named, what is wrong).
int runReplayCommand(const QStringList &arguments, QTextStream &out, QTextStream &err);

} // namespace coil::app
