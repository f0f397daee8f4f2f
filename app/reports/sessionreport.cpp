// SPDX-License-Identifier: BSD-3-Clause
#include "app/reports/sessionreport.h"

#include "app/runtime/anchorprocedure.h"
#include "app/reports/report.h"
#include "app/runtime/sessionjson.h"
#include "app/reports/sessionruns.h"
#include "app/reports/tracefigures.h"

#include "core/format.h"
#include "devices/benchprofile.h"
#include "devices/session/sessionfile.h"

#include <QJsonArray>
#include <QJsonDocument>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace coil::app {

namespace {

QJsonValue figure(bool have, double v)
{
    return have ? QJsonValue(v) : QJsonValue();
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
        "true_force_n", "goal_mm_x",   "goal_mm_y",     "goal_mm_z"};
    return columns;
}

/// What one run gathers on the walk over the samples.
struct RunFigures {
    TraceFigures trace;
    std::size_t withTruth = 0;
    double maxForceN = 0.0, maxForceEstimateN = 0.0;
    double goalErrorMm = std::numeric_limits<double>::quiet_NaN(); ///< go-to-target: the tip's distance from its goal at the end
    int target = -1;

    void add(const LoopSample &s, const std::optional<devices::GroundTruth> &truth)
    {
        if (truth) {
            ++withTruth;
            maxForceN = std::max(maxForceN, truth->contactForceN);
        }
        maxForceEstimateN = std::max(maxForceEstimateN, s.contactForceEstimateN);
        trace.add(s, truth);
        if (s.mode == LoopMode::Auto && s.target >= 0) {
            target = s.target;
            goalErrorMm = ((truth ? truth->tipMm : s.tipMm) - s.goalMm).norm();
        }
    }
};

/// The implant figures of the anchors recorded in [from, to].
Result<QJsonObject> implantJson(const devices::SessionReader &session, Timestamp from, Timestamp to,
                                const RunFigures &run, std::vector<AnchorRecord> *anchors = nullptr)
{
    std::vector<double> errors;
    QJsonArray perAnchor, transitions;
    for (const devices::SessionEvent &e : session.events()) {
        if (e.time < from || e.time > to)
            continue;
        if (e.kind == "anchor") {
            AnchorRecord a;
            if (!anchorFromJson(e.data, a))
                return Error{session.path().toStdString() + ": the anchor event at "
                             + number(seconds(e.time)) + " s has no valid record"};
            errors.push_back(std::isfinite(a.trueErrorMm) ? a.trueErrorMm : a.trackedErrorMm);
            if (anchors)
                anchors->push_back(a);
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
        }
    }
    const ErrorStats stats = errorStats(errors);
    const bool have = !errors.empty();
    return QJsonObject{{QStringLiteral("anchorsImplanted"), qint64(errors.size())},
                       {QStringLiteral("meanErrorMm"), figure(have, stats.meanMm)},
                       {QStringLiteral("minErrorMm"), figure(have, stats.minMm)},
                       {QStringLiteral("maxErrorMm"), figure(have, stats.maxMm)},
                       {QStringLiteral("maxContactForceN"), figure(run.withTruth > 0, run.maxForceN)},
                       {QStringLiteral("maxContactForceEstimateN"), run.maxForceEstimateN},
                       {QStringLiteral("perAnchor"), perAnchor},
                       {QStringLiteral("transitions"), transitions}};
}

/// The last event of `kind` at or before `to` (and at or after `from`).
const devices::SessionEvent *lastEventIn(const devices::SessionReader &session, const std::string &kind,
                                         const std::string &cause, Timestamp from, Timestamp to)
{
    const devices::SessionEvent *found = nullptr;
    for (const auto &e : session.events())
        if (e.time >= from && e.time <= to && e.kind == kind && (cause.empty() || e.cause == cause))
            found = &e;
    return found;
}

} // namespace

