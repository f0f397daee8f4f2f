// SPDX-License-Identifier: BSD-3-Clause
// The control loop's safety rules, each tripped on the simulated bench in virtual time.
#include "app/runtime/controlengine.h"
#include "app/runtime/landmarkfile.h"

#include "devices/benchprofile.h"
#include "devices/deviceregistry.h"
#include "devices/sim/simbench.h"
#include "tests/support/seedrange.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <optional>
#include <random>


#include <chrono>

using namespace coil;
using namespace coil::app;
using namespace std::chrono_literals;
using devices::Timestamp;

namespace {

class Engine : public ::testing::Test {
protected:
    void SetUp() override
    {
        auto profile = devices::loadBenchProfile(QStringLiteral(COILPILOT_SOURCE_DIR "/resources/profiles/sim.json"));
        ASSERT_TRUE(profile.ok());
        m_profile = profile.value();
        build();
    }

    void build()
    {
        auto bench = devices::DeviceRegistry::instance().create(m_profile, 11);
        ASSERT_TRUE(bench.ok());
        sim = bench.value().sim.get();
        auto engine = ControlEngine::create(
            std::move(bench).value(), m_profile, [this](const LoopMessage &m) { messages.push_back(m); },
            [this](const LoopSample &s) { last = s; });
        ASSERT_TRUE(engine.ok()) << engine.error();
        loop = std::move(engine).value();
        ASSERT_TRUE(loop->connect(now).ok());
    }

    void runFor(Timestamp span)
    {
        const Timestamp end = now + span;
        while (now < end) {
            now += 1ms;
            loop->tick(now);
        }
    }

    /// Asks for a trace of the sample annulus once the plate has been watched.
    void askToTraceTheSample()
    {
        auto fitted = fitLandmarkFile(QStringLiteral(COILPILOT_SOURCE_DIR "/resources/landmarks/sample-annulus.csv"), 500);
        ASSERT_TRUE(fitted.ok());
        ASSERT_TRUE(loop->setPath(fitted.value().pathMm).ok());
        runFor(2s); // the plate watched for its swept volume
        ASSERT_TRUE(loop->startTrace().ok());
    }

    /// Starts tracing the sample annulus once the tracker streams.
    void startTracing()
    {
        askToTraceTheSample();
        runFor(1500ms);
        ASSERT_EQ(loop->mode(), LoopMode::Auto);
    }

    /// The sample annulus raised by `upMm` (its landmarks too).
    void setRaisedAnnulus(double upMm)
    {
        auto fitted = fitLandmarkFile(QStringLiteral(COILPILOT_SOURCE_DIR "/resources/landmarks/sample-annulus.csv"), 500);
        ASSERT_TRUE(fitted.ok());
        auto path = fitted.value().pathMm;
        auto landmarks = fitted.value().landmarksMm;
        for (auto &p : path)
            p.z() += upMm;
        for (auto &p : landmarks)
            p.z() += upMm;
        ASSERT_TRUE(loop->setPath(path, landmarks).ok());
    }

    const LoopMessage *lastMessage(const char *cause) const
    {
        const LoopMessage *found = nullptr;
        for (const auto &m : messages)
            found = m.cause == cause ? &m : found;
        return found;
    }

    int count(const char *cause) const
    {
        int n = 0;
        for (const auto &m : messages)
            n += m.cause == cause ? 1 : 0;
        return n;
    }

    devices::BenchProfile m_profile;
    devices::SimBench *sim = nullptr;
    std::unique_ptr<ControlEngine> loop;
    std::vector<LoopMessage> messages;
    LoopSample last;
    Timestamp now{};
};

} // namespace

TEST_F(Engine, SetpointsAreClampedToTheCeiling)
{
    ASSERT_TRUE(loop->requestSetpoints({150.0, 20.0, 20.0}).ok());
    EXPECT_EQ(count("ceiling"), 1);
    EXPECT_NE(messages.back().text.find("chamber 1 set point 150 kPa is above the 100 kPa ceiling"),
              std::string::npos);
    runFor(3s);
    EXPECT_DOUBLE_EQ(last.setpointKPa(0), 100.0);
    EXPECT_NEAR(sim->truePressuresKPa()(0), 100.0, 1.0);
    // Negative or NaN is no pressure at all.
    EXPECT_FALSE(loop->requestSetpoints({-1.0, 0.0, 0.0}).ok());
    EXPECT_FALSE(loop->requestSetpoints({0.0, std::nan(""), 0.0}).ok());
}

TEST_F(Engine, SetpointsSlewAtTheRateLimit)
{
    ASSERT_TRUE(loop->requestSetpoints({80.0, 0.0, 0.0}).ok());
    double previous = 0.0, fastest = 0.0;
    for (int i = 0; i < 500; ++i) {
        runFor(1ms);
        fastest = std::max(fastest, (last.setpointKPa(0) - previous) / 0.001);
        previous = last.setpointKPa(0);
    }
    EXPECT_NEAR(last.setpointKPa(0), 40.0, 0.2); // 80 kPa/s for 0.5 s
    EXPECT_LE(fastest, m_profile.limits.maxPressureRateKPaPerS + 1e-6);
}

TEST_F(Engine, OverPressureVentsAndHolds)
{
    ASSERT_TRUE(loop->requestSetpoints({40.0, 40.0, 40.0}).ok());
    runFor(2s);
    sim->setExternalPressure(1, 70.0); // something squeezes chamber 2 past 105 kPa
    runFor(100ms);
    EXPECT_EQ(loop->mode(), LoopMode::SafeHold);
    ASSERT_EQ(count("over-pressure"), 1);
    EXPECT_NE(messages.back().text.find("chamber 2 measures"), std::string::npos);
    runFor(2s);
    EXPECT_LT(sim->telemetry().chambers[0].setpointKPa, 5.0); // the controller is venting
    EXPECT_FALSE(loop->requestSetpoints({10.0, 10.0, 10.0}).ok());
}

TEST_F(Engine, StaleTrackerDataStopsAutomaticMotion)
{
    startTracing();
    sim->silenceTracker();
    runFor(99ms);
    // GIVEN no frame for longer than the timeout
    runFor(100ms);
    EXPECT_EQ(loop->mode(), LoopMode::Hold);
    ASSERT_EQ(count("tracker-stale"), 1);
    EXPECT_NE(messages.back().text.find("automatic motion stopped"), std::string::npos);
    // THEN nothing more is commanded
    const Eigen::Vector3d held = last.setpointKPa;
    runFor(2s);
    EXPECT_EQ(last.setpointKPa, held);
    EXPECT_EQ(loop->mode(), LoopMode::Hold);
    // AND after a long outage it waits for the operator, who can resume
    sim->silenceTracker(false);
    runFor(200ms);
    EXPECT_EQ(loop->mode(), LoopMode::Hold);
    EXPECT_EQ(count("tracker-back"), 1);
    EXPECT_TRUE(loop->resume().ok());
    EXPECT_EQ(loop->mode(), LoopMode::Auto);
}

TEST_F(Engine, ShortTrackerOutageResumesByItself)
{
    startTracing();
    sim->silenceTracker();
    runFor(300ms);
    EXPECT_EQ(loop->mode(), LoopMode::Hold);
    sim->silenceTracker(false);
    runFor(200ms);
    EXPECT_EQ(loop->mode(), LoopMode::Auto);
    EXPECT_EQ(count("tracker-back"), 1);
}

TEST_F(Engine, ResumeIsRefusedWhileTheTrackerIsSilent)
{
    startTracing();
    loop->pause();
    EXPECT_EQ(loop->mode(), LoopMode::Hold);
    sim->silenceTracker();
    runFor(500ms);
    const Status s = loop->resume();
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.error().find("ms old"), std::string::npos);
}

TEST_F(Engine, LostPumpControllerMeansSafeHold)
{
    startTracing();
    sim->unplugPump();
    runFor(10ms);
    EXPECT_EQ(loop->mode(), LoopMode::SafeHold);
    ASSERT_EQ(count("device-lost"), 1);
    EXPECT_NE(messages.back().text.find("sim pump controller lost (USB link lost"), std::string::npos);
    // Reset cannot bring back what is gone.
    const Status reset = loop->resetEmergencyStop();
    ASSERT_FALSE(reset.ok());
    EXPECT_NE(reset.error().find("still lost"), std::string::npos);
    EXPECT_EQ(loop->mode(), LoopMode::SafeHold);
}

