// SPDX-License-Identifier: BSD-3-Clause
#include "core/model/planner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <vector>

using namespace coil;

namespace {

constexpr double kDt = 1.0 / 40.0; // one frame of a 40 Hz tracker

struct Fixture {
    BalloonModel balloon = BalloonModel::create(BalloonParams{}).value();
    Kinematics kinematics = Kinematics::create(RobotGeometry{}).value();

    PathPlanner planner(PlannerConfig config = {}) const
    {
        return PathPlanner::create(balloon, kinematics, config).value();
    }
    Eigen::Vector3d tipAt(const Eigen::Vector3d &pressures) const
    {
        return kinematics.toolTip(balloon.lengthsMmClamped(pressures)).positionMm;
    }
};

/// The loop with the offset filter alone (the adaptation off), for the filter's own tests.
PlannerConfig offsetFilterConfig()
{
    PlannerConfig config;
    config.adaptation.enabled = false;
    return config;
}

std::vector<Eigen::Vector3d> circle(double radiusMm, double zMm, int n)
{
    std::vector<Eigen::Vector3d> goals;
    for (int i = 0; i < n; ++i) {
        const double a = 2.0 * std::numbers::pi * i / n;
        goals.emplace_back(radiusMm * std::cos(a), radiusMm * std::sin(a), zMm);
    }
    return goals;
}

} // namespace

TEST(Planner, ReachingAGoalAdvancesAndKeepsTheSetpoints)
{
    const Fixture f;
    const Eigen::Vector3d pressures(20.0, 20.0, 20.0);
    const std::vector<Eigen::Vector3d> goals{f.tipAt(pressures), {5.0, 0.0, 40.0}};
    PlannerInput in{goals, goals[0] + Eigen::Vector3d(0.1, 0.0, 0.0), pressures, {}, false, kDt};
    const auto step = f.planner().step(in);
    ASSERT_TRUE(step.ok()) << step.error();
    EXPECT_TRUE(step.value().goalReached);
    EXPECT_FALSE(step.value().finished);
    EXPECT_EQ(step.value().state.goalIndex, 1u);
    EXPECT_EQ(step.value().pressureSetpointsKPa, pressures);
}

TEST(Planner, OtherwiseStepsTowardTheGoal)
{
    const Fixture f;
    const Eigen::Vector3d pressures(20.0, 20.0, 20.0);
    const Eigen::Vector3d start = f.tipAt(pressures);
    const std::vector<Eigen::Vector3d> goals{start + Eigen::Vector3d(2.0, 0.0, 0.0)};
    const auto step = f.planner().step({goals, start, pressures, {}, false, kDt});
    ASSERT_TRUE(step.ok());
    EXPECT_FALSE(step.value().goalReached);
    EXPECT_EQ(step.value().state.goalIndex, 0u);
    const Eigen::Vector3d next = f.tipAt(step.value().pressureSetpointsKPa);
    EXPECT_LT((goals[0] - next).norm(), (goals[0] - start).norm());
    EXPECT_GT(next.x(), start.x());
}

namespace {

/// Runs the planner on a plant equal to its model; returns the true error at each goal.
std::vector<double> traceOnPerfectPlant(const Fixture &f, const PlannerConfig &config,
                                        const std::vector<Eigen::Vector3d> &goals)
{
    const PathPlanner planner = f.planner(config);
    PlannerState state;
    Eigen::Vector3d pressures = Eigen::Vector3d::Zero();
    std::vector<double> errorsMm;
    for (int steps = 0; steps < 20000; ++steps) {
        const auto step = planner.step({goals, f.tipAt(pressures), pressures, state, false, kDt});
        EXPECT_TRUE(step.ok()) << step.error();
        if (!step.ok())
            break;
        if (step.value().goalReached)
            errorsMm.push_back((f.tipAt(pressures) - goals[state.goalIndex]).norm());
        pressures = step.value().pressureSetpointsKPa;
        state = step.value().state;
        if (step.value().finished)
            break;
    }
    return errorsMm;
}

} // namespace

