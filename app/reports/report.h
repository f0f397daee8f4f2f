// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "core/files/outputbatch.h"
#include "core/result.h"

#include <QByteArray>
#include <QJsonObject>
#include <QString>

#include <string>
#include <vector>

namespace coil::app {

/// Figures of a set of errors; all zero for an empty set.
struct ErrorStats {
    double medianMm = 0.0;
    double p95Mm = 0.0;
    double maxMm = 0.0;
    double minMm = 0.0;
    double meanMm = 0.0;
};
ErrorStats errorStats(std::vector<double> errorsMm);

/// A report as it is written: indented JSON.
QByteArray reportBytes(const QJsonObject &report);

/// Writes a report whole or not at all (files::writeFileAtomically); the error names the
/// file. A report that holds a non-finite number is not written. A command with more than one output uses an OutputBatch instead.
Status writeJsonReport(const QString &path, const QJsonObject &report);

/// A path as core/files takes it (the local 8-bit name).
std::string localPath(const QString &path);

/// `path` checked as an output of `batch`, before the work that makes it.
Result<files::OutputBatch::Id> addOutput(files::OutputBatch &batch, const QString &path);
/// The command's input files: no output of `batch` may be one of them (empty names skipped).
Status addInputs(files::OutputBatch &batch, std::initializer_list<QString> inputs);

/// Appends a report to an output of `batch`, refusing one that holds a non-finite number
/// (Qt would write it as null where a figure belongs).
Status appendReport(files::OutputBatch &batch, files::OutputBatch::Id output, const QJsonObject &report);

/// Appends `bytes` to an output of `batch`.
Status appendOutput(files::OutputBatch &batch, files::OutputBatch::Id output, const QByteArray &bytes);

/// Nothing but the checks of addOutput, for an output whose final names are known only
/// after the work (the implant photos, one per round): its folder can be written to and
/// the name is not a directory, FIFO or device.
Status checkOutput(const QString &path);

} // namespace coil::app
