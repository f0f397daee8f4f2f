// SPDX-License-Identifier: BSD-3-Clause
#include "measurecommand.h"

#include "app/runtime/measurement.h"
#include "commandline.h"
#include "app/reports/report.h"

#include <QCommandLineParser>
#include <QTextStream>

#include <opencv2/imgcodecs.hpp>

#include <optional>

namespace coil::app {

namespace {

constexpr const char *kCommand = "measure";

// The debug folder's files: the top view, the candidate map and every candidate with its
// verdict (candidates.json), added to `batch` and written there.
Status addDebugOutputs(files::OutputBatch &batch, const QString &dir, const vision::MeasureDiagnostics &d)
{
    auto folder = batch.addFolder(localPath(dir));
    if (!folder)
        return Error{folder.error()};
    const DiagnosticImages images = diagnosticImages(d);
    for (const auto &[name, image] : {std::pair{"topview.png", images.topView}, std::pair{"candidates.png", images.candidateMap}}) {
        std::vector<uchar> bytes;
        if (image.empty() || !cv::imencode(".png", image, bytes))
            return Error{dir.toStdString() + "/" + name + ": cannot encode the image"};
        auto file = batch.addFileIn(folder.value(), name);
        if (!file)
            return Error{file.error()};
        if (Status s = batch.append(file.value(), std::string_view(reinterpret_cast<const char *>(bytes.data()), bytes.size())); !s)
            return s;
    }
    auto file = batch.addFileIn(folder.value(), "candidates.json");
    if (!file)
        return Error{file.error()};
    return appendReport(batch, file.value(), candidatesReport(d));
}

} // namespace

CommandSpec measureSpec()
{
    return {QStringLiteral("measure"), QStringLiteral("IMAGE"),
            QStringLiteral("Measures each anchor's implant error from a top-view photo of the plate (ArUco marker for scale and pose)."),
            QList<QCommandLineOption>{QCommandLineOption(QStringLiteral("marker-mm"), QStringLiteral("ArUco marker side, mm."), QStringLiteral("M"), QStringLiteral("20")),
                 QCommandLineOption(QStringLiteral("targets"), QStringLiteral("Plan targets (JSON)."), QStringLiteral("T.json")),
                 QCommandLineOption(QStringLiteral("calibration"), QStringLiteral("Camera calibration (JSON)."), QStringLiteral("C.json")),
                 option::report(),
                 QCommandLineOption(QStringLiteral("overlay"), QStringLiteral("Overlay image (.png)."), QStringLiteral("OUT.png")),
                 QCommandLineOption(QStringLiteral("debug"), QStringLiteral("Folder for the top view, the candidate map and the rejected " "candidates with their reasons (also when the measurement fails)."), QStringLiteral("DIR"))}};
}

int runMeasureCommand(const QStringList &arguments, QTextStream &out, QTextStream &err)
{
    QCommandLineParser parser;
    const CommandSpec spec = measureSpec();
    const QCommandLineOption &markerOption = spec.option(QStringLiteral("marker-mm"));
    const QCommandLineOption &targetsOption = spec.option(QStringLiteral("targets"));
    const QCommandLineOption &calibrationOption = spec.option(QStringLiteral("calibration"));
    const QCommandLineOption &reportOption = spec.option(QStringLiteral("report"));
    const QCommandLineOption &overlayOption = spec.option(QStringLiteral("overlay"));
    const QCommandLineOption &debugOption = spec.option(QStringLiteral("debug"));
    parser.addOptions(spec.options);
    if (!parser.parse(QStringList{QStringLiteral("measure")} + arguments))
        return badInput(err, kCommand, parseErrorText(parser, arguments));
    if (parser.positionalArguments().size() != 1)
        return badInput(err, kCommand, QStringLiteral("expected one IMAGE, got %1 arguments").arg(parser.positionalArguments().size()));
    bool ok = false;
    MeasureRequest request;
    request.imagePath = parser.positionalArguments().front();
    request.markerSideMm = parser.value(markerOption).toDouble(&ok);
    if (!ok || !(request.markerSideMm >= 1.0 && request.markerSideMm <= 500.0))
        return badInput(err, kCommand, QStringLiteral("--marker-mm %1 is not a side from 1 to 500 mm").arg(quotedOption(parser.value(markerOption))));
    request.targetsPath = parser.value(targetsOption);
    request.calibrationPath = parser.value(calibrationOption);

    // Both outputs are checked before the photo is read, and written together at the end:
    // an overlay is never left without its report.
    files::OutputBatch outputs;
    std::optional<files::OutputBatch::Id> overlayOutput, reportOutput;
    if (parser.isSet(overlayOption)) {
        if (Status s = checkOverlayName(parser.value(overlayOption)); !s)
            return badInput(err, kCommand, QString::fromStdString(s.error()));
        auto added = addOutput(outputs, parser.value(overlayOption));
        if (!added)
            return badInput(err, kCommand, QString::fromStdString(added.error()));
        overlayOutput = added.value();
    }
    if (parser.isSet(reportOption)) {
        auto added = addOutput(outputs, parser.value(reportOption));
        if (!added)
            return badInput(err, kCommand, QString::fromStdString(added.error()));
        reportOutput = added.value();
    }
    if (Status s = addInputs(outputs, {request.imagePath, request.targetsPath, request.calibrationPath}); !s)
        return badInput(err, kCommand, QString::fromStdString(s.error()));

    // The debug folder is checked now too; its files are written with the other outputs, or
    // alone when the measurement fails after the marker was found (nothing to show before).
    std::optional<QString> debugDir;
    if (parser.isSet(debugOption)) {
        files::OutputBatch probe;
        if (auto added = probe.addFolder(localPath(parser.value(debugOption))); !added)
            return badInput(err, kCommand, QString::fromStdString(added.error()));
        debugDir = parser.value(debugOption);
    }

    vision::MeasureDiagnostics diagnostics;
    auto result = measurePhoto(request, &diagnostics);
    if (!result) {
        if (debugDir && diagnostics.markerFound) {
            files::OutputBatch debug;
            Status s = addDebugOutputs(debug, *debugDir, diagnostics);
            if (s)
                s = debug.commit();
            if (!s)
                return badInput(err, kCommand, QString::fromStdString(result.error() + " (and the debug folder: " + s.error() + ")"));
        }
        return badInput(err, kCommand, QString::fromStdString(result.error()));
    }
    if (debugDir) {
        if (Status s = addDebugOutputs(outputs, *debugDir, diagnostics); !s)
            return badInput(err, kCommand, QString::fromStdString(s.error()));
    }
    const vision::ImplantMeasurement &m = result.value().measurement;
    if (overlayOutput) {
        auto image = encodeOverlay(parser.value(overlayOption), result.value().overlay);
        if (!image)
            return badInput(err, kCommand, QString::fromStdString(image.error()));
        const auto &bytes = image.value();
        if (Status s = outputs.append(*overlayOutput, std::string_view(reinterpret_cast<const char *>(bytes.data()), bytes.size())); !s)
            return badInput(err, kCommand, QString::fromStdString(s.error()));
    }
    if (reportOutput) {
        if (Status s = appendReport(outputs, *reportOutput, measurementReport(request, m, &diagnostics)); !s)
            return badInput(err, kCommand, QString::fromStdString(s.error()));
    }
    if (Status s = outputs.commit(); !s)
        return badInput(err, kCommand, QString::fromStdString(s.error()));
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
        << (m.targetsFromPlan && !m.unmatchedTargets.empty()
                ? QStringLiteral("; %1 planned targets without an anchor").arg(m.unmatchedTargets.size())
                : QString())
        << (m.uncertainCount > 0 ? QStringLiteral("; %1").arg(QString::fromStdString(vision::uncertaintyNote(m)))
                                 : QString())
        << Qt::endl;
    for (const auto &w : m.warnings)
        err << "coilpilot measure: warning: " << QString::fromStdString(w) << Qt::endl;
    return 0;
}

} // namespace coil::app