TEST(Planner, TracesAClosedPathOnAPerfectPlantWithinEpsilon)
{
    // GIVEN a 200-point circle inside the workspace, a plant equal to the model, no filter
    const Fixture f;
    PlannerConfig config;
    config.tipFilterTimeConstantS = 0.0; // weight 1
    const auto goals = circle(10.0, 38.0, 200);
    // WHEN the planner runs until it reports the path done
    const auto errors = traceOnPerfectPlant(f, config, goals);
    // THEN every goal was reached, each within ε of the true tip
    ASSERT_EQ(errors.size(), goals.size());
    for (double e : errors)
        EXPECT_LT(e, config.goalToleranceMm);
}

TEST(Planner, FilteredTraceStillReachesEveryGoal)
{
    const Fixture f;
    const auto goals = circle(10.0, 38.0, 200);
    const PlannerConfig config;
    const auto errors = traceOnPerfectPlant(f, config, goals);
    ASSERT_EQ(errors.size(), goals.size());
    // The filtered estimate lags the moving tip, so single goals may be passed a little
    // beyond ε; on the whole the true tip stays within it.
    double sum = 0.0;
    for (double e : errors) {
        sum += e;
        EXPECT_LT(e, 1.0);
    }
    EXPECT_LT(sum / errors.size(), config.goalToleranceMm);
}

TEST(Planner, FilterAveragesTheOffsetFromTheModel)
{
    const Fixture f;
    PlannerConfig config = offsetFilterConfig();
    config.tipFilterTimeConstantS = timeConstantOfStepFraction(0.25, 40.0);
    const Eigen::Vector3d pressures(30.0, 30.0, 30.0);
    const Eigen::Vector3d tip = f.tipAt(pressures);
    const std::vector<Eigen::Vector3d> goals{tip + Eigen::Vector3d(0.0, 0.0, 3.0)};
    // The first reading sits 0.4 mm off the model: the estimate takes it whole.
    const Eigen::Vector3d bias(0.4, 0.0, 0.0);
    const auto first = f.planner(config).step({goals, tip + bias, pressures, {}, false, kDt});
    ASSERT_TRUE(first.ok());
    EXPECT_LT((first.value().state.model.offsetMm() - bias).norm(), 1e-12);
    EXPECT_LT((first.value().estimatedTipMm - (tip + bias)).norm(), 1e-12);
    // A second reading 1 mm further moves the offset by a quarter of that.
    const auto second = f.planner(config).step(
        {goals, tip + bias + Eigen::Vector3d(1.0, 0.0, 0.0), pressures, first.value().state, false, kDt});
    ASSERT_TRUE(second.ok());
    EXPECT_NEAR(second.value().state.model.offsetMm().x(), 0.4 + 0.25, 1e-12);
    EXPECT_NEAR(second.value().errorMm, std::hypot(1.4, 3.0), 1e-12);
}

TEST(Planner, OffsetEstimateFollowsAMovingRobotWithoutLag)
{
    // GIVEN a plant whose tip sits a constant 0.5 mm off the model, and noisy readings
    const Fixture f;
    PlannerConfig config;
    config.tipFilterTimeConstantS = timeConstantOfStepFraction(0.05, 40.0); // heavy filtering
    const auto goals = circle(10.0, 38.0, 100);
    const PathPlanner planner = f.planner(config);
    const Eigen::Vector3d bias(0.5, -0.3, 0.2);
    std::mt19937_64 rng(5);
    std::normal_distribution<double> noise(0.0, 0.3);
    PlannerState state;
    Eigen::Vector3d pressures = Eigen::Vector3d::Zero();
    double worstLateMm = 0.0;
    int reached = 0;
    for (int steps = 0; steps < 20000 && reached < int(goals.size()); ++steps) {
        const Eigen::Vector3d truth = f.tipAt(pressures) + bias;
        const Eigen::Vector3d reading = truth + Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
        const auto step = planner.step({goals, reading, pressures, state, false, kDt});
        ASSERT_TRUE(step.ok());
        if (step.value().goalReached) {
            // THEN after the first goals, the true tip is where the estimate says, within
            // a fraction of the reading noise, although the robot keeps moving
            if (++reached > 10)
                worstLateMm = std::max(worstLateMm, (truth - goals[state.goalIndex]).norm());
        }
        pressures = step.value().pressureSetpointsKPa;
        state = step.value().state;
    }
    EXPECT_EQ(reached, int(goals.size()));
    EXPECT_LT(worstLateMm, 0.3 + 0.25);
}

