// SPDX-License-Identifier: BSD-3-Clause
#include "app/runtime/realtime.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <thread>

#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>
#include <unistd.h>

using namespace coil::app;

namespace {

constexpr std::int64_t kMs = 1'000'000;

} // namespace

TEST(DeadlineMonitor, GivesTheLatenessAndTheMissesOfEachWindow)
{
    DeadlineMonitor monitor(kMs);
    std::int64_t deadline = 0;
    bool complete = false;
    // 1000 ticks a second, each 10 µs late, one of them 3.5 ms late having missed 3.
    for (int i = 0; i <= 1000 && !complete; ++i) {
        const bool stall = i == 500;
        const std::int64_t start = deadline + (stall ? 3'500'000 : 10'000);
        complete = monitor.record(deadline, start, stall ? 3 : 0);
        deadline += stall ? 4 * kMs : kMs;
    }
    ASSERT_TRUE(complete);
    const DeadlineFigures &f = monitor.figures();
    EXPECT_NEAR(f.lateP50Us, 10.0, 1e-9);
    EXPECT_NEAR(f.lateP99Us, 10.0, 1e-9);
    EXPECT_NEAR(f.lateMaxUs, 3500.0, 1e-9);
    EXPECT_EQ(f.missed, 3u);
    EXPECT_EQ(f.missedPerMinute, 3u);
    EXPECT_NEAR(f.rateHz, 997.0, 2.0);
}

TEST(DeadlineMonitor, CountsMissesOverTheLastMinuteOnly)
{
    DeadlineMonitor monitor(kMs, 1.0);
    std::int64_t t = 0;
    // Ten missed in the first second, then 70 s without a miss.
    for (int s = 0; s < 71; ++s)
        for (int i = 0; i < 1000; ++i, t += kMs)
            monitor.record(t, t, s == 0 && i == 10 ? 10 : 0);
    monitor.record(t, t, 0);
    EXPECT_EQ(monitor.figures().missedPerMinute, 0u);
    EXPECT_EQ(monitor.figures().missedTotal, 10u);
}

TEST(Realtime, SleepsToAnAbsoluteDeadline)
{
    const std::int64_t deadline = monotonicNs() + 3 * kMs;
    sleepUntilNs(deadline);
    EXPECT_GE(monotonicNs(), deadline);
    const std::int64_t before = monotonicNs();
    sleepUntilNs(before - kMs); // passed: no sleep
    EXPECT_LT(monotonicNs() - before, 50 * kMs);
}

TEST(Realtime, AGrantIsWhatTheThreadGotAndARefusalSaysHowToAllowIt)
{
    RealtimeGrant grant;
    int policy = -1;
    sched_param param{};
    std::thread([&] {
        grant = requestRealtime(kControlThreadPriority);
        pthread_getschedparam(pthread_self(), &policy, &param);
    }).join();
    std::printf("granted: %s\n", grant.describe().c_str());
    EXPECT_EQ(grant.fifo, policy == SCHED_FIFO);
    if (grant.fifo)
        EXPECT_EQ(param.sched_priority, kControlThreadPriority);
    else
        EXPECT_NE(grant.refusal.find("rtprio"), std::string::npos) << grant.refusal;
    EXPECT_EQ(grant.refusal.empty(), grant.fifo && grant.memoryLocked) << grant.refusal;
    EXPECT_NE(grant.describe().find(grant.fifo ? "SCHED_FIFO 80" : "ordinary scheduling"), std::string::npos);
}

/// In a child: a user with no rtprio and a 64 KiB memlock limit, what a fresh desktop
/// account has, asks for real time. Exits 0 when both are refused, each naming its limit.
[[noreturn]] void askWithoutTheRights()
{
    const rlimit none{0, 0};
    setrlimit(RLIMIT_RTPRIO, &none);
    const rlimit small{64 * 1024, 64 * 1024};
    setrlimit(RLIMIT_MEMLOCK, &small);
    if (geteuid() == 0 && setuid(65534) != 0)
        std::_Exit(3);
    const RealtimeGrant g = requestRealtime();
    const bool ok = !g.fifo && !g.memoryLocked && g.refusal.find("rtprio limit 0") != std::string::npos
                    && g.refusal.find("memlock limit 64 KiB") != std::string::npos
                    && g.refusal.find("cap_sys_nice") != std::string::npos;
    std::_Exit(ok ? 0 : 1);
}

[[noreturn]] void askWithRealtimeOff()
{
    setenv("COILPILOT_REALTIME", "off", 1);
    const RealtimeGrant g = requestRealtime();
    int policy = -1;
    sched_param param{};
    pthread_getschedparam(pthread_self(), &policy, &param);
    std::_Exit(g.disabled && !g.fifo && policy == SCHED_OTHER ? 0 : 1);
}

TEST(Realtime, WithoutTheRightsItIsRefusedNamingTheLimits)
{
    EXPECT_EXIT(askWithoutTheRights(), ::testing::ExitedWithCode(0), "");
}

TEST(Realtime, COILPILOT_REALTIME_offAsksForNone)
{
    EXPECT_EXIT(askWithRealtimeOff(), ::testing::ExitedWithCode(0), "");
}
