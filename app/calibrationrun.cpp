// SPDX-License-Identifier: BSD-3-Clause
#include "calibrationrun.h"

#include "controlengine.h"

#include "core/format.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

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
    return group == 0 ? std::string("all chambers together") : format("chamber {} alone", group);
}

} // namespace

std::vector<PlannedHold> actuatorSweepPlan(double maxKPa, double biasKPa)
{
    constexpr double kStictionKPa = 5.0;
    std::vector<PlannedHold> plan;
    // All together: the stiction band in 1 kPa steps, then at most 3 kPa apart.
    std::vector<double> levels{1.0, 2.0, 3.0, 4.0};
    for (double p : steps(kStictionKPa, maxKPa, stepCount(kStictionKPa, maxKPa, 3.0)))
        levels.push_back(p);
    for (double p : levels)
        plan.push_back({Eigen::Vector3d::Constant(p), 0, true});
    for (auto p = levels.rbegin() + 1; p != levels.rend(); ++p)
        plan.push_back({Eigen::Vector3d::Constant(*p), 0, false});
    // Each alone, the others at the bias, at most 4 kPa apart.
    const std::vector<double> single = steps(biasKPa, maxKPa, stepCount(biasKPa, maxKPa, 4.0));
    for (int chamber = 0; chamber < 3; ++chamber) {
        for (std::size_t i = 0; i < single.size(); ++i) {
            Eigen::Vector3d p = Eigen::Vector3d::Constant(biasKPa);
            p(chamber) = single[i];
            plan.push_back({p, chamber + 1, true});
        }
        for (std::size_t i = single.size() - 1; i-- > 0;) {
            Eigen::Vector3d p = Eigen::Vector3d::Constant(biasKPa);
            p(chamber) = single[i];
            plan.push_back({p, chamber + 1, false});
        }
    }
    return plan;
}

std::vector<PlannedHold> trackerPosePlan(int poses, double maxKPa, double biasKPa, std::uint64_t seed,
                                         const devices::NominalModel &model, const SweptSurface &tissue,
                                         double clearMm)
{
    std::mt19937_64 rng(seed ^ 0x747261636b6572ull);
    std::uniform_real_distribution<double> pressure(biasKPa, maxKPa);
    std::vector<Eigen::Vector3d> candidates, tips;
    for (int n = 0; n < 40 * std::max(poses, 1); ++n) {
        const Eigen::Vector3d p(pressure(rng), pressure(rng), pressure(rng));
        const Eigen::Vector3d tip = modelTipMm(model, p);
        if (tissue.valid && clearanceMm(tissue, tip) < clearMm)
            continue;
        candidates.push_back(p);
        tips.push_back(tip);
    }
    // Farthest-point selection: each pose is the candidate farthest from those chosen.
    std::vector<PlannedHold> plan;
    std::vector<double> nearest(candidates.size(), std::numeric_limits<double>::infinity());
    std::size_t next = 0;
    while (!candidates.empty() && int(plan.size()) < poses) {
        plan.push_back({candidates[next], int(plan.size()), true});
        const Eigen::Vector3d chosen = tips[next];
        for (std::size_t i = 0; i < candidates.size(); ++i)
            nearest[i] = std::min(nearest[i], (tips[i] - chosen).norm());
        next = std::size_t(std::max_element(nearest.begin(), nearest.end()) - nearest.begin());
        if (nearest[next] == 0.0)
            break; // every candidate is taken
    }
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
            out.notes.push_back(format("{}: stopped below {} {} {} kPa: from there on the model puts the tip within "
                                       "{} mm of the plate's swept volume",
                                       groupName(hold.group), hold.pressuresKPa(0), hold.pressuresKPa(1),
                                       hold.pressuresKPa(2), clearMm));
        }
    }
    return out;
}

CalibrationRun::CalibrationRun(PlanMaker plan, const devices::BenchProfile &profile, HoldTiming timing)
    : m_makePlan(std::move(plan))
    , m_profile(profile)
    , m_timing(timing)
    , m_baseToTracker(profile.trackerToBase.inverse())
{
}

std::string CalibrationRun::holdName() const
{
    const PlannedHold &h = m_plan[m_hold];
    return format("hold {} of {} ({}, {} {} {} kPa)", m_hold + 1, m_plan.size(), groupName(h.group),
                  h.pressuresKPa(0), h.pressuresKPa(1), h.pressuresKPa(2));
}

void CalibrationRun::fail(ControlEngine &engine, const std::string &why)
{
    m_failure = why;
    m_phase = Phase::Failed;
    engine.note({{}, "calibration", Severity::Warning, "calibration-failed", why, {}});
}

