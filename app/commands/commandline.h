// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// What every command shares: how it says its input is bad (named, exit 2), the options it
// spells the same way as the others, and a value quoted as every message quotes it.

#include "core/format.h"

#include <QCommandLineOption>
#include <QCommandLineParser>
#include <QString>
#include <QTextStream>

#include <string>

namespace coil::app {

/// The exit code of bad input: the message has named the file, option or value.
inline constexpr int kBadInput = 2;

/// Prints "coilpilot COMMAND: message" and returns kBadInput.
inline int badInput(QTextStream &err, const char *command, const QString &message)
{
    err << "coilpilot " << command << ": " << message << Qt::endl;
    return kBadInput;
}
inline int badInput(QTextStream &err, const char *command, const std::string &message)
{
    return badInput(err, command, QString::fromStdString(message));
}

/// The parser's error, or, for an argument like "-x.coilsession" (a file whose name starts
/// with '-', which Qt reads as the options -x, -., -c, ...), what to type instead.
QString parseErrorText(const QCommandLineParser &parser, const QStringList &arguments);

/// A command-line value in a message, capped as coil::quote() caps every value a message
/// shows: "--points '1e309000…' (400 characters) is not a whole number".
inline QString quotedOption(const QString &value)
{
    return QString::fromStdString(quote(value.toStdString(), '\''));
}

/// One command as its user sees it, declared once: its parser is made from `options`, and
/// so are `coilpilot --help`, `coilpilot COMMAND --help`, `coilpilot help COMMAND`, the man
/// page and the bash completion (commandhelp.h).
struct CommandSpec {
    QString name;      ///< "trace", "calibrate actuator"; empty for the console
    QString arguments; ///< the positional arguments as the synopsis shows them: "LANDMARKS", "[LANDMARKS]"
    QString summary;   ///< what it does, in a sentence or two
    QList<QCommandLineOption> options;
    /// The option called `name`; a name the spec does not declare is a programming error (aborts).
    const QCommandLineOption &option(const QString &name) const;
};

namespace option {

/// --profile P: the bench profile (default: the simulated bench).
QCommandLineOption profile();
/// --seed S: the simulation's seed (default 1).
QCommandLineOption seed();
/// --report R.json: the figures as JSON.
QCommandLineOption report();
/// --session OUT.coilsession: the run recorded.
QCommandLineOption session();
/// --out PATH, described.
QCommandLineOption out(const QString &description, const QString &valueName);

} // namespace option

} // namespace coil::app
