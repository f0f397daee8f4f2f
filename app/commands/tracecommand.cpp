// SPDX-License-Identifier: BSD-3-Clause
#include "tracecommand.h"

#include "app/runtime/controlengine.h"
#include "app/runtime/landmarkfile.h"
#include "commandline.h"
#include "app/reports/report.h"
#include "app/runtime/sessionjson.h"
#include "app/runtime/sessionrecorder.h"
#include "simrun.h"
#include "app/reports/tracefigures.h"

#include "core/path/closedspline.h"
#include "core/path/tissue.h"
#include "core/model/workspace.h"
#include "devices/benchprofile.h"
#include "devices/deviceregistry.h"
#include "devices/sim/simbench.h"

#include <QCommandLineParser>
#include <QElapsedTimer>
#include <QJsonArray>
#include <QJsonObject>
#include <QTextStream>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

namespace coil::app {

namespace {

constexpr const char *kCommand = "trace";

QString point(const Eigen::Vector3d &p)
{
    return QStringLiteral("(%1, %2, %3)").arg(p.x(), 0, 'f', 1).arg(p.y(), 0, 'f', 1).arg(p.z(), 0, 'f', 1);
}

} // namespace

CommandSpec traceSpec()
{
    return {QStringLiteral("trace"), QStringLiteral("LANDMARKS"),
            QStringLiteral("Traces the landmarks' path with the closed loop on the simulated bench, in virtual time, and reports the true tip error at each goal. Exit 0 when every goal was reached, 1 when goals were skipped."),
            QList<QCommandLineOption>{QCommandLineOption(QStringLiteral("points"), QStringLiteral("Path points."), QStringLiteral("N"), QStringLiteral("500")),
                 QCommandLineOption(QStringLiteral("allow-contact"), QStringLiteral("Trace even where the path comes closer to the plate " "than limits.minTissueClearanceMm.")),
                 QCommandLineOption(QStringLiteral("standoff-mm"), QStringLiteral("Move the path along the plate's normal until it stands " "S mm clear of the plate's swept volume."), QStringLiteral("S"))} + SimRunOptions().all()};
}

int runTraceCommand(const QStringList &arguments, QTextStream &out, QTextStream &err)
{
    QCommandLineParser parser;
    const CommandSpec spec = traceSpec();
    const QCommandLineOption &pointsOption = spec.option(QStringLiteral("points"));
    const QCommandLineOption &allowContactOption = spec.option(QStringLiteral("allow-contact"));
    const QCommandLineOption &standOffOption = spec.option(QStringLiteral("standoff-mm"));
    const SimRunOptions run; // the same options, for reading them
    parser.addOptions(spec.options);
    if (!parser.parse(QStringList{QStringLiteral("trace")} + arguments))
        return badInput(err, kCommand, parseErrorText(parser, arguments));
    if (parser.positionalArguments().size() != 1)
        return badInput(err, kCommand, QStringLiteral("expected one LANDMARKS file"));
    bool ok = false;
    const int points = parser.value(pointsOption).toInt(&ok);
    if (!ok || points < 3 || points > 100000)
        return badInput(err, kCommand, QStringLiteral("--points %1 is not a whole number from 3 to 100000")
                                 .arg(quotedOption(parser.value(pointsOption))));
    double standOffMm = 0.0;
    if (parser.isSet(standOffOption)) {
        standOffMm = parser.value(standOffOption).toDouble(&ok);
        if (!ok || !std::isfinite(standOffMm) || standOffMm < 0.0 || standOffMm > 50.0)
            return badInput(err, kCommand, QStringLiteral("--standoff-mm %1 is not a distance from 0 to 50 mm")
                                     .arg(quotedOption(parser.value(standOffOption))));
    }
    const ContactPolicy policy = parser.isSet(allowContactOption) ? ContactPolicy::AllowContact
                                                                  : ContactPolicy::KeepClear;
    auto input = readSimRun(parser, run, "trace");
    if (!input)
        return badInput(err, kCommand, QString::fromStdString(input.error()));
    const devices::BenchProfile &profile = input.value().profile;
    const std::uint64_t seed = input.value().seed;

    const QString file = parser.positionalArguments().front();
    auto fitted = fitLandmarkFile(file, points, KnotSpacing::Uniform, profile.ctToBase);
    if (!fitted)
        return badInput(err, kCommand, QString::fromStdString(fitted.error()));
    for (const auto &warning : fitted.value().imported.warnings)
        err << "coilpilot trace: warning: " << QString::fromStdString(warning) << Qt::endl;
    const auto &path = fitted.value().pathMm;
    const auto &landmarks = fitted.value().landmarksMm;

    // A path of few points is a polygon whose chords cut across the annulus: its goals are
    // all reached while the tip never follows the curve between them. Refuse a resampling
    // whose chords stray from the curve by more than the goal tolerance, and say how many
    // points would do.
    const double toleranceMm = profile.planner.goalToleranceMm;
    const auto spline = ClosedSpline::fit(landmarks);
    auto deviation = spline ? spline.value().chordDeviationMm(points) : Result<double>(Error{spline.error()});
    if (!deviation)
        return badInput(err, kCommand, file + QStringLiteral(": ") + QString::fromStdString(deviation.error()));
    const int enoughApart = int(std::ceil(fitted.value().curveLengthMm / kMaxGoalSpacingMm));
    if (const double cutMm = deviation.value(); cutMm > toleranceMm) {
        int enough = points;
        for (int round = 0; round < 20 && deviation && deviation.value() > toleranceMm; ++round) {
            // The chord's sagitta falls with the square of the spacing.
            enough = std::min(100000, int(std::ceil(enough * std::sqrt(deviation.value() / toleranceMm) * 1.05)) + 1);
            deviation = spline.value().chordDeviationMm(enough);
        }
        return badInput(err, kCommand, QStringLiteral("--points %1: the path's chords cut the annulus by up to %2 mm, more "
                                            "than the goal tolerance (%3 mm): the tip would trace a polygon, not "
                                            "the curve; use --points %4 or more")
                                 .arg(points)
                                 .arg(cutMm, 0, 'f', 2)
                                 .arg(toleranceMm, 0, 'f', 2)
                                 .arg(std::max(enough, enoughApart)));
    }

    if (const double spacingMm = fitted.value().curveLengthMm / points; spacingMm > kMaxGoalSpacingMm)
        return badInput(err, kCommand, QStringLiteral("--points %1: the path's points are %2 mm apart, more than the %3 mm "
                                                      "at which the tip settles on each goal; use --points %4 or more")
                                           .arg(points)
                                           .arg(spacingMm, 0, 'f', 3)
                                           .arg(kMaxGoalSpacingMm)
                                           .arg(enoughApart));

    // Refuse, naming them, landmarks and path points the robot cannot reach: a run that
    // wanders at the workspace's edge proves nothing.
    const auto model = devices::nominalModel(profile);
    if (!model)
        return badInput(err, kCommand, input.value().profileSource + QStringLiteral(": ") + QString::fromStdString(model.error()));
    const Kinematics &kinematics = model.value().kinematics;
    const BalloonModel &balloon = model.value().balloon;
    const auto badLandmarks = unreachablePoints(kinematics, balloon, landmarks);
    if (!badLandmarks.empty()) {
        QStringList names;
        for (std::size_t i : badLandmarks)
            names << QStringLiteral("%1 %2").arg(i + 1).arg(point(landmarks[i]));
        return badInput(err, kCommand, QStringLiteral("%1: landmark%2 outside the robot's workspace: %3")
                                 .arg(file, badLandmarks.size() > 1 ? QStringLiteral("s") : QString(),
                                      names.join(QStringLiteral(", "))));
    }
    const auto badPath = unreachablePoints(kinematics, balloon, path);
    if (!badPath.empty())
        return badInput(err, kCommand, QStringLiteral("%1: %2 of %3 path points between the landmarks are outside "
                                            "the robot's workspace, the first %4")
                                 .arg(file)
                                 .arg(badPath.size())
                                 .arg(path.size())
                                 .arg(point(path[badPath.front()])));

    // The report is checked before the run (and the session made): a report that cannot be
    // written is refused with nothing recorded.
    files::OutputBatch outputs;
    std::optional<files::OutputBatch::Id> reportOutput;
    if (parser.isSet(run.report)) {
        auto added = addOutput(outputs, parser.value(run.report));
        if (!added)
            return badInput(err, kCommand, QString::fromStdString(added.error()));
        reportOutput = added.value();
    }
    if (Status s = addInputs(outputs, {file, input.value().profileSource}); !s)
        return badInput(err, kCommand, QString::fromStdString(s.error()));

    auto bench = makeSimRunBench(input.value(), parser, run, "trace");
    if (!bench)
        return badInput(err, kCommand, QString::fromStdString(bench.error()));
    devices::SimBench *sim = bench.value().bench.sim.get();
    SessionRecorder *recorder = bench.value().recorder.get();

    std::vector<std::string> problems;
    TraceFigures figures;
    auto engine = ControlEngine::create(
        std::move(bench.value().bench), profile,
        [&](const LoopMessage &m) {
            if (m.severity != Severity::Info)
                problems.push_back(m.text);
            // Say how the path stands to the tissue; contact during the run is summed up below.
            if (m.cause == "clearance-unchecked" || m.cause == "contact-allowed" || m.cause == "stand-off")
                err << "coilpilot trace: " << QString::fromStdString(m.text) << Qt::endl;
        },
        [&](const LoopSample &s) {
            figures.add(s, devices::GroundTruth{sim->trueToolTipBaseMm(), sim->contactForceN()});
        });
    if (!engine)
        return badInput(err, kCommand, QString::fromStdString(engine.error()));
    ControlEngine &loop = *engine.value();
    loop.setRecorder(recorder);
    loop.note({{}, "run", Severity::Info, "start", "trace " + file.toStdString(), {}});

    QElapsedTimer wall;
    wall.start();
    using namespace std::chrono;
    constexpr nanoseconds kTick = milliseconds(1);
    nanoseconds now{};
    if (Status s = loop.connect(now); !s)
        return badInput(err, kCommand, QString::fromStdString(s.error()));
    if (Status s = loop.setPath(path, landmarks); !s)
        return badInput(err, kCommand, QString::fromStdString(s.error()));
    if (Status s = loop.setStandOffMm(standOffMm); !s)
        return badInput(err, kCommand, QString::fromStdString(s.error()));
    // Let the tracker deliver its first frames before the loop closes on them, and watch the
    // plate long enough to know the volume it sweeps: the plate's first frame may come after
    // the tip's, so the wait is for the swept volume itself, whenever the profile tracks one.
    const auto watchLimit = duration_cast<nanoseconds>(duration<double>(ControlEngine::kTissueWaitS));
    while ((!loop.sample().tipValid || (loop.tracksPlate() && !loop.tissue().valid)) && now < watchLimit) {
        now += kTick;
        loop.tick(now);
    }
    // A path the plate's motion comes too close to is bad input, like an unreachable one.
    auto traced = loop.pathAtStandOff();
    if (!traced) {
        discardRecording(bench.value(), loop);
        return badInput(err, kCommand, file + QStringLiteral(": ") + QString::fromStdString(traced.error()));
    }
    if (loop.tracksPlate() && !loop.tissue().valid && policy == ContactPolicy::KeepClear) {
        discardRecording(bench.value(), loop);
        err << "coilpilot trace: " << file << ": no clearance check is possible: the plate's reference sensor \""
            << QString::fromStdString(profile.referenceTool) << "\" gave no swept volume within "
            << ControlEngine::kTissueWaitS << " s; refused (--allow-contact to trace anyway)" << Qt::endl;
        return 1;
    }
    if (loop.tissue().valid && policy == ContactPolicy::KeepClear) {
        const PathClearance clearance = checkPathClearance(loop.tissue(), traced.value(), landmarks,
                                                           profile.limits.minTissueClearanceMm);
        if (!clearance.clear()) {
            discardRecording(bench.value(), loop);
            return badInput(err, kCommand, file + QStringLiteral(": ")
                                     + QString::fromStdString(describe(clearance, traced.value().size()))
                                     + QStringLiteral("; move it, trace it at a stand-off (--standoff-mm) or "
                                                      "allow contact (--allow-contact)"));
        }
    }
    if (Status s = loop.startTrace(policy); !s) {
        err << "coilpilot trace: " << QString::fromStdString(s.error()) << Qt::endl;
        return 1;
    }
    // The longest a trace may take: every goal timing out, plus the approach.
    const nanoseconds limit = duration_cast<nanoseconds>(
        duration<double>(profile.limits.goalTimeoutS * double(path.size() + 1) + 30.0));
    while (!loop.traceFinished() && now < limit
           && (loop.mode() == LoopMode::Auto || loop.awaitingTracker())) {
        now += kTick;
        loop.tick(now);
    }
    const double wallS = double(wall.nsecsElapsed()) * 1e-9;
    const double virtualS = devices::seconds(now);
    const LoopMode endMode = loop.mode();
    loop.note({{}, "run", Severity::Info, "end", "trace ended", {}});
    now = ventAndShutDown(loop, now);
    if (recorder) {
        if (Status s = recorder->flush(); !s) {
            err << "coilpilot trace: " << QString::fromStdString(s.error()) << Qt::endl;
            return 1;
        }
    }

    const std::vector<Eigen::Vector3d> &tracedPath = traced.value();
    QJsonObject report{{QStringLiteral("landmarks"), file},
                       {QStringLiteral("profile"), input.value().profileSource},
                       {QStringLiteral("seed"), QString::number(seed)},
                       {QStringLiteral("standOffMm"), standOffMm},
                       {QStringLiteral("pathShiftMm"), (tracedPath.front() - path.front()).norm()},
                       {QStringLiteral("contactAllowed"), policy == ContactPolicy::AllowContact},
                       {QStringLiteral("virtualDurationS"), virtualS},
                       {QStringLiteral("wallDurationS"), wallS}};
    const QJsonObject traceFigures = figures.json(tracedPath);
    for (auto i = traceFigures.begin(); i != traceFigures.end(); ++i)
        report.insert(i.key(), i.value());
    report.insert(QStringLiteral("finished"), loop.traceFinished());
    if (profile.planner.adaptation.enabled && loop.adaptedModel() && loop.adaptedModel()->primed)
        report.insert(QStringLiteral("adaptedModel"), adaptedModelJson(*loop.adaptedModel(), profile.balloon));
    auto number = [&](const char *key) { return traceFigures.value(QLatin1String(key)).toDouble(); };
    if (reportOutput) {
        Status s = appendReport(outputs, *reportOutput, report);
        if (s)
            s = outputs.commit();
        if (!s) {
            discardRecording(bench.value(), loop); // all outputs or none
            return badInput(err, kCommand, QString::fromStdString(s.error()));
        }
    }

    // A figure the report gives as null (no goal was reached) is no figure here either.
    auto figure = [&](const char *key) {
        const QJsonValue v = traceFigures.value(QLatin1String(key));
        return v.isDouble() ? QString::number(v.toDouble(), 'f', 3) : QStringLiteral("—");
    };
    out << QStringLiteral("trace: %1 goals, %2 reached, %3 skipped; true tip error median %4 mm, "
                          "p95 %5, max %6, min %7; %8 s virtual in %9 s")
               .arg(path.size())
               .arg(loop.goalsReached())
               .arg(loop.goalsSkipped())
               .arg(figure("medianErrorMm"), figure("p95ErrorMm"), figure("maxErrorMm"), figure("minErrorMm"))
               .arg(virtualS, 0, 'f', 1)
               .arg(wallS, 0, 'f', 2)
        << Qt::endl;
    if (figures.contactGoals() > 0)
        out << QStringLiteral("trace: the tip touched the plate on %1 of %2 goals, %3 s in contact, up to %4 N sensed; "
                              "in free space median %5 mm, max %6")
                   .arg(figures.contactGoals())
                   .arg(path.size())
                   .arg(figures.timeInContactS(), 0, 'f', 2)
                   .arg(figures.maxSensedForceN(), 0, 'f', 2)
                   .arg(number("freeSpaceMedianErrorMm"), 0, 'f', 3)
                   .arg(number("freeSpaceMaxErrorMm"), 0, 'f', 3)
            << Qt::endl;
    if (!loop.traceFinished()) {
        const std::string why = endMode == LoopMode::Auto
                                    ? "the time limit was reached"
                                    : std::string("the loop stopped in ") + toString(endMode)
                                          + (problems.empty() ? std::string() : ": " + problems.back());
        err << "coilpilot trace: the run did not finish: " << QString::fromStdString(why) << Qt::endl;
        return 1;
    }
    if (loop.goalsSkipped() > 0) {
        err << "coilpilot trace: " << loop.goalsSkipped() << " goals were skipped (not reached in "
            << profile.limits.goalTimeoutS << " s)" << Qt::endl;
        return 1;
    }
    return 0;
}

} // namespace coil::app
