// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "core/loopstate.h"

#include <deque>
#include <string>

namespace coil::app {

class ControlEngine;

/// The paper's user, for headless runs: steps the anchor procedure through the same
/// requests the console's buttons make and closes the contact with the same keyboard-jog
/// commands the console sends (ControlEngine::jog), at a person's pace (20 actions a second,
/// 2 mm/s). It turns the simulated handle while loading until the preload and while
/// implanting until the release. Reads only what the console shows: the loop's sample.
class ScriptedOperator {
public:
    /// Acts if it is time to; call after every tick.
    void act(ControlEngine &engine, Timestamp now);

    bool finished() const { return m_finished; }
    bool failed() const { return !m_failure.empty(); }
    /// Why the run stopped short: the procedure's SafeHold cause, a refusal, or a timeout.
    const std::string &failure() const { return m_failure; }

    /// Established contact: in contact over a whole beat, even at the plate's far point.
    static constexpr double kBeatS = 1.2;
    static constexpr double kStepMm = 0.1;    ///< one jog step toward the plate
    static constexpr double kLateralMm = 0.05; ///< the most it corrects sideways per step
    static constexpr double kStateTimeoutS = 60.0;

private:
    void fail(const std::string &why);
    bool request(ControlEngine &engine, ProcedureState to, bool mustSucceed);
    void turn(ControlEngine &engine, bool turning);

    Timestamp m_nextAction{};
    Timestamp m_stateSince{};
    ProcedureState m_lastState = ProcedureState::Idle;
    Timestamp m_preloadAt{-1};
    Timestamp m_establishedSince{-1};
    std::deque<std::pair<Timestamp, double>> m_gaps; ///< plate gap over the last beat
    bool m_finished = false;
    std::string m_failure;
};

} // namespace coil::app