void CalibrationRun::startHold(ControlEngine &engine)
{
    if (Status s = engine.requestSetpoints(m_plan[m_hold].pressuresKPa); !s) {
        fail(engine, holdName() + ": " + s.error());
        return;
    }
    m_phase = Phase::Moving;
    m_holdStartS = m_benchTimeS;
}

void CalibrationRun::nextHold(ControlEngine &engine)
{
    if (++m_hold >= m_plan.size()) {
        m_phase = Phase::Done;
        return;
    }
    startHold(engine);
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
        if (!fresh || !plateKnown)
            return;
        m_clearanceChecked = s.tissue.valid;
        const auto model = devices::nominalModel(m_profile);
        if (!model) {
            fail(engine, model.error());
            return;
        }
        ClearedPlan cleared = clearOfTissue(m_makePlan(s.tissue), model.value(), s.tissue,
                                            m_profile.limits.minTissueClearanceMm + kModelAllowanceMm);
        m_plan = std::move(cleared.holds);
        m_notes = std::move(cleared.notes);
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
    if (s.tissue.valid && s.tipValid && clearanceMm(s.tissue, s.tipMm) < m_profile.limits.minTissueClearanceMm) {
        const PlannedHold here = m_plan[m_hold];
        m_notes.push_back(format("{}: the tracked tip came within {} mm of the plate's swept volume; the sweep "
                                 "went no higher",
                                 holdName(), m_profile.limits.minTissueClearanceMm));
        engine.note({{}, "calibration", Severity::Warning, "clearance", m_notes.back(), {}});
        m_plan.erase(std::remove_if(m_plan.begin() + std::ptrdiff_t(m_hold) + 1, m_plan.end(),
                                    [&](const PlannedHold &h) { return h.group == here.group && h.rising; }),
                     m_plan.end());
        m_plan.erase(m_plan.begin() + std::ptrdiff_t(m_hold));
        if (m_hold >= m_plan.size()) {
            m_phase = Phase::Done;
            return;
        }
        startHold(engine);
        return;
    }

    const Eigen::Vector3d &target = m_plan[m_hold].pressuresKPa;
    switch (m_phase) {
    case Phase::Moving: {
        const bool arrived = (s.setpointKPa - target).cwiseAbs().maxCoeff() < 1e-9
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
        if (m_benchTimeS - m_phaseStartS >= m_timing.settleS) {
            m_phase = Phase::Averaging;
            m_phaseStartS = m_benchTimeS;
            m_tipSum.setZero();
            m_pressureSum.setZero();
            m_frames = 0;
            m_pressureTicks = 0;
        }
        return;
    case Phase::Averaging: {
        m_pressureSum += s.measuredKPa;
        ++m_pressureTicks;
        // A new tracker frame: its capture time moved on.
        const double frameS = t - s.trackerAgeMs / 1000.0;
        if (fresh && frameS > m_lastFrameS + 1e-6) {
            m_lastFrameS = frameS;
            m_tipSum += m_baseToTracker * s.tipMm;
            ++m_frames;
        }
        if (m_benchTimeS - m_phaseStartS >= m_timing.averageS && m_frames >= m_timing.minFrames) {
            const PlannedHold &h = m_plan[m_hold];
            m_observations.push_back(
                {m_pressureSum / m_pressureTicks, m_tipSum / m_frames, m_frames, h.group, h.rising});
            nextHold(engine);
        } else if (m_benchTimeS - m_holdStartS > m_timing.maxHoldS + m_timing.averageS + 2.0) {
            fail(engine, format("{}: only {} tracker frames in {} s", holdName(), m_frames,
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

CalibrationRun::PlanMaker actuatorPlanMaker(double maxKPa)
{
    return [maxKPa](const SweptSurface &) { return actuatorSweepPlan(maxKPa, kCalibrationBiasKPa); };
}

Result<CalibrationRun::PlanMaker> trackerPlanMaker(const devices::BenchProfile &profile, int poses,
                                                   std::uint64_t seed)
{
    auto model = devices::nominalModel(profile);
    if (!model)
        return Error{model.error()};
    const double maxKPa = std::min(kTrackerPoseMaxKPa, profile.limits.maxPressureKPa);
    const double clearMm = profile.limits.minTissueClearanceMm + CalibrationRun::kModelAllowanceMm;
    return CalibrationRun::PlanMaker(
        [poses, maxKPa, clearMm, seed, nominal = model.value()](const SweptSurface &tissue) {
            return trackerPosePlan(poses, maxKPa, kCalibrationBiasKPa, seed, nominal, tissue, clearMm);
        });
}

} // namespace coil::app
