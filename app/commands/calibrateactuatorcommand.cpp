// SPDX-License-Identifier: BSD-3-Clause
#include "calibrateactuatorcommand.h"

#include "commandline.h"
#include "simcalibration.h"

#include "app/calibration/benchcalibration.h"
#include "app/reports/report.h"
#include "app/runtime/sessionjson.h"

#include "core/model/benchfit.h"
#include "core/format.h"

#include <QCommandLineParser>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QStringList>
#include <QTextStream>

#include <cmath>

namespace coil::app {

namespace {

constexpr const char *kCommand = "calibrate actuator";
constexpr double kBiasKPa = kCalibrationBiasKPa;

} // namespace

CommandSpec calibrateActuatorSpec()
{
    return {QStringLiteral("calibrate actuator"), QStringLiteral(""),
            QStringLiteral("Sweeps the chambers on the simulated bench of the profile and fits each chamber's open-end correction and deflated length (and the chamber offset); writes the new profile with them."),
            QList<QCommandLineOption>{QCommandLineOption(QStringLiteral("max-kpa"), QStringLiteral("Sweep to K kPa (default 60, never above the ceiling)."), QStringLiteral("K"), QStringLiteral("60")),
                 QCommandLineOption(QStringLiteral("plot"), QStringLiteral("Fig. 3c as PNG or SVG."), QStringLiteral("OUT.png|.svg")),
                 QCommandLineOption(QStringLiteral("out"), QStringLiteral("The new profile (required)."), QStringLiteral("NEW.json"))} + SimRunOptions().all()};
}

int runCalibrateActuatorCommand(const QStringList &arguments, QTextStream &out, QTextStream &err)
{
    QCommandLineParser parser;
    const CommandSpec spec = calibrateActuatorSpec();
    const QCommandLineOption &maxOption = spec.option(QStringLiteral("max-kpa"));
    const QCommandLineOption &plotOption = spec.option(QStringLiteral("plot"));
    const QCommandLineOption &outOption = spec.option(QStringLiteral("out"));
    const SimRunOptions run; // the same options, for reading them
    parser.addOptions(spec.options);
    if (!parser.parse(QStringList{QStringLiteral("calibrate")} + arguments))
        return badInput(err, kCommand, parseErrorText(parser, arguments));
    if (!parser.positionalArguments().isEmpty())
        return badInput(err, kCommand, QStringLiteral("unexpected argument %1").arg(quotedOption(parser.positionalArguments().front())));
    auto input = readSimRun(parser, run, kCommand);
    if (!input)
        return badInput(err, kCommand, QString::fromStdString(input.error()));
    const devices::BenchProfile &profile = input.value().profile;
    const double ceiling = profile.limits.maxPressureKPa;
    bool ok = false;
    const double maxKPa = parser.value(maxOption).toDouble(&ok);
    if (!ok || !std::isfinite(maxKPa))
        return badInput(err, kCommand, QStringLiteral("--max-kpa %1 is not a pressure in kPa").arg(quotedOption(parser.value(maxOption))));
    if (maxKPa > ceiling)
        return badInput(err, kCommand, QStringLiteral("--max-kpa %1 is above the ceiling, limits.maxPressureKPa %2 kPa of %3")
                                 .arg(maxKPa)
                                 .arg(ceiling)
                                 .arg(input.value().profileSource));
    if (maxKPa < kMinActuatorSweepKPa)
        return badInput(err, kCommand, QStringLiteral("--max-kpa %1 leaves too little of the curve above the stiction band: "
                                            "sweep to %2 kPa or more")
                                 .arg(maxKPa)
                                 .arg(kMinActuatorSweepKPa));
    auto outPath = newProfilePath(parser, outOption, input.value().profileSource);
    if (!outPath)
        return badInput(err, kCommand, QString::fromStdString(outPath.error()));
    QString plotFormat;
    if (parser.isSet(plotOption)) {
        plotFormat = QFileInfo(parser.value(plotOption)).suffix().toLower();
        if (plotFormat != QLatin1String("png") && plotFormat != QLatin1String("svg"))
            return badInput(err, kCommand, QStringLiteral("--plot %1: a plot is .png or .svg").arg(quotedOption(parser.value(plotOption))));
    }

    // Every output is checked before anything moves, and written together or not at all.
    files::OutputBatch outputs;
    auto profileOutput = addOutput(outputs, outPath.value());
    if (!profileOutput)
        return badInput(err, kCommand, QString::fromStdString(profileOutput.error()));
    std::optional<files::OutputBatch::Id> reportOutput, plotOutput;
    for (auto [option, id] : {std::pair{&run.report, &reportOutput}, std::pair{&plotOption, &plotOutput}}) {
        if (!parser.isSet(*option))
            continue;
        auto added = addOutput(outputs, parser.value(*option));
        if (!added)
            return badInput(err, kCommand, QString::fromStdString(added.error()));
        *id = added.value();
    }
    if (Status s = addInputs(outputs, {input.value().profileSource}); !s)
        return badInput(err, kCommand, QString::fromStdString(s.error()));

    auto sweep = runCalibrationOnSim(input.value(), parser, run, kCommand, actuatorCalibrationSetup(maxKPa), err);
    if (!sweep)
        return badInput(err, kCommand, QString::fromStdString(sweep.error()) + QStringLiteral("; no profile written"));
    const SimCalibration &done = sweep.value();
    for (const std::string &note : done.notes)
        err << "coilpilot calibrate actuator: " << QString::fromStdString(note) << Qt::endl;
    if (!done.clearanceChecked)
        err << "coilpilot calibrate actuator: warning: no plate is tracked, so the sweep's clearance from the tissue "
               "was not checked"
            << Qt::endl;

    // The fit: the actuator's constants, with the tracker's mounting as a nuisance.
    const auto calibrated = calibrateActuator(profile, done.observations);
    if (!calibrated) {
        err << "coilpilot calibrate actuator: the fit failed: " << QString::fromStdString(calibrated.error())
            << "; no profile written" << Qt::endl;
        return 1;
    }
    const ActuatorCalibration &cal = calibrated.value();
    if (!cal.undetermined.empty()) {
        err << "coilpilot calibrate actuator: " << QString::fromStdString(cal.undetermined) << "; no profile written"
            << Qt::endl;
        return 1;
    }
    const BenchFit &fit = cal.fit;
    const ActuatorFigures &before = cal.beforeFigures;
    const ActuatorFigures &after = cal.afterFigures;
    const PoseDifference &mounting = cal.mountingOffset;

    auto written = withActuatorCalibration(profile.sourceJson, cal, outPath.value().toStdString());
    if (!written) {
        err << "coilpilot calibrate actuator: " << QString::fromStdString(written.error()) << Qt::endl;
        return 1;
    }
    if (Status s = outputs.append(profileOutput.value(), std::string_view(written.value().constData(), written.value().size())); !s)
        return badInput(err, kCommand, QString::fromStdString(s.error()));

    if (plotOutput) {
        auto bytes = ui::renderActuatorPlot(actuatorPlot(profile, cal, done.observations, maxKPa), plotFormat);
        if (!bytes)
            return badInput(err, kCommand, QString::fromStdString(bytes.error()));
        if (Status s = outputs.append(*plotOutput, std::string_view(bytes.value().constData(), bytes.value().size())); !s)
            return badInput(err, kCommand, QString::fromStdString(s.error()));
    }

    if (reportOutput) {
        QJsonArray holds;
        for (std::size_t k = 0; k < done.observations.size(); ++k) {
            const BenchObservation &o = done.observations[k];
            holds.append(QJsonObject{{QStringLiteral("pressuresKPa"), vectorJson(o.pressuresKPa)},
                                     {QStringLiteral("tipTrackerMm"), vectorJson(o.tipTrackerMm)},
                                     {QStringLiteral("frames"), o.frames},
                                     {QStringLiteral("group"), o.group},
                                     {QStringLiteral("rising"), o.rising},
                                     {QStringLiteral("usedInFit"), bool(fit.used[k])},
                                     {QStringLiteral("residualMm"), fit.residualsMm[k]},
                                     {QStringLiteral("measuredDisplacementMm"), vectorJson(after.measuredDisplacementMm[k])}});
        }
        QJsonArray notes;
        for (const std::string &note : done.notes)
            notes.append(QString::fromStdString(note));
        const QJsonObject report{
            {QStringLiteral("command"), QString::fromLatin1(kCommand)},
            {QStringLiteral("profile"), input.value().profileSource},
            {QStringLiteral("seed"), QString::number(input.value().seed)},
            {QStringLiteral("out"), outPath.value()},
            {QStringLiteral("maxKPa"), maxKPa},
            {QStringLiteral("biasKPa"), kBiasKPa},
            {QStringLiteral("stictionBelowKPa"), kStictionBelowKPa},
            {QStringLiteral("benchTimeS"), done.benchTimeS},
            {QStringLiteral("wallDurationS"), done.wallS},
            {QStringLiteral("clearanceChecked"), done.clearanceChecked},
            {QStringLiteral("notes"), notes},
            {QStringLiteral("before"), figuresJson(cal.before, before)},
            {QStringLiteral("after"), figuresJson(fit.constants, after)},
            {QStringLiteral("fitRmsMm"), fit.rmsMm},
            {QStringLiteral("fitIterations"), fit.iterations},
            {QStringLiteral("mountingOffsetMm"), mounting.translationMm},
            {QStringLiteral("mountingOffsetDeg"), mounting.rotationDeg},
            {QStringLiteral("stictionBand"), stictionBandJson(cal.band)},
            {QStringLiteral("holds"), holds}};
        if (Status s = appendReport(outputs, *reportOutput, report); !s)
            return badInput(err, kCommand, QString::fromStdString(s.error()));
    }
    if (Status s = outputs.commit(); !s)
        return badInput(err, kCommand, QString::fromStdString(s.error()));

    const ActuatorConstants &c = fit.constants;
    out << QStringLiteral("calibrate actuator: %1 holds in %2 s of bench time; c %3 %4 %5, l0 %6 %7 %8 mm, d %9 mm")
               .arg(done.observations.size())
               .arg(done.benchTimeS, 0, 'f', 1)
               .arg(c.openEndCorrection[0], 0, 'f', 4)
               .arg(c.openEndCorrection[1], 0, 'f', 4)
               .arg(c.openEndCorrection[2], 0, 'f', 4)
               .arg(c.deflatedLengthMm[0], 0, 'f', 3)
               .arg(c.deflatedLengthMm[1], 0, 'f', 3)
               .arg(c.deflatedLengthMm[2], 0, 'f', 3)
               .arg(c.chamberOffsetMm, 0, 'f', 3)
        << Qt::endl;
    out << QStringLiteral("calibrate actuator: above %1 kPa max error %2 -> %3 mm (%4 -> %5 %), RMS %6 -> %7 mm; "
                          "below, max %8 -> %9 mm")
               .arg(kStictionBelowKPa)
               .arg(worstOf(before, &ChamberErrorFigures::maxAboveMm), 0, 'f', 2)
               .arg(worstOf(after, &ChamberErrorFigures::maxAboveMm), 0, 'f', 2)
               .arg(worstOf(before, &ChamberErrorFigures::maxAbovePercent), 0, 'f', 2)
               .arg(worstOf(after, &ChamberErrorFigures::maxAbovePercent), 0, 'f', 2)
               .arg(worstOf(before, &ChamberErrorFigures::rmsAboveMm), 0, 'f', 2)
               .arg(worstOf(after, &ChamberErrorFigures::rmsAboveMm), 0, 'f', 2)
               .arg(worstOf(before, &ChamberErrorFigures::maxBelowMm), 0, 'f', 2)
               .arg(worstOf(after, &ChamberErrorFigures::maxBelowMm), 0, 'f', 2)
        << Qt::endl;
    const StictionBandFit &band = cal.band;
    QStringList chambers;
    for (std::size_t i = 0; i < 3; ++i)
        chambers << (band.belowKPa[i] > 0.0
                         ? QStringLiteral("%1: below %2 kPa, exponent %3, play %4 mm (%5 above)")
                               .arg(i + 1)
                               .arg(band.belowKPa[i], 0, 'f', 1)
                               .arg(band.exponent[i], 0, 'f', 2)
                               .arg(band.bandPlayMm[i], 0, 'f', 2)
                               .arg(band.playMm[i], 0, 'f', 2)
                         : QStringLiteral("%1: none").arg(i + 1));
    if (band.holds > 0)
        out << QStringLiteral("calibrate actuator: stiction band from %1 holds, chamber %2")
                   .arg(band.holds)
                   .arg(chambers.join(QStringLiteral("; chamber ")))
            << Qt::endl;
    if (cal.mountingLooksOff)
        err << QStringLiteral("coilpilot calibrate actuator: warning: the tracker's mounting looks %1 mm and %2 deg "
                              "off the profile's trackerToBase; run coilpilot calibrate tracker")
                   .arg(mounting.translationMm, 0, 'f', 1)
                   .arg(mounting.rotationDeg, 0, 'f', 1)
            << Qt::endl;
    out << "calibrate actuator: wrote " << outPath.value() << Qt::endl;
    return 0;
}

} // namespace coil::app
