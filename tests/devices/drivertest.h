// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// What the real drivers' tests share: real time, and how long a poll may take.

#include "devices/device.h"

#include "core/loopstate.h"

#include <QCoreApplication>

#include <algorithm>
#include <chrono>
#include <functional>
#include <thread>

namespace coil::test {

/// The steady clock as the control loop hands it to devices.
inline Timestamp now()
{
    return std::chrono::duration_cast<Timestamp>(std::chrono::steady_clock::now().time_since_epoch());
}

/// A poll that waited for the wire would take hundreds of milliseconds (a line's end, a
/// timeout); one that reads what is there takes microseconds. The bound between is loose
/// enough for a loaded machine.
constexpr auto kStall = std::chrono::milliseconds(50);

/// The control loop in miniature, for one device: polls it every millisecond, processing
/// this thread's events (sockets connect there), until `done` or the time is up; `each`
/// runs after every poll (heartbeats, samples, a peer's side). Keeps the longest poll.
struct Poller {
    explicit Poller(devices::Device &d, std::function<void()> after = {}) : device(d), each(std::move(after)) {}
    devices::Device &device;
    std::function<void()> each;
    Timestamp longestPoll{};

    bool runUntil(const std::function<bool()> &done, std::chrono::milliseconds limit)
    {
        const auto end = std::chrono::steady_clock::now() + limit;
        while (std::chrono::steady_clock::now() < end) {
            QCoreApplication::processEvents();
            const Timestamp before = now();
            device.poll(now());
            longestPoll = std::max(longestPoll, now() - before);
            if (each)
                each();
            if (done && done())
                return true;
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
        }
        return done ? done() : true;
    }
    void run(std::chrono::milliseconds time) { runUntil({}, time); }
};

} // namespace coil::test
