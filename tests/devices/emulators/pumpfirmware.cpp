// SPDX-License-Identifier: BSD-3-Clause
#include "pumpfirmware.h"

#include "core/format.h"


#include <cmath>

namespace coil::test {

namespace {

using Clock = std::chrono::steady_clock;
constexpr auto kWatchdog = std::chrono::milliseconds(500);
constexpr double kTimeConstantS = 0.05;  // the pressure loop on the firmware's side
constexpr double kVentRateKPaPerS = 20.0;
constexpr double kUlPerKPa = 12.0;

} // namespace

PumpFirmware::PumpFirmware()
{
    m_lastValid = Clock::now();
    m_thread = std::thread([this] { run(); });
}

PumpFirmware::~PumpFirmware()
{
    m_stop = true;
    m_thread.join();
}

void PumpFirmware::inject(const std::string &raw)
{
    m_pty.write(raw);
}

void PumpFirmware::setSilent(bool silent)
{
    m_silent = silent;
}

void PumpFirmware::unplug()
{
    m_pty.close();
}

PumpState PumpFirmware::state() const
{
    const std::lock_guard lock(m_mutex);
    return m_state;
}

std::array<double, 3> PumpFirmware::pressuresKPa() const
{
    const std::lock_guard lock(m_mutex);
    return m_pressure;
}

std::array<double, 3> PumpFirmware::setpointsKPa() const
{
    const std::lock_guard lock(m_mutex);
    return m_setpoint;
}

void PumpFirmware::reply(const std::string &line)
{
    // m_mutex held
    if (!m_silent)
        m_pty.write(line + "\n");
}

void PumpFirmware::latchFault(const char *event, const std::string &detail)
{
    // m_mutex held. Motors halt and hold: the chambers keep their pressure.
    m_state = PumpState::Fault;
    m_venting = false;
    m_setpoint = m_pressure;
    reply(std::string("EVT ") + event + (detail.empty() ? "" : " " + detail));
}

void PumpFirmware::handle(const std::string &line, Clock::time_point now)
{
    // m_mutex held
    using K = devices::pump::Command::Kind;
    auto command = devices::pump::parseCommand(line);
    if (!command) {
        ++m_malformed;
        reply("ERR 1 " + command.error());
        return;
    }
    m_lastValid = now; // any valid line feeds the watchdog, and the first arms it
    m_armed = true;
    const auto &c = command.value();
    switch (c.kind) {
    case K::Hello: reply("ID coilpump 1.4.0 3"); return;
    case K::Heartbeat:
        ++m_heartbeats;
        reply(format("ACK HB {}", c.sequence));
        return;
    case K::EStop:
        ++m_estops;
        latchFault("ESTOP", "host");
        reply("ACK ESTOP");
        return;
    case K::Clear:
        if (m_state == PumpState::Fault) {
            m_state = PumpState::Run;
            m_setpoint = m_pressure; // clearing moves nothing
            m_target = m_pressure;
        }
        reply("ACK CLEAR");
        return;
    case K::Rate:
        if (c.value < 1 || c.value > 1000) {
            reply("ERR 1 RATE out of range");
            return;
        }
        m_rateHz = c.value;
        reply("ACK RATE");
        return;
    case K::Enable:
    case K::Pid: reply(c.kind == K::Enable ? "ACK EN" : "ACK PID"); return;
    case K::Vent:
        if (m_state != PumpState::Fault) {
            m_venting = true;
            m_target = {0.0, 0.0, 0.0};
        }
        reply("ACK VENT");
        return;
    case K::Setpoint:
        if (m_state == PumpState::Fault) {
            ++m_refusals;
            reply("ERR 4 in FAULT: CLEAR first");
            return;
        }
        if (c.value < 0.0 || c.value > devices::pump::kCeilingKPa) {
            ++m_refusals;
            reply(format("ERR 3 set point {} kPa on channel {} is outside 0 to {} kPa", c.value, c.channel,
                         devices::pump::kCeilingKPa));
            latchFault("OVERPRESSURE", format("channel {}", c.channel));
            return;
        }
        m_venting = false;
        m_setpoint[std::size_t(c.channel - 1)] = c.value;
        m_target[std::size_t(c.channel - 1)] = c.value;
        m_state = PumpState::Run;
        reply("ACK SP");
        return;
    }
}

void PumpFirmware::run()
{
    std::string partial;
    auto last = Clock::now();
    auto nextTelemetry = last;
    const auto start = last;
    while (!m_stop) {
        m_pty.waitReadable(1);
        const std::string bytes = m_pty.read();
        const auto now = Clock::now();
        const std::lock_guard lock(m_mutex);
        for (const char c : bytes) {
            if (c == '\n') {
                if (!m_silent)
                    handle(partial, now);
                partial.clear();
            } else if (partial.size() < 256) {
                partial.push_back(c);
            }
        }
        // The plant: each chamber follows its set point; venting ramps the set points down.
        const double dt = std::chrono::duration<double>(now - last).count();
        last = now;
        if (m_state != PumpState::Fault) {
            for (std::size_t i = 0; i < 3; ++i) {
                if (m_venting)
                    m_setpoint[i] = std::max(m_target[i], m_setpoint[i] - kVentRateKPaPerS * dt);
                m_pressure[i] += (m_setpoint[i] - m_pressure[i]) * (1.0 - std::exp(-dt / kTimeConstantS));
            }
        }
        if (m_armed && m_state != PumpState::Fault && now - m_lastValid > kWatchdog) {
            ++m_watchdogTrips;
            latchFault("WATCHDOG", "no valid line for 500 ms");
        }
        if (now >= nextTelemetry) {
            nextTelemetry = now + std::chrono::microseconds(std::int64_t(1e6 / m_rateHz));
            devices::pump::Telemetry t;
            t.controllerMs = std::uint32_t(std::chrono::duration_cast<std::chrono::milliseconds>(now - start).count());
            for (std::size_t i = 0; i < 3; ++i)
                t.chambers[i] = {m_pressure[i], m_setpoint[i], kUlPerKPa * m_pressure[i]};
            t.state = m_state;
            reply(devices::pump::formatTelemetry(t));
        }
    }
}

} // namespace coil::test
