// SPDX-License-Identifier: BSD-3-Clause
#include "reportcommand.h"

#include "commandline.h"

#include "app/reports/experimentreport.h"
#include "app/reports/report.h"
#include "ui/language.h"

#include <QCommandLineParser>
#include <QCoreApplication>
#include <QDir>
#include <QElapsedTimer>
#include <QFileInfo>
#include <QSettings>

namespace coil::app {

namespace {

constexpr const char *kCommand = "report";

} // namespace

CommandSpec reportSpec()
{
    return {QStringLiteral("report"), QStringLiteral("SESSION..."),
            QStringLiteral("Writes the report of one or more sessions: HTML with figures, or PDF."),
            QList<QCommandLineOption>{option::out(QStringLiteral("The report's folder (default: SESSION-report beside the first session)."), QStringLiteral("DIR")),
                 QCommandLineOption(QStringLiteral("format"), QStringLiteral("html (default) or pdf."), QStringLiteral("html|pdf"), QStringLiteral("html")),
                 QCommandLineOption(QStringLiteral("language"), QStringLiteral("The report's language: en, de or es (default: the console's: the last one chosen, else the system's)."), QStringLiteral("CODE"))}};
}

int runReportCommand(const QStringList &arguments, QTextStream &out, QTextStream &err)
{
    QCommandLineParser parser;
    const CommandSpec spec = reportSpec();
    const QCommandLineOption &outOption = spec.option(QStringLiteral("out"));
    const QCommandLineOption &formatOption = spec.option(QStringLiteral("format"));
    const QCommandLineOption &languageOption = spec.option(QStringLiteral("language"));
    parser.addOptions(spec.options);
    if (!parser.parse(QStringList{QStringLiteral("report")} + arguments))
        return badInput(err, kCommand, parseErrorText(parser, arguments));
    const QStringList sessions = parser.positionalArguments();
    if (sessions.isEmpty())
        return badInput(err, kCommand, QStringLiteral("expected one or more SESSION files"));
    const QString format = parser.value(formatOption);
    if (format != QLatin1String("html") && format != QLatin1String("pdf"))
        return badInput(err, kCommand, QStringLiteral("--format %1 is not html or pdf").arg(quotedOption(format)));

    // The console's language unless one is asked for: the one it would start in.
    QString language = parser.value(languageOption);
    if (!parser.isSet(languageOption))
        language = ui::startupLanguage(QSettings().value(QLatin1String(ui::kLanguageSetting)).toString());
    else if (!ui::speaks(language))
        return badInput(err, kCommand, QStringLiteral("--language %1 is not one of %2").arg(quotedOption(language), ui::languageCodes()));

    QString dir = parser.value(outOption);
    if (parser.isSet(outOption) && dir.isEmpty())
        return badInput(err, kCommand, QStringLiteral("--out '': give the report's folder"));
    if (dir.isEmpty())
        dir = reportFolderFor(sessions.front(), QFileInfo(sessions.front()).path());
    // The folder is checked before the sessions are read: one that cannot be written is
    // refused before the work.
    {
        files::OutputBatch check;
        if (auto folder = check.addFolder(localPath(dir)); !folder)
            return badInput(err, kCommand, folder.error());
    }

    QElapsedTimer timer;
    timer.start();
    ReportRequest request;
    request.sessions = sessions;
    request.pdf = format == QLatin1String("pdf");
    request.softwareVersion = QCoreApplication::applicationVersion();
    request.language = language;
    auto report = makeReport(request);
    if (!report)
        return badInput(err, kCommand, report.error() + "; no report written");
    if (Status s = writeReport(dir, report.value(), sessions); !s)
        return badInput(err, kCommand, s.error() + "; no report written");
    out << QStringLiteral("report: %1 session%2, %3 figures in %4 s: %5")
               .arg(sessions.size())
               .arg(sessions.size() == 1 ? QString() : QStringLiteral("s"))
               .arg(report.value().figures)
               .arg(double(timer.elapsed()) / 1000.0, 0, 'f', 2)
               .arg(QDir(dir).filePath(request.pdf ? QStringLiteral("report.pdf") : QStringLiteral("report.html")))
        << Qt::endl;
    return 0;
}

} // namespace coil::app