TEST_F(Engine, LostHandleMeansSafeHold)
{
    startTracing();
    sim->unplugHandle();
    runFor(10ms);
    EXPECT_EQ(loop->mode(), LoopMode::SafeHold);
    EXPECT_NE(messages.back().text.find("sim torque handle lost (Bluetooth link lost"), std::string::npos);
}

TEST_F(Engine, HeartbeatKeepsTheWatchdogFedAndItsLossIsCaught)
{
    startTracing();
    const auto before = sim->heartbeatCount();
    runFor(10s);
    // Every 50 ms: about 200 in 10 s, and the controller never tripped its watchdog.
    EXPECT_NEAR(double(sim->heartbeatCount() - before), 200.0, 2.0);
    EXPECT_NE(loop->mode(), LoopMode::SafeHold);
    EXPECT_TRUE(sim->faultEvent().empty());
    // WHEN heartbeats stop reaching it, the controller latches FAULT and the loop holds
    sim->dropHeartbeats();
    runFor(700ms);
    EXPECT_EQ(sim->faultEvent(), "WATCHDOG");
    EXPECT_EQ(loop->mode(), LoopMode::SafeHold);
    EXPECT_EQ(count("pump-fault"), 1);
}

TEST_F(Engine, EmergencyStopFromEveryModeIsIdempotentAndLatched)
{
    for (LoopMode from : {LoopMode::Idle, LoopMode::Auto, LoopMode::Hold, LoopMode::SafeHold}) {
        SCOPED_TRACE(toString(from));
        messages.clear();
        build();
        if (from != LoopMode::Idle)
            startTracing();
        if (from == LoopMode::Hold)
            loop->pause();
        if (from == LoopMode::SafeHold) {
            sim->setExternalPressure(0, 110.0);
            runFor(50ms);
        }
        ASSERT_EQ(loop->mode(), from);

        loop->requestEmergencyStop();
        loop->requestEmergencyStop(); // idempotent
        runFor(200ms); // the stacks settle on the saline they hold (30 ms lag)
        EXPECT_EQ(loop->mode(), LoopMode::EStop);
        EXPECT_EQ(count("estop"), 1);
        EXPECT_EQ(sim->telemetry().state, devices::PumpState::Fault);
        EXPECT_EQ(sim->faultEvent(), "ESTOP");

        // Nothing moves after, and nothing recovers by itself.
        const Eigen::Vector3d lengths = sim->trueLengthsMm();
        const Eigen::Vector3d sent = last.setpointKPa;
        loop->requestEmergencyStop();
        runFor(3s);
        EXPECT_EQ(loop->mode(), LoopMode::EStop);
        EXPECT_EQ(count("estop"), 1);
        EXPECT_EQ(last.setpointKPa, sent);
        EXPECT_LT((sim->trueLengthsMm() - lengths).norm(), 0.02);
        EXPECT_FALSE(loop->startTrace().ok());
        EXPECT_FALSE(loop->requestSetpoints({10, 10, 10}).ok());
        EXPECT_FALSE(loop->resume().ok());
    }
}

TEST_F(Engine, ResetAfterEmergencyStopHoldsThePresentPressures)
{
    ASSERT_TRUE(loop->requestSetpoints({30.0, 35.0, 40.0}).ok());
    runFor(2s);
    loop->requestEmergencyStop();
    runFor(100ms);
    ASSERT_EQ(loop->mode(), LoopMode::EStop);
    const Eigen::Vector3d held = sim->truePressuresKPa();
    ASSERT_TRUE(loop->resetEmergencyStop().ok());
    runFor(1s);
    EXPECT_EQ(loop->mode(), LoopMode::Idle);
    EXPECT_LT((sim->truePressuresKPa() - held).norm(), 1.0);
    EXPECT_EQ(count("reset"), 1);
}

TEST_F(Engine, TraceWithoutTrackerDataIsRefused)
{
    ASSERT_TRUE(loop->setPath({{0, 0, 40}, {1, 0, 40}, {0, 1, 40}}).ok());
    const Status s = loop->startTrace(); // no tick yet: no tip data
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.error().find("no fresh tip data"), std::string::npos);
}

// Issue 28: "cannot start tracing in SAFE HOLD" and "check that the tip sensor is seen",
// without the real reason.
TEST_F(Engine, ARefusedStartSaysTheRealReason)
{
    auto fitted = fitLandmarkFile(QStringLiteral(COILPILOT_SOURCE_DIR "/resources/landmarks/sample-annulus.csv"), 500);
    ASSERT_TRUE(fitted.ok());
    ASSERT_TRUE(loop->setPath(fitted.value().pathMm).ok());
    runFor(2s);
    sim->silenceTracker();
    runFor(300ms);
    const Status stale = loop->startTrace();
    ASSERT_FALSE(stale.ok());
    EXPECT_NE(stale.error().find("no fresh tip data from the tracker: the tip sensor \"Tip\" is not seen"),
              std::string::npos)
        << stale.error();
    sim->silenceTracker(false);
    runFor(300ms);
    sim->unplugPump();
    runFor(10ms);
    ASSERT_EQ(loop->mode(), LoopMode::SafeHold);
    const Status held = loop->startTrace();
    ASSERT_FALSE(held.ok());
    EXPECT_NE(held.error().find("cannot start tracing in SAFE HOLD: sim pump controller lost (USB link lost"),
              std::string::npos)
        << held.error();
}

TEST_F(Engine, ManualJogMovesTheTipAndStopsWhereItIs)
{
    // Raised to about 37 mm: clear of the beating plate (its surface comes down to 40 mm),
    // which would otherwise push the tip.
    ASSERT_TRUE(loop->requestSetpoints({15.0, 15.0, 15.0}).ok());
    runFor(3s);
    ASSERT_TRUE(loop->enterManual().ok());
    EXPECT_EQ(loop->mode(), LoopMode::Manual);
    runFor(1s); // the estimator settles on the tip
    const Eigen::Vector3d start = sim->trueToolTipBaseMm();
    // Hold "+x" for 2 s: 0.1 mm every 20 ms (key auto-repeat).
    for (int i = 0; i < 100; ++i) {
        ASSERT_TRUE(loop->jog({0.1, 0.0, 0.0}).ok());
        runFor(20ms);
    }
    loop->stopJog(); // key released
    runFor(1s);
    const Eigen::Vector3d moved = sim->trueToolTipBaseMm() - start;
    EXPECT_GT(moved.x(), 4.0);
    EXPECT_LT(std::abs(moved.y()), 1.0);
    EXPECT_EQ(lastMessage("manual-in-band"), nullptr) << "15 kPa is out of the band";
    // After the release nothing more moves.
    const Eigen::Vector3d stopped = sim->trueToolTipBaseMm();
    runFor(2s);
    EXPECT_LT((sim->trueToolTipBaseMm() - stopped).norm(), 0.3);
}

