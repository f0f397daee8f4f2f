// SPDX-License-Identifier: BSD-3-Clause
#include "probecommand.h"

#include "commandline.h"
#include "app/runtime/probe.h"
#include "app/reports/report.h"

#include "devices/benchprofile.h"
#include "devices/deviceregistry.h"

#include <QCommandLineParser>
#include <QJsonArray>
#include <QJsonObject>
#include <QTextStream>

#include <optional>


namespace coil::app {

namespace {

using namespace devices;

constexpr const char *kCommand = "probe";

} // namespace

CommandSpec probeSpec()
{
    return {QStringLiteral("probe"), QStringLiteral("PROFILE"),
            QStringLiteral("Connects every device of a bench profile, streams them, and says what each delivered and whether this computer keeps the loop's time. Exit 1 when a device did not stream."),
            QList<QCommandLineOption>{QCommandLineOption(QStringLiteral("seconds"), QStringLiteral("How long to stream."), QStringLiteral("S"), QStringLiteral("3")),
                 option::report()}};
}

int runProbeCommand(const QStringList &arguments, QTextStream &out, QTextStream &err)
{
    QCommandLineParser parser;
    const CommandSpec spec = probeSpec();
    const QCommandLineOption &secondsOption = spec.option(QStringLiteral("seconds"));
    const QCommandLineOption &reportOption = spec.option(QStringLiteral("report"));
    parser.addOptions(spec.options);
    if (!parser.parse(QStringList{QStringLiteral("probe")} + arguments))
        return badInput(err, kCommand, parseErrorText(parser, arguments));
    if (parser.positionalArguments().size() != 1)
        return badInput(err, kCommand, QStringLiteral("expected one bench PROFILE"));
    bool ok = false;
    const double seconds = parser.value(secondsOption).toDouble(&ok);
    if (!ok || !(seconds >= 0.5 && seconds <= 60.0)) // NaN too
        return badInput(err, kCommand, QStringLiteral("--seconds %1 is not a number from 0.5 to 60").arg(quotedOption(parser.value(secondsOption))));
    // The report is checked before the bench is opened: seconds of probing are not spent
    // for a report that cannot be written.
    files::OutputBatch outputs;
    std::optional<files::OutputBatch::Id> reportOutput;
    if (parser.isSet(reportOption)) {
        auto added = addOutput(outputs, parser.value(reportOption));
        if (!added)
            return badInput(err, kCommand, QString::fromStdString(added.error()));
        reportOutput = added.value();
    }
    const QString profilePath = parser.positionalArguments().front();
    if (Status s = addInputs(outputs, {profilePath}); !s)
        return badInput(err, kCommand, QString::fromStdString(s.error()));
    auto profile = loadBenchProfile(profilePath);
    if (!profile)
        return badInput(err, kCommand, QString::fromStdString(profile.error()));
    auto created = DeviceRegistry::instance().create(profile.value(), 1);
    if (!created)
        return badInput(err, kCommand, QString::fromStdString(created.error()));
    Bench bench = std::move(created).value();

    ProbeLoop loop;
    const std::vector<DeviceProbe> probes = probeBench(bench, seconds, profile.value().limits.heartbeatPeriodMs, &loop);
    int streaming = 0;
    QJsonArray report;
    for (const DeviceProbe &p : probes) {
        streaming += p.streamed() ? 1 : 0;
        out << QStringLiteral("probe: ") << describe(p) << Qt::endl;
        report.append(QJsonObject{
            {QStringLiteral("role"), QString::fromStdString(p.role)},
            {QStringLiteral("name"), QString::fromStdString(p.name)},
            {QStringLiteral("state"), QString::fromLatin1(toString(p.state))},
            {QStringLiteral("connectError"), QString::fromStdString(p.connectError)},
            {QStringLiteral("faultReason"), QString::fromStdString(p.faultReason)},
            {QStringLiteral("ratePerS"), p.ratePerS},
            {QStringLiteral("unit"), QString::fromStdString(p.unit)},
            {QStringLiteral("corrupt"), double(p.health.corrupt)},
            {QStringLiteral("lost"), double(p.health.lost)},
            {QStringLiteral("refused"), double(p.health.refused)},
            {QStringLiteral("disconnects"), double(p.health.disconnects)},
            {QStringLiteral("unseen"), double(p.health.unseen)},
            {QStringLiteral("stopped"), QString::fromStdString(p.stopped)},
            {QStringLiteral("silence"), QString::fromStdString(p.silence)},
            {QStringLiteral("lastProblem"), QString::fromStdString(p.health.lastProblem)},
        });
    }
    out << QStringLiteral("probe: %1 of %2 devices streaming over %3 s").arg(streaming).arg(probes.size()).arg(seconds, 0, 'f', 1)
        << Qt::endl;
    out << QStringLiteral("probe: ") << describe(loop) << Qt::endl;
    const DeadlineFigures &d = loop.deadlines;
    const QJsonObject loopJson{{QStringLiteral("rateHz"), d.rateHz},
                               {QStringLiteral("lateP50Us"), d.lateP50Us},
                               {QStringLiteral("lateP99Us"), d.lateP99Us},
                               {QStringLiteral("lateMaxUs"), d.lateMaxUs},
                               {QStringLiteral("missed"), double(d.missed)},
                               {QStringLiteral("worstGapMs"), loop.worstGapMs},
                               {QStringLiteral("realtime"), QString::fromStdString(loop.realtime.describe())},
                               {QStringLiteral("tooLate"), QString::fromStdString(loop.tooLate)}};
    if (reportOutput) {
        const QJsonObject json{{QStringLiteral("profile"), profilePath},
                               {QStringLiteral("seconds"), seconds},
                               {QStringLiteral("devices"), report},
                               {QStringLiteral("loop"), loopJson}};
        Status s = appendReport(outputs, *reportOutput, json);
        if (s)
            s = outputs.commit();
        if (!s)
            return badInput(err, kCommand, QString::fromStdString(s.error()));
    }
    // A computer that cannot keep the loop's time is not a bench to run on, whatever streams.
    return streaming == int(probes.size()) && loop.tooLate.empty() ? 0 : 1;
}

} // namespace coil::app
