// SPDX-License-Identifier: BSD-3-Clause
#include "measurecommand.h"

#include "measurement.h"
#include "optiontext.h"
#include "report.h"

#include <QCommandLineParser>
#include <QTextStream>

#include <optional>

namespace coil::app {

namespace {

int badInput(QTextStream &err, const QString &message)
{
    err << "coilpilot measure: " << message << Qt::endl;
    return 2;
}

} // namespace

int runMeasureCommand(const QStringList &arguments, QTextStream &out, QTextStream &err)
{
    QCommandLineParser parser;
    const QCommandLineOption markerOption(QStringLiteral("marker-mm"), QStringLiteral("ArUco marker side, mm."),
                                          QStringLiteral("M"), QStringLiteral("20"));
    const QCommandLineOption targetsOption(QStringLiteral("targets"), QStringLiteral("Plan targets (JSON)."),
                                           QStringLiteral("T.json"));
    const QCommandLineOption calibrationOption(QStringLiteral("calibration"),
                                               QStringLiteral("Camera calibration (JSON)."), QStringLiteral("C.json"));
    const QCommandLineOption reportOption(QStringLiteral("report"), QStringLiteral("JSON report."),
                                          QStringLiteral("R.json"));
    const QCommandLineOption overlayOption(QStringLiteral("overlay"), QStringLiteral("Overlay image (.png)."),
                                           QStringLiteral("OUT.png"));
    parser.addOptions({markerOption, targetsOption, calibrationOption, reportOption, overlayOption});
    if (!parser.parse(QStringList{QStringLiteral("measure")} + arguments))
        return badInput(err, parser.errorText());
    if (parser.positionalArguments().size() != 1)
        return badInput(err, QStringLiteral("expected one IMAGE, got %1 arguments").arg(parser.positionalArguments().size()));
    bool ok = false;
    MeasureRequest request;
    request.imagePath = parser.positionalArguments().front();
    request.markerSideMm = parser.value(markerOption).toDouble(&ok);
    if (!ok || !(request.markerSideMm >= 1.0 && request.markerSideMm <= 500.0))
        return badInput(err, QStringLiteral("--marker-mm %1 is not a side from 1 to 500 mm").arg(quotedOption(parser.value(markerOption))));
    request.targetsPath = parser.value(targetsOption);
    request.calibrationPath = parser.value(calibrationOption);

    // Both outputs are checked before the photo is read, and written together at the end:
    // an overlay is never left without its report.
    files::OutputBatch outputs;
    std::optional<files::OutputBatch::Id> overlayOutput, reportOutput;
    if (parser.isSet(overlayOption)) {
        if (Status s = checkOverlayName(parser.value(overlayOption)); !s)
            return badInput(err, QString::fromStdString(s.error()));
        auto added = addOutput(outputs, parser.value(overlayOption));
        if (!added)
            return badInput(err, QString::fromStdString(added.error()));
        overlayOutput = added.value();
    }
    if (parser.isSet(reportOption)) {
        auto added = addOutput(outputs, parser.value(reportOption));
        if (!added)
            return badInput(err, QString::fromStdString(added.error()));
        reportOutput = added.value();
    }

    auto result = measurePhoto(request);
    if (!result)
        return badInput(err, QString::fromStdString(result.error()));
    const vision::ImplantMeasurement &m = result.value().measurement;
    if (overlayOutput) {
        auto image = encodeOverlay(parser.value(overlayOption), result.value().overlay);
        if (!image)
            return badInput(err, QString::fromStdString(image.error()));
        const auto &bytes = image.value();
        if (Status s = outputs.append(*overlayOutput, std::string_view(reinterpret_cast<const char *>(bytes.data()), bytes.size())); !s)
            return badInput(err, QString::fromStdString(s.error()));
    }
    if (reportOutput) {
        if (Status s = appendReport(outputs, *reportOutput, measurementReport(request, m)); !s)
            return badInput(err, QString::fromStdString(s.error()));
    }
    if (Status s = outputs.commit(); !s)
        return badInput(err, QString::fromStdString(s.error()));
    out << QStringLiteral("measure: %1 anchors, %2 targets (%3); error mean %4 mm, median %5, min %6, max %7; "
                          "%8 unmatched anchors")
               .arg(m.anchors.size())
               .arg(m.targets.size())
               .arg(m.targetsFromPlan ? QStringLiteral("from the plan") : QStringLiteral("from the photo"))
               .arg(m.meanErrorMm, 0, 'f', 3)
               .arg(m.medianErrorMm, 0, 'f', 3)
               .arg(m.minErrorMm, 0, 'f', 3)
               .arg(m.maxErrorMm, 0, 'f', 3)
               .arg(m.unmatchedAnchors.size())
        << (m.uncertainCount > 0 ? QStringLiteral("; %1 uncertain anchors, not in the figures").arg(m.uncertainCount)
                                 : QString())
        << Qt::endl;
    for (const auto &w : m.warnings)
        err << "coilpilot measure: warning: " << QString::fromStdString(w) << Qt::endl;
    return 0;
}

} // namespace coil::app