// With the adaptation, the follow filter averages a noisier tracker's readings over longer, in
// proportion to the noise each comes with (the steady-state Kalman gain of a slowly wandering
// offset goes as 1/σ), a quarter to four times the profile's time constant; in the stiction
// band, and for a tracker that says nothing of its noise, the profile's.
TEST(Planner, TheFollowFilterAveragesANoisierTrackerOverLonger)
{
    const Fixture f;
    const PlannerConfig config; // the adaptation on, tuned at readingNoiseMm 0.3
    const PathPlanner planner = f.planner(config);
    // How far followMm goes toward a 1 mm jump of the reading in one step.
    const auto followOfAJump = [&](const Eigen::Vector3d &pressures, double noiseMm) {
        const std::vector<Eigen::Vector3d> goals{f.tipAt(pressures) + Eigen::Vector3d(5.0, 0.0, 0.0)};
        PlannerInput in{goals, f.tipAt(pressures), pressures, planner.initialState(), false, kDt};
        in.readingNoiseMm = noiseMm;
        const auto primed = planner.step(in);
        EXPECT_TRUE(primed.ok());
        in.state = primed.value().state;
        in.measuredTipMm += Eigen::Vector3d(1.0, 0.0, 0.0);
        const auto jumped = planner.step(in);
        EXPECT_TRUE(jumped.ok());
        return jumped.value().state.followMm.x();
    };
    const double tau = config.tipFilterTimeConstantS;
    const auto weight = [&](double scale) { return offsetFilterWeight(tau * scale, kDt); };
    const Eigen::Vector3d clear(20.0, 25.0, 30.0), inBand(3.0, 25.0, 30.0);
    const double tuned = followOfAJump(clear, 0.3);
    ASSERT_GT(tuned, 0.1);
    // (The model's offset takes a little more of the jump from a quieter reading: 1 %.)
    EXPECT_NEAR(followOfAJump(clear, 0.6) / tuned, weight(2.0) / weight(1.0), 0.03);
    EXPECT_NEAR(followOfAJump(clear, 0.15) / tuned, weight(0.5) / weight(1.0), 0.03);
    EXPECT_NEAR(followOfAJump(clear, 3.0) / tuned, weight(4.0) / weight(1.0), 0.03);  // at most 4 times
    EXPECT_NEAR(followOfAJump(clear, 0.01) / tuned, weight(0.25) / weight(1.0), 0.05); // at least a quarter
    EXPECT_NEAR(followOfAJump(clear, std::nan("")), tuned, 1e-12);
    const double band = followOfAJump(inBand, 0.3);
    EXPECT_NEAR(followOfAJump(inBand, 0.6) / band, 1.0, 0.03);
}