// Low in the workspace the stacks are in the films' stiction band, with millimetres of play:
// each reversal of a chamber jumps its set point by the play while its stack stays put. A
// jog's goal and its stop were reckoned from the model at the set points, so the goal was
// dragged across the arrow by the play (under a busy machine's bunched readings, 2.3 mm in
// 2 s of a 0.4 mm/s jog) and the release left it up to the play away from the tip.
TEST_F(Engine, AHeldJogInTheStictionBandMovesAlongItsArrowAtItsSpeedAndStopsAtTheTip)
{
    ASSERT_TRUE(loop->requestSetpoints({3.0, 3.0, 3.0}).ok());
    runFor(3s);
    ASSERT_TRUE(loop->enterManual().ok());
    runFor(1s);
    const Eigen::Vector3d arrow(0.2, 0.0, 0.0); // the console's default step
    const Eigen::Vector3d start = last.goalMm;
    ASSERT_TRUE(loop->startJog(arrow).ok());
    double across = 0, lead = 0;
    Eigen::Vector3d previous = last.goalMm;
    for (int i = 0; i < 2000; ++i) {
        runFor(1ms);
        const Eigen::Vector3d step = last.goalMm - previous;
        across = std::max(across, (step - step.dot(arrow.normalized()) * arrow.normalized()).norm());
        lead = std::max(lead, (last.goalMm - last.estimatedTipMm).norm());
        previous = last.goalMm;
    }
    const Eigen::Vector3d moved = last.goalMm - start;
    const double allowed = 0.2 + ControlEngine::jogSpeedMmPerS(0.2) * (2.0 - ControlEngine::kJogDwellS);
    // The console said that the stacks stick and slip here, once.
    const LoopMessage *band = lastMessage("manual-in-band");
    ASSERT_NE(band, nullptr);
    EXPECT_NE(band->text.find("kPa is in the films' stiction band (below 5.0 kPa)"), std::string::npos) << band->text;
    EXPECT_NE(band->text.find("may move on by up to 1.0 mm after a key is released"), std::string::npos) << band->text;
    EXPECT_EQ(count("manual-in-band"), 1);
    EXPECT_LT(across, 1e-9) << "the goal moved across its arrow";
    EXPECT_NEAR(moved.dot(arrow.normalized()), allowed, 0.02);
    EXPECT_LT(lead, ControlEngine::kMaxJogLeadMm);
    loop->stopJog();
    runFor(1ms);
    EXPECT_LT((last.goalMm - last.estimatedTipMm).norm(), 1e-9) << "the release left the goal off the tip";
    const Eigen::Vector3d atRelease = sim->trueToolTipBaseMm();
    runFor(2s);
    EXPECT_LT((sim->trueToolTipBaseMm() - atRelease).norm(), 0.5) << "it ran on after the release";
    std::printf("held jog in the band: goal %.3f mm along (allowed %.3f), %.2g mm across, lead <= %.3f mm\n",
                moved.dot(arrow.normalized()), allowed, across, lead);
}

TEST_F(Engine, ManualGoalNeverLeadsTheTipFarAndHugeJogsAreRefused)
{
    ASSERT_TRUE(loop->requestSetpoints({30.0, 30.0, 30.0}).ok());
    runFor(3s);
    ASSERT_TRUE(loop->enterManual().ok());
    runFor(500ms);
    for (int i = 0; i < 50; ++i)
        ASSERT_TRUE(loop->jog({0.0, 0.5, 0.0}).ok()); // 25 mm asked at once
    runFor(1ms);
    EXPECT_LE((last.goalMm - last.estimatedTipMm).norm(), ControlEngine::kMaxJogLeadMm + 0.3);
    EXPECT_FALSE(loop->jog({5.0, 0.0, 0.0}).ok());
    EXPECT_FALSE(loop->jog({std::nan(""), 0.0, 0.0}).ok());
    loop->leaveManual();
    EXPECT_EQ(loop->mode(), LoopMode::Idle);
    EXPECT_FALSE(loop->jog({0.1, 0.0, 0.0}).ok());
}

TEST_F(Engine, ExpertModeDrivesSingleChambersWithinTheLimits)
{
    runFor(300ms);
    ASSERT_TRUE(loop->enterManual().ok());
    EXPECT_FALSE(loop->stepChamber(0, 1.0).ok()); // not in expert mode yet
    ASSERT_TRUE(loop->setExpertChambers(true).ok());
    for (int i = 0; i < 30; ++i)
        ASSERT_TRUE(loop->stepChamber(1, 5.0).ok());
    runFor(3s);
    EXPECT_DOUBLE_EQ(last.setpointKPa(1), 100.0); // 150 asked, the ceiling holds
    EXPECT_DOUBLE_EQ(last.setpointKPa(0), 0.0);
    EXPECT_FALSE(loop->stepChamber(3, 1.0).ok());
}

TEST_F(Engine, GoToProjectedTargetHandsOverToManual)
{
    runFor(3s); // two beats of plate poses for its mean
    ASSERT_EQ(last.projectedTargetsMm.size(), 3u);
    // The projected target sits the stand-off before the target on the mean plate.
    const Eigen::Vector3d mean = m_profile.sim.plate.centreMm;
    EXPECT_LT((last.projectedTargetsMm[0] - (mean + m_profile.plate.standOffMm * m_profile.sim.plate.normal)).norm() - 12.0, 0.5);
    ASSERT_TRUE(loop->goToTarget(0).ok());
    EXPECT_EQ(loop->mode(), LoopMode::Auto);
    for (int i = 0; i < 15000 && loop->mode() == LoopMode::Auto; ++i)
        runFor(1ms);
    EXPECT_EQ(loop->mode(), LoopMode::Manual);
    EXPECT_EQ(count("target-reached"), 1);
    EXPECT_LT((sim->trueToolTipBaseMm() - last.projectedTargetsMm[0]).norm(), 0.6);
    EXPECT_FALSE(loop->goToTarget(7).ok());
}

TEST_F(Engine, ShutdownVentsBeforeLettingGo)
{
    ASSERT_TRUE(loop->requestSetpoints({60.0, 50.0, 40.0}).ok());
    runFor(3s);
    loop->startVent();
    int ms = 0;
    for (; !loop->ventDone() && ms < 10000; ++ms)
        runFor(1ms);
    EXPECT_TRUE(loop->ventDone());
    EXPECT_LT(sim->truePressuresKPa().maxCoeff(), 1.5);
    EXPECT_TRUE(sim->faultEvent().empty()); // the heartbeat went on: no watchdog halt
    EXPECT_GT(ms, 2000);                    // 60 kPa at the 20 kPa/s safe rate
    loop->shutdown();
}

// Quit in the middle of a trace (ControlLoop::stop vents before letting go): the trace is
// stopped first, so that nothing steps the planner, skips goals or teaches the model while the
// robot sags; the vent completes and there is nothing to resume.
TEST_F(Engine, VentingInTheMiddleOfATraceStopsItFirst)
{
    startTracing();
    for (int ms = 0; ms < 20000 && loop->goalsReached() < 20; ++ms)
        runFor(1ms);
    ASSERT_EQ(loop->mode(), LoopMode::Auto);
    const std::size_t reached = loop->goalsReached();
    ASSERT_GE(reached, 20u);
    const Eigen::Vector3d gain = last.modelGain, shift = last.modelShiftMm, offset = last.modelOffsetMm;
    loop->startVent();
    EXPECT_EQ(loop->mode(), LoopMode::Hold);
    EXPECT_EQ(count("vent-stop"), 1);
    int ms = 0;
    for (; !loop->ventDone() && ms < 10000; ++ms) {
        runFor(1ms);
        ASSERT_EQ(loop->mode(), LoopMode::Hold) << "at " << ms << " ms of the vent";
        ASSERT_EQ(last.setpointKPa.maxCoeff(), 0.0);
    }
    EXPECT_TRUE(loop->ventDone());
    EXPECT_LT(sim->truePressuresKPa().maxCoeff(), 1.5);
    EXPECT_EQ(last.resumable, ResumeKind::None);
    EXPECT_EQ(loop->goalsReached(), reached);
    EXPECT_EQ(loop->goalsSkipped(), 0u);
    EXPECT_EQ(count("goal-skipped") + count("off-path") + count("model-lost"), 0);
    EXPECT_EQ(last.modelGain, gain); // nothing learnt from the sagging robot
    EXPECT_EQ(last.modelShiftMm, shift);
    EXPECT_EQ(last.modelOffsetMm, offset);
    EXPECT_FALSE(loop->resume().ok());
    loop->shutdown();
}

TEST_F(Engine, PauseHoldsWhatWasSent)
{
    startTracing();
    loop->pause();
    runFor(1ms);
    const Eigen::Vector3d held = last.setpointKPa;
    runFor(2s);
    EXPECT_EQ(last.setpointKPa, held);
}

TEST_F(Engine, AStallDoesNotBuyABiggerSlewStep)
{
    ASSERT_TRUE(loop->requestSetpoints({80.0, 0.0, 0.0}).ok());
    runFor(1ms);
    const double before = last.setpointKPa(0);
    now += 400ms; // the machine was busy
    loop->tick(now);
    EXPECT_LE(last.setpointKPa(0) - before, m_profile.limits.maxPressureRateKPaPerS * 0.005 + 1e-9);
}