Result<QJsonObject> sessionReport(devices::SessionReader &session, SessionReportExtras *extras)
{
    using devices::SessionEvent;
    const devices::SessionInfo &info = session.info();
    const std::string file = session.path().toStdString();
    auto found = sessionRuns(session);
    if (!found)
        return Error{found.error()};
    const std::vector<SessionRun> runs = std::move(found).value();
    const bool headless = isHeadlessSession(info.command);
    // A headless command's session ends at its "run end" (the vent after it is not of it);
    // the console's covers everything recorded.
    const Timestamp end = headless && !runs.empty() ? runs.front().end : session.lastTime();
    // Each trace's path: the last one set before it ended.
    std::vector<std::vector<Eigen::Vector3d>> paths(runs.size());
    for (std::size_t k = 0; k < runs.size(); ++k) {
        if (runs[k].kind != SessionRun::Kind::Trace)
            continue;
        const SessionEvent *pathEvent
            = lastEventIn(session, "path", {}, Timestamp::min(), headless ? Timestamp::max() : runs[k].end);
        if (!pathEvent)
            continue;
        paths[k] = pointsFromJson(pathEvent->data);
        if (paths[k].empty())
            return Error{file + ": the path event at " + number(seconds(pathEvent->time))
                         + " s holds no path (its data is not a list of points of three numbers each)"};
    }
    if (extras) {
        extras->runs = runs;
        extras->paths = paths;
        extras->anchors.assign(runs.size(), {});
        extras->calibrations.assign(runs.size(), std::nullopt);
    }

    // The runs the samples are divided into (trace, go-to-target, implant, calibration).
    std::vector<std::size_t> loopRuns;
    for (std::size_t k = 0; k < runs.size(); ++k)
        if (runs[k].kind != SessionRun::Kind::TorqueCapture && runs[k].kind != SessionRun::Kind::Measurement)
            loopRuns.push_back(k);
    std::vector<RunFigures> perRun(runs.size());
    std::size_t samples = 0;
    double maxPressureKPa = 0.0;
    std::size_t withTruth = 0;
    std::map<std::string, double> modeSeconds;
    Timestamp previous{};
    bool first = true;
    std::size_t r = 0;
    Status walked = session.forEachSample(reportColumns(), [&](const LoopSample &s, const std::optional<devices::GroundTruth> &truth) {
        if (s.time > end)
            return false;
        ++samples;
        if (!first)
            modeSeconds[toString(s.mode)] += seconds(s.time - previous);
        first = false;
        previous = s.time;
        withTruth += truth ? 1 : 0;
        maxPressureKPa = std::max(maxPressureKPa, s.measuredKPa.maxCoeff());
        while (r + 1 < loopRuns.size() && runs[loopRuns[r + 1]].start <= s.time)
            ++r;
        int in = -1;
        if (!loopRuns.empty() && (headless || (runs[loopRuns[r]].start <= s.time && s.time <= runs[loopRuns[r]].end)))
            in = int(loopRuns[r]);
        if (in >= 0)
            perRun[std::size_t(in)].add(s, truth);
        if (extras && extras->visit)
            extras->visit(s, truth, in);
        return true;
    });
    if (!walked)
        return Error{walked.error()};
    if (samples == 0)
        return Error{file + ": the session has no samples (its recording stopped before its first batch): nothing to report"};

    std::optional<devices::BenchProfile> profile;
    QJsonArray runsJson;
    QJsonValue lastTrace, lastImplant, lastCalibration;
    for (std::size_t k = 0; k < runs.size(); ++k) {
        const SessionRun &run = runs[k];
        RunFigures &f = perRun[k];
        QJsonObject o{{QStringLiteral("run"), qint64(k + 1)},
                      {QStringLiteral("kind"), QString::fromLatin1(toString(run.kind))},
                      {QStringLiteral("label"), QString::fromStdString(run.label)},
                      {QStringLiteral("startS"), seconds(run.start)},
                      {QStringLiteral("endS"), seconds(run.end)},
                      {QStringLiteral("durationS"), seconds(run.end - run.start)},
                      {QStringLiteral("ending"), QString::fromStdString(run.ending)},
                      {QStringLiteral("finished"), run.finished}};
        switch (run.kind) {
        case SessionRun::Kind::Trace:
            if (!paths[k].empty() && f.trace.reached() + f.trace.skipped() > 0) {
                lastTrace = f.trace.json(paths[k]);
                o.insert(QStringLiteral("trace"), lastTrace);
            }
            break;
        case SessionRun::Kind::GoToTarget:
            o.insert(QStringLiteral("target"), f.target >= 0 ? QJsonValue(f.target + 1) : QJsonValue());
            o.insert(QStringLiteral("finalErrorMm"), figure(std::isfinite(f.goalErrorMm), f.goalErrorMm));
            break;
        case SessionRun::Kind::Implant: {
            auto implant = implantJson(session, headless ? Timestamp::min() : run.start, headless ? end : run.end, f,
                                       extras ? &extras->anchors[k] : nullptr);
            if (!implant)
                return Error{implant.error()};
            lastImplant = implant.value();
            o.insert(QStringLiteral("implant"), lastImplant);
            break;
        }
        case SessionRun::Kind::Calibration: {
            const SessionEvent *holds = lastEventIn(session, "calibration", "holds", headless ? Timestamp::min() : run.start,
                                                    headless ? end : run.end);
            if (!holds)
                break;
            const std::string where = file + ": the calibration recorded at " + format("{} s", seconds(holds->time));
            if (!profile) {
                auto parsed = devices::parseBenchProfile(QByteArray::fromStdString(info.profileJson), file + ": meta.profile");
                if (!parsed)
                    return Error{parsed.error()};
                profile = std::move(parsed).value();
            }
            auto worked = sessionCalibration(*profile, holds->data);
            if (!worked)
                return Error{where + ": " + worked.error()};
            lastCalibration = sessionCalibrationJson(worked.value());
            o.insert(QStringLiteral("calibration"), lastCalibration);
            if (extras) {
                extras->calibration = worked.value();
                extras->calibrations[k] = std::move(worked).value();
            }
            break;
        }
        case SessionRun::Kind::TorqueCapture:
        case SessionRun::Kind::Measurement: {
            const SessionEvent &e = session.events()[run.event];
            if (run.kind == SessionRun::Kind::Measurement)
                o.insert(QStringLiteral("measurement"), QJsonDocument::fromJson(QByteArray::fromStdString(e.data)).object());
            break;
        }
        }
        runsJson.append(o);
    }

    QJsonArray safety, warnings;
    for (const SessionEvent &e : session.events()) {
        if (e.time > end)
            break;
        if (e.kind == "message" && e.severity != Severity::Info)
            (e.severity == Severity::Error ? safety : warnings)
                .append(QJsonObject{{QStringLiteral("timeS"), seconds(e.time)},
                                    {QStringLiteral("cause"), QString::fromStdString(e.cause)},
                                    {QStringLiteral("text"), QString::fromStdString(e.text)}});
    }
    if (headless && info.command == "implant" && lastImplant.isUndefined()) {
        auto implant = implantJson(session, Timestamp::min(), end, RunFigures{});
        if (implant)
            lastImplant = implant.value();
    }
    QJsonObject modes;
    for (const auto &[mode, s] : modeSeconds)
        modes.insert(QString::fromStdString(mode), s);
    auto orNull = [](const QJsonValue &v) { return v.isUndefined() ? QJsonValue() : v; };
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
        {QStringLiteral("errorSource"), withTruth > 0 ? QStringLiteral(QT_TRANSLATE_NOOP("ReportText", "ground truth"))
                                                    : QStringLiteral(QT_TRANSLATE_NOOP("ReportText", "tracker"))},
        {QStringLiteral("maxMeasuredPressureKPa"), maxPressureKPa},
        {QStringLiteral("secondsPerMode"), modes},
        {QStringLiteral("safetyEvents"), safety},
        {QStringLiteral("warnings"), warnings},
        {QStringLiteral("runs"), runsJson},
        {QStringLiteral("trace"), orNull(lastTrace)},
        {QStringLiteral("implant"), orNull(lastImplant)},
        {QStringLiteral("calibration"), orNull(lastCalibration)},
    };
}

} // namespace coil::app
