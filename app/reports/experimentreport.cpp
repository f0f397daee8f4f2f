// SPDX-License-Identifier: BSD-3-Clause
#include "app/reports/experimentreport.h"

#include "app/runtime/anchorprocedure.h"
#include "app/calibration/benchcalibration.h"
#include "app/runtime/loopdata.h"
#include "app/reports/report.h"
#include "app/reports/reportfigures.h"
#include "app/reports/reporttext.h"
#include "app/runtime/sessionjson.h"
#include "app/reports/sessionreport.h"
#include "app/reports/sessionruns.h"

#include "core/format.h"
#include "devices/benchprofile.h"
#include "devices/session/sessionfile.h"
#include "ui/figures/figure.h"
#include "ui/figures/figurestyle.h"
#include "ui/language.h"
#include "ui/panels/mainwindow.h"

#include <QBuffer>
#include <QCoreApplication>
#include <QCryptographicHash>
#include <QDateTime>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QFutureWatcher>
#include <QImage>
#include <QJsonArray>
#include <QJsonDocument>
#include <QPageLayout>
#include <QPageSize>
#include <QPdfWriter>
#include <QAbstractTextDocumentLayout>
#include <QTextBlock>
#include <QTextCursor>
#include <QTextDocument>
#include <QTextTable>
#include <QUrl>
#include <QtConcurrent/QtConcurrentRun>

#include <algorithm>
#include <cmath>
#include <functional>
#include <future>
#include <limits>
#include <map>
#include <memory>
#include <optional>

