// SPDX-License-Identifier: BSD-3-Clause
#include "commandline.h"

#include "devices/benchprofile.h"

namespace coil::app::option {

QCommandLineOption profile()
{
    return {QStringLiteral("profile"),
            QStringLiteral("Bench profile (JSON; default: the simulated bench, built in as :/profiles/sim.json)."),
            QStringLiteral("P"),
            QString::fromLatin1(devices::kDefaultProfilePath)};
}

QCommandLineOption seed()
{
    return {QStringLiteral("seed"), QStringLiteral("Simulation seed."), QStringLiteral("S"), QStringLiteral("1")};
}

QCommandLineOption report()
{
    return {QStringLiteral("report"), QStringLiteral("The figures as JSON."), QStringLiteral("R.json")};
}

QCommandLineOption session()
{
    return {QStringLiteral("session"), QStringLiteral("Record the run to this session file."),
            QStringLiteral("OUT.coilsession")};
}

QCommandLineOption out(const QString &description, const QString &valueName)
{
    return {QStringLiteral("out"), description, valueName};
}

} // namespace coil::app::option

namespace coil::app {

const QCommandLineOption &CommandSpec::option(const QString &optionName) const
{
    for (const QCommandLineOption &o : options)
        if (o.names().contains(optionName))
            return o;
    qFatal("coilpilot %s: the command declares no option --%s", qPrintable(name), qPrintable(optionName));
}

QString parseErrorText(const QCommandLineParser &parser, const QStringList &arguments)
{
    for (const QString &a : arguments)
        if (a.startsWith(QLatin1Char('-')) && !a.startsWith(QLatin1String("--")) && a.size() > 2
            && (a.contains(QLatin1Char('.')) || a.contains(QLatin1Char('/'))))
            return QStringLiteral("%1 is read as options; a file whose name starts with '-' is given as ./%1").arg(a);
    return parser.errorText();
}

} // namespace coil::app