TEST_F(Engine, ALoopThatStallsStopsAutomaticMotionUntilTheOperatorResumes)
{
    startTracing();
    runFor(200ms);
    ASSERT_EQ(count("loop-late"), 0);
    const Eigen::Vector3d sent = last.setpointKPa;
    now += 40ms; // a busy machine, but within the heartbeat's period (50 ms): counted only
    loop->tick(now);
    EXPECT_EQ(loop->mode(), LoopMode::Auto);
    EXPECT_EQ(loop->missedTicks(), 39u);
    runFor(5ms);
    now += 60ms; // past it: 59 deadlines, and a heartbeat, passed without a tick
    loop->tick(now);
    EXPECT_EQ(loop->mode(), LoopMode::Hold);
    ASSERT_EQ(count("loop-late"), 1);
    EXPECT_NE(lastMessage("loop-late")->text.find("60 ms without a tick (limit 50 ms, the heartbeat's period)"),
              std::string::npos)
        << lastMessage("loop-late")->text;
    EXPECT_EQ(loop->missedTicks(), 98u);
    runFor(1s);
    EXPECT_EQ(loop->mode(), LoopMode::Hold); // never on by itself
    EXPECT_TRUE(last.setpointKPa.isApprox(sent, 0.5)) << last.setpointKPa.transpose();
    ASSERT_TRUE(loop->resume().ok());
    runFor(100ms);
    EXPECT_EQ(loop->mode(), LoopMode::Auto);
}

TEST_F(Engine, ALoopThatMissesHalfItsTicksStopsAndOneThatMissesAFewDoesNot)
{
    startTracing();
    // A late tick now and then (a 4 ms gap five times a second): counted, motion goes on.
    for (int i = 0; i < 1000; ++i) {
        now += i % 200 == 100 ? 4ms : 1ms;
        loop->tick(now);
    }
    EXPECT_EQ(loop->mode(), LoopMode::Auto);
    EXPECT_EQ(loop->missedTicksInLastSecond(), 15u);
    // Two deadlines of every three missed: 3 ms between ticks, each far short of the stall limit.
    for (int i = 0; i < 400 && loop->mode() == LoopMode::Auto; ++i) {
        now += 3ms;
        loop->tick(now);
    }
    EXPECT_EQ(loop->mode(), LoopMode::Hold);
    ASSERT_EQ(count("loop-late"), 1);
    EXPECT_NE(lastMessage("loop-late")->text.find("missed in the last second (limit 500)"), std::string::npos)
        << lastMessage("loop-late")->text;
}

TEST_F(Engine, AStallInManualStopsJogging)
{
    runFor(1500ms);
    ASSERT_TRUE(loop->enterManual().ok());
    runFor(100ms);
    now += 80ms;
    loop->tick(now);
    EXPECT_EQ(loop->mode(), LoopMode::Hold);
    EXPECT_NE(lastMessage("loop-late")->text.find("jogging stopped"), std::string::npos);
}

TEST_F(Engine, AStallWhileIdleMovesNothingAndHoldsNothing)
{
    runFor(500ms);
    now += 200ms;
    loop->tick(now);
    EXPECT_EQ(loop->mode(), LoopMode::Idle);
    EXPECT_EQ(count("loop-late"), 0);
    EXPECT_EQ(loop->missedTicks(), 199u);
}

TEST_F(Engine, SafetyEventsDuringEmergencyStopAreStillRecorded)
{
    runFor(300ms);
    loop->requestEmergencyStop();
    runFor(50ms);
    sim->setExternalPressure(2, 120.0);
    runFor(50ms);
    EXPECT_EQ(loop->mode(), LoopMode::EStop);
    ASSERT_EQ(count("over-pressure"), 1);
    EXPECT_NE(messages.back().text.find("(in E-STOP)"), std::string::npos);
}

TEST_F(Engine, ResetAfterOverPressureKeepsVenting)
{
    ASSERT_TRUE(loop->requestSetpoints({60.0, 60.0, 60.0}).ok());
    runFor(3s);
    sim->setExternalPressure(0, 50.0);
    runFor(50ms);
    ASSERT_EQ(loop->mode(), LoopMode::SafeHold);
    sim->setExternalPressure(0, 0.0);
    ASSERT_TRUE(loop->resetEmergencyStop().ok());
    runFor(1ms);
    EXPECT_EQ(last.setpointKPa, Eigen::Vector3d::Zero());
    EXPECT_NE(messages.back().text.find("venting"), std::string::npos);
}

TEST_F(Engine, HandSetpointsCancelAPendingAutoResume)
{
    startTracing();
    sim->silenceTracker();
    runFor(300ms);
    ASSERT_EQ(loop->mode(), LoopMode::Hold);
    ASSERT_TRUE(loop->requestSetpoints({20.0, 20.0, 20.0}).ok());
    sim->silenceTracker(false);
    runFor(500ms);
    EXPECT_EQ(loop->mode(), LoopMode::Hold); // the operator took over: no automatic resume
}

TEST_F(Engine, GarbledPressureReadingsMeanSafeHold)
{
    startTracing();
    sim->corruptTelemetry();
    runFor(30ms);
    EXPECT_EQ(loop->mode(), LoopMode::SafeHold);
    EXPECT_EQ(count("pump-telemetry"), 1);
}

// The sample annulus tops out at z = 37.9; the plate's surface sweeps z 42–50 on the default
// bench. Raised 6 mm, the annulus runs through the swept volume.
TEST_F(Engine, APathThroughTheSweptVolumeIsRefusedNamingItsPoints)
{
    setRaisedAnnulus(6.0);
    runFor(2500ms); // two beats of plate poses
    ASSERT_TRUE(loop->tissue().valid);
    const Status refused = loop->startTrace();
    ASSERT_FALSE(refused.ok());
    EXPECT_EQ(loop->mode(), LoopMode::Idle);
    EXPECT_NE(refused.error().find("the first is point"), std::string::npos) << refused.error();
    EXPECT_NE(refused.error().find("nearest landmark"), std::string::npos) << refused.error();
    EXPECT_NE(refused.error().find("inside it"), std::string::npos) << refused.error();
    EXPECT_EQ(count("clearance"), 1);
    const PathClearance c = loop->pathClearance();
    EXPECT_FALSE(c.clear());
    EXPECT_LT(c.minClearanceMm, 0.0);
}

TEST_F(Engine, AnUnplannedTouchInAutomaticMotionIsAHold)
{
    // Issue 28: a trace that was to keep clear drifted into the plate (a badly tuned
    // profile) and carried on over 100 goals in contact. Here an outside load pushes every
    // chamber up into the plate while the trace keeps clear of it.
    startTracing();
    ASSERT_EQ(count("unplanned-contact"), 0);
    for (int i = 0; i < 3; ++i)
        sim->setExternalPressure(i, 60.0);
    for (int i = 0; i < 6000 && loop->mode() == LoopMode::Auto; ++i)
        runFor(1ms);
    EXPECT_EQ(loop->mode(), LoopMode::Hold);
    ASSERT_EQ(count("unplanned-contact"), 1);
    EXPECT_NE(lastMessage("unplanned-contact")->text.find("to keep clear: holding"), std::string::npos);
    // With contact allowed by the operator, a touch is no reason to stop.
    for (int i = 0; i < 3; ++i)
        sim->setExternalPressure(i, 0.0);
    loop->requestEmergencyStop();
    runFor(10ms);
    ASSERT_TRUE(loop->resetEmergencyStop().ok());
    setRaisedAnnulus(5.0);
    runFor(500ms);
    ASSERT_TRUE(loop->startTrace(ContactPolicy::AllowContact).ok());
    runFor(8s);
    EXPECT_GE(count("contact-start"), 1);
    EXPECT_EQ(count("unplanned-contact"), 1);
}