namespace coil::app {

namespace fig = ui::figure;
namespace style = ui::style;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

QString number(double v, int decimals = 2)
{
    return ReportText::number(v, decimals);
}

QString escaped(const QString &text)
{
    // Control characters (a file name may hold any byte but '/' and NUL) are not allowed in
    // HTML or XML text: each is shown as U+FFFD, so the page stays well-formed.
    QString printable = text;
    for (QChar &c : printable)
        if ((c.unicode() < 0x20 && c != QLatin1Char('\n') && c != QLatin1Char('\t'))
            || (c.unicode() >= 0x7F && c.unicode() < 0xA0))
            c = QChar(QChar::ReplacementCharacter);
    return printable.toHtmlEscaped();
}

QString escaped(const std::string &text)
{
    return escaped(QString::fromStdString(text));
}

/// A part of a session's page: the whole session's figures (run 0), or one run's.
struct Section {
    int run = 0;
    QString heading; ///< "Run 2: trace — 12.0 to 85.3 s (73.3 s), the path done"
    QString summary; ///< HTML: the run's figures in a line
    std::vector<ReportFigure> figures;
    QString tables;  ///< HTML: the per-anchor, calibration and measurement tables
};

/// One session's part of the report.
struct SessionPage {
    QString path;
    QString title;
    QJsonObject header;
    QJsonObject report; ///< replay --report's
    std::vector<Section> sections;
    QString tables;     ///< HTML: the list of runs and the comparison of runs of one kind
};

/// A table's heading row, its cells escaped.
QString headingRow(const QStringList &cells)
{
    QString row = QStringLiteral("<tr>");
    for (const QString &c : cells)
        row += QStringLiteral("<th>%1</th>").arg(escaped(c));
    return row + QStringLiteral("</tr>");
}

QString headlineRow(const QString &name, const QString &value)
{
    return QStringLiteral("<tr><th>%1</th><td>%2</td></tr>").arg(escaped(name), value);
}

QJsonObject headline(const QJsonObject &report)
{
    const QJsonObject trace = report.value(QLatin1String("trace")).toObject();
    const QJsonObject implant = report.value(QLatin1String("implant")).toObject();
    return {{QStringLiteral("command"), report.value(QLatin1String("command"))},
            {QStringLiteral("seed"), report.value(QLatin1String("seed"))},
            {QStringLiteral("durationS"), report.value(QLatin1String("durationS"))},
            {QStringLiteral("goals"), trace.value(QLatin1String("goals"))},
            {QStringLiteral("goalsReached"), trace.value(QLatin1String("goalsReached"))},
            {QStringLiteral("medianErrorMm"), trace.value(QLatin1String("medianErrorMm"))},
            {QStringLiteral("p95ErrorMm"), trace.value(QLatin1String("p95ErrorMm"))},
            {QStringLiteral("maxErrorMm"), trace.value(QLatin1String("maxErrorMm"))},
            {QStringLiteral("anchorsImplanted"), implant.value(QLatin1String("anchorsImplanted"))},
            {QStringLiteral("meanAnchorErrorMm"), implant.value(QLatin1String("meanErrorMm"))},
            {QStringLiteral("maxContactForceN"), implant.value(QLatin1String("maxContactForceN"))},
            {QStringLiteral("safetyEvents"), qint64(report.value(QLatin1String("safetyEvents")).toArray().size())}};
}

QString cell(const QJsonValue &v, int decimals)
{
    if (v.isDouble())
        return number(v.toDouble(), decimals);
    if (v.isString())
        return escaped(v.toString());
    return QStringLiteral("–");
}

/// The file's BLAKE2b-256, as `b2sum -l 256` gives it: 2.0 s a GB here, where Qt's SHA-256
/// takes 4.6 s (measured on a 1 GB session).
Result<QByteArray> fileHash(const QString &path)
{
    QFile file(path);
    if (!file.open(QIODevice::ReadOnly))
        return Error{path.toStdString() + ": cannot read: " + file.errorString().toStdString()};
    QCryptographicHash hash(QCryptographicHash::Blake2b_256);
    if (!hash.addData(&file))
        return Error{path.toStdString() + ": cannot read: " + file.errorString().toStdString()};
    return hash.result().toHex();
}

QString anchorTable(const std::vector<AnchorRecord> &anchors)
{
    if (anchors.empty())
        return {};
    QString rows;
    for (const AnchorRecord &a : anchors)
        rows += QStringLiteral("<tr><td>%1</td><td>%2</td><td>%3</td><td>%4</td><td>%5</td><td>%6</td><td>%7</td></tr>")
                    .arg(a.anchor + 1)
                    .arg(a.target + 1)
                    .arg(number(a.trueErrorMm), number(a.trackedErrorMm), number(a.preloadNmm), number(a.peakNmm),
                         number(a.contactForceMaxN));
    return QStringLiteral("<h4>%1</h4><table>%2%3</table>")
        .arg(escaped(ReportText::tr("Anchors")),
             headingRow({ReportText::tr("anchor"), ReportText::tr("target"), ReportText::tr("error (mm)"),
                         ReportText::tr("tracked error (mm)"), ReportText::tr("preload (N·mm)"),
                         ReportText::tr("peak (N·mm)"), ReportText::tr("max force (N)")}),
             rows);
}

QString calibrationTables(const SessionCalibration &cal)
{
    QString out;
    if (!cal.failure.empty())
        out += QStringLiteral("<p class=\"warning\">%1</p>")
                   .arg(escaped(ReportText::tr("The %1 calibration's fit refused its holds: %2")
                                    .arg(QString::fromStdString(cal.recorded.kind), QString::fromStdString(cal.failure))));
    if (const auto &a = cal.actuator) {
        QString rows;
        for (int i = 0; i < 3; ++i) {
            const ChamberErrorFigures &b = a->beforeFigures.chambers[std::size_t(i)];
            const ChamberErrorFigures &f = a->afterFigures.chambers[std::size_t(i)];
            rows += QStringLiteral("<tr><td>%1</td><td>%2 → %3</td><td>%4 → %5</td><td>%6 → %7</td><td>%8 → %9</td></tr>")
                        .arg(i + 1)
                        .arg(number(a->before.openEndCorrection[i], 4), number(a->fit.constants.openEndCorrection[i], 4),
                             number(a->before.deflatedLengthMm[i], 3), number(a->fit.constants.deflatedLengthMm[i], 3),
                             number(b.maxAboveMm), number(f.maxAboveMm), number(b.rmsAboveMm), number(f.rmsAboveMm));
        }
        out += QStringLiteral("<h4>%1</h4><table>%2%3</table>")
                   .arg(escaped(ReportText::tr("Actuator calibration")),
                        headingRow({ReportText::tr("chamber"), QStringLiteral("c"), QStringLiteral("ℓ0 (mm)"),
                                    ReportText::tr("max error above %1 kPa (mm)").arg(number(kStictionBelowKPa, 0)),
                                    ReportText::tr("RMS above (mm)")}),
                        rows);
    }
    return out;
}

/// The measurement's table beside its figure.
QString measurementTable(const ReportFigure &f)
{
    QString rows;
    for (const QJsonValue &v : f.numbers.value(QLatin1String("errors")).toArray()) {
        const QJsonObject err = v.toObject();
        rows += QStringLiteral("<tr><td>%1</td><td>%2</td><td>%3</td><td>%4</td></tr>")
                    .arg(err.value(QLatin1String("anchor")).toInt())
                    .arg(err.value(QLatin1String("target")).toInt())
                    .arg(number(err.value(QLatin1String("errorMm")).toDouble(kNaN), 2),
                         err.value(QLatin1String("uncertain")).toBool() ? ReportText::tr("uncertain") : QString());
    }
    return QStringLiteral("<h4>%1</h4><table>%2%3</table>")
        .arg(escaped(f.figure.title),
             headingRow({ReportText::tr("anchor"), ReportText::tr("target"), ReportText::tr("error (mm)"), QString()}),
             rows);
}

/// The list of the session's runs, and for each kind with more than one run a table that
/// compares them.
QString runTables(const QJsonArray &runs)
{
    if (runs.isEmpty())
        return {};
    QString out = QStringLiteral("<h3>%1</h3><table>%2")
                      .arg(escaped(ReportText::tr("Runs")),
                           headingRow({ReportText::tr("run"), ReportText::tr("kind"), ReportText::tr("what"),
                                       ReportText::tr("from (s)"), ReportText::tr("length (s)"),
                                       ReportText::tr("how it ended")}));
    // A run's kind, label and ending are the session's words: translated where they are
    // ours (sessionruns.cpp), recorded texts as they were recorded.
    auto word = [](const QJsonValue &v) { return escaped(ReportText::tr(v.toString().toStdString())); };
    std::map<QString, int> perKind;
    for (const QJsonValue &v : runs) {
        const QJsonObject o = v.toObject();
        ++perKind[o.value(QLatin1String("kind")).toString()];
        out += QStringLiteral("<tr><td>%1</td><td>%2</td><td>%3</td><td>%4</td><td>%5</td><td>%6</td></tr>")
                   .arg(cell(o.value(QLatin1String("run")), 0), word(o.value(QLatin1String("kind"))),
                        word(o.value(QLatin1String("label"))), cell(o.value(QLatin1String("startS")), 1),
                        cell(o.value(QLatin1String("durationS")), 1), word(o.value(QLatin1String("ending"))));
    }
    out += QStringLiteral("</table>\n");
    auto compare = [&](const char *kind, const char *key, const QString &title, const QStringList &headings,
                       const std::vector<std::pair<const char *, int>> &fields) {
        if (perKind[QLatin1String(kind)] < 2)
            return;
        out += QStringLiteral("<h3>%1</h3><table>%2")
                   .arg(escaped(title), headingRow(QStringList{ReportText::tr("run")} + headings));
        for (const QJsonValue &v : runs) {
            const QJsonObject o = v.toObject();
            if (o.value(QLatin1String("kind")).toString() != QLatin1String(kind))
                continue;
            const QJsonObject figures = key ? o.value(QLatin1String(key)).toObject() : o;
            out += QStringLiteral("<tr><td>%1</td>").arg(cell(o.value(QLatin1String("run")), 0));
            for (const auto &[field, decimals] : fields)
                out += QStringLiteral("<td>%1</td>").arg(cell(figures.value(QLatin1String(field)), decimals));
            out += QStringLiteral("</tr>");
        }
        out += QStringLiteral("</table>\n");
    };
    compare("trace", "trace", ReportText::tr("The traces compared"),
            {ReportText::tr("goals"), ReportText::tr("reached"), ReportText::tr("skipped"), ReportText::tr("median (mm)"),
             ReportText::tr("p95 (mm)"), ReportText::tr("max (mm)")},
            {{"goals", 0}, {"goalsReached", 0}, {"goalsSkipped", 0}, {"medianErrorMm", 3}, {"p95ErrorMm", 3}, {"maxErrorMm", 3}});
    compare("go-to-target", nullptr, ReportText::tr("The go-to-targets compared"),
            {ReportText::tr("target"), ReportText::tr("final error (mm)"), ReportText::tr("length (s)")},
            {{"target", 0}, {"finalErrorMm", 2}, {"durationS", 1}});
    compare("implant", "implant", ReportText::tr("The anchor procedures compared"),
            {ReportText::tr("anchors"), ReportText::tr("mean error (mm)"), ReportText::tr("max error (mm)"),
             ReportText::tr("max force (N)")},
            {{"anchorsImplanted", 0}, {"meanErrorMm", 2}, {"maxErrorMm", 2}, {"maxContactForceN", 2}});
    return out;
}

Result<SessionPage> sessionPage(const QString &path, int index, bool several)
{
    // SQLite's check of every table the walk does not read, then the file's hash, on a
    // thread of their own (seconds for an hour-long session) while this one walks the
    // samples (a damaged page of them fails the walk). One thread: two cores are two.
    auto integrity = std::async(std::launch::async, [path]() -> Result<QByteArray> {
        auto reader = devices::SessionReader::open(path);
        if (!reader)
            return Error{reader.error()};
        if (Status s = reader.value()->checkAllButSamples(); !s)
            return Error{s.error()};
        reader.value().reset();
        return fileHash(path);
    });
    auto opened = devices::SessionReader::open(path);
    if (!opened)
        return Error{opened.error()};
    devices::SessionReader &session = *opened.value();
    const devices::SessionInfo &info = session.info();
    auto profile = devices::parseBenchProfile(QByteArray::fromStdString(info.profileJson), path.toStdString() + ": meta.profile");
    if (!profile)
        return Error{profile.error()};

    SampleSeries samples(seconds(session.firstTime()), seconds(session.lastTime()));
    // Each run's own series, made as its first sample comes (the runs are known by then).
    SessionReportExtras extras;
    std::vector<std::unique_ptr<SampleSeries>> runSamples;
    extras.visit = [&](const LoopSample &s, const std::optional<devices::GroundTruth> &truth, int run) {
        samples.add(s, truth);
        if (run < 0)
            return;
        runSamples.resize(extras.runs.size());
        auto &series = runSamples[std::size_t(run)];
        if (!series)
            series = std::make_unique<SampleSeries>(seconds(extras.runs[std::size_t(run)].start),
                                                    seconds(extras.runs[std::size_t(run)].end));
        series->add(s, truth);
    };
    auto report = sessionReport(session, &extras);
    auto hash = integrity.get(); // a damaged file's check says best what is wrong with it
    if (!hash)
        return Error{hash.error()};
    if (!report)
        return Error{report.error()};
    runSamples.resize(extras.runs.size());

    SessionPage page;
    page.path = path;
    page.report = report.value();
    const QString prefix = several ? QStringLiteral("s%1-").arg(index + 1) : QString();
    const QString started = info.startUtcMs > 0
                                ? QDateTime::fromMSecsSinceEpoch(info.startUtcMs, Qt::UTC).toString(Qt::ISODate)
                                : ReportText::tr("unknown");
    page.title = (several ? QStringLiteral("%1. ").arg(index + 1) : QString())
                 + ReportText::tr("%1 session: %2").arg(QString::fromStdString(info.command), QFileInfo(path).fileName());
    page.header = {{QStringLiteral("session"), path},
                   {QStringLiteral("blake2b256"), QString::fromLatin1(hash.value())},
                   {QStringLiteral("profileName"), QString::fromStdString(profile.value().name)},
                   {QStringLiteral("profileSource"), QString::fromStdString(info.profileSource)},
                   {QStringLiteral("startedUtc"), started},
                   {QStringLiteral("seed"), QString::number(info.seed)},
                   {QStringLiteral("recordedBy"), QString::fromStdString(info.appVersion)},
                   {QStringLiteral("command"), QString::fromStdString(info.command)},
                   {QStringLiteral("clock"), QString::fromStdString(info.clock)},
                   {QStringLiteral("trackerRateHz"), info.trackerRateHz}};

    const QJsonObject &r = page.report;
    const QJsonArray runs = r.value(QLatin1String("runs")).toArray();
    const std::vector<Eigen::Vector3d> targets =
        info.plateTargetsMm.empty() ? profile.value().plate.targetsMm : info.plateTargetsMm;
    // The session-wide figures first: the timeline and the pressures.
    {
        Section whole;
        whole.figures = runFigures(prefix, r, samples);
        page.sections.push_back(std::move(whole));
    }
    for (std::size_t k = 0; k < extras.runs.size(); ++k) {
        const SessionRun &run = extras.runs[k];
        const QJsonObject o = runs[qsizetype(k)].toObject();
        // A session of one run keeps the figure names it always had.
        const QString runPrefix = extras.runs.size() == 1 ? prefix : prefix + QStringLiteral("run%1-").arg(k + 1);
        Section section;
        section.run = int(k + 1);
        section.heading = ReportText::tr("Run %1: %2 — %3 to %4 s (%5 s), %6")
                              .arg(QString::number(k + 1), ReportText::tr(run.label), number(seconds(run.start), 1),
                                   number(seconds(run.end), 1), number(seconds(run.end - run.start), 1),
                                   ReportText::tr(run.ending));
        SampleSeries empty(seconds(run.start), seconds(run.end));
        SampleSeries &series = runSamples[k] ? *runSamples[k] : empty;
        switch (run.kind) {
        case SessionRun::Kind::Trace:
            if (o.value(QLatin1String("trace")).isObject()) {
                const QJsonObject trace = o.value(QLatin1String("trace")).toObject();
                section.summary = ReportText::tr("%1 of %2 goals reached, %3 skipped; error median %4 mm, p95 %5 mm, max %6 mm (%7)")
                                      .arg(cell(trace.value(QLatin1String("goalsReached")), 0),
                                           cell(trace.value(QLatin1String("goals")), 0),
                                           cell(trace.value(QLatin1String("goalsSkipped")), 0),
                                           cell(trace.value(QLatin1String("medianErrorMm")), 3),
                                           cell(trace.value(QLatin1String("p95ErrorMm")), 3),
                                           cell(trace.value(QLatin1String("maxErrorMm")), 3),
                                           escaped(ReportText::tr(r.value(QLatin1String("errorSource")).toString().toStdString())));
                const std::vector<Eigen::Vector3d> &traced = extras.paths[k];
                section.figures = traceFigures(runPrefix, trace, traced, series);
            } else {
                section.summary = escaped(ReportText::tr("no goal reached"));
            }
            break;
        case SessionRun::Kind::GoToTarget:
            section.summary = ReportText::tr("target %1; the tip %2 mm from it at the end")
                                  .arg(cell(o.value(QLatin1String("target")), 0), cell(o.value(QLatin1String("finalErrorMm")), 2));
            break;
        case SessionRun::Kind::Implant: {
            const QJsonObject implant = o.value(QLatin1String("implant")).toObject();
            const std::vector<AnchorRecord> &anchors = extras.anchors[k];
            section.summary = ReportText::tr("%1 anchors; mean error %2 mm; max contact force %3 N")
                                  .arg(cell(implant.value(QLatin1String("anchorsImplanted")), 0),
                                       cell(implant.value(QLatin1String("meanErrorMm")), 2),
                                       cell(implant.value(QLatin1String("maxContactForceN")), 2));
            section.figures = implantFigures(runPrefix, implant, anchors, targets, series);
            section.tables = anchorTable(anchors);
            break;
        }
        case SessionRun::Kind::Calibration:
            if (const auto &cal = extras.calibrations[k]) {
                section.figures = calibrationFigures(runPrefix, profile.value(), *cal);
                section.tables = calibrationTables(*cal);
            } else {
                section.summary = escaped(ReportText::tr("no holds recorded"));
            }
            break;
        case SessionRun::Kind::TorqueCapture:
            section.summary = escaped(run.ending);
            break;
        case SessionRun::Kind::Measurement:
            for (ReportFigure &f : measureFigures(runPrefix, std::vector<devices::SessionEvent>{session.events()[run.event]})) {
                section.tables = measurementTable(f);
                section.figures.push_back(std::move(f));
            }
            break;
        }
        page.sections.push_back(std::move(section));
    }
    page.tables = runTables(runs);
    return page;
}

constexpr const char *kCss =
    "body{font-family:'DejaVu Sans',sans-serif;max-width:1240px;margin:24px auto;color:#111;}"
    "h1{font-size:22px;}h2{font-size:18px;border-top:1px solid #999;padding-top:12px;}h3{font-size:15px;}"
    "table{border-collapse:collapse;margin:8px 0 16px 0;font-size:13px;}"
    "th,td{border:1px solid #ccc;padding:3px 8px;text-align:left;}th{background:#f2f2f2;}"
    "figure{margin:16px 0;}img{max-width:100%;height:auto;}figcaption{font-size:13px;color:#333;}"
    ".warning{color:#a04000;}.caption{font-size:12px;color:#333;}";

/// The printed page's style: A4, type in points (body 10 pt, tables and captions 9 pt).
constexpr const char *kPrintCss =
    "body{color:#111;font-size:10pt;}"
    "h1{font-size:16pt;}h2{font-size:13pt;margin-top:14pt;}h3{font-size:11pt;margin-top:10pt;}h4{font-size:10pt;}"
    "table{border-collapse:collapse;margin:4pt 0 8pt 0;font-size:9pt;}"
    "th,td{border:1px solid #bbb;text-align:left;}th{background:#f2f2f2;}"
    "code{font-size:9pt;}.caption{font-size:9pt;color:#333;}.warning{color:#a04000;}";

/// The printed page: A4 with these margins, laid out at the PDF's resolution so that a
/// point is a point on paper.
constexpr double kPrintMarginMm = 18.0;
/// A figure is drawn for print at this share of its size (then scaled to the column).
constexpr double kPrintFigureScale = 0.7;
constexpr int kPrintDpi = 300;
/// The width of the printed text column in CSS pixels (1/96 inch: an image's width in the
/// page is scaled from them to the PDF's resolution): a figure 1200 px wide is printed this wide.
int printWidthPx()
{
    const QPageLayout page(QPageSize(QPageSize::A4), QPageLayout::Portrait,
                           QMarginsF(kPrintMarginMm, kPrintMarginMm, kPrintMarginMm, kPrintMarginMm),
                           QPageLayout::Millimeter);
    return page.paintRectPixels(96).width();
}

/// The page. `source(figureName)` gives an image's src: a data URL in the HTML file, a
/// resource name for the PDF. `print`: the markup QTextDocument lays out (no <figure>), the
/// figures scaled to the printed page.
QString pageHtml(const ReportRequest &request, const std::vector<SessionPage> &pages,
                 const std::vector<ReportFigure> &comparison, const std::function<QString(const fig::Figure &)> &source,
                 bool print)
{
    QString html;
    html += QStringLiteral("<!DOCTYPE html>\n<html xmlns=\"http://www.w3.org/1999/xhtml\" lang=\"%1\">\n<head>\n"
                           "<meta charset=\"utf-8\"/>\n<title>%2</title>\n<style>%3</style>\n</head>\n<body>\n")
                .arg(ReportText::language(), escaped(ReportText::tr("CoilPilot report")), QLatin1String(print ? kPrintCss : kCss));
    html += QStringLiteral("<h1>%1</h1>\n<p>%2</p>\n")
                .arg(escaped(ReportText::tr("CoilPilot experiment report")),
                     escaped(pages.size() == 1 ? ReportText::tr("1 session, reported by CoilPilot %1.").arg(request.softwareVersion)
                                               : ReportText::tr("%1 sessions, reported by CoilPilot %2.")
                                                     .arg(QString::number(pages.size()), request.softwareVersion)));
    int figureNumber = 0;
    auto figureHtml = [&](const ReportFigure &f) {
        ++figureNumber;
        const int width = print ? std::min(printWidthPx(), f.figure.size.width() * printWidthPx() / 1200)
                                : f.figure.size.width();
        // All the values in one arg() call, so that no value is scanned for another's placeholder.
        const QString markup = print ? QStringLiteral("<p><a name=\"%1\"></a><img src=\"%2\" width=\"%3\" alt=\"%4\"/></p>\n"
                                                      "<p class=\"caption\">%5 (%1.png, %1.svg)</p>\n")
                                     : QStringLiteral("<figure id=\"%1\"><img src=\"%2\" width=\"%3\" alt=\"%4\"/>\n"
                                                      "<figcaption>%5 (%1.png, %1.svg)</figcaption></figure>\n");
        const QString caption = ReportText::tr("Figure %1. %2").arg(QString::number(figureNumber), f.figure.caption);
        return markup.arg(escaped(f.figure.name), source(f.figure), QString::number(width), escaped(f.figure.title),
                          escaped(caption));
    };
    if (pages.size() > 1) {
        html += QStringLiteral("<h2>%1</h2>\n<table>%2\n")
                    .arg(escaped(ReportText::tr("Comparison")),
                         headingRow({ReportText::tr("session"), ReportText::tr("command"), ReportText::tr("seed"),
                                     ReportText::tr("duration (s)"), ReportText::tr("goals reached"),
                                     ReportText::tr("median error (mm)"), ReportText::tr("p95 (mm)"),
                                     ReportText::tr("max (mm)"), ReportText::tr("anchors"),
                                     ReportText::tr("mean anchor error (mm)"), ReportText::tr("max force (N)"),
                                     ReportText::tr("safety events")}));
        for (std::size_t k = 0; k < pages.size(); ++k) {
            const QJsonObject h = headline(pages[k].report);
            html += QStringLiteral("<tr><td>%1. %2</td><td>%3</td><td>%4</td><td>%5</td><td>%6</td><td>%7</td><td>%8</td>")
                        .arg(k + 1)
                        .arg(escaped(QFileInfo(pages[k].path).fileName()), cell(h.value(QLatin1String("command")), 0),
                             cell(h.value(QLatin1String("seed")), 0), cell(h.value(QLatin1String("durationS")), 1),
                             ReportText::tr("%1 of %2").arg(cell(h.value(QLatin1String("goalsReached")), 0),
                                                            cell(h.value(QLatin1String("goals")), 0)),
                             cell(h.value(QLatin1String("medianErrorMm")), 3), cell(h.value(QLatin1String("p95ErrorMm")), 3));
            html += QStringLiteral("<td>%1</td><td>%2</td><td>%3</td><td>%4</td><td>%5</td></tr>\n")
                        .arg(cell(h.value(QLatin1String("maxErrorMm")), 3), cell(h.value(QLatin1String("anchorsImplanted")), 0),
                             cell(h.value(QLatin1String("meanAnchorErrorMm")), 2),
                             cell(h.value(QLatin1String("maxContactForceN")), 2), cell(h.value(QLatin1String("safetyEvents")), 0));
        }
        html += QStringLiteral("</table>\n");
        for (const ReportFigure &f : comparison)
            html += figureHtml(f);
    }
    for (const SessionPage &page : pages) {
        const QJsonObject &h = page.header;
        html += QStringLiteral("<h2>%1</h2>\n<table>\n").arg(escaped(page.title));
        // A resource path (":/profiles/sim.json") is the profile built into CoilPilot.
        const QString source = h.value(QLatin1String("profileSource")).toString();
        const QString where = source.startsWith(QLatin1String(":/"))
                                  ? ReportText::tr("built in: %1").arg(QFileInfo(source).fileName())
                                  : source;
        html += headlineRow(ReportText::tr("bench profile"), escaped(h.value(QLatin1String("profileName")).toString())
                                                                 + QStringLiteral(" (") + escaped(where) + QStringLiteral(")"));
        html += headlineRow(ReportText::tr("started (UTC)"), escaped(h.value(QLatin1String("startedUtc")).toString()));
        html += headlineRow(ReportText::tr("seed"), escaped(h.value(QLatin1String("seed")).toString()));
        html += headlineRow(ReportText::tr("recorded by"),
                            escaped(ReportText::tr("CoilPilot %1 (%2 clock)")
                                        .arg(h.value(QLatin1String("recordedBy")).toString(),
                                             ReportText::tr(h.value(QLatin1String("clock")).toString().toStdString()))));
        html += headlineRow(ReportText::tr("session file"), escaped(page.path));
        html += headlineRow(QStringLiteral("BLAKE2b-256"),
                            QStringLiteral("<code>%1</code>").arg(h.value(QLatin1String("blake2b256")).toString()));
        const QJsonObject hl = headline(page.report);
        html += headlineRow(ReportText::tr("duration"), ReportText::tr("%1 s").arg(cell(hl.value(QLatin1String("durationS")), 1)));
        std::map<QString, int> kinds;
        for (const QJsonValue &v : page.report.value(QLatin1String("runs")).toArray())
            ++kinds[v.toObject().value(QLatin1String("kind")).toString()];
        QStringList counts;
        for (const auto &[kind, n] : kinds)
            counts << QStringLiteral("%1: %2").arg(ReportText::tr(kind.toStdString())).arg(n);
        html += headlineRow(ReportText::tr("runs"),
                            escaped(counts.isEmpty() ? ReportText::tr("none") : counts.join(QStringLiteral(", "))));
        html += headlineRow(ReportText::tr("safety events"), cell(hl.value(QLatin1String("safetyEvents")), 0));
        html += QStringLiteral("</table>\n");
        for (const Section &section : page.sections) {
            if (section.run > 0)
                html += QStringLiteral("<h3>%1</h3>\n").arg(escaped(section.heading));
            if (!section.summary.isEmpty())
                html += QStringLiteral("<p>%1</p>\n").arg(section.summary);
            for (const ReportFigure &f : section.figures)
                html += figureHtml(f);
            html += section.tables;
            if (section.run == 0)
                html += page.tables;
        }
        const QJsonArray safety = page.report.value(QLatin1String("safetyEvents")).toArray();
        if (!safety.isEmpty()) {
            html += QStringLiteral("<h3>%1</h3><table>%2")
                        .arg(escaped(ReportText::tr("Safety events")),
                             headingRow({ReportText::tr("time (s)"), ReportText::tr("cause"), ReportText::tr("message")}));
            for (const QJsonValue &v : safety) {
                const QJsonObject e = v.toObject();
                html += QStringLiteral("<tr><td>%1</td><td>%2</td><td>%3</td></tr>")
                            .arg(number(e.value(QLatin1String("timeS")).toDouble(), 2),
                                 escaped(e.value(QLatin1String("cause")).toString()),
                                 escaped(e.value(QLatin1String("text")).toString()));
            }
            html += QStringLiteral("</table>\n");
        }
    }
    html += QStringLiteral("</body>\n</html>\n");
    if (print) // QTextDocument pads cells by the attribute, not by CSS
        html.replace(QStringLiteral("<table>"), QStringLiteral("<table cellpadding=\"4\" cellspacing=\"0\">"));
    return html;
}

/// A heading that would end a page, the block after it on the next, starts that page
/// instead; likewise a figure whose caption would go to the next page.
void keepHeadingsWithWhatFollows(QTextDocument &document, double pageHeight)
{
    QAbstractTextDocumentLayout *layout = document.documentLayout();
    auto pageOf = [&](double y) { return int(std::floor(y / pageHeight)); };
    for (QTextBlock block = document.begin(); block.isValid(); block = block.next()) {
        const bool heading = block.blockFormat().headingLevel() > 0;
        const bool figure = !heading && block.text().trimmed() == QString(QChar::ObjectReplacementCharacter);
        if (!heading && !figure)
            continue;
        QTextBlock next = block.next();
        while (next.isValid() && next.text().trimmed().isEmpty() && next.blockFormat().headingLevel() == 0
               && !next.text().contains(QChar::ObjectReplacementCharacter))
            next = next.next();
        if (!next.isValid())
            continue;
        const QRectF here = layout->blockBoundingRect(block);
        QRectF after = layout->blockBoundingRect(next);
        // A table after a heading goes with it whole, unless it is long anyway.
        if (QTextTable *table = QTextCursor(next).currentTable()) {
            const QRectF whole = layout->frameBoundingRect(table);
            if (whole.height() < pageHeight / 2.0)
                after = whole;
        }
        if (here.height() <= 0.0 || pageOf(here.top()) == pageOf(after.bottom() - 1.0))
            continue;
        if (pageOf(here.top()) * pageHeight == here.top())
            continue; // already at a page's top
        QTextCursor cursor(block);
        QTextBlockFormat format = block.blockFormat();
        format.setPageBreakPolicy(QTextFormat::PageBreak_AlwaysBefore);
        cursor.setBlockFormat(format);
        // The layout moves only the block changed: lay out all that follows again, so that
        // the next positions read, and the page count, are right.
        document.markContentsDirty(block.position(), document.characterCount() - block.position());
    }
}

Result<QByteArray> printedPdf(const QString &html, const std::vector<std::pair<QString, QImage>> &images)
{
    QByteArray bytes;
    QBuffer buffer(&bytes);
    buffer.open(QIODevice::WriteOnly);
    {
        QPdfWriter pdf(&buffer);
        pdf.setPageSize(QPageSize(QPageSize::A4));
        pdf.setPageMargins(QMarginsF(kPrintMarginMm, kPrintMarginMm, kPrintMarginMm, kPrintMarginMm), QPageLayout::Millimeter);
        pdf.setResolution(kPrintDpi);
        pdf.setTitle(ReportText::tr("CoilPilot report"));
        pdf.setCreator(QStringLiteral("CoilPilot"));
        // Laid out on the writer itself, one page the size of its paint rectangle: type set in
        // points prints at its size, and the page breaks are the layout's own.
        QTextDocument document;
        document.documentLayout()->setPaintDevice(&pdf);
        for (const auto &[name, image] : images)
            document.addResource(QTextDocument::ImageResource, QUrl(name), image);
        QFont body = style::figureFont(13);
        body.setPointSizeF(10.0);
        document.setDefaultFont(body);
        document.setDocumentMargin(0.0);
        const QSizeF page = pdf.pageLayout().paintRectPixels(kPrintDpi).size();
        document.setPageSize(page);
        document.setHtml(html);
        keepHeadingsWithWhatFollows(document, page.height());
        document.print(&pdf);
    }
    if (bytes.size() < 5 || !bytes.startsWith("%PDF"))
        return Error{"the PDF writer made nothing"};
    return bytes;
}

} // namespace

