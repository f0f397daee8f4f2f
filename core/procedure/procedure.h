// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// The anchor procedure as an explicit state machine (DESIGN.md, Runtime): named states,
// the transitions allowed between them, and a record of every transition with its time and
// cause. Pure: the runtime requests a transition, checks its own conditions (devices, path,
// preload, contact) and confirms it here; SafeHold is reachable from every state.

#include "core/loopstate.h"
#include "core/result.h"

#include <string>
#include <vector>

namespace coil {



struct ProcedureTransition {
    Timestamp time{};
    ProcedureState from = ProcedureState::Idle;
    ProcedureState to = ProcedureState::Idle;
    int anchor = -1;   ///< the anchor the procedure is on, or −1
    std::string cause; ///< why: the operator's request, a confirmation, a safety event
};

class ProcedureStateMachine {
public:
    ProcedureState state() const { return m_state; }
    /// The anchor in work (0-based), −1 before the first Load.
    int anchor() const { return m_anchor; }

    /// Whether `to` follows the present state (the runtime's conditions aside).
    bool allows(ProcedureState to) const;
    /// The states the present one may go to, for the console to offer.
    std::vector<ProcedureState> allowed() const;

    /// Moves to `to` if the table allows it; records the transition. Load starts the next
    /// anchor. Errors name both states.
    Status transition(ProcedureState to, Timestamp now, std::string cause);
    /// To SafeHold from any state (abort, E-stop, a safety rule); recorded once per entry.
    void safeHold(Timestamp now, std::string cause);

    const std::vector<ProcedureTransition> &history() const { return m_history; }

private:
    ProcedureState m_state = ProcedureState::Idle;
    int m_anchor = -1;
    std::vector<ProcedureTransition> m_history;
};

} // namespace coil
