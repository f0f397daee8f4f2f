// SPDX-License-Identifier: BSD-3-Clause
// The anchor procedure on the simulated bench in virtual time: the paper's protocol with
// the scripted operator, and each of its safety rules tripped.
#include "app/runtime/controlengine.h"
#include "app/runtime/landmarkfile.h"
#include "app/runtime/scriptedoperator.h"

#include "devices/benchprofile.h"
#include "devices/deviceregistry.h"
#include "devices/sim/simbench.h"

#include <gtest/gtest.h>

#include <optional>

#include <chrono>
#include <numeric>

using namespace coil;
using namespace coil::app;
using namespace std::chrono_literals;
using devices::Timestamp;
using S = ProcedureState;

namespace {

class Procedure : public ::testing::Test {
protected:
    void build(std::uint64_t seed = 5, AnchorMedium medium = AnchorMedium::EF30, int anchors = 3)
    {
        auto profile = devices::loadBenchProfile(QStringLiteral(COILPILOT_SOURCE_DIR "/resources/profiles/sim.json"));
        ASSERT_TRUE(profile.ok());
        if (plateCentreZMm)
            profile.value().sim.plate.centreMm.z() = *plateCentreZMm;
        auto bench = devices::DeviceRegistry::instance().create(profile.value(), seed);
        ASSERT_TRUE(bench.ok());
        sim = bench.value().sim.get();
        auto engine = ControlEngine::create(
            std::move(bench).value(), profile.value(), [this](const LoopMessage &m) { messages.push_back(m); }, {});
        ASSERT_TRUE(engine.ok()) << engine.error();
        loop = std::move(engine).value();
        ASSERT_TRUE(loop->connect(now).ok());
        ASSERT_TRUE(loop->procedure().setAnchorsPlanned(anchors).ok());
        ASSERT_TRUE(loop->procedure().setMedium(medium).ok());
    }

    /// The scripted operator at work until `until` says stop (or 10 virtual minutes).
    template <typename Until>
    void operate(Until until)
    {
        for (const Timestamp end = now + 600s; now < end && !until() && !user.finished() && !user.failed();) {
            now += 1ms;
            loop->tick(now);
            user.act(*loop, now);
            maxForceN = std::max(maxForceN, sim->contactForceN());
        }
    }

    void runFor(Timestamp span)
    {
        for (const Timestamp end = now + span; now < end;) {
            now += 1ms;
            loop->tick(now);
            maxForceN = std::max(maxForceN, sim->contactForceN());
        }
    }

    bool said(const char *cause) const
    {
        return std::any_of(messages.begin(), messages.end(), [&](const LoopMessage &m) { return m.cause == cause; });
    }

    std::optional<double> plateCentreZMm; ///< the simulated plate's centre, when not the profile's
    devices::SimBench *sim = nullptr;
    std::unique_ptr<ControlEngine> loop;
    std::vector<LoopMessage> messages;
    ScriptedOperator user;
    Timestamp now{};
    double maxForceN = 0.0;
};

} // namespace

TEST_F(Procedure, ThePapersProtocolReachesItsFiguresAcrossSeedsAndMedia)
{
    // GIVEN the default bench (three targets on a 12 mm radius, the plate beating 8 mm)
    // (Two runs here, to keep the sanitizer builds within their time; README's figures come
    // from `coilpilot implant` over 30 seeds per medium.)
    for (const auto &[seed, medium] : {std::pair{std::uint64_t(1), AnchorMedium::EF30},
                                       std::pair{std::uint64_t(2), AnchorMedium::Tissue}}) {
        {
            SCOPED_TRACE(testing::Message() << "seed " << seed << " " << toString(medium));
            messages.clear();
            user = ScriptedOperator();
            maxForceN = 0.0;
            now = {};
            build(seed, medium, 9);
            // WHEN the operator runs nine anchors
            operate([] { return false; });
            // THEN every anchor is in, within 1 mm on average, and the tissue was never
            // pressed harder than 5.5 N
            ASSERT_TRUE(user.finished()) << user.failure();
            const auto &anchors = loop->procedure().anchors();
            ASSERT_EQ(anchors.size(), 9u);
            double sum = 0.0;
            for (const AnchorRecord &a : anchors) {
                sum += a.trueErrorMm;
                EXPECT_EQ(a.target, a.anchor % 3);
                EXPECT_NEAR(a.peakNmm, mediumPreset(medium).expectedPeakNmm,
                            0.25 * mediumPreset(medium).expectedPeakNmm);
                EXPECT_GE(a.preloadNmm, mediumPreset(medium).preloadNmm);
                EXPECT_GT(a.contactForceMeanN, 0.2);
            }
            EXPECT_LE(sum / 9.0, 1.0);
            EXPECT_LE(maxForceN, 5.5);
            EXPECT_EQ(loop->procedure().state(), S::Done);
            EXPECT_TRUE(said("anchor-implanted"));
        }
    }
}

