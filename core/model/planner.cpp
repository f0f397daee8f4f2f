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
// The least step the other way that reverses a chamber through its play.
constexpr double kReversalMm = 0.01;
// How far the pumps' lag behind the set points may hold the tip from where the set points
// put it (PlannerState::lagFollowMm − followMm) for a goal to count: 2.5 ε of the default
// profile. As tight as ε, goals waited out the pumps' lag in every ramp (106 skipped over
// 120 random benches, against 13).
constexpr double kMaxPumpLagMm = 0.3;
// How far the follow filter's time constant is scaled by the reading's noise
// (PathPlanner::followTimeConstantS): a quarter to four times the profile's.
constexpr double kMinFollowScale = 0.25;
constexpr double kMaxFollowScale = 4.0;

void rememberStacks(PlannerState &s, const Eigen::Vector3d &stackMm, const Eigen::Vector3d &curveMm)
{
    s.stackHistory[s.stackNext] = {s.clockS, stackMm, stackMm - curveMm};
    s.stackNext = (s.stackNext + 1) % PlannerState::kStackHistory;
    s.stackSamples = std::min(s.stackSamples + 1, PlannerState::kStackHistory);
}

// The stacks at clock time t, between the two steps around it; the oldest remembered if t
// is before it.
PlannerState::StackSample stacksAt(const PlannerState &s, double t)
{
    constexpr std::size_t n = PlannerState::kStackHistory;
    const auto at = [&](std::size_t back) -> const PlannerState::StackSample & {
        return s.stackHistory[(s.stackNext + n - 1 - back) % n];
    };
    for (std::size_t back = 0; back + 1 < s.stackSamples; ++back) {
        const auto &newer = at(back);
        const auto &older = at(back + 1);
        if (t >= older.clockS) {
            const double span = newer.clockS - older.clockS;
            const double w = span > 0.0 ? std::clamp((t - older.clockS) / span, 0.0, 1.0) : 1.0;
            return {t, older.stackMm + w * (newer.stackMm - older.stackMm),
                    older.inPlayMm + w * (newer.inPlayMm - older.inPlayMm)};
        }
    }
    return at(s.stackSamples - 1);
}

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
    , m_model(balloon, kinematics, config.adaptation)
{
}

PlannerState PathPlanner::initialState() const
{
    PlannerState s;
    s.model = ModelEstimate(m_config.adaptation);
    return s;
}

Eigen::Vector3d PathPlanner::estimatedTipMm(const PlannerState &s, const Eigen::Vector3d &setpointsKPa) const
{
    if (!s.stackMm.allFinite())
        return m_model.tipMm(s.model, setpointsKPa);
    Eigen::Vector3d tipMm;
    Eigen::Matrix3d jacobian;
    m_model.tipAtLengths(s.model, s.stackMm, tipMm, jacobian);
    return m_config.adaptation.enabled ? Eigen::Vector3d(tipMm + s.followMm) : tipMm;
}

double PathPlanner::followTimeConstantS(const PlannerInput &in) const
{
    const double tau = m_config.tipFilterTimeConstantS;
    const AdaptationConfig &a = m_config.adaptation;
    if (!a.enabled || !std::isfinite(in.readingNoiseMm))
        return tau;
    // In the stiction band what the readings show is the stacks sticking and slipping, not
    // noise: the profile's time constant there.
    for (int i = 0; i < 3; ++i)
        if (in.pressuresKPa(i) < m_balloon.stictionBandKPa(i, a.stictionBelowKPa))
            return tau;
    // The steady-state Kalman gain of a slowly wandering offset goes as 1/σ: the time constant
    // scales with the reading's noise against the noise it was tuned at.
    const double noiseMm = std::max(in.readingNoiseMm, a.minReadingNoiseMm);
    return tau * std::clamp(noiseMm / a.readingNoiseMm, kMinFollowScale, kMaxFollowScale);
}