TEST(Planner, AReadingIsComparedWithTheModelWhereTheStacksWereAtItsCapture)
{
    // GIVEN a plant 0.5 mm off the model, read by a tracker 75 ms late (three frames at
    // 40 Hz) while the loop traces a circle
    const Fixture f;
    const auto goals = circle(10.0, 38.0, 200);
    const Eigen::Vector3d bias(0.5, -0.3, 0.2);
    constexpr int kLateFrames = 3;
    const auto trace = [&](bool lateAware, bool adapt) {
        PlannerConfig config;
        config.adaptation.enabled = adapt;
        const PathPlanner planner = f.planner(config);
        PlannerState state = planner.initialState();
        std::vector<Eigen::Vector3d> sent(kLateFrames + 1, Eigen::Vector3d::Zero());
        double worstMm = 0.0;
        int reached = 0;
        for (int steps = 0; steps < 20000 && reached < int(goals.size()); ++steps) {
            const Eigen::Vector3d then = sent.front(); // the set points kLateFrames ago
            PlannerInput in{goals, f.tipAt(then) + bias, sent.back(), state, false, kDt};
            if (lateAware) {
                in.readingAgeS = kLateFrames * kDt;
                in.capturePressuresKPa = then; // the pumps keep up: measured = set
            }
            const auto step = planner.step(in);
            EXPECT_TRUE(step.ok());
            if (!step.ok())
                break;
            // the estimate against the tip now, once the loop is on its way
            if (reached > 10)
                worstMm = std::max(worstMm, (step.value().estimatedTipMm - (f.tipAt(sent.back()) + bias)).norm());
            reached += step.value().goalReached ? 1 : 0;
            sent.erase(sent.begin());
            sent.push_back(step.value().pressureSetpointsKPa);
            state = step.value().state;
        }
        EXPECT_EQ(reached, int(goals.size()));
        return worstMm;
    };
    for (const bool adapt : {false, true}) {
        // WHEN the reading's age (and the pressures at its capture) are given, and when not
        const double given = trace(true, adapt);
        const double ignored = trace(false, adapt);
        // THEN with its age the estimate is where the tip is now; without it, the offset
        // carries the tip's motion over the latency, and the estimate is where it was
        EXPECT_LT(given, 0.02) << "adaptation " << adapt;
        EXPECT_GT(ignored, 0.1) << "adaptation " << adapt;
        std::printf("adaptation %d: the estimate off the tip by %.3g mm with the reading's age, %.3g mm without\n",
                    int(adapt), given, ignored);
    }
}

TEST(Planner, LastGoalFinishes)
{
    const Fixture f;
    const Eigen::Vector3d pressures(25.0, 25.0, 25.0);
    const std::vector<Eigen::Vector3d> goals{f.tipAt(pressures)};
    const auto step = f.planner().step({goals, goals[0], pressures, {}, false, kDt});
    ASSERT_TRUE(step.ok());
    EXPECT_TRUE(step.value().finished);
}

TEST(Planner, BadInputIsAnErrorNotANaN)
{
    const Fixture f;
    const PathPlanner planner = f.planner();
    const std::vector<Eigen::Vector3d> goals{{0.0, 0.0, 40.0}};
    const Eigen::Vector3d ok(20.0, 20.0, 20.0);
    const Eigen::Vector3d tip(0.0, 0.0, 36.0);
    const double nan = std::nan("");

    auto step = planner.step({{}, tip, ok, {}, false, kDt});
    ASSERT_FALSE(step.ok());
    EXPECT_NE(step.error().find("no goals"), std::string::npos);

    step = planner.step({goals, {nan, 0.0, 0.0}, ok, {}, false, kDt});
    ASSERT_FALSE(step.ok());
    EXPECT_NE(step.error().find("tip measurement"), std::string::npos);

    step = planner.step({goals, tip, {20.0, 120.0, 20.0}, {}, false, kDt});
    ASSERT_FALSE(step.ok());
    EXPECT_NE(step.error().find("chamber 2"), std::string::npos);

    step = planner.step({goals, tip, {20.0, 20.0, nan}, {}, false, kDt});
    ASSERT_FALSE(step.ok());
    EXPECT_NE(step.error().find("chamber 3"), std::string::npos);

    PlannerState past;
    past.goalIndex = 1;
    step = planner.step({goals, tip, ok, past, false, kDt});
    ASSERT_FALSE(step.ok());
    EXPECT_NE(step.error().find("goal index 1"), std::string::npos);

    const std::vector<Eigen::Vector3d> badGoal{{0.0, nan, 40.0}};
    step = planner.step({badGoal, tip, ok, {}, false, kDt});
    ASSERT_FALSE(step.ok());
    EXPECT_NE(step.error().find("goal 0"), std::string::npos);

    // The time since the last step is an input, never guessed.
    for (double dt : {nan, 0.0, -0.025, 5.0}) {
        step = planner.step({goals, tip, ok, {}, false, dt});
        ASSERT_FALSE(step.ok()) << dt;
        EXPECT_NE(step.error().find("dtS"), std::string::npos) << step.error();
    }
    step = planner.step({goals, tip, ok, {}});
    ASSERT_FALSE(step.ok()) << "dtS left out";
}

