// SPDX-License-Identifier: BSD-3-Clause
#include "handlefirmware.h"


#include <chrono>

namespace coil::test {

HandleFirmware::HandleFirmware()
{
    m_thread = std::thread([this] { run(); });
}

HandleFirmware::~HandleFirmware()
{
    m_stop = true;
    m_thread.join();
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
        if (!m_silent && !m_pty.write(std::string_view(reinterpret_cast<const char *>(bytes.data()), bytes.size())))
            ++m_unsent;
    }
}

} // namespace coil::test