TEST_F(Engine, GoalsThatKeepFailingAreAHold)
{
    // Issue 28: on a weak plant every goal timed out in turn and a trace ran on for hours of
    // virtual time. Here pumps a hundredth as strong as the profile says cannot move the
    // tip to any goal in the time allowed.
    m_profile.sim.pump.maxFlowUlPerS = 12.0;
    m_profile.limits.goalTimeoutS = 0.2;
    build();
    startTracing();
    for (int i = 0; i < 20000 && loop->mode() == LoopMode::Auto; ++i)
        runFor(1ms);
    EXPECT_EQ(loop->mode(), LoopMode::Hold);
    ASSERT_EQ(count("goals-failing"), 1);
    EXPECT_NE(lastMessage("goals-failing")->text.find("10 goals in a row not reached"), std::string::npos)
        << lastMessage("goals-failing")->text;
    EXPECT_LE(loop->goalsSkipped(), ControlEngine::kMaxSkippedInARow + 1);
    EXPECT_FALSE(loop->traceFinished());
    // A resumed trace gets as many again before it stops again, not one.
    ASSERT_TRUE(loop->resume().ok());
    runFor(200ms);
    EXPECT_EQ(loop->mode(), LoopMode::Auto);
}

TEST_F(Engine, AllowedContactTracesAndSaysWhenContactStartsAndEnds)
{
    setRaisedAnnulus(5.0);
    runFor(2500ms);
    ASSERT_TRUE(loop->startTrace(ContactPolicy::AllowContact).ok());
    EXPECT_EQ(count("contact-allowed"), 1);
    EXPECT_EQ(loop->mode(), LoopMode::Auto);
    runFor(8s);
    EXPECT_GE(count("contact-start"), 1);
    EXPECT_GE(count("contact-end"), 1);
    ASSERT_NE(lastMessage("contact-start"), nullptr);
    EXPECT_NE(lastMessage("contact-start")->text.find("at goal"), std::string::npos);
}

TEST_F(Engine, ContactMessagesDoNotChatterWithTrackerNoise)
{
    // The gap to the plate is read through 0.3 mm of tracker noise: at the contact threshold
    // the flag flickers within one touch. The log says once per touch, not per flicker —
    // eight beats are at most a start and an end each.
    setRaisedAnnulus(5.0);
    runFor(2500ms);
    ASSERT_TRUE(loop->startTrace(ContactPolicy::AllowContact).ok());
    runFor(8s);
    EXPECT_GE(count("contact-start"), 1);
    EXPECT_LE(count("contact-start"), 9);
    // A touch is over for the log once the tip has been off for 0.3 s: no two starts closer,
    // and none lasts "0 s".
    double lastStartS = -1.0;
    for (const auto &m : messages) {
        if (m.cause == "contact-start") {
            if (lastStartS >= 0.0)
                EXPECT_GE(seconds(m.time) - lastStartS, 0.3) << m.text;
            lastStartS = seconds(m.time);
        }
        if (m.cause == "contact-end")
            EXPECT_EQ(m.text.find("after 0 s"), std::string::npos) << m.text;
    }
    EXPECT_LE(count("contact-end"), count("contact-start"));
    EXPECT_GE(count("contact-end"), count("contact-start") - 1);
}

TEST_F(Engine, TheSampleAnnulusIsClearOnTheDefaultBench)
{
    setRaisedAnnulus(0.0);
    runFor(2500ms);
    const PathClearance c = loop->pathClearance();
    EXPECT_TRUE(c.clear()) << describe(c, 500);
    EXPECT_GT(c.minClearanceMm, 2.5);
    ASSERT_TRUE(loop->startTrace().ok());
    EXPECT_EQ(count("clearance"), 0);
}

TEST_F(Engine, WithThePlateNotSeenATraceWaitsAndIsRefusedUnlessContactIsAllowed)
{
    // GIVEN a profile that tracks the plate, whose sensor is not seen
    sim->hidePlate();
    setRaisedAnnulus(6.0);
    runFor(2500ms);
    EXPECT_FALSE(loop->tissue().valid);
    // WHEN the operator starts: it waits a few beats for the swept volume…
    ASSERT_TRUE(loop->startTrace().ok());
    EXPECT_EQ(count("trace-waiting"), 1);
    runFor(std::chrono::milliseconds(int(ControlEngine::kTissueWaitS * 1000) - 100));
    EXPECT_EQ(loop->mode(), LoopMode::Idle);
    // …and THEN refuses, naming why; nothing moved automatically
    runFor(200ms);
    EXPECT_EQ(loop->mode(), LoopMode::Idle);
    ASSERT_NE(lastMessage("tissue-unknown"), nullptr);
    EXPECT_NE(lastMessage("tissue-unknown")->text.find("reference sensor \"Plate\" is not tracked"), std::string::npos)
        << lastMessage("tissue-unknown")->text;
    EXPECT_EQ(count("clearance-unchecked"), 0);
    // A target too
    static_cast<void>(loop->goToTarget(0));
    runFor(4s);
    EXPECT_NE(loop->mode(), LoopMode::Auto);
    // With contact allowed the operator may go on, warned that nothing was checked.
    ASSERT_TRUE(loop->startTrace(ContactPolicy::AllowContact).ok());
    runFor(4s);
    EXPECT_EQ(loop->mode(), LoopMode::Auto);
    ASSERT_NE(lastMessage("clearance-unchecked"), nullptr);
    EXPECT_NE(lastMessage("clearance-unchecked")->text.find("no clearance check was possible"), std::string::npos);
}

TEST_F(Engine, APlateSeenAfterTheTipCannotLetATraceThroughUnchecked)
{
    // The race of issue 27: the tip's first frame came before the plate's, and the trace
    // started with no clearance check through a path inside the swept volume.
    sim->hidePlate();
    setRaisedAnnulus(6.0); // inside the plate's swept volume
    while (!last.tipValid)
        runFor(1ms);
    ASSERT_FALSE(last.plateValid);
    ASSERT_TRUE(loop->startTrace().ok());
    runFor(300ms);
    sim->hidePlate(false); // the plate appears a moment later
    for (int i = 0; i < 4000; ++i) {
        runFor(1ms);
        ASSERT_NE(loop->mode(), LoopMode::Auto) << "automatic motion before the swept volume was known";
    }
    EXPECT_TRUE(loop->tissue().valid);
    EXPECT_EQ(count("clearance"), 1); // checked, and refused: the path runs through the tissue
    EXPECT_EQ(count("clearance-unchecked"), 0);
}

TEST_F(Engine, AResetDiscardsTheRunTheEStopInterrupted)
{
    startTracing();
    loop->requestEmergencyStop();
    runFor(10ms);
    ASSERT_EQ(loop->mode(), LoopMode::EStop);
    ASSERT_TRUE(loop->resetEmergencyStop().ok());
    runFor(10ms);
    EXPECT_EQ(last.resumable, ResumeKind::None);
    // Manual, then a Hold (the tracker goes silent): F6 goes back to manual, not to the trace.
    ASSERT_TRUE(loop->enterManual().ok());
    sim->silenceTracker();
    runFor(300ms);
    ASSERT_EQ(loop->mode(), LoopMode::Hold);
    sim->silenceTracker(false);
    runFor(300ms);
    EXPECT_EQ(last.resumable, ResumeKind::Manual);
    ASSERT_TRUE(loop->resume().ok());
    EXPECT_EQ(loop->mode(), LoopMode::Manual);
    EXPECT_EQ(lastMessage("resume")->text, "manual control resumed");
    // A pause, then an E-stop and reset: nothing left to resume.
    loop->leaveManual();
    ASSERT_TRUE(loop->startTrace().ok());
    runFor(200ms);
    ASSERT_EQ(loop->mode(), LoopMode::Auto);
    loop->pause();
    runFor(10ms);
    EXPECT_EQ(last.resumable, ResumeKind::Trace);
    loop->requestEmergencyStop();
    runFor(10ms);
    ASSERT_TRUE(loop->resetEmergencyStop().ok());
    // (a Hold that paused nothing)
    const Status s = loop->resume();
    ASSERT_FALSE(s.ok());
    EXPECT_EQ(loop->mode(), LoopMode::Idle);
}

