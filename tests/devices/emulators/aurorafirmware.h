// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "pseudoterminal.h"

#include "devices/ndi/combinedapi.h"

#include <array>
#include <atomic>
#include <chrono>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace coil::test {

namespace ndi = coil::devices::ndi;
using coil::devices::PoseStatus;

/// An NDI Aurora behind a pseudo-terminal, for the tracker driver's tests: the Combined
/// API with its CRCs (protocols/ndi-combined-api.md), reset by a NUL byte (a BREAK does not
/// cross a pseudo-terminal), COMM, the port-handle bring-up (PHSR, PINIT, PENA), TSTART,
/// TX and BX replies at 40 Hz frames: handle 0x0A moves on a circle, 0x0B stands still.
/// Misbehaves on request. Runs on its own thread; every public member is thread-safe.
class AuroraFirmware {
public:
    AuroraFirmware();
    ~AuroraFirmware();

    const std::string &portName() const { return m_pty.slaveName(); }

    /// Where handle 0x0A is at the tracker's frame `frame`, in mm.
    static std::array<double, 3> tipAt(std::uint32_t frame);

    void setMissing(int handle, bool missing);
    void setOutOfVolume(int handle, bool out);
    /// The frame counter stops: the same pose, the same frame number, over and over.
    void setFrozen(bool frozen);
    /// The next `n` replies carry a wrong CRC.
    void corruptReplies(int n);
    void setSilent(bool silent);
    /// Does not answer the reset (a tracker switched off).
    void setDeaf(bool deaf);
    void inject(const std::string &raw);
    void unplug();

    /// Every command received, without its CRC, in order.
    std::vector<std::string> commands() const;
    int badCrcCommands() const { return m_badCrc; }
    std::string comm() const;

private:
    void run();
    void handle(const std::string &command);
    void send(const std::string &bytes);
    ndi::TrackingFrame frame() const;

    PseudoTerminal m_pty;
    std::thread m_thread;
    std::atomic<bool> m_stop{false}, m_silent{false}, m_deaf{false}, m_frozen{false};
    std::atomic<int> m_corrupt{0}, m_badCrc{0};

    mutable std::mutex m_mutex; // guards below
    std::vector<std::string> m_commands;
    std::map<int, bool> m_missing, m_outOfVolume;
    std::vector<int> m_initialised, m_enabled;
    bool m_tracking = false;
    std::string m_comm;
    std::chrono::steady_clock::time_point m_start;
    std::uint32_t m_frozenFrame = 0;
};

} // namespace coil::test
