// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// The command line's one declaration (each command's CommandSpec, and the console's) and
// everything made from it: `coilpilot --help`, `coilpilot COMMAND --help`, `coilpilot help
// COMMAND`, the man page and the bash completion.

#include "commandline.h"

#include <QString>
#include <QStringList>

#include <optional>
#include <vector>

class QTextStream;

namespace coil::app {

/// The console's options (`coilpilot [options]`).
CommandSpec consoleSpec();
/// The console, then every command in the order `coilpilot --help` lists them.
std::vector<CommandSpec> commandSpecs();
/// The command called `name` ("trace", "calibrate actuator"), if there is one.
std::optional<CommandSpec> findCommandSpec(const QString &name);

/// `coilpilot --help`: every command's synopsis and summary, and the console's options.
QString usageText();
/// `coilpilot COMMAND --help`: its synopsis, what it does, each option with its default.
/// "calibrate" lists its kinds.
QString commandHelpText(const QString &name);
/// The man page, coilpilot(1), in troff.
QString manPage();
/// A bash completion script for coilpilot: commands, calibrate's kinds, each command's options.
QString bashCompletion();

/// `coilpilot help [COMMAND | --man | --completion]`: 0, or 2 for a name that is not a command.
int runHelpCommand(const QStringList &arguments, QTextStream &out, QTextStream &err);

} // namespace coil::app