TEST(Planner, UnreachableGoalKeepsSetpointsInRange)
{
    const Fixture f;
    const std::vector<Eigen::Vector3d> goals{{0.0, 0.0, 200.0}};
    Eigen::Vector3d pressures(90.0, 95.0, 99.0);
    PlannerState state;
    for (int i = 0; i < 200; ++i) {
        const auto step = f.planner().step({goals, f.tipAt(pressures), pressures, state, false, kDt});
        ASSERT_TRUE(step.ok()) << step.error();
        pressures = step.value().pressureSetpointsKPa;
        state = step.value().state;
        ASSERT_TRUE(pressures.allFinite());
        ASSERT_TRUE((pressures.array() >= 0.0).all() && (pressures.array() <= 100.0).all());
    }
    EXPECT_NEAR(pressures.minCoeff(), 100.0, 1e-9);
}

TEST(Planner, BadConfigurationIsRefused)
{
    const Fixture f;
    PlannerConfig config;
    config.gainTimeConstantS = 0.0;
    auto planner = PathPlanner::create(f.balloon, f.kinematics, config);
    ASSERT_FALSE(planner.ok());
    EXPECT_NE(planner.error().find("gainTimeConstantS"), std::string::npos);
    for (double bad : {-0.1, std::nan("")}) {
        config = {};
        config.tipFilterTimeConstantS = bad;
        planner = PathPlanner::create(f.balloon, f.kinematics, config);
        ASSERT_FALSE(planner.ok());
        EXPECT_NE(planner.error().find("tipFilterTimeConstantS"), std::string::npos);
        config = {};
        config.firstGoalSettleS = bad;
        planner = PathPlanner::create(f.balloon, f.kinematics, config);
        ASSERT_FALSE(planner.ok());
        EXPECT_NE(planner.error().find("firstGoalSettleS"), std::string::npos);
    }
    config = {};
    config.maxChamberSpeedMmPerS = 0.0;
    planner = PathPlanner::create(f.balloon, f.kinematics, config);
    ASSERT_FALSE(planner.ok());
    EXPECT_NE(planner.error().find("maxChamberSpeedMmPerS"), std::string::npos);
    config = {};
    config.goalToleranceMm = 0.0;
    planner = PathPlanner::create(f.balloon, f.kinematics, config);
    ASSERT_FALSE(planner.ok());
    EXPECT_NE(planner.error().find("goalToleranceMm"), std::string::npos);
}

// Time, not frames: the same settings do the same per second at 20, 40 and 60 Hz.

TEST(PlannerTiming, ConversionOfPerFrameWeightsIsExactAt40Hz)
{
    for (double w : {0.06, 0.35, 0.5, 0.99}) {
        const double tau = timeConstantOfStepFraction(w, 40.0);
        EXPECT_NEAR(stepFraction(tau, 1.0 / 40.0), w, 1e-14) << w;
    }
    EXPECT_EQ(timeConstantOfStepFraction(1.0, 40.0), 0.0);
    EXPECT_EQ(stepFraction(0.0, 0.025), 1.0);
    // Two frames at 40 Hz weigh what one frame at 20 Hz does.
    const double tau = timeConstantOfStepFraction(0.06, 40.0);
    EXPECT_NEAR(1.0 - (1.0 - stepFraction(tau, 0.025)) * (1.0 - stepFraction(tau, 0.025)), stepFraction(tau, 0.05), 1e-15);
}

