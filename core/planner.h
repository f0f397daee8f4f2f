// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "balloon.h"
#include "dls.h"
#include "kinematics.h"
#include "result.h"

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <span>

namespace coil {

/// Tuning of the path-tracing loop (paper, Algorithm 1).
struct PlannerConfig {
    double gain = 0.5;              ///< k < 1 in Δq = k J⁺ e
    /// ε: a goal counts as reached when the estimated tip is closer than this. The 500 path
    /// points lie ~0.16 mm apart, closer than the tracker's noise, so the test is made on a
    /// filtered estimate rather than a single reading (DESIGN.md).
    double goalToleranceMm = 0.3;
    /// Weight of a new reading in the estimator, in (0, 1]; 1 is no filtering. What is
    /// filtered is the offset between the reading and the nominal model's tip at the
    /// commanded lengths: it changes slowly (model error), while the tip itself moves,
    /// so heavy filtering costs no lag in following the path.
    double tipFilterWeight = 0.35;
    /// Steps in a row within ε before the first goal counts as reached. The approach from
    /// rest crosses the stiction band, where the model is far off; settling on the first
    /// goal lets the estimate catch up before the path is timed (the paper too starts
    /// measuring once the first point is reached).
    int firstGoalSettleSteps = 1;
    DlsConfig dls;
};

/// What the planner carries from one step to the next. Value type: the caller keeps it.
struct PlannerState {
    std::size_t goalIndex = 0;
    Eigen::Vector3d offsetMm = Eigen::Vector3d::Zero(); ///< filtered reading − model tip
    bool filterPrimed = false;
    int stepsWithin = 0; ///< consecutive steps within ε of the current goal
};

/// Inputs of one step, all in the base frame {B}.
struct PlannerInput {
    std::span<const Eigen::Vector3d> goalsMm; ///< the discretized path g
    Eigen::Vector3d measuredTipMm;            ///< r, the tracker's tool-tip reading
    Eigen::Vector3d pressuresKPa;             ///< the current chamber set points P_i
    PlannerState state;
    /// In contact the reading is held back by the surface: that is deflection, not model
    /// error, and must not enter the offset (or the loop would push ever harder). The
    /// estimate then stays where the model puts the tip, and reading − estimate is the
    /// SBA's deflection.
    bool holdOffset = false;
};

/// Outputs of one step.
struct PlannerStep {
    Eigen::Vector3d pressureSetpointsKPa; ///< P_{i+1}; equal to P_i on a goal advance
    PlannerState state;                   ///< carries the new goal index
    Eigen::Vector3d estimatedTipMm;       ///< r̂ = model tip + filtered offset
    bool goalReached = false;             ///< this step advanced past a goal
    bool finished = false;                ///< every goal has been reached
    double errorMm = 0.0;                 ///< |g_n − r| of the raw reading
    double filteredErrorMm = 0.0;         ///< |g_n − r̂| of the filtered estimate
    std::array<bool, 3> chamberAtLimit{};
};

/// Algorithm 1 as a pure step function: no clock, no thread, no device. With e = g_n − r̂
/// (r̂ the estimated tip: the nominal model's tip at the current lengths plus the filtered
/// offset of the readings from it), a goal is reached when |e| < ε and the next one taken; otherwise
/// the chamber lengths q = ℓ(P) move by Δq = k J⁺ e (damped least squares, clamped, with
/// chamber limits) and the new set points are P(q + Δq) by the inverse balloon model.
class PathPlanner {
public:
    static Result<PathPlanner> create(const BalloonModel &balloon, const Kinematics &kinematics,
                                      const PlannerConfig &config);

    const PlannerConfig &config() const { return m_config; }

    /// The message of an error names the bad input (goal index, chamber, value).
    Result<PlannerStep> step(const PlannerInput &input) const;

private:
    PathPlanner(const BalloonModel &balloon, const Kinematics &kinematics,
                const PlannerConfig &config);

    BalloonModel m_balloon;
    Kinematics m_kinematics;
    PlannerConfig m_config;
};

} // namespace coil
