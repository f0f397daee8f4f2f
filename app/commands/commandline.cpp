// SPDX-License-Identifier: BSD-3-Clause
#include "commandline.h"

#include "devices/benchprofile.h"

namespace coil::app::option {

QCommandLineOption profile()
{
    return {QStringLiteral("profile"), QStringLiteral("Bench profile (JSON)."), QStringLiteral("P"),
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