Result<Report> makeReport(const ReportRequest &request)
{
    if (request.sessions.isEmpty())
        return Error{"no session to report"};
    const ReportText::Scope language(request.language);
    if (!language.ok())
        return Error{"the language '" + request.language.toStdString() + "': not one of " + ui::languageCodes().toStdString()};
    const bool several = request.sessions.size() > 1;
    std::vector<SessionPage> pages;
    for (qsizetype k = 0; k < request.sessions.size(); ++k) {
        auto page = sessionPage(request.sessions[k], int(k), several);
        if (!page)
            return Error{page.error()};
        pages.push_back(std::move(page).value());
    }
    std::vector<QJsonObject> reports;
    for (const SessionPage &page : pages)
        reports.push_back(page.report);
    const std::vector<ReportFigure> comparison = several ? comparisonFigures(reports) : std::vector<ReportFigure>{};

    Report report;
    QJsonArray sessionsJson;
    std::map<QString, QByteArray> pngs;
    std::vector<std::pair<QString, QImage>> images;
    auto render = [&](const ReportFigure &f, QJsonArray &list, int run) -> Status {
        fig::Figure figure = f.figure;
        figure.locale = ReportText::locale(); // the ticks' numbers
        auto png = fig::png(figure, kReportPngScale);
        if (!png)
            return Error{figure.name.toStdString() + ": " + png.error()};
        auto svg = fig::svg(figure);
        if (!svg)
            return Error{figure.name.toStdString() + ": " + svg.error()};
        const QString pngName = figure.name + QStringLiteral(".png");
        const QString svgName = figure.name + QStringLiteral(".svg");
        report.files.push_back({pngName.toStdString(), png.value()});
        report.files.push_back({svgName.toStdString(), svg.value()});
        if (request.pdf) {
            // On paper a figure 1200 px wide is 174 mm: drawn for print at a smaller size and
            // scaled up, its type comes out at 6–7 pt instead of 4–5.
            fig::Figure printed = figure;
            printed.size = (QSizeF(figure.size) * kPrintFigureScale).toSize();
            auto forPrint = fig::png(printed, kReportPngScale / kPrintFigureScale);
            if (!forPrint)
                return Error{figure.name.toStdString() + ": " + forPrint.error()};
            images.emplace_back(pngName, QImage::fromData(forPrint.value(), "PNG"));
        }
        pngs[figure.name] = png.value();
        ++report.figures;
        list.append(QJsonObject{{QStringLiteral("name"), figure.name},
                                {QStringLiteral("title"), figure.title},
                                {QStringLiteral("files"), QJsonArray{pngName, svgName}},
                                {QStringLiteral("size"), QJsonArray{figure.size.width(), figure.size.height()}},
                                {QStringLiteral("layout"), fig::layoutJson(figure)},
                                {QStringLiteral("numbers"), f.numbers},
                                {QStringLiteral("run"), run > 0 ? QJsonValue(run) : QJsonValue()}});
        return {};
    };
    for (const SessionPage &page : pages) {
        QJsonArray figures;
        for (const Section &section : page.sections)
            for (const ReportFigure &f : section.figures)
                if (Status s = render(f, figures, section.run); !s)
                    return Error{s.error()};
        sessionsJson.append(QJsonObject{{QStringLiteral("header"), page.header},
                                        {QStringLiteral("report"), page.report},
                                        {QStringLiteral("figures"), figures}});
    }
    QJsonArray comparisonJson;
    for (const ReportFigure &f : comparison)
        if (Status s = render(f, comparisonJson, 0); !s)
            return Error{s.error()};
    QJsonArray table;
    for (const SessionPage &page : pages)
        table.append(headline(page.report));

    report.json = {{QStringLiteral("generator"), QString(QStringLiteral("CoilPilot ") + request.softwareVersion)},
                   {QStringLiteral("format"), request.pdf ? QStringLiteral("pdf") : QStringLiteral("html")},
                   {QStringLiteral("pngScale"), kReportPngScale},
                   {QStringLiteral("sessions"), sessionsJson},
                   {QStringLiteral("comparison"), several ? QJsonValue(QJsonObject{{QStringLiteral("table"), table},
                                                                                  {QStringLiteral("figures"), comparisonJson}})
                                                          : QJsonValue()}};
    if (request.pdf) {
        const QString html = pageHtml(
            request, pages, comparison, [](const fig::Figure &f) -> QString { return f.name + QStringLiteral(".png"); },
            true);
        auto pdf = printedPdf(html, images);
        if (!pdf)
            return Error{pdf.error()};
        report.files.push_back({"report.pdf", pdf.value()});
    } else {
        const QString html = pageHtml(
            request, pages, comparison,
            [&](const fig::Figure &f) -> QString {
                return QStringLiteral("data:image/png;base64,") + QString::fromLatin1(pngs[f.name].toBase64());
            },
            false);
        report.files.push_back({"report.html", html.toUtf8()});
    }
    report.files.push_back({"report.json", reportBytes(report.json)});
    return report;
}

