// SPDX-License-Identifier: BSD-3-Clause
#include "calibratetrackercommand.h"

#include "commandline.h"
#include "simcalibration.h"

#include "app/calibration/benchcalibration.h"
#include "app/reports/report.h"
#include "app/runtime/sessionjson.h"

#include "core/model/benchfit.h"

#include <QCommandLineParser>
#include <QJsonArray>
#include <QJsonObject>
#include <QTextStream>

#include <algorithm>
#include <cmath>

namespace coil::app {

namespace {

constexpr const char *kCommand = "calibrate tracker";

} // namespace

CommandSpec calibrateTrackerSpec()
{
    return {QStringLiteral("calibrate tracker"), QStringLiteral(""),
            QStringLiteral("Registers the tracker to the robot from poses of the simulated bench; writes the new profile."),
            QList<QCommandLineOption>{QCommandLineOption(QStringLiteral("poses"), QStringLiteral("Poses to register (default 20)."), QStringLiteral("N"), QStringLiteral("20")),
                 QCommandLineOption(QStringLiteral("out"), QStringLiteral("The new profile (required)."), QStringLiteral("NEW.json"))} + SimRunOptions().all()};
}

int runCalibrateTrackerCommand(const QStringList &arguments, QTextStream &out, QTextStream &err)
{
    QCommandLineParser parser;
    const CommandSpec spec = calibrateTrackerSpec();
    const QCommandLineOption &posesOption = spec.option(QStringLiteral("poses"));
    const QCommandLineOption &outOption = spec.option(QStringLiteral("out"));
    const SimRunOptions run; // the same options, for reading them
    parser.addOptions(spec.options);
    if (!parser.parse(QStringList{QStringLiteral("calibrate")} + arguments))
        return badInput(err, kCommand, parseErrorText(parser, arguments));
    if (!parser.positionalArguments().isEmpty())
        return badInput(err, kCommand, QStringLiteral("unexpected argument %1").arg(quotedOption(parser.positionalArguments().front())));
    bool ok = false;
    const int poses = parser.value(posesOption).toInt(&ok);
    if (!ok || poses < 6 || poses > 200)
        return badInput(err, kCommand, QStringLiteral("--poses %1 is not a whole number from 6 to 200 (a registration needs at "
                                            "least 6 poses)")
                                 .arg(quotedOption(parser.value(posesOption))));
    auto input = readSimRun(parser, run, kCommand);
    if (!input)
        return badInput(err, kCommand, QString::fromStdString(input.error()));
    const devices::BenchProfile &profile = input.value().profile;
    if (auto model = devices::nominalModel(profile); !model)
        return badInput(err, kCommand, input.value().profileSource + QStringLiteral(": ") + QString::fromStdString(model.error()));
    auto outPath = newProfilePath(parser, outOption, input.value().profileSource);
    if (!outPath)
        return badInput(err, kCommand, QString::fromStdString(outPath.error()));

    files::OutputBatch outputs;
    auto profileOutput = addOutput(outputs, outPath.value());
    if (!profileOutput)
        return badInput(err, kCommand, QString::fromStdString(profileOutput.error()));
    std::optional<files::OutputBatch::Id> reportOutput;
    if (parser.isSet(run.report)) {
        auto added = addOutput(outputs, parser.value(run.report));
        if (!added)
            return badInput(err, kCommand, QString::fromStdString(added.error()));
        reportOutput = added.value();
    }
    if (Status s = addInputs(outputs, {input.value().profileSource}); !s)
        return badInput(err, kCommand, QString::fromStdString(s.error()));

    const std::uint64_t seed = input.value().seed;
    auto moved = runCalibrationOnSim(input.value(), parser, run, kCommand, trackerCalibrationSetup(profile, poses), err);
    if (!moved)
        return badInput(err, kCommand, QString::fromStdString(moved.error()) + QStringLiteral("; no profile written"));
    const SimCalibration &done = moved.value();
    for (const std::string &note : done.notes)
        err << "coilpilot calibrate tracker: " << QString::fromStdString(note) << Qt::endl;

    const auto registration = registerTracker(profile.balloon, profile.geometry, profile.trackerToBase, done.observations);
    if (!registration)
        return badInput(err, kCommand, QString::fromStdString(registration.error()) + QStringLiteral("; no profile written"));
    const TrackerRegistration &r = registration.value();
    const PoseDifference moveBy = poseDifference(r.trackerToBase, profile.trackerToBase);

    auto written = withTrackerToBase(profile.sourceJson, r.trackerToBase, outPath.value().toStdString());
    if (!written)
        return badInput(err, kCommand, QString::fromStdString(written.error()));
    if (Status s = outputs.append(profileOutput.value(), std::string_view(written.value().constData(), written.value().size())); !s)
        return badInput(err, kCommand, QString::fromStdString(s.error()));

    std::size_t worstPose = 0;
    for (std::size_t k = 0; k < r.looTreMm.size(); ++k)
        if (std::isfinite(r.looTreMm[k]) && !(r.looTreMm[k] <= r.looTreMm[worstPose]))
            worstPose = k;
    if (reportOutput) {
        QJsonArray posesJson;
        for (std::size_t k = 0; k < done.observations.size(); ++k) {
            const BenchObservation &o = done.observations[k];
            posesJson.append(QJsonObject{{QStringLiteral("pressuresKPa"), vectorJson(o.pressuresKPa)},
                                         {QStringLiteral("tipTrackerMm"), vectorJson(o.tipTrackerMm)},
                                         {QStringLiteral("frames"), o.frames},
                                         {QStringLiteral("residualMm"), r.residualsMm[k]},
                                         {QStringLiteral("leaveOneOutTreMm"), r.looTreMm[k]}});
        }
        const Eigen::Vector3d t = r.trackerToBase.translation();
        const QJsonObject report{
            {QStringLiteral("command"), QString::fromLatin1(kCommand)},
            {QStringLiteral("profile"), input.value().profileSource},
            {QStringLiteral("seed"), QString::number(seed)},
            {QStringLiteral("out"), outPath.value()},
            {QStringLiteral("benchTimeS"), done.benchTimeS},
            {QStringLiteral("wallDurationS"), done.wallS},
            {QStringLiteral("clearanceChecked"), done.clearanceChecked},
            {QStringLiteral("usedPoses"), r.usedPoses},
            {QStringLiteral("freMm"), r.freMm},
            {QStringLiteral("treMm"), r.treMm},
            {QStringLiteral("trackerToBase"), devices::rigidTransformJson(r.trackerToBase)},
            {QStringLiteral("changeMm"), moveBy.translationMm},
            {QStringLiteral("changeDeg"), moveBy.rotationDeg},
            {QStringLiteral("translationMm"), vectorJson(t)},
            {QStringLiteral("fittedOpenEndCorrection"),
             QJsonArray{r.constants.openEndCorrection[0], r.constants.openEndCorrection[1], r.constants.openEndCorrection[2]}},
            {QStringLiteral("fittedDeflatedLengthMm"),
             QJsonArray{r.constants.deflatedLengthMm[0], r.constants.deflatedLengthMm[1], r.constants.deflatedLengthMm[2]}},
            {QStringLiteral("fittedChamberOffsetMm"), r.constants.chamberOffsetMm},
            {QStringLiteral("poses"), posesJson}};
        if (Status s = appendReport(outputs, *reportOutput, report); !s)
            return badInput(err, kCommand, QString::fromStdString(s.error()));
    }
    if (Status s = outputs.commit(); !s)
        return badInput(err, kCommand, QString::fromStdString(s.error()));

    out << QStringLiteral("calibrate tracker: %1 poses in %2 s of bench time; trackerToBase moved %3 mm and %4 deg; "
                          "FRE %5 mm, leave-one-out TRE %6 mm (worst: pose %7, %8 mm)")
               .arg(r.usedPoses)
               .arg(done.benchTimeS, 0, 'f', 1)
               .arg(moveBy.translationMm, 0, 'f', 2)
               .arg(moveBy.rotationDeg, 0, 'f', 2)
               .arg(r.freMm, 0, 'f', 3)
               .arg(r.treMm, 0, 'f', 3)
               .arg(worstPose + 1)
               .arg(r.looTreMm.empty() ? 0.0 : r.looTreMm[worstPose], 0, 'f', 3)
        << Qt::endl;
    out << "calibrate tracker: wrote " << outPath.value() << Qt::endl;
    return 0;
}

} // namespace coil::app