Result<PlannerStep> PathPlanner::step(const PlannerInput &in) const
{
    if (in.goalsMm.empty())
        return Error{"the path has no goals"};
    if (in.state.goalIndex >= in.goalsMm.size())
        return Error{format("goal index {} is past the last of {} goals", in.state.goalIndex,
                            in.goalsMm.size())};
    if (!in.goalsMm[in.state.goalIndex].allFinite())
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

    PlannerStep out{.state = in.state};
    ModelEstimate &model = out.state.model;
    const bool adapt = m_config.adaptation.enabled;
    // The adaptation compares a reading with the pressures measured when it was captured;
    // the offset filter, with the set points, as it was tuned (its lag absorbs the pumps').
    const Eigen::Vector3d capture = adapt && in.capturePressuresKPa.allFinite() ? in.capturePressuresKPa : in.pressuresKPa;
    // The stacks through their play: each stays put until its curve has moved half the play
    // past it.
    const Eigen::Vector3d curve = m_model.lengthsMm(model, in.pressuresKPa);
    Eigen::Vector3d play;
    for (int i = 0; i < 3; ++i) {
        play(i) = m_balloon.playMm(i, in.pressuresKPa(i));
        const double was = out.state.stackMm(i);
        out.state.stackMm(i) = std::isfinite(was) ? std::clamp(was, curve(i) - 0.5 * play(i), curve(i) + 0.5 * play(i))
                                                  : curve(i);
    }
    const Eigen::Vector3d stack = out.state.stackMm;
    out.state.clockS += in.dtS;
    rememberStacks(out.state, stack, curve);

    // The model learns the plant from the pressures measured at the reading's capture (with
    // the adaptation on); what the model still does not explain is low-passed, as the
    // offset filter does: with the adaptation, into followMm and lagFollowMm (PlannerState);
    // without, into the offset, which then carries the whole model error.
    const bool first = !model.primed;
    if (adapt)
        out.adaptation =
            m_model.update(model, in.measuredTipMm, capture, in.readingNoiseMm, in.dtS,
                           !in.holdOffset && !(in.freezeModel && model.primed));
    else
        out.adaptation = in.holdOffset ? UpdateOutcome::Frozen : UpdateOutcome::Used;
    Eigen::Vector3d modelTipMm;
    Eigen::Matrix3d jacobian;
    m_model.tipAtLengths(model, stack, modelTipMm, jacobian);
    const Eigen::Vector3d base = adapt ? modelTipMm : Eigen::Vector3d(modelTipMm - model.offsetMm());
    // The reading against the model where the stacks were when it was captured: on the
    // curve of the set points then, and of the pressures measured then where they are given.
    const double ageS = std::isfinite(in.readingAgeS) && in.readingAgeS > 0.0 ? in.readingAgeS : 0.0;
    const PlannerState::StackSample then = stacksAt(out.state, out.state.clockS - ageS);
    const auto modelTipAt = [&](const Eigen::Vector3d &lengthsMm) {
        Eigen::Vector3d tipMm;
        Eigen::Matrix3d unused;
        m_model.tipAtLengths(model, lengthsMm, tipMm, unused);
        return Eigen::Vector3d(tipMm - (modelTipMm - base));
    };
    const Eigen::Vector3d setpointResidual = in.measuredTipMm - (ageS > 0.0 ? modelTipAt(then.stackMm) : base);
    // Only the adaptation compares with the measured pressures (as `capture` above); without
    // it the two residuals, and so followMm and lagFollowMm, are the same whatever is given.
    const Eigen::Vector3d measuredResidual =
        adapt && in.capturePressuresKPa.allFinite()
            ? Eigen::Vector3d(in.measuredTipMm - modelTipAt(m_model.lengthsMm(model, in.capturePressuresKPa) + then.inPlayMm))
            : setpointResidual;
    const double weight = offsetFilterWeight(followTimeConstantS(in), in.dtS);
    const auto lowPass = [&](Eigen::Vector3d &filtered, const Eigen::Vector3d &residual) {
        if (first || !filtered.allFinite())
            filtered = residual;
        else if (!in.holdOffset)
            filtered += weight * (residual - filtered);
    };
    Eigen::Vector3d follow = adapt ? out.state.followMm : model.offsetMm();
    Eigen::Vector3d lagFollow = adapt ? out.state.lagFollowMm : model.offsetMm();
    lowPass(follow, measuredResidual);
    lowPass(lagFollow, setpointResidual);
    out.estimatedTipMm = base + follow;
    if (adapt) {
        out.state.followMm = follow;
        out.state.lagFollowMm = lagFollow;
    } else {
        model.theta.tail<3>() = lagFollow; // the same: without the adaptation nothing is measured
        model.primed = true;
    }
    out.pressureSetpointsKPa = in.pressuresKPa;

    // The goal test. A goal reached costs the step its motion: stepping on toward the next
    // goal at once was measured (issue 35) to trace 20–40 % faster and to cost accuracy
    // (median 0.12–0.52 → 0.13–0.59 mm over bench_tracking's random benches), since the
    // estimate's lag is then not waited out at any goal.
    const Eigen::Vector3d &goal = in.goalsMm[out.state.goalIndex];
    out.errorMm = (goal - in.measuredTipMm).norm();
    const Eigen::Vector3d error = goal - out.estimatedTipMm;
    out.filteredErrorMm = error.norm();
    // The first goal is settled on for a time; the others count at the first step within ε.
    const double settleS = out.state.goalIndex == 0 ? m_config.firstGoalSettleS : 0.0;
    // Time within ε counts up and time outside counts down (not to 0 at once): the noise of
    // a slow tracker's estimate (each reading weighs more) must not restart the settling at
    // every brief excursion, while an estimate still drifting away never settles.
    // A goal counts where the pumps have delivered: not while their lag keeps the tip more
    // than kMaxPumpLagMm from where the set points put it.
    const bool delivered = (lagFollow - follow).norm() < kMaxPumpLagMm;
    if (out.filteredErrorMm < m_config.goalToleranceMm && delivered) {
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

    const Eigen::Vector3d &q = stack;
    DlsConfig dlsConfig = m_config.dls;
    dlsConfig.maxStepMm = m_config.maxChamberSpeedMmPerS * in.dtS;
    const double gain = stepFraction(m_config.gainTimeConstantS, in.dtS);
    const DlsStep dls = dampedLeastSquaresStep(jacobian, gain * error, q, m_model.minLengthsMm(model),
                                               m_model.maxLengthsMm(model), dlsConfig);
    out.chamberAtLimit = dls.atLimit;
    // The curve to command: the stack moves with it once the play is taken up, so that a
    // chamber driven the way it was last driven leads its stack by half the play, and one
    // reversed jumps the play first. A reversal smaller than kReversalMm is not made (the
    // estimate's noise would chatter the play back and forth).
    Eigen::Vector3d wanted = curve;
    for (int i = 0; i < 3; ++i) {
        const double dq = dls.deltaMm(i);
        const int way = dq > 0.0 ? 1 : dq < 0.0 ? -1 : 0;
        int &driven = out.state.driven[std::size_t(i)];
        if (way == 0 || (driven != 0 && way != driven && std::abs(dq) < kReversalMm))
            continue;
        driven = way;
        wanted(i) = q(i) + dq + 0.5 * play(i) * way;
    }
    out.pressureSetpointsKPa = m_model.pressuresKPa(model, wanted);
    return out;
}

} // namespace coil
