// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "core/model/adaptation.h"
#include "core/model/balloon.h"
#include "core/model/dls.h"
#include "core/model/kinematics.h"
#include "core/result.h"

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <limits>
#include <span>

namespace coil {

/// The tracker rate at which the step counts of schema-1 profiles are converted to times:
/// the Aurora's 40 Hz (devices/README.md, "Schema 1 profiles").
inline constexpr double kNominalTrackerRateHz = 40.0;

/// The fraction of the way a first-order lag with time constant `timeConstantS` goes in
/// `dtS`: 1 − exp(−dt/τ); 1 for τ = 0 (no lag).
double stepFraction(double timeConstantS, double dtS);
/// The weight of a new reading in the offset estimator, for its time constant at the
/// nominal rate (kNominalTrackerRateHz) and the time `dtS` since the reading before:
/// 1 − exp(−√(dt·dt₀)/τ), dt₀ = 1/40 s; 1 for τ = 0. It is the steady-state Kalman gain
/// of an offset that wanders slowly, read with noise of a fixed size per frame: the gain
/// goes as √dt, so the estimate's lag is τ·√(dt/dt₀) — τ at 40 Hz, τ·√2 at 20 Hz — and
/// a slower tracker's fewer readings are averaged over longer (noise ∝ (dt/dt₀)^¼ instead
/// of (dt/dt₀)^½ with a fixed time constant), the best trade of noise against lag.
double offsetFilterWeight(double timeConstantS, double dtS);
/// The time constant whose stepFraction over one frame at `rateHz` is `fraction`, in (0, 1]:
/// τ = −1/(f·ln(1 − w)); 0 for w = 1. The inverse of stepFraction, for converting
/// per-frame weights and gains.
double timeConstantOfStepFraction(double fraction, double rateHz);

/// Tuning of the path-tracing loop (paper, Algorithm 1). Every setting is a time or a
/// speed, not a count of steps: the loop steps once per tracker frame, and trackers run at
/// 20 to 60 Hz, so that a count of frames would mean a different time on each.
struct PlannerConfig {
    /// The error e closes as a first-order lag with this time constant: each step moves by
    /// Δq = k J⁺ e with k = 1 − exp(−dt/τ). 0.036 s is k = 0.5 at 40 Hz. The step acts
    /// on the model's tip at the commanded lengths, which has no tracker latency, so that
    /// the larger k of a slow tracker (0.75 at 20 Hz) does not make the loop ring.
    double gainTimeConstantS = 0.025 / 0.69314718055994530942;
    /// ε: a goal counts as reached when the estimated tip is closer than this. The 500 path
    /// points lie ~0.16 mm apart, closer than the tracker's noise, so the test is made on a
    /// filtered estimate rather than a single reading (DESIGN.md).
    double goalToleranceMm = 0.3;
    /// Time constant of the estimator at the nominal 40 Hz, for a reading of the adaptation's
    /// readingNoiseMm; 0 is no filtering. With the adaptation and a tracker that gives each
    /// reading's noise σ, out of the stiction band, it is scaled by σ / readingNoiseMm (a
    /// quarter to four times): the steady-state Kalman gain goes as 1/σ. A reading
    /// enters with weight offsetFilterWeight(τ, dt): 1 − exp(−dt/τ) at 40 Hz, and a time
    /// constant of τ·√(40 Hz/f) at f (for the default 0.058 s: 0.082 s at 20 Hz, 0.047 s at
    /// 60 Hz; for sim.json's 0.404 s: 0.57 s and 0.33 s). What is filtered is the offset between the reading and the nominal
    /// model's tip at the commanded lengths: it changes slowly (model error), while the tip
    /// itself moves, so heavy filtering costs no lag in following the path.
    double tipFilterTimeConstantS = 0.058;
    /// How long the estimate must stay within ε before the first goal counts as reached
    /// (0: at once); time outside ε meanwhile counts against it. The approach from rest crosses the stiction band, where the model is
    /// far off; settling on the first goal lets the estimate catch up before the path is
    /// timed (the paper too starts measuring once the first point is reached).
    double firstGoalSettleS = 0.0;
    /// The fastest any one chamber's length is changed (the step is scaled down to
    /// speed × dt); 20 mm/s is 0.5 mm a step at 40 Hz.
    double maxChamberSpeedMmPerS = 20.0;
    /// Damping of the least-squares step; its maxStepMm is set on each step from
    /// maxChamberSpeedMmPerS.
    DlsConfig dls;
    /// The model's online adaptation (adaptation.h). Off: the nominal model with the
    /// offset low-passed at tipFilterTimeConstantS.
    AdaptationConfig adaptation;
};

/// What the planner carries from one step to the next. Value type: the caller keeps it.
struct PlannerState {
    std::size_t goalIndex = 0;
    /// The model's estimated error: per-chamber gains and shifts, and the tip offset
    /// (reading − model tip), primed by the first reading.
    ModelEstimate model;
    /// With the adaptation on: the readings' residual from the adapted model's tip where
    /// the stacks were at each reading's capture, low-passed as the offset filter does
    /// (tipFilterTimeConstantS): on the curve of the pressures measured then (followMm),
    /// and of the set points then (lagFollowMm). followMm holds what the model cannot (the
    /// stacks' lag behind their pressures, what of the model error is still being learnt)
    /// and is what the loop closes on: the pumps' lag is not in it, so that it does not
    /// feed back (it made the loop swing on a late tracker). lagFollowMm holds the pumps'
    /// lag besides: a goal counts only while the two differ by less than 0.3 mm, where the
    /// pumps have delivered, not where the set points alone would put the tip (a pump that
    /// cannot deliver reaches nothing).
    Eigen::Vector3d followMm = Eigen::Vector3d::Zero();
    Eigen::Vector3d lagFollowMm = Eigen::Vector3d::Zero();
    /// The stacks' lengths through their play (BalloonParams::playMm), and the way each was
    /// last driven (+1 out, −1 in, 0 not yet): a reversal first takes up the play.
    Eigen::Vector3d stackMm = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
    std::array<int, 3> driven{};
    bool within = false;  ///< the last step was within ε of the current goal
    double withinS = 0.0; ///< time within ε less time outside since (not below 0)
    /// The stacks' lengths at the last steps (their time on a clock that sums the steps'
    /// dtS), and how far each stood from its set point's curve in its play: a reading is
    /// compared with the model where the stacks were when it was captured, not where they
    /// are now (PlannerInput::readingAgeS).
    struct StackSample {
        double clockS = 0.0;
        Eigen::Vector3d stackMm = Eigen::Vector3d::Zero();
        Eigen::Vector3d inPlayMm = Eigen::Vector3d::Zero(); ///< stack − curve
    };
    static constexpr std::size_t kStackHistory = 16; ///< 0.27 s at 60 Hz: past the longest tracker timeout (250 ms)
    std::array<StackSample, kStackHistory> stackHistory{};
    std::size_t stackSamples = 0; ///< how many of stackHistory are filled
    std::size_t stackNext = 0;    ///< where the next goes (a ring: the newest is just before it)
    double clockS = 0.0;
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
    /// The time since the last step (since the reading before this one), in seconds: the
    /// filter's weight, the gain and the settling are reckoned from it. Not given (NaN) is
    /// an error, not a guess.
    double dtS = std::numeric_limits<double>::quiet_NaN();
    /// The chambers' measured pressures when the reading was captured (the tracker's
    /// latency before now), which the reading is compared with (the stacks then on their
    /// curve at these pressures, as far into their play as they were): the pumps' lag then
    /// is not taken for model error. NaN: the set points then.
    Eigen::Vector3d capturePressuresKPa = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
    /// The tracker's noise for this reading (its RMS), mm; NaN: the adaptation's default.
    double readingNoiseMm = std::numeric_limits<double>::quiet_NaN();
    /// How long before this step the reading was captured (the tracker's latency), s. The
    /// reading is compared with the model's tip where the stacks were then, so that the
    /// offset carries the model's error and not the tip's motion over the latency (a Smith
    /// predictor: the loop then closes on the model, without the tracker's delay). 0 or NaN:
    /// the stacks now.
    double readingAgeS = 0.0;
    /// The model's adaptation takes no reading (its estimate only ages): while the operator
    /// jogs, the model does not change under their hands, and a released key stops the tip
    /// where the estimate was.
    bool freezeModel = false;
};

/// Outputs of one step.
struct PlannerStep {
    Eigen::Vector3d pressureSetpointsKPa = Eigen::Vector3d::Zero(); ///< P_{i+1}; equal to P_i on a goal advance
    PlannerState state;                   ///< carries the new goal index
    /// r̂ = model tip + filtered offset: with the adaptation, the tip the set points make,
    /// the pumps' lag apart (PlannerState::followMm), which the step closes on.
    Eigen::Vector3d estimatedTipMm = Eigen::Vector3d::Zero();
    bool goalReached = false;             ///< this step advanced past a goal
    bool finished = false;                ///< every goal has been reached
    /// The reading's outcome in the model's adaptation; Lost: the innovation has stayed too
    /// large, the model no longer follows the robot (the caller stops: HOLD).
    UpdateOutcome adaptation = UpdateOutcome::Frozen;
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
    const AdaptedModel &model() const { return m_model; }
    /// The state a run starts from: the goal test fresh, the model's estimate at its prior.
    PlannerState initialState() const;

    /// The message of an error names the bad input (goal index, chamber, dtS, value).
    Result<PlannerStep> step(const PlannerInput &input) const;
    /// The tip as the last step estimated it (its PlannerStep::estimatedTipMm): the model
    /// through the stacks, which stand in their play (not at the set points' curve: after a
    /// reversal the set points jump the play, the stacks do not), and the follow filter;
    /// before a first step, the model's tip at the set points.
    Eigen::Vector3d estimatedTipMm(const PlannerState &state, const Eigen::Vector3d &setpointsKPa) const;

private:
    PathPlanner(const BalloonModel &balloon, const Kinematics &kinematics,
                const PlannerConfig &config);
    /// tipFilterTimeConstantS for this reading: scaled by its noise (PlannerConfig).
    double followTimeConstantS(const PlannerInput &in) const;

    BalloonModel m_balloon;
    Kinematics m_kinematics;
    PlannerConfig m_config;
    AdaptedModel m_model;
};

} // namespace coil