TEST_F(Engine, AHeldJogMovesAtTheStepsSpeedAndATapMovesOneStep)
{
    auto fitted = fitLandmarkFile(QStringLiteral(COILPILOT_SOURCE_DIR "/resources/landmarks/sample-annulus.csv"), 500);
    ASSERT_TRUE(fitted.ok());
    ASSERT_TRUE(loop->setPath(fitted.value().pathMm).ok());
    ASSERT_TRUE(loop->requestSetpoints({20.0, 20.0, 20.0}).ok());
    runFor(4s);
    ASSERT_TRUE(loop->enterManual().ok());
    runFor(500ms);
    const Eigen::Vector3d side(1.0, 0.0, 0.0);
    // A tap: pressed and released at once, one whole step (0.5 mm) of the goal; the tip
    // follows it to within the loop's goal tolerance.
    Eigen::Vector3d start = sim->trueToolTipBaseMm();
    const Eigen::Vector3d goalBefore = last.goalMm;
    ASSERT_TRUE(loop->startJog(0.5 * side).ok());
    runFor(30ms);
    loop->stopJog();
    runFor(2s);
    EXPECT_NEAR((last.goalMm - goalBefore).dot(side), 0.5, 0.05);
    EXPECT_GT((sim->trueToolTipBaseMm() - start).dot(side), 0.1);
    // Held for 3 s: the step at once, then 1 mm/s after the dwell; stops on release.
    start = sim->trueToolTipBaseMm();
    ASSERT_TRUE(loop->startJog(0.5 * side).ok());
    EXPECT_DOUBLE_EQ(ControlEngine::jogSpeedMmPerS(0.5), 1.0);
    runFor(3s);
    EXPECT_TRUE(last.jogHeld);
    loop->stopJog();
    const double atRelease = (sim->trueToolTipBaseMm() - start).dot(side);
    runFor(2s);
    const double moved = (sim->trueToolTipBaseMm() - start).dot(side);
    const double expected = 0.5 + 1.0 * (3.0 - ControlEngine::kJogDwellS);
    EXPECT_NEAR(moved, expected, 0.5);
    EXPECT_LT(moved - atRelease, 0.6) << "it ran on after the release";
    EXPECT_FALSE(last.jogHeld);
    // The fastest jog is bounded whatever the step.
    EXPECT_DOUBLE_EQ(ControlEngine::jogSpeedMmPerS(5.0), ControlEngine::kMaxJogSpeedMmPerS);
}

TEST_F(Engine, ATraceAskedForEarlyWaitsForTwoBeatsOfPlatePoses)
{
    setRaisedAnnulus(6.0);
    runFor(500ms);
    ASSERT_TRUE(last.plateValid);
    EXPECT_FALSE(loop->tissue().valid);
    ASSERT_TRUE(loop->startTrace().ok());
    EXPECT_EQ(count("trace-waiting"), 1);
    EXPECT_EQ(loop->mode(), LoopMode::Idle);
    runFor(2s);
    // Then checked as any other: this path runs through the tissue.
    EXPECT_TRUE(loop->tissue().valid);
    EXPECT_EQ(count("clearance"), 1);
    EXPECT_TRUE(loop->refusedForClearance());
    EXPECT_EQ(loop->mode(), LoopMode::Idle);

    // A clear path waits and goes; a pause meanwhile cancels it.
    m_profile.sim.plate.strokeMm = 8.0;
    build();
    setRaisedAnnulus(0.0);
    runFor(300ms);
    ASSERT_TRUE(loop->startTrace().ok());
    loop->pause();
    runFor(2s);
    EXPECT_EQ(loop->mode(), LoopMode::Idle);
    ASSERT_TRUE(loop->startTrace().ok());
    runFor(10ms);
    EXPECT_EQ(loop->mode(), LoopMode::Auto);
}

TEST_F(Engine, AStandOffMovesThePathClearOfTheSweptVolume)
{
    setRaisedAnnulus(6.0);
    runFor(2500ms);
    EXPECT_FALSE(loop->setStandOffMm(-1.0).ok());
    EXPECT_FALSE(loop->setStandOffMm(std::nan("")).ok());
    EXPECT_FALSE(loop->setStandOffMm(1e308).ok());
    ASSERT_TRUE(loop->setStandOffMm(3.0).ok());
    const PathClearance c = loop->pathClearance();
    EXPECT_TRUE(c.clear());
    EXPECT_NEAR(c.minClearanceMm, 3.0, 1e-9);
    ASSERT_TRUE(loop->startTrace().ok()) << (messages.empty() ? "" : messages.back().text);
    EXPECT_EQ(count("stand-off"), 1);
    runFor(1ms);
    // Moved along the plate's normal (toward the robot: down), by more than the 6 mm raise less 3.
    EXPECT_LT(last.pathShiftMm.z(), -3.0);
    EXPECT_NEAR(last.pathShiftMm.head<2>().norm(), 0.0, 0.2);
    EXPECT_TRUE(last.tissue.valid);
    EXPECT_EQ(last.tissueMarginMm, m_profile.limits.minTissueClearanceMm);
}

TEST_F(Engine, AStandOffBeyondTheReachIsRefusedNamingIt)
{
    setRaisedAnnulus(0.0);
    runFor(2500ms);
    ASSERT_TRUE(loop->setStandOffMm(40.0).ok());
    const Status refused = loop->startTrace();
    ASSERT_FALSE(refused.ok());
    EXPECT_NE(refused.error().find("beyond the robot's reach"), std::string::npos) << refused.error();
    EXPECT_EQ(loop->mode(), LoopMode::Idle);
}

TEST_F(Engine, GoingToATargetTooCloseToTheTissueIsRefusedUnlessAllowed)
{
    m_profile.plate.standOffMm = 3.0; // 1 mm inside the 4 mm half stroke
    build();
    runFor(2500ms);
    const Status refused = loop->goToTarget(0);
    ASSERT_FALSE(refused.ok());
    EXPECT_NE(refused.error().find("projected target 1"), std::string::npos) << refused.error();
    EXPECT_EQ(loop->mode(), LoopMode::Idle);
    ASSERT_TRUE(loop->goToTarget(0, ContactPolicy::AllowContact).ok());
    EXPECT_EQ(loop->mode(), LoopMode::Auto);
}

TEST_F(Engine, TheApproachFromRestDoesNotOvershootTowardTheTissue)
{
    // From rest the chambers lag through the stiction band; closed on in one jump, the first
    // goal was overshot by 6 mm, into the plate's swept volume. At a bounded speed the tip
    // stays within the clearance margin of the path.
    auto fitted = fitLandmarkFile(QStringLiteral(COILPILOT_SOURCE_DIR "/resources/landmarks/sample-annulus.csv"), 500);
    ASSERT_TRUE(fitted.ok());
    const Eigen::Vector3d first = fitted.value().pathMm.front();
    ASSERT_TRUE(loop->setPath(fitted.value().pathMm).ok());
    runFor(2s);
    ASSERT_TRUE(loop->startTrace().ok());
    double overshootMm = 0.0;
    for (int i = 0; i < 8000; ++i) {
        runFor(1ms);
        overshootMm = std::max(overshootMm, sim->trueToolTipBaseMm().z() - first.z());
    }
    EXPECT_LT(overshootMm, m_profile.limits.minTissueClearanceMm);
    EXPECT_GT(loop->goalsReached(), 10u);
    EXPECT_EQ(loop->goalsSkipped(), 0u);
}

TEST_F(Engine, GoingToATargetDoesNotOvershootTowardThePlate)
{
    runFor(2500ms);
    ASSERT_TRUE(loop->goToTarget(0).ok());
    const Eigen::Vector3d normal = last.plateToBase.linear().col(2); // toward the robot
    const double targetHeight = -normal.dot(last.projectedTargetsMm[0]);
    double overshootMm = 0.0;
    for (int i = 0; i < 15000 && loop->mode() == LoopMode::Auto; ++i) {
        runFor(1ms);
        overshootMm = std::max(overshootMm, -normal.dot(sim->trueToolTipBaseMm()) - targetHeight);
    }
    EXPECT_EQ(loop->mode(), LoopMode::Manual);
    EXPECT_LT(overshootMm, m_profile.limits.minTissueClearanceMm);
}