Status writeReport(const QString &dir, const Report &report, const QStringList &inputs)
{
    files::OutputBatch batch;
    for (const QString &input : inputs)
        if (Status s = batch.addInput(localPath(input)); !s)
            return s;
    auto folder = batch.addFolder(localPath(dir));
    if (!folder)
        return Error{folder.error()};
    for (const ReportFile &f : report.files) {
        auto file = batch.addFileIn(folder.value(), f.name);
        if (!file)
            return Error{file.error()};
        if (f.name == "report.json") {
            if (Status s = appendReport(batch, file.value(), report.json); !s)
                return s;
        } else if (Status s = appendOutput(batch, file.value(), f.bytes); !s) {
            return s;
        }
    }
    return batch.commit();
}

QString reportFolderFor(const QString &session, const QString &parent)
{
    return QDir(parent).filePath(QFileInfo(session).completeBaseName() + QStringLiteral("-report"));
}

void exportReportFromWindow(ui::MainWindow &window, const QString &session, const QString &parent)
{
    struct Outcome {
        QString folder;
        QString error;
        int figures = 0;
    };
    window.setExportReportEnabled(false);
    window.appendMessage(LoopMessage{window.sessionTime(), Severity::Info, "report", "making the report of " + session.toStdString()});
    auto *watcher = new QFutureWatcher<Outcome>(&window);
    QObject::connect(watcher, &QFutureWatcherBase::finished, &window, [watcher, &window] {
        watcher->deleteLater();
        const Outcome out = watcher->result();
        window.setExportReportEnabled(true);
        if (out.error.isEmpty())
            window.appendMessage(LoopMessage{window.sessionTime(), Severity::Info, "report",
                                             format("report written: {} figures in {}", out.figures,
                                                    out.folder.toStdString())});
        else
            window.appendMessage(LoopMessage{window.sessionTime(), Severity::Warning, "report",
                                             "no report written: " + out.error.toStdString()});
    });
    const QString version = QCoreApplication::applicationVersion();
    // In the console's language as it is now: a switch while the report is made changes
    // nothing in it.
    const QString language = ui::currentLanguage();
    watcher->setFuture(QtConcurrent::run([session, parent, version, language] {
        Outcome out;
        ReportRequest request;
        request.sessions = {session};
        request.softwareVersion = version;
        request.language = language;
        auto report = makeReport(request);
        if (!report) {
            out.error = QString::fromStdString(report.error());
            return out;
        }
        const QString folder = reportFolderFor(session, parent);
        if (Status s = writeReport(folder, report.value()); !s) {
            out.error = QString::fromStdString(s.error());
            return out;
        }
        out.folder = folder;
        out.figures = report.value().figures;
        return out;
    }));
}

} // namespace coil::app
