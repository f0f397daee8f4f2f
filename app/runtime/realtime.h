// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// The control thread's claim on the machine: real-time scheduling where the system allows
// it, and the figures of how well it kept its deadlines (resources/guide/real-time.md).

#include <cstdint>
#include <deque>

#include <pthread.h>
#include <string>
#include <vector>

namespace coil::app {

/// The control thread's SCHED_FIFO priority: as cyclictest's, above the kernel's threaded
/// interrupt handlers (50) and every ordinary program, below the kernel's own watchdogs (99).
inline constexpr int kControlThreadPriority = 80;

/// What the calling thread was granted by requestRealtime().
struct RealtimeGrant {
    bool fifo = false;         ///< SCHED_FIFO at `priority`
    int priority = 0;
    bool memoryLocked = false; ///< mlockall: its pages are never swapped out
    std::string refusal;       ///< what was not granted, why, and how to allow it; empty when all was
    bool disabled = false;     ///< COILPILOT_REALTIME=off asked for none

    /// One line: "SCHED_FIFO 80, memory locked" or "ordinary scheduling: …".
    std::string describe() const;
};

/// Asks for SCHED_FIFO at `priority` for the calling thread and locks the process's memory
/// (MCL_CURRENT | MCL_FUTURE | MCL_ONFAULT: what is touched stays resident, nothing is
/// touched in advance). Either may be refused (no CAP_SYS_NICE or rtprio limit, no
/// CAP_IPC_LOCK and a memlock limit below unlimited): the refusal says which and how to
/// allow it. Memory is locked only with an unlimited memlock limit, so that a limit never
/// turns into allocations that fail later. COILPILOT_REALTIME=off in the environment asks
/// for neither.
RealtimeGrant requestRealtime(int priority = kControlThreadPriority);

/// A mutex with priority inheritance (PTHREAD_PRIO_INHERIT), for what the control thread
/// shares with ordinary ones (the GUI's mailboxes, the recorder's queue): a thread that
/// holds it while the loop waits runs at the loop's priority until it lets go, so that an
/// ordinary thread preempted with the lock held never stalls the loop (priority
/// inversion). Lockable: use it with std::lock_guard, std::unique_lock and
/// std::condition_variable_any.
class PiMutex {
public:
    PiMutex();
    ~PiMutex();
    PiMutex(const PiMutex &) = delete;
    PiMutex &operator=(const PiMutex &) = delete;
    void lock();
    void unlock();
    bool try_lock();

private:
    pthread_mutex_t m_mutex;
};

/// The q-quantile (0–1) of `values` by rank, reordering them; 0 when empty.
double percentile(std::vector<double> &values, double q);

/// CLOCK_MONOTONIC in ns: the clock the loop's deadlines are kept by.
std::int64_t monotonicNs();

/// Sleeps until CLOCK_MONOTONIC reads `deadlineNs` (absolute: no drift, however long the
/// caller took since the last deadline); returns at once if it has passed.
void sleepUntilNs(std::int64_t deadlineNs);

/// How a periodic loop kept its deadlines.
struct DeadlineFigures {
    double windowS = 0.0;      ///< the window's span, from its first tick to the next window's
    double rateHz = 0.0;       ///< ticks per second over the window
    double lateP50Us = 0.0;    ///< how late a tick started after its deadline
    double lateP99Us = 0.0;
    double lateMaxUs = 0.0;
    std::uint64_t missed = 0;        ///< deadlines passed with no tick, over the window
    std::uint64_t missedPerMinute = 0; ///< over the last minute
    std::uint64_t missedTotal = 0;
    std::uint64_t ticks = 0;         ///< in total
};

/// Keeps a periodic loop's timing: each tick's start against its deadline, and the
/// deadlines it missed outright. Figures over windows of `windowS`, misses also per minute.
class DeadlineMonitor {
public:
    explicit DeadlineMonitor(std::int64_t periodNs, double windowS = 1.0);

    /// A tick that was due at `deadlineNs` started at `startNs`; the deadlines between it
    /// and the one before that got no tick are `missed`. Returns true when a window is
    /// complete (figures() then has it).
    bool record(std::int64_t deadlineNs, std::int64_t startNs, std::uint64_t missed);
    /// Ends the window under way at `endNs` (a loop that stops), if it has a tick.
    void finish(std::int64_t endNs);
    /// The last complete window.
    const DeadlineFigures &figures() const { return m_figures; }

private:
    void complete(std::int64_t endNs);
    std::int64_t m_windowNs;
    std::int64_t m_windowStartNs = -1;
    std::vector<double> m_lateUs;
    std::uint64_t m_windowMissed = 0;
    std::deque<std::pair<std::int64_t, std::uint64_t>> m_minute; ///< (window end, missed)
    std::uint64_t m_missedTotal = 0;
    std::uint64_t m_ticks = 0;
    DeadlineFigures m_figures;
};

} // namespace coil::app
