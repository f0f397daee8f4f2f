// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "pseudoterminal.h"

#include "devices/serial/pumpprotocol.h"

#include <array>
#include <atomic>
#include <chrono>
#include <mutex>
#include <string>
#include <thread>

namespace coil::test {

/// The pump controller's firmware, emulated behind a pseudo-terminal for the driver's
/// tests: the line protocol (protocols/pump-controller.md), a first-order pressure plant
/// per channel, telemetry at RATE Hz, the 500 ms watchdog (no valid line: latched FAULT;
/// armed by the first valid line),
/// the refusal of set points above the ceiling (ERR, latched FAULT), ESTOP and CLEAR.
/// It also misbehaves on request: raw bytes injected, silence, unplugging. Runs on a
/// thread of its own; every public member is thread-safe.
class PumpFirmware {
public:
    PumpFirmware();
    ~PumpFirmware();

    /// The port the driver opens (the pseudo-terminal's slave side, /dev/pts/N).
    const std::string &portName() const { return m_pty.slaveName(); }

    /// Bytes written to the host as they are, between whole lines.
    void inject(const std::string &raw);
    /// Stops answering and reporting (the firmware hung); the watchdog runs on.
    void setSilent(bool silent);
    /// Closes its side of the link: the port is gone, as when the USB cable is pulled.
    void unplug();

    PumpState state() const;
    std::array<double, 3> pressuresKPa() const;
    std::array<double, 3> setpointsKPa() const;
    int heartbeats() const { return m_heartbeats; }
    int watchdogTrips() const { return m_watchdogTrips; }
    int refusals() const { return m_refusals; }
    int estops() const { return m_estops; }
    int malformed() const { return m_malformed; }

private:
    void run();
    void handle(const std::string &line, std::chrono::steady_clock::time_point now);
    void reply(const std::string &line);
    void latchFault(const char *event, const std::string &detail);

    PseudoTerminal m_pty;
    std::thread m_thread;
    std::atomic<bool> m_stop{false};
    std::atomic<bool> m_silent{false};

    mutable std::mutex m_mutex; // guards everything below
    PumpState m_state = PumpState::Idle;
    std::array<double, 3> m_pressure{};
    std::array<double, 3> m_setpoint{};
    std::array<double, 3> m_target{}; ///< where the set point ramps to while venting
    bool m_venting = false;
    bool m_armed = false; ///< the watchdog runs from the first valid line: before, nobody is there to lose
    double m_rateHz = 100.0;
    std::chrono::steady_clock::time_point m_lastValid;
    std::atomic<int> m_heartbeats{0}, m_watchdogTrips{0}, m_refusals{0}, m_estops{0}, m_malformed{0};
};

} // namespace coil::test
