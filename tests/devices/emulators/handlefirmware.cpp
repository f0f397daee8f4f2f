// SPDX-License-Identifier: BSD-3-Clause
#include "handlefirmware.h"

#include <fcntl.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <stdexcept>

namespace coil::test {

HandleFirmware::HandleFirmware()
{
    int slave = -1;
    char name[128] = {};
    if (::openpty(&m_master, &slave, name, nullptr, nullptr) != 0)
        throw std::runtime_error("openpty failed");
    termios raw{};
    ::tcgetattr(slave, &raw);
    ::cfmakeraw(&raw);
    ::tcsetattr(slave, TCSANOW, &raw);
    ::close(slave);
    m_slaveName = name;
    ::fcntl(m_master, F_SETFL, ::fcntl(m_master, F_GETFL) | O_NONBLOCK);
    m_thread = std::thread([this] { run(); });
}

HandleFirmware::~HandleFirmware()
{
    m_stop = true;
    m_thread.join();
    unplug();
}

void HandleFirmware::inject(const std::string &raw)
{
    const std::lock_guard lock(m_mutex);
    if (m_master >= 0)
        (void)!::write(m_master, raw.data(), raw.size());
}

void HandleFirmware::unplug()
{
    const std::lock_guard lock(m_mutex);
    if (m_master >= 0)
        ::close(m_master);
    m_master = -1;
}

void HandleFirmware::run()
{
    const auto start = std::chrono::steady_clock::now();
    auto next = start;
    std::uint16_t sequence = 0;
    while (!m_stop) {
        std::this_thread::sleep_until(next);
        next += std::chrono::milliseconds(10);
        devices::handle::Payload p;
        p.ms = std::uint32_t(std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - start).count());
        p.sequence = sequence++;
        p.torqueNmm = float(0.001 * double(p.sequence % 3000)); // a slow ramp, N·mm
        p.raw = std::uint16_t(512 + 15 * p.torqueNmm);
        p.battery = 87;
        ++m_made;
        if (m_drop > 0) {
            --m_drop;
            continue;
        }
        auto bytes = devices::handle::frame(p);
        const int every = m_corruptEvery;
        if (m_corrupt > 0 || (every > 0 && p.sequence % every == 0)) {
            if (m_corrupt > 0)
                --m_corrupt;
            bytes.back() ^= 0x5A;
        }
        const std::lock_guard lock(m_mutex);
        if (m_master >= 0 && !m_silent)
            (void)!::write(m_master, bytes.data(), bytes.size());
    }
}

} // namespace coil::test