namespace {

/// The offset filter's response, after `seconds`, to a step of 1 mm in the reading's offset.
double filterStepResponse(const Fixture &f, const PlannerConfig &config, double rateHz, double seconds)
{
    const PathPlanner planner = f.planner(config);
    const Eigen::Vector3d pressures(30.0, 30.0, 30.0);
    const Eigen::Vector3d tip = f.tipAt(pressures);
    const std::vector<Eigen::Vector3d> goals{tip + Eigen::Vector3d(0.0, 0.0, 5.0)};
    PlannerState state;
    auto step = planner.step({goals, tip, pressures, state, false, 1.0 / rateHz}); // primes at 0
    EXPECT_TRUE(step.ok());
    state = step.value().state;
    const int frames = int(std::lround(seconds * rateHz));
    for (int i = 0; i < frames; ++i) {
        step = planner.step({goals, tip + Eigen::Vector3d(1.0, 0.0, 0.0), pressures, state, false, 1.0 / rateHz});
        EXPECT_TRUE(step.ok());
        state = step.value().state;
    }
    return state.model.offsetMm().x();
}

/// Steps on a goal held within ε until it counts; returns the time that took.
double settleTime(const Fixture &f, const PlannerConfig &config, double rateHz)
{
    const PathPlanner planner = f.planner(config);
    const Eigen::Vector3d pressures(30.0, 30.0, 30.0);
    const Eigen::Vector3d tip = f.tipAt(pressures);
    const std::vector<Eigen::Vector3d> goals{tip, tip + Eigen::Vector3d(1.0, 0.0, 0.0)};
    PlannerState state;
    for (int i = 0; i < 100000; ++i) {
        // The reading stays on the model's tip: the estimate is within ε from the start.
        const auto step = planner.step({goals, tip, pressures, state, false, 1.0 / rateHz});
        EXPECT_TRUE(step.ok());
        if (step.value().goalReached)
            return i / rateHz; // the first step is at time 0
        state = step.value().state;
    }
    return -1.0;
}

} // namespace

TEST(PlannerTiming, FilterLagGoesAsTheRootOfTheFrameIntervalAt20To60Hz)
{
    // A steady-state Kalman filter of a wandering offset: the time constant is τ at 40 Hz
    // and τ·√(40 Hz/f) at f, so that a slower tracker's readings are averaged longer.
    const Fixture f;
    PlannerConfig config = offsetFilterConfig();
    config.tipFilterTimeConstantS = 0.4;
    for (double t : {0.1, 0.3, 0.6, 1.2}) {
        for (double rate : {20.0, 40.0, 60.0}) {
            const double expected = 1.0 - std::exp(-t / (0.4 * std::sqrt(40.0 / rate)));
            EXPECT_NEAR(filterStepResponse(f, config, rate, t), expected, 1e-9) << rate << " Hz at " << t << " s";
        }
    }
    EXPECT_NEAR(offsetFilterWeight(0.4, 0.025), stepFraction(0.4, 0.025), 1e-15);
    EXPECT_EQ(offsetFilterWeight(0.0, 0.05), 1.0);
}

TEST(PlannerTiming, FilterNoiseGrowsOnlyAsTheFourthRootOfTheFrameInterval)
{
    // The estimate's noise for white noise of one size per reading: at 20 Hz 2^¼ times
    // that at 40 Hz (a fixed time constant would give √2), at 60 Hz (2/3)^¼ times.
    auto noiseRatio = [](double rate) {
        const double w = offsetFilterWeight(0.4, 1.0 / rate);
        const double w40 = offsetFilterWeight(0.4, 1.0 / 40.0);
        return std::sqrt((w / (2.0 - w)) / (w40 / (2.0 - w40)));
    };
    EXPECT_NEAR(noiseRatio(20.0), std::pow(2.0, 0.25), 0.01);
    EXPECT_NEAR(noiseRatio(60.0), std::pow(2.0 / 3.0, 0.25), 0.01);
}

TEST(PlannerTiming, FirstGoalSettlesForTheSameTimeAt20To60Hz)
{
    const Fixture f;
    PlannerConfig config;
    config.firstGoalSettleS = 0.6;
    for (double rate : {20.0, 40.0, 60.0})
        EXPECT_NEAR(settleTime(f, config, rate), 0.6, 1e-9) << rate << " Hz";
    // A schema-1 count of 30 steps is (30 − 1) frame intervals at 40 Hz, as before.
    config.firstGoalSettleS = 29.0 / 40.0;
    EXPECT_NEAR(settleTime(f, config, 40.0), 29.0 / 40.0, 1e-12);
    config.firstGoalSettleS = 0.0;
    for (double rate : {20.0, 40.0, 60.0})
        EXPECT_EQ(settleTime(f, config, rate), 0.0) << rate << " Hz";
}

