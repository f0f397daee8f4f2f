// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// An experiment's report, for `coilpilot report` and File → Export report: per session a
// page with a header (the bench profile, the date, the seed, the software, the file's
// BLAKE2b-256) and the figures of what it holds — a trace, an implant run, a calibration, a
// photo measurement — and, for several sessions, a comparison. Made in memory, then written
// all or nothing: report.html (self-contained: the figures inlined as PNG) or report.pdf
// (the same page through Qt's PDF writer), every figure as PNG and SVG, and report.json
// with every figure's numbers; each session's "report" there is `replay --report`'s, exactly.
// Needs a QGuiApplication (the offscreen platform will do); runs on any one thread.

#include "core/result.h"

#include <QByteArray>
#include <QJsonObject>
#include <QString>
#include <QStringList>

#include <string>
#include <vector>

namespace coil::ui {
class MainWindow;
}

namespace coil::app {

struct ReportRequest {
    QStringList sessions;
    bool pdf = false;        ///< report.pdf instead of report.html
    QString softwareVersion; ///< the CoilPilot that makes the report
    QString language = QStringLiteral("en"); ///< the page's and figures' words and numbers: "en", "de" or "es"
};

struct ReportFile {
    std::string name; ///< in the report's folder
    QByteArray bytes;
};

struct Report {
    std::vector<ReportFile> files; ///< the page, the figures, report.json
    QJsonObject json;              ///< report.json's content
    int figures = 0;
};

/// The PNG files are drawn at this multiple of a figure's size (for print); report.json
/// gives each figure's layout at 1×.
inline constexpr double kReportPngScale = 2.0;

/// The report of `request.sessions`. The error names the session and what is wrong with it
/// (not a session, damaged, from a newer CoilPilot); nothing is made then.
Result<Report> makeReport(const ReportRequest &request);

/// Writes `report` into the folder `dir` (made if missing; in one that exists, the files of
/// the same names are replaced: a report made again), all of it or none: the error names the
/// file that could not be written and the cause.
/// `inputs` (the sessions) are never written over, whatever their names.
Status writeReport(const QString &dir, const Report &report, const QStringList &inputs = {});

/// The default folder of a session's report: SESSION-report (without the extension) in `parent`.
QString reportFolderFor(const QString &session, const QString &parent);

/// File → Export report, in the console and the replay window: the report of `session`, in
/// the console's language, made on a worker thread and written into reportFolderFor(session, parent), the action off
/// meanwhile; the outcome is told in the window's message log.
void exportReportFromWindow(ui::MainWindow &window, const QString &session, const QString &parent);

} // namespace coil::app
