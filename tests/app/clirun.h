// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// The coilpilot executable run as a user runs it, for the command-line tests.

#include <QProcess>
#include <QProcessEnvironment>
#include <QString>
#include <QStringList>

namespace coil::clitest {

struct CliRun {
    int exitCode = -1; ///< −1 timed out, −2 crashed
    QString out;
    QString err;
};

inline CliRun runCoilpilot(const QStringList &arguments, int timeoutMs = 300000,
                           const QProcessEnvironment &environment = QProcessEnvironment::systemEnvironment())
{
    QProcess process;
    process.setProcessEnvironment(environment);
    process.start(QStringLiteral(COILPILOT_EXECUTABLE), arguments);
    if (!process.waitForFinished(timeoutMs)) {
        process.kill();
        process.waitForFinished();
        return {-1, {}, QStringLiteral("timed out")};
    }
    return {process.exitStatus() == QProcess::NormalExit ? process.exitCode() : -2,
            QString::fromUtf8(process.readAllStandardOutput()), QString::fromUtf8(process.readAllStandardError())};
}

} // namespace coil::clitest