TEST(PlannerTiming, ABriefExcursionDelaysTheSettlingByItsLengthNotFromScratch)
{
    const Fixture f;
    PlannerConfig config = offsetFilterConfig();
    config.firstGoalSettleS = 0.5;
    const PathPlanner planner = f.planner(config);
    const Eigen::Vector3d pressures(30.0, 30.0, 30.0);
    const Eigen::Vector3d tip = f.tipAt(pressures);
    const std::vector<Eigen::Vector3d> goals{tip, tip + Eigen::Vector3d(1.0, 0.0, 0.0)};
    PlannerState state;
    // Primed on the tip, then 10 frames within, then one 1 mm out, then within again.
    int reachedAt = -1;
    for (int i = 0; i < 200 && reachedAt < 0; ++i) {
        const Eigen::Vector3d reading = tip + (i == 11 ? Eigen::Vector3d(30.0, 0.0, 0.0) : Eigen::Vector3d::Zero());
        const auto step = planner.step({goals, reading, pressures, state, false, 0.025});
        ASSERT_TRUE(step.ok());
        state = step.value().state;
        state.model.theta.tail<3>().setZero(); // keep the estimate on the model: only the test is looked at
        if (step.value().goalReached)
            reachedAt = i;
    }
    // 20 intervals within are needed; the excursion costs its own frame and one more.
    EXPECT_GT(reachedAt, 20);
    EXPECT_LE(reachedAt, 24);
}

TEST(PlannerTiming, GainClosesTheSameShareOfTheErrorPerSecondAt20To60Hz)
{
    // On a perfect plant with no filter, the model error left after t seconds is the same.
    const Fixture f;
    PlannerConfig config;
    config.tipFilterTimeConstantS = 0.0;
    config.maxChamberSpeedMmPerS = 1000.0;
    config.goalToleranceMm = 0.01;
    const PathPlanner planner = f.planner(config);
    const Eigen::Vector3d start(30.0, 30.0, 30.0);
    const Eigen::Vector3d goal = f.tipAt(start) + Eigen::Vector3d(0.6, -0.4, 0.3);
    const std::vector<Eigen::Vector3d> goals{goal};
    auto errorAfter = [&](double rate, double seconds) {
        Eigen::Vector3d p = start;
        PlannerState state;
        const int frames = int(std::lround(seconds * rate));
        for (int i = 0; i < frames; ++i) {
            const auto step = planner.step({goals, f.tipAt(p), p, state, false, 1.0 / rate});
            EXPECT_TRUE(step.ok());
            if (step.value().goalReached)
                break;
            p = step.value().pressureSetpointsKPa;
            state = step.value().state;
        }
        return (f.tipAt(p) - goal).norm();
    };
    const double e0 = 0.6 * 0.6 + 0.4 * 0.4 + 0.3 * 0.3;
    for (double t : {0.05, 0.1}) {
        const double at40 = errorAfter(40.0, t);
        EXPECT_LT(at40, std::sqrt(e0) * 0.6) << t;
        for (double rate : {20.0, 60.0})
            EXPECT_NEAR(errorAfter(rate, t), at40, 0.15 * std::sqrt(e0)) << rate << " Hz at " << t << " s";
    }
}

TEST(Planner, PerChamberConstantsThatAreEqualKeepTheStraightPoseExact)
{
    BalloonParams params;
    params.openEndCorrection = {0.43, 0.43, 0.43};
    params.deflatedLengthMm = {9.7, 9.7, 9.7};
    Fixture f;
    f.balloon = BalloonModel::create(params).value();
    f.kinematics = Kinematics::create({.chamberOffsetMm = {6.2, 6.2, 6.2}, .toolGuideMm = 6.0}).value();
    const Eigen::Vector3d pressures(30.0, 30.0, 30.0);
    const Eigen::Vector3d tip = f.tipAt(pressures);
    EXPECT_EQ(tip.x(), 0.0);
    EXPECT_EQ(tip.y(), 0.0);
    // A goal straight ahead moves the three chambers alike.
    const std::vector<Eigen::Vector3d> goals{tip + Eigen::Vector3d(0.0, 0.0, 3.0)};
    PlannerInput in{goals, tip, pressures, {}, false, kDt};
    const auto step = f.planner().step(in);
    ASSERT_TRUE(step.ok()) << step.error();
    const Eigen::Vector3d out = step.value().pressureSetpointsKPa;
    EXPECT_GT(out(0), 30.0);
    EXPECT_EQ(out(0), out(1));
    EXPECT_EQ(out(1), out(2));
}

