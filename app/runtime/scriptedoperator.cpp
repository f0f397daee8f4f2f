// SPDX-License-Identifier: BSD-3-Clause
#include "app/runtime/scriptedoperator.h"

#include "app/runtime/controlengine.h"

#include "core/format.h"

#include <algorithm>

namespace coil::app {

namespace {

constexpr auto kActionPeriod = std::chrono::milliseconds(50);

} // namespace

void ScriptedOperator::fail(const std::string &why)
{
    if (m_failure.empty())
        m_failure = why;
}

void ScriptedOperator::turn(ControlEngine &engine, bool turning)
{
    if (const Status ok = engine.turnSimulatedHandle(turning); !ok)
        fail(ok.error());
}

bool ScriptedOperator::request(ControlEngine &engine, ProcedureState to, bool mustSucceed)
{
    const Status ok = engine.requestProcedure(to);
    if (!ok && mustSucceed)
        fail(format("{} refused: {}", toString(to), ok.error()));
    return ok.ok();
}

void ScriptedOperator::act(ControlEngine &engine, Timestamp now)
{
    if (m_finished || failed() || now < m_nextAction)
        return;
    m_nextAction = now + kActionPeriod;
    const LoopSample &s = engine.sample();
    const ProcedureState state = engine.procedure().state();
    if (state != m_lastState) {
        m_lastState = state;
        m_stateSince = now;
        m_establishedSince = Timestamp{-1};
        m_preloadAt = Timestamp{-1};
        m_gaps.clear();
    }
    if (seconds(now - m_stateSince) > kStateTimeoutS && state != ProcedureState::Done) {
        fail(format("the procedure stayed in {} for {} s", toString(state), kStateTimeoutS));
        return;
    }
    if (s.plateValid) {
        m_gaps.emplace_back(now, s.plateGapMm);
        while (!m_gaps.empty() && seconds(now - m_gaps.front().first) > kBeatS)
            m_gaps.pop_front();
    }
    const bool fullBeat = !m_gaps.empty() && seconds(now - m_gaps.front().first) >= kBeatS - 0.1;
    double maxGap = -1e9, minGap = 1e9;
    for (const auto &g : m_gaps) {
        maxGap = std::max(maxGap, g.second);
        minGap = std::min(minGap, g.second);
    }
    const Eigen::Vector3d normal = s.plateToBase.linear().col(2); // toward the robot

    switch (state) {
    case ProcedureState::Idle:
        // Ready needs the devices streaming: wait for the bench rather than fail.
        if (s.tipValid && s.plateValid)
            request(engine, ProcedureState::Ready, false);
        break;
    case ProcedureState::Ready:
        request(engine, ProcedureState::Planned, true);
        break;
    case ProcedureState::Planned:
        request(engine, ProcedureState::Load, true);
        break;
    case ProcedureState::Load:
        if (!s.preloadReached) {
            if (!s.handleTurning)
                turn(engine, true);
        } else {
            // Stop at the preload, as the display says, then go.
            if (s.handleTurning)
                turn(engine, false);
            if (m_preloadAt < Timestamp{0})
                m_preloadAt = now;
            else if (seconds(now - m_preloadAt) > 0.3)
                request(engine, ProcedureState::Navigate, true);
        }
        break;
    case ProcedureState::Navigate:
        break; // the closed loop drives; Contact follows the arrival
    case ProcedureState::Contact: {
        if (s.mode != LoopMode::Manual || s.anchorTarget < 0 || s.anchorTarget >= int(s.targetsMm.size()))
            break;
        // Watch the tip against the live target, as on the screen: correct sideways,
        // close in along the plate's normal until the contact holds over a whole beat.
        Eigen::Vector3d toTarget = s.targetsMm[std::size_t(s.anchorTarget)] - s.tipMm;
        Eigen::Vector3d lateral = toTarget - toTarget.dot(normal) * normal;
        if (lateral.norm() > kLateralMm)
            lateral *= kLateralMm / lateral.norm();
        const bool established = fullBeat && maxGap <= 0.0;
        Eigen::Vector3d jog = lateral;
        if (!established)
            jog -= normal * kStepMm;
        if (jog.norm() > 1e-6)
            static_cast<void>(engine.jog(jog)); // a refusal (the force limit) is a cue, not a failure
        if (established) {
            if (m_establishedSince < Timestamp{0})
                m_establishedSince = now;
            else if (seconds(now - m_establishedSince) > 0.5)
                request(engine, ProcedureState::Implant, false);
        } else {
            m_establishedSince = Timestamp{-1};
        }
        break;
    }
    case ProcedureState::Implant:
        if (!s.handleTurning)
            turn(engine, true);
        break;
    case ProcedureState::Verify:
        if (s.handleTurning)
            turn(engine, false);
        if (!(fullBeat && minGap >= AnchorProcedure::kRetractedGapMm + 0.5)) {
            if (s.mode == LoopMode::Manual)
                static_cast<void>(engine.jog(normal * (2.0 * kStepMm)));
        } else if (int(engine.procedure().anchors().size()) >= engine.procedure().anchorsPlanned()) {
            request(engine, ProcedureState::Done, true);
        } else {
            request(engine, ProcedureState::Load, true);
        }
        break;
    case ProcedureState::Done:
        m_finished = true;
        break;
    case ProcedureState::SafeHold: {
        const auto &history = engine.procedure().machine().history();
        fail("the procedure went to SafeHold: " + (history.empty() ? std::string() : history.back().cause));
        break;
    }
    }
}

} // namespace coil::app
