// SPDX-License-Identifier: BSD-3-Clause
#include "fitcommand.h"

#include "app/runtime/landmarkfile.h"
#include "commandline.h"
#include "app/reports/report.h"

#include "core/path/closedspline.h"
#include "core/path/landmarkcsv.h"

#include <QCommandLineParser>
#include <QTextStream>

#include <optional>

namespace coil::app {

namespace {

constexpr int kMaxPathPoints = 1'000'000;

constexpr const char *kCommand = "fit";

} // namespace

CommandSpec fitSpec()
{
    return {QStringLiteral("fit"), QStringLiteral("LANDMARKS"),
            QStringLiteral("Fits the closed spline through the landmarks (.mrk.json, .fcsv, .vtp, .vtk, .csv) and resamples it; prints the path or writes it."),
            QList<QCommandLineOption>{QCommandLineOption(QStringLiteral("points"), QStringLiteral("Points in the resampled path (default 500)."), QStringLiteral("N"), QStringLiteral("500")),
                 QCommandLineOption(QStringLiteral("knots"), QStringLiteral("Knot spacing: uniform, chord or centripetal."), QStringLiteral("SPACING"), QStringLiteral("uniform")),
                 QCommandLineOption(QStringLiteral("out"), QStringLiteral("Write the path as x,y,z rows (mm)."), QStringLiteral("PATH.csv"))}};
}

int runFitCommand(const QStringList &arguments, QTextStream &out, QTextStream &err)
{
    QCommandLineParser parser;
    const CommandSpec spec = fitSpec();
    parser.setSingleDashWordOptionMode(QCommandLineParser::ParseAsLongOptions);
    const QCommandLineOption &points = spec.option(QStringLiteral("points"));
    const QCommandLineOption &knots = spec.option(QStringLiteral("knots"));
    const QCommandLineOption &outPath = spec.option(QStringLiteral("out"));
    parser.addOptions(spec.options);
    if (!parser.parse(QStringList{QStringLiteral("fit")} + arguments))
        return badInput(err, kCommand, parseErrorText(parser, arguments));
    const QStringList positional = parser.positionalArguments();
    if (positional.size() != 1)
        return badInput(err, kCommand, QStringLiteral("expected one LANDMARKS file, got %1 arguments")
                                 .arg(positional.size()));

    bool numeric = false;
    const int count = parser.value(points).toInt(&numeric);
    if (!numeric || count < 3 || count > kMaxPathPoints)
        return badInput(err, kCommand, QStringLiteral("--points %1 is not a whole number from 3 to %2")
                                 .arg(quotedOption(parser.value(points)))
                                 .arg(kMaxPathPoints));
    const auto spacing = parseKnotSpacing(parser.value(knots).toStdString());
    if (!spacing)
        return badInput(err, kCommand, QStringLiteral("--knots: ") + QString::fromStdString(spacing.error()));

    // The output is checked before the work: a folder that is not there, or a directory or
    // device given as the file, is refused before anything is read.
    files::OutputBatch outputs;
    std::optional<files::OutputBatch::Id> csvOutput;
    if (parser.isSet(outPath)) {
        auto added = addOutput(outputs, parser.value(outPath));
        if (!added)
            return badInput(err, kCommand, QString::fromStdString(added.error()));
        csvOutput = added.value();
    }
    if (Status s = addInputs(outputs, {positional.front()}); !s)
        return badInput(err, kCommand, QString::fromStdString(s.error()));

    const auto fitted = fitLandmarkFile(positional.front(), count, spacing.value());
    if (!fitted)
        return badInput(err, kCommand, QString::fromStdString(fitted.error()));
    const std::vector<Eigen::Vector3d> &path = fitted.value().pathMm;
    const anatomy::LandmarkSet &imported = fitted.value().imported;
    for (const auto &warning : imported.warnings)
        err << "coilpilot fit: warning: " << QString::fromStdString(warning) << Qt::endl;

    if (csvOutput) {
        // Written beside the target, synced and renamed: a full disk leaves no half a path.
        Status s = outputs.append(*csvOutput, writePointsCsv(path));
        if (s)
            s = outputs.commit();
        if (!s)
            return badInput(err, kCommand, QString::fromStdString(s.error()));
    }

    const PathSpacing s = closedPathSpacing(path);
    // The path is in the landmarks' own frame, converted to LPS if the file was RAS.
    const QString system = QString::fromLatin1(anatomy::toString(imported.source.system));
    const QString convention =
        imported.source.stated ? system
        : imported.source.system == anatomy::CoordinateSystem::RAS
            ? QStringLiteral("no convention stated, RAS assumed (as 3D Slicer before 4.11 wrote), converted to LPS")
            : QStringLiteral("no convention stated, %1 assumed").arg(system);
    // The curve's length, and the polygon's through the path points (shorter by the chords'
    // cut across the bends: 0.06 mm at 50 points on the sample annulus).
    out << QStringLiteral("fit: %1 landmarks -> %2 points, curve length %3 mm, polygon %4 mm, spacing %5 to %6 mm "
                          "(%7 knots; %8, %9)")
               .arg(fitted.value().landmarksMm.size())
               .arg(path.size())
               .arg(fitted.value().curveLengthMm, 0, 'f', 3)
               .arg(s.perimeterMm, 0, 'f', 3)
               .arg(s.minSpacingMm, 0, 'f', 4)
               .arg(s.maxSpacingMm, 0, 'f', 4)
               .arg(parser.value(knots))
               .arg(QString::fromStdString(imported.formatName), convention)
        << Qt::endl;
    return 0;
}

} // namespace coil::app