TEST(Planner, UnequalChambersAreInvertedChamberByChamber)
{
    BalloonParams params;
    params.openEndCorrection = {0.40, 0.42, 0.44};
    params.deflatedLengthMm = {9.6, 10.0, 10.3};
    Fixture f;
    f.balloon = BalloonModel::create(params).value();
    f.kinematics = Kinematics::create({.chamberOffsetMm = {5.8, 6.0, 6.3}, .toolGuideMm = 6.0}).value();
    // The loop closes on a goal the per-chamber model says is reachable, from a pose apart.
    const std::vector<Eigen::Vector3d> goals{f.tipAt({25.0, 35.0, 45.0})};
    Eigen::Vector3d pressures(30.0, 30.0, 30.0);
    PlannerState state;
    for (int n = 0; n < 400 && state.goalIndex == 0; ++n) {
        PlannerInput in{goals, f.tipAt(pressures), pressures, state, false, kDt};
        const auto step = f.planner().step(in);
        ASSERT_TRUE(step.ok()) << step.error();
        state = step.value().state;
        pressures = step.value().pressureSetpointsKPa;
    }
    EXPECT_EQ(state.goalIndex, 1u);
    EXPECT_LT((f.tipAt(pressures) - goals[0]).norm(), PlannerConfig{}.goalToleranceMm);
}

TEST(Planner, AReversalTakesUpThePlayFirst)
{
    // GIVEN a model whose stacks have 1 mm of play
    BalloonParams params;
    params.playMm = {1.0, 1.0, 1.0};
    const BalloonModel balloon = BalloonModel::create(params).value();
    const Kinematics kinematics = Kinematics::create(RobotGeometry{}).value();
    const PathPlanner planner = PathPlanner::create(balloon, kinematics, {}).value();
    const Eigen::Vector3d p0(30.0, 30.0, 30.0);
    const Eigen::Vector3d tip = kinematics.toolTip(balloon.lengthsMmClamped(p0)).positionMm;
    // WHEN it is driven out (every chamber longer), then back in
    const std::vector<Eigen::Vector3d> up{tip + Eigen::Vector3d(0.0, 0.0, 3.0)};
    const auto out = planner.step({up, tip, p0, planner.initialState(), false, kDt});
    ASSERT_TRUE(out.ok()) << out.error();
    const Eigen::Vector3d p1 = out.value().pressureSetpointsKPa;
    const std::vector<Eigen::Vector3d> down{tip - Eigen::Vector3d(0.0, 0.0, 3.0)};
    const auto back = planner.step({down, tip, p1, out.value().state, false, kDt});
    ASSERT_TRUE(back.ok()) << back.error();
    const Eigen::Vector3d p2 = back.value().pressureSetpointsKPa;
    // THEN out, each chamber's curve leads its stack by half the play; back, the curve
    // drops by the whole play and the step (each step is at most 0.5 mm at 40 Hz)
    for (int i = 0; i < 3; ++i) {
        const double stack = out.value().state.stackMm(i);
        EXPECT_GT(balloon.lengthMmClamped(i, p1(i)) - stack, 0.5) << "chamber " << i + 1;
        EXPECT_GT(balloon.lengthMmClamped(i, p1(i)) - balloon.lengthMmClamped(i, p2(i)), 1.0) << "chamber " << i + 1;
        EXPECT_LT(balloon.lengthMmClamped(i, p1(i)) - balloon.lengthMmClamped(i, p2(i)), 1.5 + 1e-9) << "chamber " << i + 1;
    }
}
