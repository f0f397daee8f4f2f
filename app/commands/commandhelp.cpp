// SPDX-License-Identifier: BSD-3-Clause
#include "commandhelp.h"

#include "calibrateactuatorcommand.h"
#include "calibratetorquecommand.h"
#include "calibratetrackercommand.h"
#include "fitcommand.h"
#include "implantcommand.h"
#include "measurecommand.h"
#include "probecommand.h"
#include "replaycommand.h"
#include "reportcommand.h"
#include "tracecommand.h"

#include "devices/benchprofile.h"

#include <QTextStream>

namespace coil::app {

namespace {

constexpr int kWidth = 100;     // the lines of --help
constexpr int kOptionColumn = 30; // where an option's description starts

/// `words` in lines of at most `width` characters, never cut inside a word.
QStringList wrapped(const QStringList &words, int width)
{
    QStringList lines;
    QString line;
    for (const QString &word : words) {
        if (!line.isEmpty() && line.size() + 1 + word.size() > width) {
            lines << line;
            line.clear();
        }
        line += (line.isEmpty() ? QString() : QStringLiteral(" ")) + word;
    }
    if (!line.isEmpty())
        lines << line;
    return lines;
}

QStringList wrapped(const QString &text, int width)
{
    return wrapped(text.split(QLatin1Char(' '), Qt::SkipEmptyParts), width);
}

/// "--points N"
QString optionName(const QCommandLineOption &o)
{
    QString name = QStringLiteral("--") + o.names().first();
    if (!o.valueName().isEmpty())
        name += QLatin1Char(' ') + o.valueName();
    return name;
}

/// The description, and the default when the description does not say it.
QString optionText(const QCommandLineOption &o)
{
    QString text = o.description();
    if (!o.defaultValues().isEmpty() && !text.contains(QLatin1String("default")))
        text += QStringLiteral(" Default: %1.").arg(o.defaultValues().join(QLatin1Char(' ')));
    return text;
}

/// The synopsis, word by word: "coilpilot", "trace", "LANDMARKS", "[--points N]" …
QStringList synopsis(const CommandSpec &spec)
{
    QStringList words{QStringLiteral("coilpilot")};
    if (!spec.name.isEmpty())
        words << spec.name;
    if (!spec.arguments.isEmpty())
        words << spec.arguments;
    for (const QCommandLineOption &o : spec.options)
        words << QStringLiteral("[%1]").arg(optionName(o));
    return words;
}

void appendOptions(QString &out, const CommandSpec &spec)
{
    for (const QCommandLineOption &o : spec.options) {
        const QString name = QStringLiteral("  ") + optionName(o);
        const QStringList text = wrapped(optionText(o), kWidth - kOptionColumn);
        QString first = name.leftJustified(kOptionColumn - 1) + QLatin1Char(' ');
        if (name.size() >= kOptionColumn - 1) {
            out += name + QLatin1Char('\n');
            first = QString(kOptionColumn, QLatin1Char(' '));
        }
        for (int i = 0; i < text.size(); ++i)
            out += (i == 0 ? first : QString(kOptionColumn, QLatin1Char(' '))) + text[i] + QLatin1Char('\n');
    }
}

/// troff: backslashes and hyphens escaped, a line never starting with a control character.
QString troff(const QString &text)
{
    QString out = text;
    out.replace(QLatin1Char('\\'), QLatin1String("\\e"));
    out.replace(QLatin1Char('-'), QLatin1String("\\-"));
    if (out.startsWith(QLatin1Char('.')) || out.startsWith(QLatin1Char('\'')))
        out.prepend(QLatin1String("\\&"));
    return out;
}

QString manOptions(const CommandSpec &spec)
{
    QString out;
    for (const QCommandLineOption &o : spec.options) {
        // .BI: the name bold, then " VALUE" italic, with nothing between.
        out += o.valueName().isEmpty()
                   ? QStringLiteral(".TP\n.B \\-\\-%1\n").arg(troff(o.names().first()))
                   : QStringLiteral(".TP\n.BI \\-\\-%1 \" %2\"\n").arg(troff(o.names().first()), troff(o.valueName()));
        out += troff(optionText(o)) + QLatin1Char('\n');
    }
    return out;
}

/// The names of `spec`'s options, "--points --knots …", for the completion.
QString optionWords(const CommandSpec &spec)
{
    QStringList words;
    for (const QCommandLineOption &o : spec.options)
        words << QStringLiteral("--") + o.names().first();
    words << QStringLiteral("--help");
    return words.join(QLatin1Char(' '));
}

} // namespace

CommandSpec consoleSpec()
{
    return {QString(), QString(),
            QStringLiteral("Opens the console on the bench of the profile (the simulated bench by default), records "
                           "the session, and streams to 3D Slicer with --igtl."),
            QList<QCommandLineOption>{
                QCommandLineOption(QStringLiteral("profile"), QStringLiteral("Bench profile (JSON; default: the simulated bench, built in as :/profiles/sim.json)."), QStringLiteral("BENCH.json"), QString::fromLatin1(coil::devices::kDefaultProfilePath)),
                 QCommandLineOption(QStringLiteral("seed"), QStringLiteral("Simulation seed."), QStringLiteral("S"), QStringLiteral("1")),
                 QCommandLineOption( QStringLiteral("landmarks"), QStringLiteral("Annulus landmarks to trace (.mrk.json, .fcsv, .vtp, .vtk, .csv), " "placed with the profile's ctToBase."), QStringLiteral("FILE")),
                 QCommandLineOption( QStringLiteral("anatomy"), QStringLiteral("Anatomy to show (.stl, .ply, .obj, .vtp, .vtk, .nrrd, .mha, .nii)."), QStringLiteral("FILE")),
                 QCommandLineOption( QStringLiteral("session"), QStringLiteral("Record the session to this file (default: a new file in the " "sessions folder)."), QStringLiteral("OUT.coilsession")),
                 QCommandLineOption(QStringLiteral("no-session"), QStringLiteral("Do not record the session.")),
                 QCommandLineOption(QStringLiteral("replay"), QStringLiteral("Replay a recorded session (no bench is connected)."), QStringLiteral("SESSION")),
                 QCommandLineOption(QStringLiteral("language"), QStringLiteral("The console's language: en, de or es (default: the last " "one chosen, else the system's)."), QStringLiteral("CODE")),
                 QCommandLineOption(QStringLiteral("igtl"), QStringLiteral("Stream the tip, the goal and the mode to 3D Slicer over " "OpenIGTLink on this port (Slicer's default is 18944)."), QStringLiteral("PORT")),
                 QCommandLineOption( QStringLiteral("igtl-bind"), QStringLiteral("The address the OpenIGTLink server listens on (default 127.0.0.1, this computer only; " "0.0.0.0 lets every network reach it)."), QStringLiteral("ADDR")),
                 QCommandLineOption( QStringLiteral("igtl-landmarks"), QStringLiteral("The name under which 3D Slicer sends the annulus landmarks over OpenIGTLink (a markups " "node as POINT, or a curve model as POLYDATA), offered as an import (default Annulus)."), QStringLiteral("NAME"), QStringLiteral("Annulus"))}};
}

std::vector<CommandSpec> commandSpecs()
{
    return {consoleSpec(),           fitSpec(),           traceSpec(),           implantSpec(),
            measureSpec(),           replaySpec(),        reportSpec(),          probeSpec(),
            calibrateActuatorSpec(), calibrateTrackerSpec(), calibrateTorqueSpec()};
}

std::optional<CommandSpec> findCommandSpec(const QString &name)
{
    for (CommandSpec &spec : commandSpecs())
        if (!spec.name.isEmpty() && spec.name == name)
            return std::move(spec);
    return std::nullopt;
}

QString usageText()
{
    QString out = QStringLiteral("usage: coilpilot [options]                    the console\n"
                                 "       coilpilot COMMAND [arguments] [options]  a command, without the console\n"
                                 "       coilpilot COMMAND --help | help COMMAND  a command's options\n"
                                 "       coilpilot --version | --help\n\ncommands:\n");
    for (const CommandSpec &spec : commandSpecs()) {
        if (spec.name.isEmpty())
            continue;
        out += QStringLiteral("  ") + wrapped(synopsis(spec), kWidth - 10).join(QStringLiteral("\n          "))
               + QLatin1Char('\n');
    }
    out += QStringLiteral("\nthe console's options:\n");
    appendOptions(out, consoleSpec());
    out += QLatin1Char('\n')
           + wrapped(QStringLiteral("Exit status: 0 done; 1 ran but did not succeed (goals skipped, a device that did "
                                    "not stream); 2 bad input, named."),
                     kWidth)
                 .join(QLatin1Char('\n'))
           + QStringLiteral("\nThe guide: Help → User guide (F1) in the console, or /usr/share/doc/coilpilot/guide.\n");
    return out;
}

QString commandHelpText(const QString &name)
{
    if (name == QLatin1String("calibrate")) {
        QString out = QStringLiteral("usage: coilpilot calibrate actuator|tracker|torque [options]\n\n");
        for (const CommandSpec &spec : commandSpecs())
            if (spec.name.startsWith(QLatin1String("calibrate ")))
                out += QStringLiteral("  ") + spec.name + QLatin1Char('\n') + QStringLiteral("      ")
                       + wrapped(spec.summary, kWidth - 6).join(QStringLiteral("\n      ")) + QLatin1Char('\n');
        return out + QStringLiteral("\ncoilpilot calibrate KIND --help: its options.\n");
    }
    const std::optional<CommandSpec> spec = name.isEmpty() ? std::optional<CommandSpec>(consoleSpec())
                                                           : findCommandSpec(name);
    if (!spec)
        return {};
    QString out = QStringLiteral("usage: ") + wrapped(synopsis(*spec), kWidth - 7).join(QStringLiteral("\n       "))
                  + QStringLiteral("\n\n") + wrapped(spec->summary, kWidth).join(QLatin1Char('\n'))
                  + QStringLiteral("\n\noptions:\n");
    CommandSpec withHelp = *spec;
    withHelp.options << QCommandLineOption(QStringLiteral("help"), QStringLiteral("This help."));
    appendOptions(out, withHelp);
    return out;
}

QString manPage()
{
    QString out = QStringLiteral(".\\\" coilpilot(1), made by `coilpilot help --man` from the command line's declaration\n"
                                 ".TH COILPILOT 1 \"\" \"coilpilot %1\" \"User Commands\"\n"
                                 ".SH NAME\ncoilpilot \\- the bench console of a soft robotic catheter that implants "
                                 "coiled anchors\n.SH SYNOPSIS\n")
                      .arg(QStringLiteral(COILPILOT_VERSION));
    for (const CommandSpec &spec : commandSpecs()) {
        out += QStringLiteral(".B coilpilot%1\n").arg(spec.name.isEmpty() ? QString() : QLatin1Char(' ') + troff(spec.name));
        out += (spec.arguments.isEmpty() ? QString() : QStringLiteral("\\fI%1\\fR ").arg(troff(spec.arguments)))
               + QStringLiteral("[\\fIoptions\\fR]\n.br\n");
    }
    out += QStringLiteral(".SH DESCRIPTION\n") + troff(consoleSpec().summary)
           + QStringLiteral(" Each command runs without the console, on the simulated bench in virtual time where it "
                            "runs the robot.\n.SH CONSOLE OPTIONS\n")
           + manOptions(consoleSpec()) + QStringLiteral(".SH COMMANDS\n");
    for (const CommandSpec &spec : commandSpecs()) {
        if (spec.name.isEmpty())
            continue;
        out += QStringLiteral(".SS coilpilot %1 %2\n").arg(troff(spec.name), troff(spec.arguments)) + troff(spec.summary)
               + QLatin1Char('\n') + manOptions(spec);
    }
    out += QStringLiteral(".SH EXIT STATUS\n0 done; 1 ran but did not succeed (goals skipped, a device that did "
                          "not stream); 2 bad input, with a message naming the file, option or value.\n"
                          ".SH SEE ALSO\nThe guide in the console (Help \\(-> User guide, F1) and in "
                          "/usr/share/doc/coilpilot/guide.\n");
    return out;
}

QString bashCompletion()
{
    QString commands, cases;
    for (const CommandSpec &spec : commandSpecs()) {
        if (spec.name.isEmpty())
            continue;
        const QString first = spec.name.section(QLatin1Char(' '), 0, 0);
        if (!commands.split(QLatin1Char(' ')).contains(first))
            commands += (commands.isEmpty() ? QString() : QStringLiteral(" ")) + first;
        cases += QStringLiteral("        \"%1\") options=\"%2\" ;;\n").arg(spec.name, optionWords(spec));
    }
    QString valued;
    for (const CommandSpec &spec : commandSpecs())
        for (const QCommandLineOption &o : spec.options)
            if (!o.valueName().isEmpty() && !valued.split(QLatin1Char('|')).contains(QStringLiteral("--") + o.names().first()))
                valued += (valued.isEmpty() ? QString() : QStringLiteral("|")) + QStringLiteral("--") + o.names().first();
    return QStringLiteral("# bash completion for coilpilot, made by `coilpilot help --completion` from the command "
                          "line's declaration\n"
                          "_coilpilot()\n{\n"
                          "    local cur=${COMP_WORDS[COMP_CWORD]} prev=${COMP_WORDS[COMP_CWORD-1]} command options\n"
                          "    if [[ $COMP_CWORD -eq 1 && $cur != -* ]]; then\n"
                          "        COMPREPLY=($(compgen -W \"%1 help\" -- \"$cur\"))\n"
                          "        return\n    fi\n"
                          "    command=${COMP_WORDS[1]}\n"
                          "    [[ $command == -* ]] && command=\"\"\n"
                          "    if [[ $command == calibrate ]]; then\n"
                          "        if [[ $COMP_CWORD -eq 2 ]]; then\n"
                          "            COMPREPLY=($(compgen -W \"actuator tracker torque\" -- \"$cur\"))\n"
                          "            return\n        fi\n"
                          "        command=\"calibrate ${COMP_WORDS[2]}\"\n    fi\n"
                          "    if [[ $command == help ]]; then\n"
                          "        COMPREPLY=($(compgen -W \"%1 --man --completion\" -- \"$cur\"))\n"
                          "        return\n    fi\n"
                          "    case $prev in\n        %2) COMPREPLY=($(compgen -f -- \"$cur\")); return ;;\n    esac\n"
                          "    case $command in\n"
                          "        \"\") options=\"%3\" ;;\n%4"
                          "    esac\n"
                          "    if [[ $cur == -* ]]; then\n"
                          "        COMPREPLY=($(compgen -W \"$options\" -- \"$cur\"))\n"
                          "    else\n"
                          "        COMPREPLY=($(compgen -f -- \"$cur\"))\n"
                          "    fi\n}\n"
                          "complete -o filenames -F _coilpilot coilpilot\n")
        .arg(commands, valued, optionWords(consoleSpec()) + QStringLiteral(" --version"), cases);
}

int runHelpCommand(const QStringList &arguments, QTextStream &out, QTextStream &err)
{
    const QString what = arguments.join(QLatin1Char(' '));
    if (what.isEmpty()) {
        out << usageText();
        return 0;
    }
    if (what == QLatin1String("--man")) {
        out << manPage();
        return 0;
    }
    if (what == QLatin1String("--completion")) {
        out << bashCompletion();
        return 0;
    }
    const QString text = commandHelpText(what);
    if (text.isEmpty())
        return badInput(err, "help", QStringLiteral("%1 is not a command (see coilpilot --help)").arg(quotedOption(what)));
    out << text;
    return 0;
}

} // namespace coil::app