TEST_F(Engine, AModelThatLosesTheRobotHoldsWithAMessage)
{
    // GIVEN the adaptation on, and a tip sensor that reads 30 mm from where the robot is (a
    // sensor come loose in its sheath, a wrong mounting): no gain or shift explains it
    m_profile.planner.adaptation.enabled = true;
    Eigen::Isometry3d shifted = m_profile.trackerToBase;
    shifted.pretranslate(Eigen::Vector3d(30.0, 0.0, 0.0));
    m_profile.sim.trackerToBase = shifted;
    build();
    askToTraceTheSample();
    // WHEN it traces
    for (int i = 0; i < 200 && loop->mode() == LoopMode::Auto; ++i)
        runFor(50ms);
    // THEN it holds, saying why, and commands nothing more
    EXPECT_EQ(loop->mode(), LoopMode::Hold);
    const LoopMessage *lost = lastMessage("model-lost");
    ASSERT_NE(lost, nullptr);
    EXPECT_NE(lost->text.find("no longer follows its model"), std::string::npos) << lost->text;
    const Eigen::Vector3d held = last.setpointKPa;
    runFor(1s);
    EXPECT_EQ(last.setpointKPa, held);
}

TEST_F(Engine, AGoalBeyondTheAdaptedModelsReachIsAHoldThatNamesIt)
{
    // GIVEN a plant whose chambers stroke a quarter less than the profile's model says (c x0.78
    // against the model's x1.04), the adaptation on, and the sample annulus widened 1.5 times:
    // within the model's reach, beyond this plant's
    for (const bool adaptation : {true, false}) {
        m_profile.planner.adaptation.enabled = adaptation;
        m_profile.sim.plant.openEndCorrectionScale.fill(0.78);
        build();
        auto fitted = fitLandmarkFile(QStringLiteral(COILPILOT_SOURCE_DIR "/resources/landmarks/sample-annulus.csv"), 500);
        ASSERT_TRUE(fitted.ok());
        std::vector<Eigen::Vector3d> path = fitted.value().pathMm;
        Eigen::Vector3d centre = Eigen::Vector3d::Zero();
        for (const auto &p : path)
            centre += p / double(path.size());
        for (auto &p : path)
            p.head<2>() = centre.head<2>() + 1.5 * (p.head<2>() - centre.head<2>());
        ASSERT_TRUE(loop->setPath(path).ok()); // the profile's model reaches all of it
        runFor(2s);
        ASSERT_TRUE(loop->startTrace().ok());
        // WHEN it traces
        for (int i = 0; i < 2400 && loop->mode() == LoopMode::Auto; ++i)
            runFor(50ms);
        // THEN with the adaptation it stops at the first goal it skips, saying that goal and
        // the ones after it are beyond the robot as its model has learnt it, before the ten
        // skips of the model-free rule; without it, the ten skips stop it
        EXPECT_EQ(loop->mode(), LoopMode::Hold);
        if (adaptation) {
            const LoopMessage *beyond = lastMessage("goal-beyond-model");
            ASSERT_NE(beyond, nullptr);
            EXPECT_NE(beyond->text.find("beyond the robot's reach as its model has learnt it"), std::string::npos)
                << beyond->text;
            EXPECT_NE(beyond->text.find("of the profile's"), std::string::npos) << beyond->text;
            EXPECT_EQ(lastMessage("goals-failing"), nullptr);
            EXPECT_LE(loop->goalsSkipped(), 2u) << beyond->text;
            std::printf("adapted: %s (%zu reached, %zu skipped)\n", beyond->text.c_str(), loop->goalsReached(),
                        loop->goalsSkipped());
        } else {
            EXPECT_NE(lastMessage("goals-failing"), nullptr);
            EXPECT_EQ(lastMessage("goal-beyond-model"), nullptr);
            std::printf("offset filter: %zu reached, %zu skipped\n", loop->goalsReached(), loop->goalsSkipped());
        }
        loop->shutdown();
        messages.clear();
    }
}

TEST_F(Engine, APathThatNeedsAChamberInItsStictionBandIsSaidBeforeTheTrace)
{
    // GIVEN the sample annulus 12 mm lower, where the short chambers are nearly deflated
    setRaisedAnnulus(-12.0);
    runFor(2s);
    // WHEN the trace starts
    ASSERT_TRUE(loop->startTrace().ok());
    // THEN the operator is told where, which chamber, and what to expect, before any motion
    const LoopMessage *band = lastMessage("path-in-band");
    ASSERT_NE(band, nullptr);
    EXPECT_EQ(band->severity, Severity::Warning);
    EXPECT_NE(band->text.find("goals "), std::string::npos) << band->text;
    EXPECT_NE(band->text.find("need chamber "), std::string::npos) << band->text;
    EXPECT_NE(band->text.find("expect errors of up to about 1.5 mm"), std::string::npos) << band->text;
    EXPECT_EQ(band->text.find("calibrate actuator"), std::string::npos) << band->text; // sim.json's model has the band
    // AND a profile whose model has no band says more is to be expected, and how to measure it
    loop->shutdown();
    messages.clear();
    m_profile.balloon.stictionBelowKPa.fill(0.0);
    build();
    setRaisedAnnulus(-12.0);
    runFor(2s);
    ASSERT_TRUE(loop->startTrace().ok());
    const LoopMessage *noBand = lastMessage("path-in-band");
    ASSERT_NE(noBand, nullptr);
    EXPECT_NE(noBand->text.find("expect errors of 1 to 2.5 mm, and goals skipped"), std::string::npos) << noBand->text;
    EXPECT_NE(noBand->text.find("`calibrate actuator` measures it"), std::string::npos) << noBand->text;
    // AND the sample annulus where it is needs none
    loop->shutdown();
    messages.clear();
    build();
    setRaisedAnnulus(0.0);
    runFor(2s);
    ASSERT_TRUE(loop->startTrace().ok());
    EXPECT_EQ(lastMessage("path-in-band"), nullptr);
}

namespace {

/// A tracker whose sender marks the tip not seen, as PLUS does with TransformStatus INVALID.
class UnseenTipTracker final : public devices::PoseTracker {
public:
    UnseenTipTracker() : PoseTracker("unseen tip") {}
    std::vector<std::string> tools() const override { return {"Tip", "Plate"}; }
    devices::ToolPose latest(const std::string &) const override { return {}; } // Missing
    double nominalRateHz() const override { return 40.0; }
    devices::LinkHealth linkHealth() const override
    {
        devices::LinkHealth h;
        h.unseen = 12;
        h.lastProblem = "TipToTracker not seen, its sender says (TransformStatus INVALID): 12 time(s)";
        return h;
    }

protected:
    Status onConnect() override { return {}; }
    void onPoll(Timestamp) override {}
};

} // namespace

TEST(EngineDevices, TheDevicesPanelSaysWhyTheTipIsNotSeen)
{
    auto profile = devices::loadBenchProfile(QStringLiteral(COILPILOT_SOURCE_DIR "/resources/profiles/sim.json"));
    ASSERT_TRUE(profile.ok());
    auto bench = devices::DeviceRegistry::instance().create(profile.value(), 11);
    ASSERT_TRUE(bench.ok());
    bench.value().tracker = std::make_unique<UnseenTipTracker>();
    auto engine = ControlEngine::create(std::move(bench).value(), profile.value(), [](const LoopMessage &) {},
                                        [](const LoopSample &) {});
    ASSERT_TRUE(engine.ok()) << engine.error();
    ASSERT_TRUE(engine.value()->connect(Timestamp{}).ok());
    for (Timestamp t{}; t < 200ms; t += 1ms)
        engine.value()->tick(t);
    bool found = false;
    for (const DeviceStatus &d : engine.value()->deviceStatuses()) {
        if (d.role != "tracker")
            continue;
        found = true;
        EXPECT_NE(d.detail.find("TransformStatus INVALID"), std::string::npos) << d.detail;
        EXPECT_EQ(d.detail.rfind("0 Hz", 0), 0u) << d.detail;
    }
    EXPECT_TRUE(found);
    // And the loop refuses to trace, saying the tip is not seen.
    auto fitted = fitLandmarkFile(QStringLiteral(COILPILOT_SOURCE_DIR "/resources/landmarks/sample-annulus.csv"), 500);
    ASSERT_TRUE(fitted.ok());
    ASSERT_TRUE(engine.value()->setPath(fitted.value().pathMm).ok());
    const Status refused = engine.value()->startTrace();
    ASSERT_FALSE(refused.ok());
    EXPECT_NE(refused.error().find("is not seen"), std::string::npos) << refused.error();
}

