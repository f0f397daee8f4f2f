// SPDX-License-Identifier: BSD-3-Clause
#include "app/calibration/calibrationrun.h"

#include "app/runtime/controlengine.h"
#include "app/runtime/sessionjson.h"

#include "core/format.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>

#include <algorithm>
#include <cmath>
#include <limits>

namespace coil::app {

namespace {

/// n ≥ 2 values from a to b, both ends included.
std::vector<double> steps(double a, double b, int n)
{
    std::vector<double> out;
    for (int i = 0; i < n; ++i)
        out.push_back(a + (b - a) * i / (n - 1));
    return out;
}

/// Enough steps from a to b that none is longer than `most`.
int stepCount(double a, double b, double most)
{
    return std::max(2, int(std::ceil((b - a) / most - 1e-9)) + 1);
}

Eigen::Vector3d modelTipMm(const devices::NominalModel &model, const Eigen::Vector3d &pressuresKPa)
{
    return model.kinematics.toolTip(model.balloon.lengthsMmClamped(pressuresKPa)).positionMm;
}

std::string groupName(int group)
{
    if (group == 0)
        return "all chambers together";
    if (group <= 3)
        return format("chamber {} alone", group);
    return format("chambers {} and {} together", group == 4 ? 2 : 1, group == 6 ? 2 : 3);
}

} // namespace

std::vector<PlannedHold> actuatorSweepPlan(double maxKPa, double biasKPa)
{
    constexpr double kStictionKPa = 5.0;
    std::vector<PlannedHold> plan;
    // All together: the stiction band in 1 kPa steps, then at most 3 kPa apart.
    std::vector<double> levels{0.0, 1.0, 2.0, 3.0, 4.0};
    for (double p : steps(kStictionKPa, maxKPa, stepCount(kStictionKPa, maxKPa, 3.0)))
        levels.push_back(p);
    for (double p : levels)
        plan.push_back({Eigen::Vector3d::Constant(p), 0, true});
    for (auto p = levels.rbegin() + 1; p != levels.rend(); ++p)
        plan.push_back({Eigen::Vector3d::Constant(*p), 0, false});
    // Each alone, the others at the bias; then each pair together, the third at the bias (it
    // bends the other way). At most 6 kPa apart.
    const std::vector<double> single = steps(biasKPa, maxKPa, stepCount(biasKPa, maxKPa, 6.0));
    for (bool pair : {false, true}) {
        for (int chamber = 0; chamber < 3; ++chamber) {
            const int group = pair ? chamber + 4 : chamber + 1;
            auto at = [&](double kPa) {
                Eigen::Vector3d p = Eigen::Vector3d::Constant(pair ? kPa : biasKPa);
                p(chamber) = pair ? biasKPa : kPa;
                return p;
            };
            for (std::size_t i = 0; i < single.size(); ++i)
                plan.push_back({at(single[i]), group, true});
            for (std::size_t i = single.size() - 1; i-- > 0;)
                plan.push_back({at(single[i]), group, false});
        }
    }
    return plan;
}

std::vector<PlannedHold> trackerPosePlan(int poses, double maxKPa, double biasKPa, const devices::BenchProfile &profile,
                                         const SweptSurface &tissue, double clearMm)
{
    const auto pressures = trackerPosePressures(
        profile.balloon, profile.geometry, poses, biasKPa, maxKPa,
        [&](const Eigen::Vector3d &tipMm) { return !tissue.valid || clearanceMm(tissue, tipMm) >= clearMm; });
    std::vector<PlannedHold> plan;
    for (const Eigen::Vector3d &p : pressures)
        plan.push_back({p, int(plan.size()), true, true});
    return plan;
}

ClearedPlan clearOfTissue(const std::vector<PlannedHold> &plan, const devices::NominalModel &model,
                          const SweptSurface &tissue, double clearMm)
{
    if (!tissue.valid)
        return {plan, {}};
    ClearedPlan out;
    std::vector<int> cappedGroups;
    for (const PlannedHold &hold : plan) {
        const bool capped = std::find(cappedGroups.begin(), cappedGroups.end(), hold.group) != cappedGroups.end();
        if (capped && hold.rising)
            continue;
        if (clearanceMm(tissue, modelTipMm(model, hold.pressuresKPa)) >= clearMm) {
            out.holds.push_back(hold);
            continue;
        }
        if (!capped) {
            cappedGroups.push_back(hold.group);
            const double kPa = std::round(hold.pressuresKPa.maxCoeff() * 10.0) / 10.0;
            out.notes.push_back(format("{}: stopped below {} kPa: from there on the model puts the tip within "
                                       "{} mm of the plate's swept volume",
                                       groupName(hold.group), kPa, clearMm));
        }
    }
    return out;
}

CalibrationRun::CalibrationRun(PlanMaker plan, const devices::BenchProfile &profile, HoldTiming timing,
                               std::size_t enough, std::string kind)
    : m_makePlan(std::move(plan))
    , m_kind(std::move(kind))
    , m_profile(profile)
    , m_timing(timing)
    , m_enough(enough)
    , m_baseToTracker(profile.trackerToBase.inverse())
{
}

std::string CalibrationRun::holdName() const
{
    const PlannedHold &h = m_plan[m_hold];
    return format("hold {} of {} ({}, {} {} {} kPa)", m_hold + 1, m_plan.size(),
                  h.pose ? format("pose {}", h.group + 1) : groupName(h.group), h.pressuresKPa(0), h.pressuresKPa(1),
                  h.pressuresKPa(2));
}

void CalibrationRun::fail(ControlEngine &engine, const std::string &why)
{
    m_failure = why;
    m_phase = Phase::Failed;
    engine.note({{}, "calibration", Severity::Warning, "calibration-failed", why, {}});
}

void CalibrationRun::dropHold(ControlEngine &engine, const char *why)
{
    const PlannedHold here = m_plan[m_hold];
    m_notes.push_back(format("{}: {} {} mm of the plate's swept volume; {}", holdName(), why,
                             m_profile.limits.minTissueClearanceMm,
                             here.pose ? "the pose is left out" : "the sweep went no higher"));
    engine.note({{}, "calibration", Severity::Warning, "clearance", m_notes.back(), {}});
    // The rest of the sweep's way up goes, and so does its way down above this hold.
    const auto notBelow = [&](const PlannedHold &h) {
        return ((h.pressuresKPa - here.pressuresKPa).array() >= -1e-9).all();
    };
    m_plan.erase(std::remove_if(m_plan.begin() + std::ptrdiff_t(m_hold) + 1, m_plan.end(),
                                [&](const PlannedHold &h) {
                                    return !h.pose && h.group == here.group && (h.rising || notBelow(h));
                                }),
                 m_plan.end());
    m_plan.erase(m_plan.begin() + std::ptrdiff_t(m_hold));
    if (m_hold >= m_plan.size()) {
        finish(engine);
        return;
    }
    startHold(engine);
}

void CalibrationRun::startHold(ControlEngine &engine)
{
    // Where the next hold takes the tip: the tracked tip moved by the model's step. A step
    // that would end within the margin is not taken (the model's error on a small step is a
    // fraction of the step; on the whole plan it was allowed for when the plan was made).
    const LoopSample &s = engine.sample();
    if (m_model && s.tissue.valid && s.tipValid && !m_plan[m_hold].pressuresKPa.isZero()) {
        const auto tip = [&](const Eigen::Vector3d &kPa) {
            return m_model->kinematics.toolTip(m_model->balloon.lengthsMmClamped(kPa)).positionMm;
        };
        const Eigen::Vector3d predicted = s.tipMm + tip(m_plan[m_hold].pressuresKPa) - tip(s.setpointKPa);
        if (clearanceMm(s.tissue, predicted) < m_profile.limits.minTissueClearanceMm) {
            dropHold(engine, "the step would bring the tracked tip within");
            return;
        }
    }

    // A hold at 0 kPa is taken vented: the controller empties the chambers, and the stacks are
    // at their deflated lengths (a set point of 0 leaves the pumps dithering about it, and a
    // tenth of a kPa is a millimetre of stack).
    const bool vent = m_plan[m_hold].pressuresKPa.isZero();
    if (Status s = vent ? engine.ventChambers() : engine.requestSetpoints(m_plan[m_hold].pressuresKPa); !s) {
        fail(engine, holdName() + ": " + s.error());
        return;
    }
    m_phase = Phase::Moving;
    m_holdStartS = m_benchTimeS;
    m_extremeKPa = m_smoothedKPa;
}

void CalibrationRun::nextHold(ControlEngine &engine)
{
    m_fromKPa = m_plan[m_hold].pressuresKPa;
    if (++m_hold >= m_plan.size() || (m_enough > 0 && m_observations.size() >= m_enough)) {
        finish(engine);
        return;
    }
    startHold(engine);
}

std::string unsteadyHold(const std::vector<Eigen::Vector3d> &tipsMm)
{
    const std::size_t n = tipsMm.size();
    if (n < 4)
        return {};
    // The tracker's noise from successive differences, which a steady drift hardly moves
    // (von Neumann): the RMS of a frame about the tip, over the three axes.
    double differences = 0.0;
    for (std::size_t k = 1; k < n; ++k)
        differences += (tipsMm[k] - tipsMm[k - 1]).squaredNorm();
    const double noiseMm = std::sqrt(differences / (2.0 * double(n - 1)));
    if (noiseMm > kMaxHoldSpreadMm)
        return format("its {} frames spread {} mm RMS (at most {} mm)", n, std::round(noiseMm * 100.0) / 100.0,
                      kMaxHoldSpreadMm);
    // The halves' means differ by noise of about noise·2/√n: beyond four times that, the tip moved.
    Eigen::Vector3d first = Eigen::Vector3d::Zero(), second = Eigen::Vector3d::Zero();
    for (std::size_t k = 0; k < n; ++k)
        (k < n / 2 ? first : second) += tipsMm[k];
    first /= double(n / 2);
    second /= double(n - n / 2);
    const double driftMm = (second - first).norm();
    const double limitMm = std::max(kMinHoldDriftMm, 4.0 * noiseMm * 2.0 / std::sqrt(double(n)));
    if (driftMm > limitMm)
        return format("the tip moved {} mm while held (its noise allows {} mm)", std::round(driftMm * 100.0) / 100.0,
                      std::round(limitMm * 100.0) / 100.0);
    return {};
}

void CalibrationRun::startAveraging()
{
    m_phaseStartS = m_benchTimeS;
    m_holdTips.clear();
    m_pressureSum.setZero();
    m_pressureFrames = 0;
}

bool CalibrationRun::newFrame(const LoopSample &s, double nowS, bool fresh)
{
    const double frameS = nowS - s.trackerAgeMs / 1000.0;
    if (!fresh || frameS <= m_lastFrameS + 1e-6)
        return false;
    m_lastFrameS = frameS;
    return true;
}

void CalibrationRun::finish(ControlEngine &engine)
{
    m_phase = Phase::Done;
    if (!m_kind.empty())
        engine.note({{}, "calibration", Severity::Info, "holds",
                     format("{} calibration: {} holds", m_kind, m_observations.size()), holdsJson(m_kind, m_observations)});
}

void CalibrationRun::tick(ControlEngine &engine, Timestamp now)
{
    if (finished())
        return;
    const LoopSample &s = engine.sample();
    const double t = devices::seconds(now);
    if (m_startS < 0.0) {
        m_startS = t;
        m_lastFreshS = t;
    }
    m_benchTimeS = t - m_startS;

    if (s.mode == LoopMode::EStop || s.mode == LoopMode::SafeHold) {
        fail(engine, format("the run was stopped at {}: the loop is in {}",
                            m_plan.empty() ? std::string("the start") : holdName(), toString(s.mode)));
        return;
    }
    if (s.mode == LoopMode::Auto || s.mode == LoopMode::Manual) {
        fail(engine, format("the run was stopped: the loop went to {}", toString(s.mode)));
        return;
    }
    const bool fresh = s.tipValid && s.trackerAgeMs <= m_profile.limits.trackerTimeoutMs;
    if (fresh)
        m_lastFreshS = t;
    if (t - m_lastFreshS > m_profile.limits.trackerAutoResumeMs / 1000.0) {
        fail(engine, format("the tracker dropped out{}: no tip for more than {} ms",
                            m_plan.empty() ? std::string() : " at " + holdName(),
                            m_profile.limits.trackerAutoResumeMs));
        return;
    }

    if (m_phase == Phase::Watching) {
        // Watch the plate long enough to know the volume it sweeps (or that there is none).
        const bool plateKnown = s.plateValid ? s.tissue.valid
                                             : m_benchTimeS >= ControlEngine::kMinTissueObservationS + 0.2;
        if (newFrame(s, t, fresh)) {
            m_watchTipSum += s.tipMm;
            m_watchKPaSum += s.measuredKPa;
            ++m_watchFrames;
        }
        if (!fresh || !plateKnown)
            return;
        m_clearanceChecked = s.tissue.valid;
        auto model = devices::nominalModel(m_profile);
        if (!model) {
            fail(engine, model.error());
            return;
        }
        m_model = model.value();
        // The plan is the model's, so it is cleared against the plate where it is relative to
        // the tip, as the tracker sees both: the plate moved by the model's tip less the
        // tracked tip at rest. A tracker mounted a few mm and degrees off (what the tracker
        // calibration is for) moves the plate as seen in {B} by as much, but the tip with it.
        SweptSurface tissue = s.tissue;
        if (tissue.valid && m_watchFrames >= kMinFramesPerPose) {
            const Eigen::Vector3d offsetMm
                = modelTipMm(model.value(), m_watchKPaSum / m_watchFrames) - m_watchTipSum / m_watchFrames;
            tissue = shifted(tissue, offsetMm);
            if (offsetMm.norm() > 1.0)
                m_notes.push_back(format("the tracked tip is {} mm from the model's at the start: the plan "
                                         "is cleared against the plate as placed relative to the tracked tip",
                                         std::round(offsetMm.norm() * 10.0) / 10.0));
        }
        ClearedPlan cleared = clearOfTissue(m_makePlan(tissue), model.value(), tissue,
                                            m_profile.limits.minTissueClearanceMm + kModelAllowanceMm);
        m_plan = std::move(cleared.holds);
        m_notes.insert(m_notes.end(), cleared.notes.begin(), cleared.notes.end());
        if (m_plan.empty()) {
            fail(engine, format("every hold of the plan brings the tip within {} mm of the plate's swept volume",
                                m_profile.limits.minTissueClearanceMm + kModelAllowanceMm));
            return;
        }
        m_hold = 0;
        startHold(engine);
        return;
    }

    // The tracked tip too close to the tissue: this hold goes, and with it the rest of its
    // sweep's way up.
    // Once tripped, the guard re-arms when the tip is clear again (the next hold moves it
    // away: the plan is clear of the tissue by the model's allowance).
    const double tipClearanceMm = s.tissue.valid && s.tipValid ? clearanceMm(s.tissue, s.tipMm)
                                                                : std::numeric_limits<double>::infinity();
    if (m_guardTripped && tipClearanceMm >= m_profile.limits.minTissueClearanceMm)
        m_guardTripped = false;
    if (!m_guardTripped && tipClearanceMm < m_profile.limits.minTissueClearanceMm) {
        m_guardTripped = true;
        dropHold(engine, "the tracked tip came within");
        return;
    }

    // Every telemetry frame since the last tick, however many ticks a busy machine lost: the
    // measured pressures smoothed over about 30 ms (three frames), their extreme on the way
    // into the hold (the pump's overshoot, which the stacks' play follows), and, while
    // averaging, their sum over the frames taken during it.
    const Eigen::Vector3d &target = m_plan[m_hold].pressuresKPa;
    for (const auto &[time, kPa] : engine.pressureHistory()) {
        if (time <= m_lastTelemetry)
            continue;
        const double dt = m_lastTelemetry.count() > 0 ? devices::seconds(time - m_lastTelemetry) : 0.0;
        m_lastTelemetry = time;
        m_smoothedKPa += (kPa - m_smoothedKPa) * (1.0 - std::exp(-dt / 0.03));
        if (m_phase == Phase::Moving || m_phase == Phase::Settling) {
            for (int i = 0; i < 3; ++i)
                m_extremeKPa(i) = target(i) >= m_fromKPa(i) ? std::max(m_extremeKPa(i), m_smoothedKPa(i))
                                                              : std::min(m_extremeKPa(i), m_smoothedKPa(i));
        } else if (m_phase == Phase::Averaging && devices::seconds(time) - m_startS >= m_phaseStartS - 1e-9) {
            m_pressureSum += kPa;
            ++m_pressureFrames;
        }
    }
    switch (m_phase) {
    case Phase::Moving: {
        const bool arrived = target.isZero()
                                 ? engine.ventDone() && s.measuredKPa.maxCoeff() < kDeflatedBelowKPa
                                 : (s.setpointKPa - target).cwiseAbs().maxCoeff() < 1e-9
                                       && (s.measuredKPa - target).cwiseAbs().maxCoeff() <= m_timing.pressureToleranceKPa;
        if (arrived) {
            m_phase = Phase::Settling;
            m_phaseStartS = m_benchTimeS;
        } else if (m_benchTimeS - m_holdStartS > m_timing.maxHoldS) {
            int worst = 0;
            (s.measuredKPa - target).cwiseAbs().maxCoeff(&worst);
            fail(engine, format("{} did not settle in {} s: chamber {} at {} kPa", holdName(), m_timing.maxHoldS,
                                worst + 1, s.measuredKPa(worst)));
        }
        return;
    }
    case Phase::Settling:
        // A vent runs on until the syringes are empty: give it longer.
        if (m_benchTimeS - m_phaseStartS >= m_timing.settleS + (target.isZero() ? 0.5 : 0.0)) {
            m_phase = Phase::Averaging;
            m_averagedAgain = false;
            startAveraging();
        }
        return;
    case Phase::Averaging: {
        if (newFrame(s, t, fresh))
            m_holdTips.push_back(m_baseToTracker * s.tipMm);
        const int frames = int(m_holdTips.size());
        const double averageS = target.isZero() ? std::max(m_timing.averageS, m_timing.ventedAverageS) : m_timing.averageS;
        if (m_benchTimeS - m_phaseStartS >= averageS && frames >= m_timing.minFrames && m_pressureFrames > 0) {
            // Judged by its frames, not the clock: a tip that still moved, or frames spread
            // wider than a tracker's noise, is averaged again, and a hold that stays so ends the run.
            const bool fitted = target.isZero() || target.minCoeff() >= kStictionBelowKPa;
            if (const std::string unsteady = fitted ? unsteadyHold(m_holdTips) : std::string(); !unsteady.empty()) {
                if (m_averagedAgain) {
                    fail(engine, format("{} would not hold steady: {}", holdName(), unsteady));
                    return;
                }
                m_averagedAgain = true;
                m_notes.push_back(format("{}: averaged again, {}", holdName(), unsteady));
                engine.note({{}, "calibration", Severity::Info, "unsteady", m_notes.back(), {}});
                startAveraging();
                return;
            }
            const PlannedHold &h = m_plan[m_hold];
            Eigen::Vector3d tipSum = Eigen::Vector3d::Zero();
            for (const Eigen::Vector3d &tip : m_holdTips)
                tipSum += tip;
            BenchObservation o{m_pressureSum / m_pressureFrames, tipSum / frames, frames, h.group, h.rising};
            o.deflated = h.pressuresKPa.isZero() && s.measuredKPa.maxCoeff() < kDeflatedBelowKPa
                         && o.pressuresKPa.maxCoeff() < kDeflatedBelowKPa;
            // A chamber that did not move has no way in; one that did records its extreme
            // only if it went past the hold (an overshoot).
            for (int i = 0; i < 3; ++i) {
                const double step = h.pressuresKPa(i) - m_fromKPa(i);
                const double past = step >= 0.0 ? m_extremeKPa(i) - o.pressuresKPa(i) : o.pressuresKPa(i) - m_extremeKPa(i);
                if (std::abs(step) > kPlayStillKPa && past > 0.0)
                    o.approachExtremeKPa(i) = m_extremeKPa(i);
            }
            m_observations.push_back(o);
            nextHold(engine);
        } else if (m_benchTimeS - m_phaseStartS > m_timing.maxHoldS + averageS) {
            fail(engine, format("{}: only {} tracker frames in {} s", holdName(), frames,
                                m_benchTimeS - m_phaseStartS));
        }
        return;
    }
    case Phase::Watching:
    case Phase::Done:
    case Phase::Failed:
        return;
    }
}

CalibrationSetup actuatorCalibrationSetup(double maxKPa)
{
    return {[maxKPa](const SweptSurface &) { return actuatorSweepPlan(maxKPa, kCalibrationBiasKPa); },
            HoldTiming::actuator(), 0, "actuator"};
}

CalibrationSetup trackerCalibrationSetup(const devices::BenchProfile &profile, int poses)
{
    const double maxKPa = std::min(kTrackerPoseMaxKPa, profile.limits.maxPressureKPa);
    const double clearMm = profile.limits.minTissueClearanceMm + CalibrationRun::kPoseAllowanceMm;
    return {[poses, maxKPa, clearMm, profile](const SweptSurface &tissue) {
                return trackerPosePlan(poses + poses / 2, maxKPa, kCalibrationBiasKPa, profile, tissue, clearMm);
            },
            HoldTiming::tracker(), std::size_t(poses), "tracker"};
}

namespace {

bool vector3(const QJsonValue &value, Eigen::Vector3d &v)
{
    const QJsonArray a = value.toArray();
    if (a.size() != 3)
        return false;
    for (int i = 0; i < 3; ++i) {
        if (!a[i].isDouble() || !std::isfinite(a[i].toDouble()))
            return false;
        v[i] = a[i].toDouble();
    }
    return true;
}

} // namespace

std::string holdsJson(const std::string &kind, const std::vector<BenchObservation> &holds)
{
    QJsonArray list;
    for (const BenchObservation &o : holds) {
        QJsonArray extreme; // per chamber: a chamber's extreme may be unrecorded (NaN) alone
        for (int i = 0; i < 3; ++i)
            extreme.append(std::isfinite(o.approachExtremeKPa[i]) ? QJsonValue(o.approachExtremeKPa[i]) : QJsonValue());
        list.append(QJsonObject{{QStringLiteral("pressuresKPa"), vectorJson(o.pressuresKPa)},
                                {QStringLiteral("tipTrackerMm"), vectorJson(o.tipTrackerMm)},
                                {QStringLiteral("frames"), o.frames},
                                {QStringLiteral("group"), o.group},
                                {QStringLiteral("rising"), o.rising},
                                {QStringLiteral("approachExtremeKPa"), extreme},
                                {QStringLiteral("deflated"), o.deflated}});
    }
    const QJsonObject root{{QStringLiteral("kind"), QString::fromStdString(kind)}, {QStringLiteral("holds"), list}};
    return QJsonDocument(root).toJson(QJsonDocument::Compact).toStdString();
}

Result<RecordedHolds> holdsFromJson(const std::string &json)
{
    QJsonParseError parseError{};
    const QJsonDocument document = QJsonDocument::fromJson(QByteArray::fromStdString(json), &parseError);
    if (parseError.error != QJsonParseError::NoError || !document.isObject())
        return Error{"the calibration's holds are not a JSON object"};
    const QJsonObject root = document.object();
    RecordedHolds out;
    out.kind = root.value(QLatin1String("kind")).toString().toStdString();
    if (out.kind != "actuator" && out.kind != "tracker")
        return Error{"the calibration's kind " + quote(out.kind) + " is not actuator or tracker"};
    const QJsonArray list = root.value(QLatin1String("holds")).toArray();
    for (qsizetype k = 0; k < list.size(); ++k) {
        const QJsonObject h = list[k].toObject();
        BenchObservation o;
        const QJsonArray extreme = h.value(QLatin1String("approachExtremeKPa")).toArray();
        bool ok = vector3(h.value(QLatin1String("pressuresKPa")), o.pressuresKPa)
                  && vector3(h.value(QLatin1String("tipTrackerMm")), o.tipTrackerMm)
                  && h.value(QLatin1String("frames")).isDouble() && h.value(QLatin1String("group")).isDouble()
                  && h.value(QLatin1String("rising")).isBool() && h.value(QLatin1String("deflated")).isBool()
                  && extreme.size() == 3;
        for (int i = 0; ok && i < 3; ++i) {
            ok = extreme[i].isNull() || (extreme[i].isDouble() && std::isfinite(extreme[i].toDouble()));
            o.approachExtremeKPa[i] = extreme[i].isNull() ? std::numeric_limits<double>::quiet_NaN() : extreme[i].toDouble();
        }
        if (!ok)
            return Error{format("the calibration's hold {} is not a complete record", k + 1)};
        o.frames = h.value(QLatin1String("frames")).toInt();
        o.group = h.value(QLatin1String("group")).toInt();
        o.rising = h.value(QLatin1String("rising")).toBool();
        o.deflated = h.value(QLatin1String("deflated")).toBool();
        out.holds.push_back(o);
    }
    return out;
}

} // namespace coil::app
