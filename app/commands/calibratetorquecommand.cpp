// SPDX-License-Identifier: BSD-3-Clause
#include "calibratetorquecommand.h"

#include "commandline.h"
#include "app/calibration/torquecalibrate.h"

#include "devices/benchprofile.h"

#include <QCommandLineParser>
#include <QTextStream>

#include <cmath>

namespace coil::app {

namespace {

constexpr const char *kCommand = "calibrate torque";

QString figures(double rms, double max)
{
    return QStringLiteral("RMS %1 N·mm, max %2 N·mm").arg(rms, 0, 'f', 4).arg(max, 0, 'f', 4);
}

} // namespace

CommandSpec calibrateTorqueSpec()
{
    return {QStringLiteral("calibrate torque"), QStringLiteral("PAIRS.csv | COUNTS_LOG.csv REFERENCE_LOG.csv"),
            QStringLiteral("Fits the handle's torque calibration from pairs of raw counts and reference torques (or two logs); writes the new profile."),
            QList<QCommandLineOption>{option::profile(),
                 QCommandLineOption(QStringLiteral("degree"), QStringLiteral("Polynomial degree, 1 to 3."), QStringLiteral("D"), QString::number(TorqueCalibration::defaultDegree)),
                 option::report(),
                 QCommandLineOption(QStringLiteral("out"), QStringLiteral("The new profile (required; never the input profile)."), QStringLiteral("NEW.json"))}};
}

int runCalibrateTorqueCommand(const QStringList &arguments, QTextStream &out, QTextStream &err)
{
    QCommandLineParser parser;
    const CommandSpec spec = calibrateTorqueSpec();
    parser.setSingleDashWordOptionMode(QCommandLineParser::ParseAsLongOptions);
    const QCommandLineOption &profileOption = spec.option(QStringLiteral("profile"));
    const QCommandLineOption &degreeOption = spec.option(QStringLiteral("degree"));
    const QCommandLineOption &reportOption = spec.option(QStringLiteral("report"));
    const QCommandLineOption &outOption = spec.option(QStringLiteral("out"));
    parser.addOptions(spec.options);
    if (!parser.parse(QStringList{QStringLiteral("torque")} + arguments))
        return badInput(err, kCommand, parseErrorText(parser, arguments));
    const QStringList positional = parser.positionalArguments();
    if (positional.size() != 1 && positional.size() != 2)
        return badInput(err, kCommand, QStringLiteral("expected PAIRS.csv, or COUNTS_LOG.csv REFERENCE_LOG.csv; got %1 arguments")
                                 .arg(positional.size()));
    bool ok = false;
    const int degree = parser.value(degreeOption).toInt(&ok);
    if (!ok || degree < 1 || degree > 3)
        return badInput(err, kCommand, QStringLiteral("--degree %1 is not 1, 2 or 3").arg(quotedOption(parser.value(degreeOption))));
    if (!parser.isSet(outOption))
        return badInput(err, kCommand, QStringLiteral("--out NEW.json is required: the calibrated profile is written to a new "
                                            "file, the input profile is never overwritten"));

    // The outputs are checked before anything is read; nothing is written unless all is well.
    const QString profilePath = parser.value(profileOption);
    auto outputs = TorqueCalibrationOutputs::prepare(parser.value(outOption), profilePath, parser.value(reportOption),
                                                     positional);
    if (!outputs)
        return badInput(err, kCommand, QString::fromStdString(outputs.error()));
    auto profile = devices::loadBenchProfile(profilePath);
    if (!profile)
        return badInput(err, kCommand, QString::fromStdString(profile.error()));

    std::vector<CalibrationPair> pairs;
    QString from;
    std::string source;
    if (positional.size() == 1) {
        auto read = readTorquePairsFile(positional[0]);
        if (!read)
            return badInput(err, kCommand, QString::fromStdString(read.error()));
        pairs = std::move(read).value();
        source = positional[0].toStdString();
        from = QStringLiteral("%1 pairs").arg(pairs.size());
    } else {
        auto aligned = readTorqueLogs(positional[0], positional[1]);
        if (!aligned)
            return badInput(err, kCommand, QString::fromStdString(aligned.error()));
        const AlignedTorquePairs &a = aligned.value();
        source = positional[0].toStdString() + " and " + positional[1].toStdString();
        from = QStringLiteral("%1 pairs aligned by time (of %2 counts samples, %3 outside the reference's span, "
                              "%4 spikes left out; %5 to %6 s)")
                   .arg(a.pairs.size())
                   .arg(a.countsSamples)
                   .arg(a.outsideReferenceSpan)
                   .arg(a.spikesLeftOut)
                   .arg(a.fromS, 0, 'f', 3)
                   .arg(a.toS, 0, 'f', 3);
        pairs = std::move(aligned).value().pairs;
    }

    auto calibrated = calibrateTorque(profile.value(), std::move(pairs), degree, source);
    if (!calibrated)
        return badInput(err, kCommand, QString::fromStdString(calibrated.error()));
    const TorqueCalibrationOutcome &o = calibrated.value();
    if (Status s = outputs.value()->commit(o); !s)
        return badInput(err, kCommand, QString::fromStdString(s.error()));

    const TorqueCalibration &c = o.calibration;
    QString before = QStringLiteral("before: none in the profile (the handle's own estimate)");
    if (o.before)
        before = QStringLiteral("before (the profile's degree-%1 fit): ").arg(o.beforeDegree)
                 + figures(o.before->rmsErrorNmm, o.before->maxErrorNmm);
    out << QStringLiteral("calibrate torque: %1; degree %2, monotonic, %3 over the pairs, mean %4 %; counts %5 to %6 "
                          "-> %7 to %8 N·mm (covers the tissue preload %9 N·mm); %10; wrote %11")
               .arg(from)
               .arg(c.degree())
               .arg(figures(o.figures.rmsErrorNmm, o.figures.maxErrorNmm))
               .arg(std::isfinite(o.figures.meanAbsPercentError)
                        ? QString::number(o.figures.meanAbsPercentError, 'f', 2)
                        : QStringLiteral("(no pair at 0.2 N·mm or more)"))
               .arg(c.minCounts(), 0, 'f', 1)
               .arg(c.maxCounts(), 0, 'f', 1)
               .arg(o.rangeFromNmm, 0, 'f', 3)
               .arg(o.rangeToNmm, 0, 'f', 3)
               .arg(o.preloadNmm)
               .arg(before, parser.value(outOption))
        << (o.profilePairs.size() < o.pairs.size()
                ? QStringLiteral(" (%1 group means of the pairs in the profile)").arg(o.profilePairs.size())
                : QString())
        << Qt::endl;
    for (const auto &w : o.warnings)
        err << "coilpilot calibrate torque: warning: " << QString::fromStdString(w) << Qt::endl;
    return 0;
}

} // namespace coil::app