TEST_F(Procedure, EveryStepChecksItsConditionFirst)
{
    build();
    runFor(300ms);
    ASSERT_TRUE(loop->requestProcedure(S::Ready).ok());
    ASSERT_TRUE(loop->requestProcedure(S::Planned).ok());
    ASSERT_TRUE(loop->requestProcedure(S::Load).ok());
    // Navigate before the preload: refused, with the torque it has.
    auto early = loop->requestProcedure(S::Navigate);
    ASSERT_FALSE(early.ok());
    EXPECT_NE(early.error().find("the preload is not reached"), std::string::npos) << early.error();
    ASSERT_TRUE(loop->turnSimulatedHandle(true).ok());
    for (int i = 0; i < 20000 && !loop->procedure().preloadReached(); ++i)
        runFor(1ms);
    ASSERT_TRUE(loop->procedure().preloadReached());
    ASSERT_TRUE(loop->turnSimulatedHandle(false).ok());
    ASSERT_TRUE(loop->requestProcedure(S::Navigate).ok());
    // Arrival at the projected target confirms Contact, with the loop in Manual.
    for (int i = 0; i < 20000 && loop->procedure().state() != S::Contact; ++i)
        runFor(1ms);
    ASSERT_EQ(loop->procedure().state(), S::Contact);
    EXPECT_EQ(loop->mode(), LoopMode::Manual);
    // Implant while 6 mm off the plate: refused.
    auto apart = loop->requestProcedure(S::Implant);
    ASSERT_FALSE(apart.ok());
    EXPECT_NE(apart.error().find("no contact with the plate"), std::string::npos) << apart.error();
    EXPECT_EQ(loop->procedure().state(), S::Contact);
}

TEST_F(Procedure, ImplantNeedsTheTipOverItsTarget)
{
    // GIVEN contact closed 5 mm to the side of the target (the operator pushed along the tool)
    build();
    operate([this] { return loop->procedure().state() == S::Contact; });
    const Eigen::Vector3d normal = loop->sample().plateToBase.linear().col(2);
    const Eigen::Vector3d side = loop->sample().plateToBase.linear().col(0);
    for (int i = 0; i < 50; ++i) {
        ASSERT_TRUE(loop->jog(side * 0.1).ok());
        runFor(50ms);
    }
    for (int i = 0; i < 200 && !(loop->sample().inContact && loop->sample().plateGapMm < 0.0); ++i) {
        static_cast<void>(loop->jog(-normal * 0.2));
        runFor(50ms);
    }
    ASSERT_TRUE(loop->sample().inContact);
    // THEN the anchor is not driven there
    auto off = loop->requestProcedure(S::Implant);
    ASSERT_FALSE(off.ok());
    EXPECT_NE(off.error().find("mm from target 1 (3 mm at most): move over the target first"), std::string::npos)
        << off.error();
    EXPECT_EQ(loop->procedure().state(), S::Contact);
}

TEST_F(Procedure, TheProcedureStartsVentedAndTheOperatorCanVent)
{
    // GIVEN chambers left inflated (a trace before, say)
    build();
    runFor(300ms);
    ASSERT_TRUE(loop->requestSetpoints({20.0, 20.0, 20.0}).ok());
    runFor(2s);
    auto inflated = loop->requestProcedure(S::Ready);
    ASSERT_FALSE(inflated.ok());
    EXPECT_NE(inflated.error().find("Control → Vent chambers"), std::string::npos) << inflated.error();
    // WHEN the operator vents
    ASSERT_TRUE(loop->ventChambers().ok());
    runFor(3s);
    // THEN the procedure starts, and motion afterwards sends set points again
    ASSERT_TRUE(loop->requestProcedure(S::Ready).ok()) << loop->sample().measuredKPa.transpose();
    ASSERT_TRUE(loop->enterManual().ok());
    ASSERT_TRUE(loop->jog({0.0, 0.0, 1.0}).ok());
    runFor(1s);
    // (1 mm from deflated is a few Pa: the stack's cube root is steep at zero)
    EXPECT_GT(loop->sample().setpointKPa.maxCoeff(), 0.0);
    EXPECT_GT(sim->telemetry().chambers[0].setpointKPa + sim->telemetry().chambers[1].setpointKPa
                  + sim->telemetry().chambers[2].setpointKPa,
              0.0); // the controller got them: the vent is over
}

TEST_F(Procedure, TheNextAnchorWaitsForTheTipToLeaveThePlate)
{
    build();
    operate([this] { return loop->procedure().state() == S::Verify; });
    ASSERT_EQ(loop->procedure().state(), S::Verify);
    auto next = loop->requestProcedure(S::Load);
    ASSERT_FALSE(next.ok());
    EXPECT_NE(next.error().find("retract the tip from the plate first"), std::string::npos) << next.error();
}

