// SPDX-License-Identifier: BSD-3-Clause
#include "app/runtime/realtime.h"

#include "core/format.h"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>

namespace coil::app {

namespace {

constexpr int kCapIpcLock = 14; // linux/capability.h

/// Whether the process holds an effective capability (/proc/self/status: CapEff).
bool hasCapability(int capability)
{
    std::ifstream status("/proc/self/status");
    std::string line;
    while (std::getline(status, line))
        if (line.rfind("CapEff:", 0) == 0)
            return (std::stoull(line.substr(7), nullptr, 16) >> capability) & 1U;
    return false;
}

} // namespace

double percentile(std::vector<double> &values, double q)
{
    if (values.empty())
        return 0.0;
    const auto at = std::size_t(q * double(values.size() - 1));
    std::nth_element(values.begin(), values.begin() + std::ptrdiff_t(at), values.end());
    return values[at];
}

std::string RealtimeGrant::describe() const
{
    if (disabled)
        return "ordinary scheduling: COILPILOT_REALTIME=off";
    std::string out = fifo ? format("SCHED_FIFO {}", priority) : std::string("ordinary scheduling");
    if (memoryLocked)
        out += ", memory locked";
    if (!refusal.empty())
        out += "; " + refusal;
    return out;
}

RealtimeGrant requestRealtime(int priority)
{
    RealtimeGrant grant;
    if (const char *env = std::getenv("COILPILOT_REALTIME"); env && std::strcmp(env, "off") == 0) {
        grant.disabled = true;
        return grant;
    }
    std::vector<std::string> refused;
    sched_param param{};
    param.sched_priority = std::clamp(priority, sched_get_priority_min(SCHED_FIFO), sched_get_priority_max(SCHED_FIFO));
    if (const int error = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param); error == 0) {
        grant.fifo = true;
        grant.priority = param.sched_priority;
    } else {
        rlimit rt{};
        getrlimit(RLIMIT_RTPRIO, &rt);
        refused.push_back(format("SCHED_FIFO {} refused ({}; rtprio limit {}): allow it with an rtprio of at least {} "
                                 "in /etc/security/limits.d (e.g. \"@coilpilot - rtprio {}\") or "
                                 "\"setcap cap_sys_nice+ep\" on the program",
                                 param.sched_priority, std::strerror(error),
                                 rt.rlim_cur == RLIM_INFINITY ? std::string("unlimited") : std::to_string(rt.rlim_cur),
                                 param.sched_priority, param.sched_priority));
    }
    // A finite memlock limit would make later allocations fail once it is reached (with
    // MCL_FUTURE): lock only when nothing limits it, or CAP_IPC_LOCK puts it out of force.
    rlimit mem{};
    getrlimit(RLIMIT_MEMLOCK, &mem);
    if (mem.rlim_cur != RLIM_INFINITY && mem.rlim_max == RLIM_INFINITY) {
        const rlimit unlimited{RLIM_INFINITY, RLIM_INFINITY};
        if (setrlimit(RLIMIT_MEMLOCK, &unlimited) == 0)
            mem = unlimited;
    }
    if (mem.rlim_cur != RLIM_INFINITY && !hasCapability(kCapIpcLock)) {
        refused.push_back(format("memory not locked (memlock limit {} KiB): allow it with \"memlock unlimited\" in "
                                 "/etc/security/limits.d or \"setcap cap_ipc_lock+ep\"",
                                 mem.rlim_cur / 1024));
    } else if (mlockall(MCL_CURRENT | MCL_FUTURE | MCL_ONFAULT) == 0) {
        grant.memoryLocked = true;
    } else {
        refused.push_back(format("memory not locked ({})", std::strerror(errno)));
    }
    for (const std::string &r : refused)
        grant.refusal += (grant.refusal.empty() ? "" : "; ") + r;
    return grant;
}

PiMutex::PiMutex()
{
    pthread_mutexattr_t attributes;
    pthread_mutexattr_init(&attributes);
    pthread_mutexattr_setprotocol(&attributes, PTHREAD_PRIO_INHERIT);
    pthread_mutex_init(&m_mutex, &attributes);
    pthread_mutexattr_destroy(&attributes);
}

PiMutex::~PiMutex()
{
    pthread_mutex_destroy(&m_mutex);
}

void PiMutex::lock()
{
    pthread_mutex_lock(&m_mutex);
}

void PiMutex::unlock()
{
    pthread_mutex_unlock(&m_mutex);
}

bool PiMutex::try_lock()
{
    return pthread_mutex_trylock(&m_mutex) == 0;
}

std::int64_t monotonicNs()
{
    timespec ts{};
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return std::int64_t(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

void sleepUntilNs(std::int64_t deadlineNs)
{
    const timespec ts{time_t(deadlineNs / 1'000'000'000), long(deadlineNs % 1'000'000'000)};
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    }
}

DeadlineMonitor::DeadlineMonitor(std::int64_t periodNs, double windowS)
    : m_windowNs(std::int64_t(windowS * 1e9))
{
    m_lateUs.reserve(std::size_t(m_windowNs / std::max<std::int64_t>(periodNs, 1)) + 16);
}

bool DeadlineMonitor::record(std::int64_t deadlineNs, std::int64_t startNs, std::uint64_t missed)
{
    if (m_windowStartNs < 0)
        m_windowStartNs = startNs;
    m_lateUs.push_back(double(std::max<std::int64_t>(startNs - deadlineNs, 0)) * 1e-3);
    m_windowMissed += missed;
    ++m_ticks;
    if (startNs - m_windowStartNs < m_windowNs)
        return false;
    complete(startNs);
    return true;
}

void DeadlineMonitor::finish(std::int64_t endNs)
{
    if (!m_lateUs.empty() && endNs > m_windowStartNs)
        complete(endNs);
}

void DeadlineMonitor::complete(std::int64_t endNs)
{
    DeadlineFigures f;
    f.windowS = double(endNs - m_windowStartNs) * 1e-9;
    f.rateHz = double(m_lateUs.size()) / f.windowS;
    f.lateMaxUs = *std::max_element(m_lateUs.begin(), m_lateUs.end());
    f.lateP50Us = percentile(m_lateUs, 0.5);
    f.lateP99Us = percentile(m_lateUs, 0.99);
    f.missed = m_windowMissed;
    m_missedTotal += m_windowMissed;
    m_minute.emplace_back(endNs, m_windowMissed);
    while (!m_minute.empty() && endNs - m_minute.front().first >= 60'000'000'000)
        m_minute.pop_front();
    for (const auto &w : m_minute)
        f.missedPerMinute += w.second;
    f.missedTotal = m_missedTotal;
    f.ticks = m_ticks;
    m_figures = f;
    m_lateUs.clear();
    m_windowMissed = 0;
    m_windowStartNs = endNs;
}

} // namespace coil::app
