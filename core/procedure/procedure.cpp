// SPDX-License-Identifier: BSD-3-Clause
#include "core/procedure/procedure.h"

#include "core/format.h"

#include <algorithm>

namespace coil {

const char *toString(ProcedureState state)
{
    switch (state) {
    case ProcedureState::Idle: return "Idle";
    case ProcedureState::Ready: return "Ready";
    case ProcedureState::Planned: return "Planned";
    case ProcedureState::Load: return "Load";
    case ProcedureState::Navigate: return "Navigate";
    case ProcedureState::Contact: return "Contact";
    case ProcedureState::Implant: return "Implant";
    case ProcedureState::Verify: return "Verify";
    case ProcedureState::Done: return "Done";
    case ProcedureState::SafeHold: return "SafeHold";
    }
    return "?";
}

bool ProcedureStateMachine::allows(ProcedureState to) const
{
    using S = ProcedureState;
    if (to == S::SafeHold)
        return m_state != S::SafeHold;
    switch (m_state) {
    case S::Idle: return to == S::Ready;
    case S::Ready: return to == S::Planned;
    case S::Planned: return to == S::Load;
    case S::Load: return to == S::Navigate;
    case S::Navigate: return to == S::Contact;
    // Contact may go back to Navigate (the operator lost the target and lets the loop
    // approach again).
    case S::Contact: return to == S::Implant || to == S::Navigate;
    case S::Implant: return to == S::Verify;
    case S::Verify: return to == S::Load || to == S::Done;
    case S::Done: return to == S::Planned;
    // Out of SafeHold only to Ready: the runtime checks devices and chambers again.
    case S::SafeHold: return to == S::Ready;
    }
    return false;
}

std::vector<ProcedureState> ProcedureStateMachine::allowed() const
{
    std::vector<ProcedureState> out;
    for (int s = 0; s <= int(ProcedureState::SafeHold); ++s)
        if (allows(ProcedureState(s)))
            out.push_back(ProcedureState(s));
    return out;
}

Status ProcedureStateMachine::transition(ProcedureState to, Timestamp now, std::string cause)
{
    if (!allows(to))
        return Error{format("the procedure cannot go from {} to {}", toString(m_state), toString(to))};
    if (to == ProcedureState::Load)
        ++m_anchor;
    if (m_state == ProcedureState::Done && to == ProcedureState::Planned)
        m_anchor = -1; // a new run; after a SafeHold the count goes on

    m_history.push_back({now, m_state, to, m_anchor, std::move(cause)});
    m_state = to;
    return {};
}

void ProcedureStateMachine::safeHold(Timestamp now, std::string cause)
{
    if (m_state == ProcedureState::SafeHold)
        return;
    m_history.push_back({now, m_state, ProcedureState::SafeHold, m_anchor, std::move(cause)});
    m_state = ProcedureState::SafeHold;
}

} // namespace coil
