// SPDX-License-Identifier: BSD-3-Clause
#include "app/reports/sessionreport.h"

#include "app/runtime/anchorprocedure.h"
#include "app/reports/report.h"
#include "app/runtime/sessionjson.h"
#include "app/reports/tracefigures.h"

#include "core/format.h"
#include "devices/benchprofile.h"
#include "devices/session/sessionfile.h"

#include <QJsonArray>

#include <algorithm>
#include <cmath>
#include <map>

namespace coil::app {

namespace {

QJsonValue figure(bool have, double v)
{
    return have ? QJsonValue(v) : QJsonValue();
}

/// The last event of `kind` (with `cause`, when given).
const devices::SessionEvent *lastEvent(const devices::SessionReader &session, const std::string &kind,
                                       const std::string &cause = {})
{
    const devices::SessionEvent *found = nullptr;
    for (const auto &e : session.events())
        if (e.kind == kind && (cause.empty() || e.cause == cause))
            found = &e;
    return found;
}

/// Every field of the samples that the report's walk reads — here, in TraceFigures::add and
/// in a report's figures (SessionReportExtras::visit) — and no other: over an hour-long
/// session the walk takes well under half the time of reading every column.
const std::vector<std::string> &reportColumns()
{
    static const std::vector<std::string> columns{
        "mode",        "sp1_kpa",         "sp2_kpa",       "sp3_kpa",       "p1_kpa",        "p2_kpa",
        "p3_kpa",      "tip_valid",       "tip_mm_x",      "tip_mm_y",      "tip_mm_z",      "goal_count",
        "reached",     "skipped",         "target",        "contact",       "contact_force_n", "procedure",
        "anchor",      "torque_nmm",      "preload_reached", "true_tip_x_mm", "true_tip_y_mm", "true_tip_z_mm",
        "true_force_n"};
    return columns;
}

} // namespace

Result<QJsonObject> sessionReport(devices::SessionReader &session, SessionReportExtras *extras)
{
    using devices::SessionEvent;
    const devices::SessionInfo &info = session.info();
    const SessionEvent *pathEvent = lastEvent(session, "path");
    const std::vector<Eigen::Vector3d> path = pathEvent ? pointsFromJson(pathEvent->data) : std::vector<Eigen::Vector3d>{};
    if (pathEvent && path.empty())
        return Error{session.path().toStdString() + ": the path event at " + number(seconds(pathEvent->time))
                     + " s holds no path (its data is not a list of points of three numbers each)"};
    const SessionEvent *runEnd = lastEvent(session, "run", "end");
    const Timestamp end = runEnd ? runEnd->time : session.lastTime();

    TraceFigures figures;
    std::size_t samples = 0, withTruth = 0;
    double maxForceN = 0.0, maxForceEstimateN = 0.0, maxPressureKPa = 0.0;
    std::map<std::string, double> modeSeconds;
    Timestamp previous{};
    bool first = true;
    Status walked = session.forEachSample(reportColumns(), [&](const LoopSample &s, const std::optional<devices::GroundTruth> &truth) {
        if (s.time > end)
            return false;
        ++samples;
        if (!first)
            modeSeconds[toString(s.mode)] += seconds(s.time - previous);
        first = false;
        previous = s.time;
        if (truth) {
            ++withTruth;
            maxForceN = std::max(maxForceN, truth->contactForceN);
        }
        maxForceEstimateN = std::max(maxForceEstimateN, s.contactForceEstimateN);
        maxPressureKPa = std::max(maxPressureKPa, s.measuredKPa.maxCoeff());
        figures.add(s, truth);
        if (extras && extras->visit)
            extras->visit(s, truth);
        return true;
    });
    if (!walked)
        return Error{walked.error()};
    if (samples == 0)
        return Error{session.path().toStdString()
                     + ": the session has no samples (its recording stopped before its first batch): nothing to report"};

    const QJsonObject trace = figures.json(path);
    const bool traced = !path.empty() && (figures.reached() + figures.skipped()) > 0;

    std::vector<double> anchorErrors;
    QJsonArray perAnchor;
    QJsonArray transitions;
    QJsonArray safety;
    for (const SessionEvent &e : session.events()) {
        if (e.time > end)
            break;
        if (e.kind == "anchor") {
            AnchorRecord a;
            if (!anchorFromJson(e.data, a))
                return Error{session.path().toStdString() + ": the anchor event at "
                             + number(seconds(e.time)) + " s has no valid record"};
            anchorErrors.push_back(std::isfinite(a.trueErrorMm) ? a.trueErrorMm : a.trackedErrorMm);
            perAnchor.append(QJsonObject{{QStringLiteral("anchor"), a.anchor + 1},
                                         {QStringLiteral("target"), a.target + 1},
                                         {QStringLiteral("implanted"), true},
                                         {QStringLiteral("errorMm"), figure(std::isfinite(a.trueErrorMm), a.trueErrorMm)},
                                         {QStringLiteral("trackedErrorMm"), a.trackedErrorMm},
                                         {QStringLiteral("contactForceMeanN"), figure(std::isfinite(a.contactForceMeanN), a.contactForceMeanN)},
                                         {QStringLiteral("contactForceMaxN"), figure(std::isfinite(a.contactForceMaxN), a.contactForceMaxN)},
                                         {QStringLiteral("preloadNmm"), a.preloadNmm},
                                         {QStringLiteral("torquePeakNmm"), a.peakNmm},
                                         {QStringLiteral("releaseTimeS"), a.releaseAfterS}});
        } else if (e.kind == "transition") {
            transitions.append(QJsonObject{{QStringLiteral("timeS"), seconds(e.time)},
                                           {QStringLiteral("text"), QString::fromStdString(e.text)}});
        } else if (e.kind == "message" && e.severity == Severity::Error) {
            safety.append(QJsonObject{{QStringLiteral("timeS"), seconds(e.time)},
                                      {QStringLiteral("cause"), QString::fromStdString(e.cause)},
                                      {QStringLiteral("text"), QString::fromStdString(e.text)}});
        }
    }
    const ErrorStats anchorStats = errorStats(anchorErrors);
    const bool haveAnchors = !anchorErrors.empty();
    QJsonObject implant{{QStringLiteral("anchorsImplanted"), qint64(anchorErrors.size())},
                        {QStringLiteral("meanErrorMm"), figure(haveAnchors, anchorStats.meanMm)},
                        {QStringLiteral("minErrorMm"), figure(haveAnchors, anchorStats.minMm)},
                        {QStringLiteral("maxErrorMm"), figure(haveAnchors, anchorStats.maxMm)},
                        {QStringLiteral("maxContactForceN"), figure(withTruth > 0, maxForceN)},
                        {QStringLiteral("maxContactForceEstimateN"), maxForceEstimateN},
                        {QStringLiteral("perAnchor"), perAnchor},
                        {QStringLiteral("transitions"), transitions}};
    QJsonValue calibration;
    if (const SessionEvent *holds = lastEvent(session, "calibration", "holds"); holds && holds->time <= end) {
        const std::string where = session.path().toStdString() + ": the calibration recorded at "
                                  + format("{} s", seconds(holds->time));
        auto profile = devices::parseBenchProfile(QByteArray::fromStdString(info.profileJson),
                                                  session.path().toStdString() + ": meta.profile");
        if (!profile)
            return Error{profile.error()};
        auto worked = sessionCalibration(profile.value(), holds->data);
        if (!worked)
            return Error{where + ": " + worked.error()};
        calibration = sessionCalibrationJson(worked.value());
        if (extras)
            extras->calibration = std::move(worked).value();
    }
    QJsonObject modes;
    for (const auto &[mode, s] : modeSeconds)
        modes.insert(QString::fromStdString(mode), s);
    return QJsonObject{
        {QStringLiteral("session"), session.path()},
        {QStringLiteral("schema"), info.schema},
        {QStringLiteral("command"), QString::fromStdString(info.command)},
        {QStringLiteral("clock"), QString::fromStdString(info.clock)},
        {QStringLiteral("seed"), QString::number(info.seed)},
        {QStringLiteral("profile"), QString::fromStdString(info.profileSource)},
        {QStringLiteral("samples"), qint64(samples)},
        {QStringLiteral("durationS"), seconds(end - session.firstTime())},
        {QStringLiteral("virtualDurationS"), seconds(end)},
        {QStringLiteral("errorSource"), withTruth > 0 ? QStringLiteral("ground truth") : QStringLiteral("tracker")},
        {QStringLiteral("maxMeasuredPressureKPa"), maxPressureKPa},
        {QStringLiteral("secondsPerMode"), modes},
        {QStringLiteral("safetyEvents"), safety},
        {QStringLiteral("trace"), traced ? QJsonValue(trace) : QJsonValue()},
        {QStringLiteral("implant"), haveAnchors || info.command == "implant" ? QJsonValue(implant) : QJsonValue()},
        {QStringLiteral("calibration"), calibration},
    };
}

} // namespace coil::app