TEST_F(Procedure, AnEmergencyStopDuringImplantIsASafeHoldAndTheRunStops)
{
    build();
    operate([this] { return loop->procedure().state() == S::Implant; });
    ASSERT_EQ(loop->procedure().state(), S::Implant);
    loop->requestEmergencyStop();
    runFor(10ms);
    EXPECT_EQ(loop->procedure().state(), S::SafeHold);
    EXPECT_EQ(loop->procedure().machine().history().back().cause, "the loop is in E-STOP");
    // The operator cannot carry on: every step is refused until the loop is reset.
    auto on = loop->requestProcedure(S::Ready);
    ASSERT_FALSE(on.ok());
    EXPECT_NE(on.error().find("reset it first"), std::string::npos) << on.error();
    operate([] { return false; });
    ASSERT_TRUE(user.failed());
    EXPECT_NE(user.failure().find("SafeHold"), std::string::npos) << user.failure();
    EXPECT_FALSE(sim->handle().turning() && sim->handle().released());
}

TEST_F(Procedure, AbortFromAnyStepStopsTheMotion)
{
    build();
    operate([this] { return loop->procedure().state() == S::Navigate; });
    ASSERT_EQ(loop->mode(), LoopMode::Auto);
    ASSERT_TRUE(loop->requestProcedure(S::SafeHold).ok());
    EXPECT_EQ(loop->procedure().state(), S::SafeHold);
    EXPECT_EQ(loop->procedure().machine().history().back().cause, "operator abort");
    // The loop is in SafeHold too: nothing moves until the operator's reset.
    EXPECT_EQ(loop->mode(), LoopMode::SafeHold);
    EXPECT_FALSE(loop->resume().ok());
    EXPECT_FALSE(loop->goToTarget(0).ok());
    EXPECT_FALSE(loop->enterManual().ok());
    const Eigen::Vector3d held = loop->sample().setpointKPa;
    runFor(2s);
    EXPECT_LT((loop->sample().setpointKPa - held).norm(), 1e-9);
}

TEST_F(Procedure, NothingMovesTheRobotWhileAnAnchorIsDriven)
{
    build();
    operate([this] { return loop->procedure().state() == S::Implant; });
    ASSERT_EQ(loop->procedure().state(), S::Implant);
    const Eigen::Vector3d normal = loop->sample().plateToBase.linear().col(2);
    const Eigen::Vector3d side = loop->sample().plateToBase.linear().col(0);
    EXPECT_FALSE(loop->goToTarget(1).ok());
    EXPECT_FALSE(loop->requestSetpoints({10, 10, 10}).ok());
    EXPECT_FALSE(loop->setExpertChambers(true).ok());
    auto sideways = loop->jog(side * 0.2);
    ASSERT_FALSE(sideways.ok());
    EXPECT_NE(sideways.error().find("an anchor is being driven"), std::string::npos) << sideways.error();
    EXPECT_FALSE(loop->jog(-normal * 0.2).ok());
    EXPECT_TRUE(loop->jog(normal * 0.2).ok()); // straight away from the plate is allowed
}

TEST_F(Procedure, ReenteringManualInContactKeepsTheSensedForce)
{
    // GIVEN the tip pressed on the plate with a sensed force
    build();
    operate([this] { return loop->procedure().state() == S::Contact; });
    const Eigen::Vector3d normal = loop->sample().plateToBase.linear().col(2);
    double force = 0.0;
    for (int i = 0; i < 200 && force < 0.8; ++i) {
        static_cast<void>(loop->jog(-normal * 0.2));
        runFor(50ms);
        force = loop->sample().contactForceEstimateN;
    }
    ASSERT_GT(force, 0.8);
    // WHEN the operator leaves manual and takes it again, still pressed on the plate
    loop->leaveManual();
    runFor(100ms);
    ASSERT_TRUE(loop->enterManual().ok());
    // THEN over the next beat the deflection is still read as force, not learnt as model error
    double after = 0.0;
    for (int i = 0; i < 1200; ++i) {
        runFor(1ms);
        after = std::max(after, loop->sample().contactForceEstimateN);
    }
    EXPECT_GT(after, 0.6);
}

