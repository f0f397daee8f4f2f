// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <QStringList>

class QTextStream;

namespace coil::app {

struct CommandSpec;
/// The command's name, arguments, summary and options, declared once.
CommandSpec reportSpec();

/// `coilpilot report SESSION... [--out DIR] [--format html|pdf]`: the experiment's report
/// (app/reports/experimentreport.h) into DIR (default: SESSION-report beside the first session).
/// Returns the exit status: 0 written, 2 bad input (a damaged or foreign session, a folder
/// that cannot be written: named, and no report folder made).
int runReportCommand(const QStringList &arguments, QTextStream &out, QTextStream &err);

} // namespace coil::app
