// SPDX-License-Identifier: BSD-3-Clause
#include "pseudoterminal.h"

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <stdexcept>
#include <thread>

namespace coil::test {

PseudoTerminal::PseudoTerminal()
{
    int slave = -1;
    char name[128] = {};
    if (::openpty(&m_master, &slave, name, nullptr, nullptr) != 0)
        throw std::runtime_error("openpty failed");
    termios raw{};
    ::tcgetattr(slave, &raw);
    ::cfmakeraw(&raw);
    ::tcsetattr(slave, TCSANOW, &raw);
    ::close(slave); // the driver opens it by name
    m_slaveName = name;
    ::fcntl(m_master, F_SETFL, ::fcntl(m_master, F_GETFL) | O_NONBLOCK);
}

PseudoTerminal::~PseudoTerminal()
{
    close();
}

void PseudoTerminal::waitReadable(int ms) const
{
    int fd;
    {
        const std::lock_guard lock(m_mutex);
        fd = m_master;
    }
    if (fd < 0) {
        std::this_thread::sleep_for(std::chrono::milliseconds(ms));
        return;
    }
    pollfd p{fd, POLLIN, 0};
    ::poll(&p, 1, ms);
}

std::string PseudoTerminal::read()
{
    const std::lock_guard lock(m_mutex);
    std::string out;
    if (m_master < 0)
        return out;
    char buffer[512];
    for (ssize_t n; (n = ::read(m_master, buffer, sizeof buffer)) > 0;)
        out.append(buffer, std::size_t(n));
    return out;
}

bool PseudoTerminal::write(std::string_view bytes)
{
    const std::lock_guard lock(m_mutex);
    return m_master >= 0 && ::write(m_master, bytes.data(), bytes.size()) == static_cast<ssize_t>(bytes.size());
}

void PseudoTerminal::close()
{
    const std::lock_guard lock(m_mutex);
    if (m_master >= 0)
        ::close(m_master);
    m_master = -1;
}

} // namespace coil::test
