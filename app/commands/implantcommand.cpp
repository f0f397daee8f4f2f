// SPDX-License-Identifier: BSD-3-Clause
#include "implantcommand.h"

#include "app/runtime/controlengine.h"
#include "app/runtime/landmarkfile.h"
#include "commandline.h"
#include "app/runtime/measurement.h"
#include "app/reports/report.h"
#include "app/runtime/scriptedoperator.h"
#include "app/runtime/sessionrecorder.h"
#include "simrun.h"

#include "core/path/closedspline.h"
#include "core/model/workspace.h"
#include "core/vision/measureoptions.h"
#include "core/vision/syntheticplatephoto.h"
#include "devices/benchprofile.h"
#include "devices/deviceregistry.h"
#include "devices/sim/simbench.h"

#include <QCommandLineParser>
#include <QElapsedTimer>
#include <QJsonArray>
#include <QJsonObject>
#include <QDir>
#include <QFileInfo>
#include <QTextStream>

#include <Eigen/SVD>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <optional>

namespace coil::app {

namespace {

constexpr double kTissueDamageN = 5.5; // the contact force the paper cites as harmful
constexpr double kMaxMeanErrorMm = 1.0;
constexpr int kTargets = 3;

constexpr const char *kCommand = "implant";

std::vector<Eigen::Vector3d> circleTargets(double radiusMm)
{
    std::vector<Eigen::Vector3d> out;
    for (int i = 0; i < kTargets; ++i) {
        const double a = 2.0 * std::numbers::pi * i / kTargets;
        out.emplace_back(radiusMm * std::cos(a), radiusMm * std::sin(a), 0.0);
    }
    return out;
}

/// Three points equally spaced along the annulus, laid on the plate: relative to the
/// annulus's centroid, in its best-fit plane.
Result<std::vector<Eigen::Vector3d>> annulusTargets(const FittedPath &path)
{
    const auto &p = path.pathMm;
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (const auto &q : p)
        centroid += q;
    centroid /= double(p.size());
    Eigen::MatrixXd centred(3, Eigen::Index(p.size()));
    for (std::size_t i = 0; i < p.size(); ++i)
        centred.col(Eigen::Index(i)) = p[i] - centroid;
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(centred, Eigen::ComputeThinU);
    const Eigen::Vector3d u = svd.matrixU().col(0), v = svd.matrixU().col(1);
    std::vector<Eigen::Vector3d> out;
    for (int i = 0; i < kTargets; ++i) {
        const Eigen::Vector3d d = p[p.size() * std::size_t(i) / kTargets] - centroid;
        out.emplace_back(d.dot(u), d.dot(v), 0.0);
    }
    return out;
}

/// Where the photo's plan goes: OUT.targets.json beside OUT.png.
QString plateTargetsPath(const QString &photo)
{
    const QFileInfo info(photo);
    return info.dir().filePath(info.completeBaseName()) + QStringLiteral(".targets.json");
}

/// The plate after each round of targets as the bench camera photographs it (core/vision's
/// conventions): the ArUco marker beside the targets, the target dots, an anchor head where
/// each anchor of the round truly went in; a slight tilt, blur, noise and uneven light. A
/// round is one anchor per target: as in the paper's trials, each round is on a fresh plate
/// (two anchors cannot share a spot). One round: OUT.png; more: OUT-round1.png, ... The
/// plan's targets, in the marker's frame, go to OUT.targets.json with one anchor per target
/// (a round's photo that shows fewer is measured with a warning). Written into `outputs`,
/// put in place with the run's other outputs.
Status addPlatePhotos(files::OutputBatch &outputs, const QString &path, const std::vector<Eigen::Vector3d> &targetsMm,
                      const std::vector<AnchorRecord> &anchors, std::uint64_t seed)
{
    const QFileInfo info(path);
    const QString stem = info.dir().filePath(info.completeBaseName());
    const cv::Point2d shift(30.0, 0.0); // the marker lies 30 mm to the side of the targets' centre
    const std::size_t perRound = std::max<std::size_t>(targetsMm.size(), 1);
    const std::size_t rounds = (anchors.size() + perRound - 1) / perRound;
    for (std::size_t round = 0; round < std::max<std::size_t>(rounds, 1); ++round) {
        vision::SyntheticPlateScene scene;
        scene.imageSize = {2400, 1800};
        scene.pxPerMm = 30.0;
        scene.viewCentreMm = {18.0, 0.0};
        scene.tiltDeg = 8.0;
        scene.tiltAzimuthDeg = 30.0;
        scene.lightingGradient = 0.2;
        scene.glare = 0.6;
        scene.seed = seed * 100 + round;
        for (const auto &t : targetsMm)
            scene.targetsMm.push_back(cv::Point2d(t.x(), t.y()) + shift);
        for (std::size_t i = round * perRound; i < std::min(anchors.size(), (round + 1) * perRound); ++i)
            scene.anchorsMm.push_back(cv::Point2d(anchors[i].anchorPlateMm.x(), anchors[i].anchorPlateMm.y()) + shift);
        auto photo = vision::renderSyntheticPlatePhoto(scene);
        if (!photo)
            return Error{path.toStdString() + ": " + photo.error()};
        const QString file = rounds <= 1 ? path
                                         : QStringLiteral("%1-round%2.%3").arg(stem).arg(round + 1).arg(info.suffix());
        auto image = encodeOverlay(file, photo.value().image);
        if (!image)
            return Error{image.error()};
        auto added = addOutput(outputs, file);
        if (!added)
            return Error{added.error()};
        const auto &bytes = image.value();
        if (Status s = outputs.append(added.value(), std::string_view(reinterpret_cast<const char *>(bytes.data()), bytes.size())); !s)
            return s;
    }
    QJsonArray plan;
    for (const auto &t : targetsMm)
        plan.append(QJsonArray{t.x() + shift.x, t.y() + shift.y});
    auto added = addOutput(outputs, plateTargetsPath(path));
    if (!added)
        return Error{added.error()};
    return appendOutput(outputs, added.value(),
                        reportBytes(QJsonObject{{QStringLiteral("schema"), QStringLiteral("coilpilot.targets/1")},
                                                {QStringLiteral("targetsMm"), plan},
                                                {QStringLiteral("anchorsPerTarget"), 1}}));
}

} // namespace

CommandSpec implantSpec()
{
    return {QStringLiteral("implant"), QStringLiteral("[LANDMARKS]"),
            QStringLiteral("Runs the anchor procedure on the simulated bench: each target approached, contacted, the anchor driven by the handle and released; reports each anchor's implant error."),
            QList<QCommandLineOption>{QCommandLineOption(QStringLiteral("circle-radius-mm"), QStringLiteral("Targets on a circle of this radius (mm)."), QStringLiteral("R"), QStringLiteral("12")),
                 QCommandLineOption(QStringLiteral("anchors"), QStringLiteral("Anchors to implant."), QStringLiteral("N"), QStringLiteral("9")),
                 QCommandLineOption(QStringLiteral("medium"), QStringLiteral("ef30 or tissue."), QStringLiteral("M"), QStringLiteral("ef30")),
                 QCommandLineOption(QStringLiteral("photo"), QStringLiteral("A top-view photo of the plate after the run (.png), " "as the bench camera would take it, for `coilpilot measure`."), QStringLiteral("OUT.png"))} + SimRunOptions().all()};
}

int runImplantCommand(const QStringList &arguments, QTextStream &out, QTextStream &err)
{
    QCommandLineParser parser;
    const CommandSpec spec = implantSpec();
    const QCommandLineOption &radiusOption = spec.option(QStringLiteral("circle-radius-mm"));
    const QCommandLineOption &anchorsOption = spec.option(QStringLiteral("anchors"));
    const QCommandLineOption &mediumOption = spec.option(QStringLiteral("medium"));
    const QCommandLineOption &photoOption = spec.option(QStringLiteral("photo"));
    const SimRunOptions run; // the same options, for reading them
    parser.addOptions(spec.options);
    if (!parser.parse(QStringList{QStringLiteral("implant")} + arguments))
        return badInput(err, kCommand, parseErrorText(parser, arguments));
    if (parser.positionalArguments().size() > 1)
        return badInput(err, kCommand, QStringLiteral("expected at most one LANDMARKS file"));
    if (parser.positionalArguments().size() == 1 && parser.isSet(radiusOption))
        return badInput(err, kCommand, QStringLiteral("give LANDMARKS or --circle-radius-mm, not both"));
    bool ok = false;
    const double radiusMm = parser.value(radiusOption).toDouble(&ok);
    if (!ok || !(radiusMm > 0.0 && radiusMm <= 30.0))
        return badInput(err, kCommand, QStringLiteral("--circle-radius-mm %1 is not a radius from 0 to 30 mm")
                                 .arg(quotedOption(parser.value(radiusOption))));
    const int anchors = parser.value(anchorsOption).toInt(&ok);
    if (!ok || anchors < 1 || anchors > 64)
        return badInput(err, kCommand, QStringLiteral("--anchors %1 is not a whole number from 1 to 64")
                                 .arg(quotedOption(parser.value(anchorsOption))));
    const auto medium = parseAnchorMedium(parser.value(mediumOption).toStdString());
    if (!medium)
        return badInput(err, kCommand, QStringLiteral("--medium: ") + QString::fromStdString(medium.error()));
    auto input = readSimRun(parser, run, "implant");
    if (!input)
        return badInput(err, kCommand, QString::fromStdString(input.error()));
    devices::BenchProfile &profile = input.value().profile;
    const std::uint64_t seed = input.value().seed;
    if (parser.positionalArguments().size() == 1) {
        auto fitted = fitLandmarkFile(parser.positionalArguments().front(), 300);
        if (!fitted)
            return badInput(err, kCommand, QString::fromStdString(fitted.error()));
        profile.plate.targetsMm = annulusTargets(fitted.value()).value();
    } else {
        profile.plate.targetsMm = circleTargets(radiusMm);
    }

    // Targets closer than two heads' width (a head and the error of placing it) put one
    // anchor on another: a run over them implants nothing anyone could measure.
    {
        const auto &targets = profile.plate.targetsMm;
        const double minApartMm = 2.0 * vision::MeasureOptions{}.anchorHeadDiameterMm;
        for (std::size_t i = 0; i < targets.size(); ++i)
            for (std::size_t j = i + 1; j < targets.size(); ++j)
                if (const double apartMm = (targets[i] - targets[j]).norm(); apartMm < minApartMm)
                    return badInput(err, kCommand, QStringLiteral("targets %1 and %2 are %3 mm apart, closer than two "
                                                                  "anchor heads (%4 mm): their anchors would overlap")
                                                       .arg(i + 1)
                                                       .arg(j + 1)
                                                       .arg(apartMm, 0, 'f', 2)
                                                       .arg(minApartMm));
    }

    // Refuse targets the robot cannot reach: the projected goal before each, and the spot
    // on the plate where contact must hold at the plate's farthest point.
    {
        const auto model = devices::nominalModel(profile);
        if (!model)
            return badInput(err, kCommand, QString::fromStdString(model.error()));
        const devices::SimPlateParams &plate = profile.sim.plate;
        Eigen::Isometry3d meanPlate = Eigen::Isometry3d::Identity();
        meanPlate.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), plate.normal).toRotationMatrix();
        meanPlate.translation() = plate.centreMm;
        QStringList unreachable;
        const auto &targets = profile.plate.targetsMm;
        for (std::size_t i = 0; i < targets.size(); ++i) {
            const std::vector<Eigen::Vector3d> goals{
                projectedTargetMm(meanPlate, targets[i], profile.plate.standOffMm),
                meanPlate * targets[i] - plate.normal * (0.5 * plate.strokeMm)};
            if (!unreachablePoints(model.value().kinematics, model.value().balloon, goals).empty())
                unreachable << QStringLiteral("%1 (%2, %3) mm").arg(i + 1).arg(targets[i].x(), 0, 'f', 1).arg(targets[i].y(), 0, 'f', 1);
        }
        if (!unreachable.isEmpty())
            return badInput(err, kCommand, QStringLiteral("target%1 beyond the robot's reach at the plate: %2")
                                     .arg(unreachable.size() > 1 ? QStringLiteral("s") : QString(),
                                          unreachable.join(QStringLiteral(", "))));
    }

    // Every output is checked before the run, and all are written together after it: a
    // photo that cannot be written leaves no report either (and no session).
    files::OutputBatch outputs;
    std::optional<files::OutputBatch::Id> reportOutput;
    if (parser.isSet(run.report)) {
        auto added = addOutput(outputs, parser.value(run.report));
        if (!added)
            return badInput(err, kCommand, QString::fromStdString(added.error()));
        reportOutput = added.value();
    }
    if (Status s = addInputs(outputs, {input.value().profileSource}); !s)
        return badInput(err, kCommand, QString::fromStdString(s.error()));
    if (parser.isSet(photoOption)) {
        // The photos' names (one per round) are known after the run; their folder now.
        const QString photo = parser.value(photoOption);
        for (Status s : {checkOverlayName(photo), checkOutput(photo), checkOutput(plateTargetsPath(photo))})
            if (!s)
                return badInput(err, kCommand, QString::fromStdString(s.error()));
    }

    auto bench = makeSimRunBench(input.value(), parser, run, "implant");
    if (!bench)
        return badInput(err, kCommand, QString::fromStdString(bench.error()));
    SessionRecorder *recorder = bench.value().recorder.get();
    std::vector<std::string> problems;
    auto engine = ControlEngine::create(std::move(bench.value().bench), profile,
                                        [&](const LoopMessage &m) {
                                            if (m.severity == Severity::Error)
                                                problems.push_back(m.text);
                                        },
                                        {});
    if (!engine)
        return badInput(err, kCommand, QString::fromStdString(engine.error()));
    ControlEngine &loop = *engine.value();
    loop.setRecorder(recorder);
    loop.note({{}, "run", Severity::Info, "start",
               "implant " + std::to_string(anchors) + " anchors, " + toString(medium.value()), {}});
    if (Status s = loop.procedure().setAnchorsPlanned(anchors); !s)
        return badInput(err, kCommand, QString::fromStdString(s.error()));
    if (Status s = loop.procedure().setMedium(medium.value()); !s)
        return badInput(err, kCommand, QString::fromStdString(s.error()));

    QElapsedTimer wall;
    wall.start();
    using namespace std::chrono;
    constexpr nanoseconds kTick = milliseconds(1);
    nanoseconds now{};
    if (Status s = loop.connect(now); !s)
        return badInput(err, kCommand, QString::fromStdString(s.error()));
    devices::SimBench *sim = loop.simulation();
    ScriptedOperator user;
    double maxForceN = 0.0;
    const nanoseconds limit = std::chrono::seconds(90) * anchors + std::chrono::seconds(30);
    while (!user.finished() && !user.failed() && now < limit) {
        now += kTick;
        loop.tick(now);
        user.act(loop, now);
        maxForceN = std::max(maxForceN, sim->contactForceN());
    }
    if (!user.finished() && !user.failed())
        problems.push_back("the run did not finish in its time");
    const double wallS = double(wall.nsecsElapsed()) * 1e-9;
    const double virtualS = devices::seconds(now);
    loop.note({{}, "run", Severity::Info, "end", "implant ended", {}});
    now = ventAndShutDown(loop, now);
    if (recorder)
        if (Status s = recorder->flush(); !s)
            problems.push_back(s.error());

    const auto &records = loop.procedure().anchors();
    std::vector<double> errors;
    QJsonArray perAnchor;
    for (const AnchorRecord &r : records) {
        errors.push_back(r.trueErrorMm);
        perAnchor.append(QJsonObject{{QStringLiteral("anchor"), r.anchor + 1},
                                     {QStringLiteral("target"), r.target + 1},
                                     {QStringLiteral("implanted"), true},
                                     {QStringLiteral("errorMm"), r.trueErrorMm},
                                     {QStringLiteral("trackedErrorMm"), r.trackedErrorMm},
                                     {QStringLiteral("contactForceMeanN"), r.contactForceMeanN},
                                     {QStringLiteral("contactForceMaxN"), r.contactForceMaxN},
                                     {QStringLiteral("preloadNmm"), r.preloadNmm},
                                     {QStringLiteral("torquePeakNmm"), r.peakNmm},
                                     {QStringLiteral("releaseTimeS"), r.releaseAfterS}});
    }
    const ErrorStats stats = errorStats(errors);
    auto figure = [&](double v) { return errors.empty() ? QJsonValue() : QJsonValue(v); };
    QJsonArray transitions;
    for (const ProcedureTransition &t : loop.procedure().machine().history())
        transitions.append(QJsonObject{{QStringLiteral("timeS"), devices::seconds(t.time)},
                                       {QStringLiteral("from"), QString::fromLatin1(toString(t.from))},
                                       {QStringLiteral("to"), QString::fromLatin1(toString(t.to))},
                                       {QStringLiteral("anchor"), t.anchor >= 0 ? QJsonValue(t.anchor + 1) : QJsonValue()},
                                       {QStringLiteral("cause"), QString::fromStdString(t.cause)}});
    QJsonArray targets;
    for (const auto &t : profile.plate.targetsMm)
        targets.append(QJsonArray{t.x(), t.y(), t.z()});

    QStringList reasons;
    if (user.failed())
        reasons << QString::fromStdString(user.failure());
    for (const auto &p : problems)
        reasons << QString::fromStdString(p);
    if (int(records.size()) < anchors)
        reasons << QStringLiteral("%1 of %2 anchors implanted").arg(records.size()).arg(anchors);
    if (!errors.empty() && stats.meanMm > kMaxMeanErrorMm)
        reasons << QStringLiteral("mean implant error %1 mm is above %2 mm").arg(stats.meanMm, 0, 'f', 2).arg(kMaxMeanErrorMm);
    if (maxForceN > kTissueDamageN)
        reasons << QStringLiteral("contact force reached %1 N, above the %2 N tissue-damage threshold")
                       .arg(maxForceN, 0, 'f', 2)
                       .arg(kTissueDamageN);
    reasons.removeDuplicates();

    QJsonObject calibration{{QStringLiteral("source"), QStringLiteral("the handle's own estimate")}};
    if (const auto &c = loop.procedure().calibration())
        calibration = QJsonObject{{QStringLiteral("source"), QStringLiteral("profile torqueCalibration")},
                                  {QStringLiteral("degree"), c->degree()},
                                  {QStringLiteral("pairs"), qint64(c->pairCount())},
                                  {QStringLiteral("meanAbsPercentError"), c->meanAbsPercentError()},
                                  {QStringLiteral("rmsErrorNmm"), c->rmsErrorNmm()},
                                  {QStringLiteral("maxErrorNmm"), c->maxErrorNmm()}};
    const QJsonObject report{{QStringLiteral("profile"), input.value().profileSource},
                             {QStringLiteral("torqueCalibration"), calibration},
                             {QStringLiteral("seed"), QString::number(seed)},
                             {QStringLiteral("medium"), QString::fromLatin1(toString(medium.value()))},
                             {QStringLiteral("targetsMm"), targets},
                             {QStringLiteral("anchors"), anchors},
                             {QStringLiteral("anchorsImplanted"), qint64(records.size())},
                             {QStringLiteral("meanErrorMm"), figure(stats.meanMm)},
                             {QStringLiteral("minErrorMm"), figure(stats.minMm)},
                             {QStringLiteral("maxErrorMm"), figure(stats.maxMm)},
                             {QStringLiteral("maxContactForceN"), maxForceN},
                             {QStringLiteral("succeeded"), reasons.isEmpty()},
                             {QStringLiteral("failures"), QJsonArray::fromStringList(reasons)},
                             {QStringLiteral("virtualDurationS"), virtualS},
                             {QStringLiteral("wallDurationS"), wallS},
                             {QStringLiteral("perAnchor"), perAnchor},
                             {QStringLiteral("transitions"), transitions}};
    Status written;
    if (reportOutput)
        written = appendReport(outputs, *reportOutput, report);
    if (written && parser.isSet(photoOption))
        written = addPlatePhotos(outputs, parser.value(photoOption), profile.plate.targetsMm, records, seed);
    if (written)
        written = outputs.commit();
    if (!written) {
        discardRecording(bench.value(), loop);
        return badInput(err, kCommand, QString::fromStdString(written.error()));
    }

    // With no anchor in, there is no error to give: "—", as the report's null.
    auto shown = [&](double mm) { return errors.empty() ? QStringLiteral("—") : QString::number(mm, 'f', 2); };
    out << QStringLiteral("implant: %1 of %2 anchors implanted (%3); true error mean %4 mm, min %5, max %6; "
                          "contact force max %7 N; %8 s virtual in %9 s")
               .arg(records.size())
               .arg(anchors)
               .arg(QString::fromLatin1(toString(medium.value())))
               .arg(shown(stats.meanMm), shown(stats.minMm), shown(stats.maxMm))
               .arg(maxForceN, 0, 'f', 2)
               .arg(virtualS, 0, 'f', 1)
               .arg(wallS, 0, 'f', 2)
        << Qt::endl;
    if (!reasons.isEmpty()) {
        err << "coilpilot implant: " << reasons.join(QStringLiteral("; ")) << Qt::endl;
        return 1;
    }
    return 0;
}

} // namespace coil::app