TEST_F(Procedure, LosingThePlateInContactHoldsAndNothingCountsAsContact)
{
    build();
    operate([this] { return loop->procedure().state() == S::Contact; });
    const Eigen::Vector3d normal = loop->sample().plateToBase.linear().col(2);
    for (int i = 0; i < 200 && !loop->sample().inContact; ++i) {
        static_cast<void>(loop->jog(-normal * 0.2));
        runFor(50ms);
    }
    ASSERT_TRUE(loop->sample().inContact);
    // WHEN the plate's sensor leaves the field while the tip presses on it
    sim->hidePlate();
    runFor(300ms);
    // THEN the loop holds, and neither contact nor "clear of the plate" is claimed
    EXPECT_EQ(loop->mode(), LoopMode::Hold);
    EXPECT_TRUE(said("plate-stale"));
    EXPECT_FALSE(loop->sample().inContact);
    EXPECT_TRUE(std::isnan(loop->sample().plateGapMm));
    auto implant = loop->requestProcedure(S::Implant);
    ASSERT_FALSE(implant.ok());
    EXPECT_NE(implant.error().find("implant from manual contact"), std::string::npos) << implant.error();
}

TEST_F(Procedure, PushingHardIntoThePlateIsLimitedBelowTissueDamage)
{
    // GIVEN the tip at a target, in Manual, with the plate 2 mm nearer than on the default
    // bench, well within the robot's reach, so that it can press past the force limit
    plateCentreZMm = 44.0;
    build();
    operate([this] { return loop->procedure().state() == S::Contact; });
    ASSERT_EQ(loop->procedure().state(), S::Contact);
    // WHEN the operator keeps pushing toward the plate for 15 s (1 mm every 50 ms)
    const Eigen::Vector3d towardPlate = -loop->sample().plateToBase.linear().col(2);
    int refused = 0;
    for (int i = 0; i < 300; ++i) {
        refused += loop->jog(towardPlate * 1.0).ok() ? 0 : 1;
        runFor(50ms);
    }
    // THEN the force the loop senses is held at its limit, jogs toward the plate are
    // refused, and the true force never reaches the 5.5 N of tissue damage.
    EXPECT_GT(refused, 0);
    EXPECT_TRUE(said("contact-force"));
    EXPECT_LT(maxForceN, 5.5);
    EXPECT_GT(maxForceN, 1.0); // it did press
}

TEST_F(Procedure, ResumeInContactNeverTracesAStaleRunAgain)
{
    // The scenario of issue 27: a trace E-stopped and reset, then the anchor procedure to
    // Contact, then a Hold because the plate's pose was not fresh; F6 resumed the old trace.
    build();
    auto fitted = fitLandmarkFile(QStringLiteral(COILPILOT_SOURCE_DIR "/resources/landmarks/sample-annulus.csv"), 500);
    ASSERT_TRUE(fitted.ok());
    ASSERT_TRUE(loop->setPath(fitted.value().pathMm).ok());
    runFor(2s);
    ASSERT_TRUE(loop->startTrace().ok());
    runFor(3s);
    ASSERT_EQ(loop->mode(), LoopMode::Auto);
    loop->requestEmergencyStop();
    runFor(10ms);
    ASSERT_TRUE(loop->resetEmergencyStop().ok());
    ASSERT_TRUE(loop->ventChambers().ok());
    runFor(3s);
    operate([this] { return loop->procedure().state() == S::Contact; });
    ASSERT_EQ(loop->procedure().state(), S::Contact);
    ASSERT_EQ(loop->mode(), LoopMode::Manual);
    sim->hidePlate();
    runFor(300ms);
    ASSERT_EQ(loop->mode(), LoopMode::Hold);
    sim->hidePlate(false);
    runFor(300ms);
    EXPECT_EQ(loop->sample().resumable, ResumeKind::Manual);
    ASSERT_TRUE(loop->resume().ok());
    EXPECT_EQ(loop->mode(), LoopMode::Manual);
    for (int i = 0; i < 1000; ++i) {
        runFor(1ms);
        ASSERT_NE(loop->mode(), LoopMode::Auto);
    }
    EXPECT_EQ(loop->procedure().state(), S::Contact);
}

TEST_F(Procedure, ImplantAndThePanelJudgeContactOverTheLastBeat)
{
    build();
    operate([this] { return loop->procedure().state() == S::Contact; });
    const Eigen::Vector3d normal = loop->sample().plateToBase.linear().col(2);
    // Close until the beating plate touches the tip at some point of each beat.
    for (int i = 0; i < 200 && !loop->sample().contactHeld; ++i) {
        static_cast<void>(loop->jog(-normal * 0.2));
        runFor(50ms);
    }
    ASSERT_TRUE(loop->sample().contactHeld);
    // WHEN Implant is asked for at an instant the beating plate has moved off the tip
    bool apart = false;
    for (int i = 0; i < 2000 && !apart; ++i) {
        runFor(1ms);
        apart = loop->sample().contactHeld && !loop->sample().inContact;
    }
    ASSERT_TRUE(apart) << "the plate never left the tip within a beat";
    // THEN it is taken on the panel's decision (contact over the last beat), not refused
    // for a gap of this instant
    const Status implant = loop->requestProcedure(S::Implant);
    EXPECT_TRUE(implant.ok()) << implant.error();
}
