// SPDX-License-Identifier: BSD-3-Clause
#include "core/model/planner.h"

#include "core/format.h"

#include <algorithm>
#include <cmath>

namespace coil {

namespace {

// The longest dt a step takes at face value: the loop holds on tip data older than 100 ms
// (limits.trackerTimeoutMs), so that a longer gap is the first step after a hold.
constexpr double kMaxStepDtS = 1.0;
// Sums of frame intervals are not exact: 29 steps of 25 ms may add up to 0.72499999 s.
constexpr double kSettleSlackS = 1e-9;

} // namespace

double stepFraction(double timeConstantS, double dtS)
{
    if (!(timeConstantS > 0.0))
        return 1.0;
    return -std::expm1(-dtS / timeConstantS);
}

double offsetFilterWeight(double timeConstantS, double dtS)
{
    if (!(timeConstantS > 0.0))
        return 1.0;
    // Steady-state Kalman gain of a slowly wandering offset (a random walk) read with
    // white noise of a fixed size per frame: K ≈ √(q·dt/R), ∝ √dt. As a lag, the time
    // constant is τ·√(dt/dt₀), τ at the nominal dt₀ = 1/40 s.
    return -std::expm1(-std::sqrt(dtS / kNominalTrackerRateHz) / timeConstantS);
}

double timeConstantOfStepFraction(double fraction, double rateHz)
{
    if (fraction >= 1.0)
        return 0.0;
    return -1.0 / (rateHz * std::log1p(-fraction));
}

Result<PathPlanner> PathPlanner::create(const BalloonModel &balloon, const Kinematics &kinematics,
                                        const PlannerConfig &config)
{
    if (!(config.gainTimeConstantS > 0.0) || !std::isfinite(config.gainTimeConstantS))
        return Error{format("planner gainTimeConstantS must be a positive time in s, got {}",
                            config.gainTimeConstantS)};
    if (!(config.goalToleranceMm > 0.0) || !std::isfinite(config.goalToleranceMm))
        return Error{format("planner goalToleranceMm must be positive, got {}",
                            config.goalToleranceMm)};
    if (!(config.tipFilterTimeConstantS >= 0.0) || !std::isfinite(config.tipFilterTimeConstantS))
        return Error{format("planner tipFilterTimeConstantS must be a time of 0 s or more, got {}",
                            config.tipFilterTimeConstantS)};
    if (!(config.firstGoalSettleS >= 0.0) || !std::isfinite(config.firstGoalSettleS))
        return Error{format("planner firstGoalSettleS must be a time of 0 s or more, got {}",
                            config.firstGoalSettleS)};
    if (!(config.maxChamberSpeedMmPerS > 0.0) || !std::isfinite(config.maxChamberSpeedMmPerS))
        return Error{format("planner maxChamberSpeedMmPerS must be positive, got {}",
                            config.maxChamberSpeedMmPerS)};
    if (!(config.dls.singularThreshold > 0.0) || !(config.dls.maxDamping >= 0.0))
        return Error{"planner dls settings must be positive (singularThreshold, maxDamping)"};
    return PathPlanner(balloon, kinematics, config);
}

PathPlanner::PathPlanner(const BalloonModel &balloon, const Kinematics &kinematics,
                         const PlannerConfig &config)
    : m_balloon(balloon), m_kinematics(kinematics), m_config(config)
{
}

Result<PlannerStep> PathPlanner::step(const PlannerInput &in) const
{
    if (in.goalsMm.empty())
        return Error{"the path has no goals"};
    if (in.state.goalIndex >= in.goalsMm.size())
        return Error{format("goal index {} is past the last of {} goals", in.state.goalIndex,
                            in.goalsMm.size())};
    const Eigen::Vector3d &goal = in.goalsMm[in.state.goalIndex];
    if (!goal.allFinite())
        return Error{format("goal {} is not a finite point", in.state.goalIndex)};
    if (!in.measuredTipMm.allFinite())
        return Error{"the tip measurement is not a finite point"};
    if (!(in.dtS > 0.0 && in.dtS <= kMaxStepDtS))
        return Error{format("dtS, the time since the last step, is {} s: not in (0, {}] s", in.dtS,
                            kMaxStepDtS)};
    const double maxKPa = m_balloon.params().maxPressureKPa;
    for (int i = 0; i < 3; ++i) {
        const double p = in.pressuresKPa(i);
        if (!std::isfinite(p) || p < 0.0 || p > maxKPa)
            return Error{format("chamber {} pressure {} kPa is outside 0 to {} kPa", i + 1, p,
                                maxKPa)};
    }

    const Eigen::Vector3d q = m_balloon.lengthsMmClamped(in.pressuresKPa);
    Eigen::Vector3d modelTipMm;
    Eigen::Matrix3d jacobian;
    m_kinematics.toolTipWithJacobian(q, modelTipMm, jacobian);

    PlannerStep out;
    out.state = in.state;
    const Eigen::Vector3d offset = in.measuredTipMm - modelTipMm;
    if (!out.state.filterPrimed || !out.state.offsetMm.allFinite()) {
        out.state.offsetMm = offset;
        out.state.filterPrimed = true;
    } else if (!in.holdOffset) {
        out.state.offsetMm += offsetFilterWeight(m_config.tipFilterTimeConstantS, in.dtS) * (offset - out.state.offsetMm);
    }
    out.estimatedTipMm = modelTipMm + out.state.offsetMm;

    const Eigen::Vector3d error = goal - out.estimatedTipMm;
    out.errorMm = (goal - in.measuredTipMm).norm();
    out.filteredErrorMm = error.norm();
    out.pressureSetpointsKPa = in.pressuresKPa;

    // The first goal is settled on for a time; the others count at the first step within ε.
    const double settleS = out.state.goalIndex == 0 ? m_config.firstGoalSettleS : 0.0;
    // Time within ε counts up and time outside counts down (not to 0 at once): the noise of
    // a slow tracker's estimate (each reading weighs more) must not restart the settling at
    // every brief excursion, while an estimate still drifting away never settles.
    if (out.filteredErrorMm < m_config.goalToleranceMm) {
        if (out.state.within)
            out.state.withinS += in.dtS;
        out.state.within = true;
    } else {
        out.state.within = false;
        out.state.withinS = std::max(0.0, out.state.withinS - in.dtS);
    }
    if (out.state.within && out.state.withinS >= settleS - kSettleSlackS) {
        out.state.within = false;
        out.state.withinS = 0.0;
        out.goalReached = true;
        ++out.state.goalIndex;
        out.finished = out.state.goalIndex == in.goalsMm.size();
        return out;
    }

    const Eigen::Vector3d qMin = m_balloon.minLengthsMm();
    const Eigen::Vector3d qMax = m_balloon.maxLengthsMm();
    DlsConfig dlsConfig = m_config.dls;
    dlsConfig.maxStepMm = m_config.maxChamberSpeedMmPerS * in.dtS;
    const double gain = stepFraction(m_config.gainTimeConstantS, in.dtS);
    const DlsStep dls = dampedLeastSquaresStep(jacobian, gain * error, q, qMin, qMax, dlsConfig);
    out.chamberAtLimit = dls.atLimit;
    out.pressureSetpointsKPa = m_balloon.pressuresKPaClamped(q + dls.deltaMm);
    return out;
}

} // namespace coil
