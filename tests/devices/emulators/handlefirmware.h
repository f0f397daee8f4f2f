// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "pseudoterminal.h"

#include "devices/handle/handlepayload.h"

#include <atomic>
#include <cstdint>
#include <string>
#include <thread>

namespace coil::test {

/// The torque handle's serial fallback behind a pseudo-terminal: framed samples at 100 Hz
/// (a torque ramp, its Hall counts, a battery), and on request samples that never leave
/// (sequence gaps), frames with a wrong CRC, noise, silence, unplugging. Thread-safe.
class HandleFirmware {
public:
    HandleFirmware();
    ~HandleFirmware();
    const std::string &portName() const { return m_pty.slaveName(); }

    /// The next `n` samples are counted but never sent (lost in the air).
    void drop(int n) { m_drop = n; }
    /// The next `n` frames go out with a wrong CRC.
    void corrupt(int n) { m_corrupt = n; }
    /// Every `n`th frame goes out with a wrong CRC, from now on (0: none).
    void corruptEvery(int n) { m_corruptEvery = n; }
    void inject(const std::string &raw) { m_pty.write(raw); }
    void setSilent(bool silent) { m_silent = silent; }
    void unplug() { m_pty.close(); }
    /// Samples made so far (sent or not).
    int made() const { return m_made; }
    /// Frames the terminal's full buffer took only part of, or none (the reader fell behind).
    int unsent() const { return m_unsent; }

private:
    void run();

    PseudoTerminal m_pty;
    std::thread m_thread;
    std::atomic<bool> m_stop{false}, m_silent{false};
    std::atomic<int> m_drop{0}, m_corrupt{0}, m_corruptEvery{0}, m_made{0}, m_unsent{0};
};

} // namespace coil::test
