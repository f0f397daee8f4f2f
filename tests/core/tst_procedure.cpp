// SPDX-License-Identifier: BSD-3-Clause
#include "core/procedure/procedure.h"

#include <gtest/gtest.h>

using namespace coil;
using namespace std::chrono_literals;
using S = ProcedureState;

namespace {

/// Walks the machine through `states` in order, each transition expected to succeed.
void walk(ProcedureStateMachine &m, std::initializer_list<S> states)
{
    Timestamp t{};
    for (S s : states) {
        t += 1s;
        ASSERT_TRUE(m.transition(s, t, "test").ok()) << toString(m.state()) << " -> " << toString(s);
    }
}

} // namespace

TEST(Procedure, OneAnchorThenTheNextThenDone)
{
    ProcedureStateMachine m;
    EXPECT_EQ(m.anchor(), -1);
    walk(m, {S::Ready, S::Planned, S::Load, S::Navigate, S::Contact, S::Implant, S::Verify});
    EXPECT_EQ(m.anchor(), 0);
    walk(m, {S::Load, S::Navigate, S::Contact, S::Navigate, S::Contact, S::Implant, S::Verify, S::Done});
    EXPECT_EQ(m.anchor(), 1);
    ASSERT_EQ(m.history().size(), 15u);
    EXPECT_EQ(m.history()[2].from, S::Planned);
    EXPECT_EQ(m.history()[2].to, S::Load);
    EXPECT_EQ(m.history()[2].anchor, 0);
    EXPECT_EQ(m.history().back().to, S::Done);
    walk(m, {S::Planned}); // a new run counts from the first anchor again
    EXPECT_EQ(m.anchor(), -1);
}

TEST(Procedure, RefusesSkippedStepsAndSaysWhich)
{
    ProcedureStateMachine m;
    auto skip = m.transition(S::Implant, 1s, "hurry");
    ASSERT_FALSE(skip.ok());
    EXPECT_EQ(skip.error(), "the procedure cannot go from Idle to Implant");
    walk(m, {S::Ready, S::Planned, S::Load});
    EXPECT_FALSE(m.transition(S::Contact, 5s, "").ok()); // navigate first
    EXPECT_FALSE(m.transition(S::Verify, 5s, "").ok());
    EXPECT_EQ(m.state(), S::Load);
    EXPECT_EQ(m.history().size(), 3u); // refusals change nothing and record nothing
}

TEST(Procedure, SafeHoldFromEveryStateAndOutOnlyToReady)
{
    for (int s = 0; s < int(S::SafeHold); ++s) {
        ProcedureStateMachine m;
        const std::vector<S> path{S::Ready, S::Planned, S::Load, S::Navigate, S::Contact, S::Implant, S::Verify, S::Done};
        for (int i = 0; i < s; ++i)
            ASSERT_TRUE(m.transition(path[std::size_t(i)], 1s, "").ok());
        ASSERT_EQ(int(m.state()), s);
        EXPECT_TRUE(m.allows(S::SafeHold));
        m.safeHold(2s, "E-stop");
        m.safeHold(3s, "E-stop again"); // recorded once
        EXPECT_EQ(m.state(), S::SafeHold);
        EXPECT_EQ(m.history().back().cause, "E-stop");
        EXPECT_EQ(m.history().back().time, 2s);
        EXPECT_EQ(m.allowed(), std::vector<S>{S::Ready});
    }
    ProcedureStateMachine m;
    walk(m, {S::Ready, S::Planned, S::Load});
    m.safeHold(4s, "abort");
    walk(m, {S::Ready, S::Planned, S::Load});
    EXPECT_EQ(m.anchor(), 1); // after a SafeHold the count goes on: anchor 0 may be in
}
