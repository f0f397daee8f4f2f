// SPDX-License-Identifier: BSD-3-Clause
#include "planner.h"

#include "format.h"

#include <algorithm>
#include <cmath>

namespace coil {

Result<PathPlanner> PathPlanner::create(const BalloonModel &balloon, const Kinematics &kinematics,
                                        const PlannerConfig &config)
{
    if (!(config.gain > 0.0 && config.gain < 1.0))
        return Error{format("planner gain must be in (0, 1), got {}", config.gain)};
    if (!(config.goalToleranceMm > 0.0) || !std::isfinite(config.goalToleranceMm))
        return Error{format("planner goalToleranceMm must be positive, got {}",
                            config.goalToleranceMm)};
    if (!(config.tipFilterWeight > 0.0 && config.tipFilterWeight <= 1.0))
        return Error{format("planner tipFilterWeight must be in (0, 1], got {}",
                            config.tipFilterWeight)};
    if (!(config.dls.maxStepMm > 0.0) || !(config.dls.singularThreshold > 0.0)
        || !(config.dls.maxDamping >= 0.0))
        return Error{"planner dls settings must be positive (maxStepMm, singularThreshold, maxDamping)"};
    if (config.firstGoalSettleSteps < 1)
        return Error{format("planner firstGoalSettleSteps must be at least 1, got {}",
                            config.firstGoalSettleSteps)};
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
    const double maxKPa = m_balloon.params().maxPressureKPa;
    for (int i = 0; i < 3; ++i) {
        const double p = in.pressuresKPa(i);
        if (!std::isfinite(p) || p < 0.0 || p > maxKPa)
            return Error{format("chamber {} pressure {} kPa is outside 0 to {} kPa", i + 1, p,
                                maxKPa)};
    }

    Eigen::Vector3d q;
    for (int i = 0; i < 3; ++i)
        q(i) = m_balloon.lengthMmClamped(in.pressuresKPa(i));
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
        out.state.offsetMm += m_config.tipFilterWeight * (offset - out.state.offsetMm);
    }
    out.estimatedTipMm = modelTipMm + out.state.offsetMm;

    const Eigen::Vector3d error = goal - out.estimatedTipMm;
    out.errorMm = (goal - in.measuredTipMm).norm();
    out.filteredErrorMm = error.norm();
    out.pressureSetpointsKPa = in.pressuresKPa;

    const int settle = out.state.goalIndex == 0 ? std::max(1, m_config.firstGoalSettleSteps) : 1;
    out.state.stepsWithin = out.filteredErrorMm < m_config.goalToleranceMm ? out.state.stepsWithin + 1 : 0;
    if (out.state.stepsWithin >= settle) {
        out.state.stepsWithin = 0;
        out.goalReached = true;
        ++out.state.goalIndex;
        out.finished = out.state.goalIndex == in.goalsMm.size();
        return out;
    }

    const Eigen::Vector3d qMin = Eigen::Vector3d::Constant(m_balloon.minLengthMm());
    const Eigen::Vector3d qMax = Eigen::Vector3d::Constant(m_balloon.maxLengthMm());
    const DlsStep dls = dampedLeastSquaresStep(jacobian, m_config.gain * error, q, qMin, qMax,
                                               m_config.dls);
    out.chamberAtLimit = dls.atLimit;
    for (int i = 0; i < 3; ++i)
        out.pressureSetpointsKPa(i) = m_balloon.pressureKPaClamped(q(i) + dls.deltaMm(i));
    return out;
}

} // namespace coil