TEST_F(Engine, ALateFastTrackerIsHeard)
{
    // GIVEN a simulated tracker at 60 Hz whose frames arrive 75 ms after their capture (4.5
    // frames: issue 35's range), the timeout raised for it as a bench's profile must
    loop->shutdown();
    m_profile.sim.tracker.rateHz = 60.0;
    m_profile.sim.tracker.latencyMs = 75.0;
    m_profile.limits.trackerTimeoutMs = 150.0;
    build();
    setRaisedAnnulus(0.0);
    runFor(2s);
    // THEN its poses are fresh and a trace starts (the simulator called every pose older than
    // three frames missing, latency included, so that such a tracker was never seen)
    EXPECT_TRUE(last.tipValid);
    const Status started = loop->startTrace();
    EXPECT_TRUE(started.ok()) << started.error();
}

// Operators pause and resume (F6) at any moment of a trace, press F6 when nothing is paused,
// and take the keys in the middle of it and give them back, also while the adaptation is
// still learning a plant whose chambers differ and while a goal waits on the pumps' lag.
// GIVEN a bench whose chambers' strokes are 12 % off their model, one each way
// WHEN seeded sequences of such actions come at random moments of a trace
// THEN on every tick no set point passes the ceiling; while paused the set points stay as
//      they were sent; in Manual the model learns nothing (the adaptation takes no reading
//      there); a released jog does not run on; F6 with nothing paused is refused and moves
//      nothing; a resumed trace goes on at the goal it was paused at; nothing stops the
//      loop on its own (no Hold, SafeHold or lost model); and the last trace finishes.
TEST_F(Engine, OperatorSequencesWhileTheModelLearnsKeepItsRules)
{
    auto fitted = fitLandmarkFile(QStringLiteral(COILPILOT_SOURCE_DIR "/resources/landmarks/sample-annulus.csv"), 500);
    ASSERT_TRUE(fitted.ok());
    const double ceiling = m_profile.limits.maxPressureKPa;
    // COILPILOT_OPERATOR_SEEDS=N or FIRST-LAST re-runs sequences (80 passed when this was written).
    const auto [firstSeed, lastSeed] = coil::testing::seedRange("COILPILOT_OPERATOR_SEEDS", 1, 24);
    for (std::uint64_t seed = firstSeed; seed <= lastSeed; ++seed) {
        SCOPED_TRACE(::testing::Message() << "operator sequence seed " << seed);
        m_profile.sim.plant.openEndCorrectionScale = {0.88, 1.12, 1.0};
        build();
        messages.clear();
        std::mt19937_64 rng(seed);
        auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
        auto ms = [](double s) { return std::chrono::milliseconds(std::lround(1000 * s)); };
        // Every tick's checks; `held`: the set points a pause must keep.
        std::optional<Eigen::Vector3d> held;
        std::optional<std::array<Eigen::Vector3d, 3>> frozen;
        auto tickFor = [&](double seconds) {
            const Timestamp end = now + ms(seconds);
            while (now < end) {
                now += 1ms;
                loop->tick(now);
                ASSERT_LE(last.setpointKPa.maxCoeff(), ceiling + 1e-9);
                if (held) {
                    ASSERT_EQ(last.setpointKPa, *held) << "a pause moved the set points";
                }
                if (frozen && last.mode == LoopMode::Manual) {
                    ASSERT_EQ(last.modelGain, (*frozen)[0]) << "the model learnt in Manual";
                    ASSERT_EQ(last.modelShiftMm, (*frozen)[1]);
                    ASSERT_EQ(last.modelOffsetMm, (*frozen)[2]);
                }
                ASSERT_NE(last.mode, LoopMode::SafeHold);
                ASSERT_NE(last.mode, LoopMode::EStop);
            }
        };
        ASSERT_TRUE(loop->setPath(fitted.value().pathMm).ok());
        tickFor(2.0);
        ASSERT_TRUE(loop->startTrace().ok());
        bool tookTheKeys = false;
        int refusedF6 = 0, pauses = 0, jogsInBand = 0;
        for (int action = 0; action < 5; ++action) {
            tickFor(uniform(0.3, 4.0));
            if (loop->mode() != LoopMode::Auto)
                break;
            const double pick = uniform(0, 1);
            if (pick < 0.25) {
                // F6 with nothing paused: refused, nothing moves.
                const std::size_t goal = last.goalIndex;
                EXPECT_FALSE(loop->resume().ok());
                ++refusedF6;
                tickFor(0.05);
                EXPECT_EQ(loop->mode(), LoopMode::Auto);
                EXPECT_GE(last.goalIndex, goal);
            } else if (pick < 0.75 || tookTheKeys) {
                // Pause, wait, F6 (twice: the second finds nothing paused).
                loop->pause();
                ++pauses;
                tickFor(0.001);
                const std::size_t goal = last.goalIndex;
                held = last.setpointKPa;
                tickFor(uniform(0.1, 2.0));
                held.reset();
                ASSERT_TRUE(loop->resume().ok());
                EXPECT_FALSE(loop->resume().ok());
                tickFor(0.001);
                EXPECT_EQ(loop->mode(), LoopMode::Auto);
                // At the goal it was paused at (which it may reach in that first step).
                EXPECT_TRUE(last.goalIndex == goal || last.goalIndex == goal + 1)
                    << "the resumed trace went on at goal " << last.goalIndex + 1 << ", paused at " << goal + 1;
            } else {
                // The keys taken in the middle of the trace (from Auto or from a pause), a
                // held jog, released; the model frozen meanwhile; then a new trace.
                tookTheKeys = true;
                if (uniform(0, 1) < 0.5) {
                    loop->pause();
                    tickFor(uniform(0.05, 0.5));
                }
                ASSERT_TRUE(loop->enterManual().ok());
                tickFor(0.001);
                if (last.modelAdapted)
                    frozen = std::array<Eigen::Vector3d, 3>{last.modelGain, last.modelShiftMm, last.modelOffsetMm};
                const double a = uniform(0, 2 * M_PI);
                ASSERT_TRUE(loop->startJog({0.2 * std::cos(a), 0.2 * std::sin(a), 0.0}).ok());
                tickFor(uniform(0.3, 1.5));
                const Eigen::Vector3d atStop = last.setpointKPa;
                loop->stopJog();
                tickFor(0.3);
                const Eigen::Vector3d released = sim->trueToolTipBaseMm();
                tickFor(1.5);
                // Out of the films' stiction band a released jog stops; in it the stacks stick
                // and slip by up to their play (2.8 mm on this bench) whatever the loop does,
                // and the console says so at the first jog there.
                const bool inBand = atStop.minCoeff() < m_profile.planner.adaptation.stictionBelowKPa;
                if (inBand) {
                    EXPECT_NE(lastMessage("manual-in-band"), nullptr) << "a jog in the band, not said";
                    ++jogsInBand;
                } else {
                    EXPECT_LT((sim->trueToolTipBaseMm() - released).norm(), 0.5)
                        << "the jog ran on after its release; set points " << atStop.transpose();
                }
                loop->leaveManual();
                frozen.reset();
                EXPECT_FALSE(loop->resume().ok()) << "F6 after the keys were given back";
                tickFor(0.5);
                ASSERT_TRUE(loop->startTrace().ok());
            }
        }
        for (int i = 0; i < 2400 && loop->mode() == LoopMode::Auto; ++i)
            tickFor(0.05);
        EXPECT_TRUE(loop->traceFinished()) << "mode " << toString(loop->mode()) << ", last message: "
                                           << (messages.empty() ? "" : messages.back().text);
        EXPECT_EQ(lastMessage("model-lost"), nullptr);
        EXPECT_EQ(lastMessage("off-path"), nullptr);
        EXPECT_LE(loop->goalsSkipped(), 3u);
        std::printf("seed %llu: %d pauses resumed, %d F6 refused, keys %s%s; %zu reached, %zu skipped; gains %.3f "
                    "%.3f %.3f\n", static_cast<unsigned long long>(seed), pauses, refusedF6,
                    tookTheKeys ? "taken" : "not taken", jogsInBand ? " (in the band)" : "",
                    loop->goalsReached(), loop->goalsSkipped(), last.modelGain(0), last.modelGain(1), last.modelGain(2));
        loop->shutdown();
    }
}
