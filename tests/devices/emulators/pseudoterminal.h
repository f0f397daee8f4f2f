// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <mutex>
#include <string>
#include <string_view>

namespace coil::test {

/// The emulators' end of a pseudo-terminal: a raw, non-blocking master whose slave the
/// driver opens by name, as it would a USB serial port. Thread-safe.
class PseudoTerminal {
public:
    PseudoTerminal(); ///< throws std::runtime_error when no pseudo-terminal can be had
    ~PseudoTerminal();
    PseudoTerminal(const PseudoTerminal &) = delete;
    PseudoTerminal &operator=(const PseudoTerminal &) = delete;

    /// The port the driver opens (/dev/pts/N).
    const std::string &slaveName() const { return m_slaveName; }
    /// Waits up to `ms` for bytes from the driver.
    void waitReadable(int ms) const;
    /// What the driver wrote since the last call; never blocks.
    std::string read();
    /// Never blocks: with the terminal's buffer full (a driver that does not read, a busy
    /// machine) the rest is lost, as on a real line. Whether all of it went.
    bool write(std::string_view bytes);
    /// Closes this end: the port is gone, as when the cable is pulled.
    void close();

private:
    mutable std::mutex m_mutex;
    int m_master = -1;
    std::string m_slaveName;
};

} // namespace coil::test
