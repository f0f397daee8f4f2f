// SPDX-License-Identifier: BSD-3-Clause
#include "aurorafirmware.h"

#include "devices/wirebytes.h"


#include <algorithm>
#include <cmath>

namespace coil::test {

namespace {

using Clock = std::chrono::steady_clock;
constexpr int kHandles[] = {0x0A, 0x0B};
constexpr double kFrameRateHz = 40.0;

} // namespace

AuroraFirmware::AuroraFirmware()
{
    m_start = Clock::now();
    m_thread = std::thread([this] { run(); });
}

AuroraFirmware::~AuroraFirmware()
{
    m_stop = true;
    m_thread.join();
}

std::array<double, 3> AuroraFirmware::tipAt(std::uint32_t frame)
{
    const double a = 2.0 * M_PI * double(frame) / 80.0; // a turn every 2 s
    return {10.0 * std::cos(a), 10.0 * std::sin(a), -150.0};
}

void AuroraFirmware::setMissing(int handle, bool missing)
{
    const std::lock_guard lock(m_mutex);
    m_missing[handle] = missing;
}

void AuroraFirmware::setOutOfVolume(int handle, bool out)
{
    const std::lock_guard lock(m_mutex);
    m_outOfVolume[handle] = out;
}

void AuroraFirmware::setFrozen(bool frozen)
{
    const std::lock_guard lock(m_mutex);
    m_frozenFrame = std::uint32_t(std::chrono::duration<double>(Clock::now() - m_start).count() * kFrameRateHz);
    m_frozen = frozen;
}

void AuroraFirmware::corruptReplies(int n) { m_corrupt = n; }
void AuroraFirmware::setSilent(bool silent) { m_silent = silent; }
void AuroraFirmware::setDeaf(bool deaf) { m_deaf = deaf; }

void AuroraFirmware::inject(const std::string &raw)
{
    m_pty.write(raw);
}

void AuroraFirmware::unplug()
{
    m_pty.close();
}

std::vector<std::string> AuroraFirmware::commands() const
{
    const std::lock_guard lock(m_mutex);
    return m_commands;
}

std::string AuroraFirmware::comm() const
{
    const std::lock_guard lock(m_mutex);
    return m_comm;
}

void AuroraFirmware::send(const std::string &bytes)
{
    // m_mutex held
    if (m_silent)
        return;
    std::string out = bytes;
    if (m_corrupt > 0 && out.size() > 3) {
        --m_corrupt;
        out[out.size() - 2] ^= 0x01; // the CRC's last byte (text) or the body CRC (binary)
    }
    m_pty.write(out);
}

ndi::TrackingFrame AuroraFirmware::frame() const
{
    // m_mutex held
    const std::uint32_t number = m_frozen ? m_frozenFrame
                                          : std::uint32_t(std::chrono::duration<double>(Clock::now() - m_start).count()
                                                          * kFrameRateHz);
    ndi::TrackingFrame f;
    for (int handle : m_enabled) {
        ndi::HandleFrame h;
        h.handle = handle;
        h.frame = number;
        h.portStatus = ndi::kPortOccupied | 0x30; // occupied, initialised, enabled
        const auto missing = m_missing.find(handle);
        if (missing != m_missing.end() && missing->second) {
            h.status = PoseStatus::Missing;
        } else {
            h.status = PoseStatus::Valid;
            const auto p = handle == 0x0A ? tipAt(number) : std::array<double, 3>{0.0, 0.0, -200.0};
            std::copy(p.begin(), p.end(), h.positionMm);
            h.rmsError = 0.02;
            if (const auto out = m_outOfVolume.find(handle); out != m_outOfVolume.end() && out->second)
                h.portStatus |= ndi::kPortOutOfVolume;
        }
        f.handles.push_back(h);
    }
    return f;
}

void AuroraFirmware::handle(const std::string &line)
{
    // m_mutex held
    auto checked = ndi::checkedCommand(line);
    if (!checked) {
        ++m_badCrc;
        send(ndi::reply("ERROR04")); // invalid CRC
        return;
    }
    const std::string command = checked.value();
    m_commands.push_back(command);
    const auto colon = command.find(':');
    const std::string verb = command.substr(0, colon);
    const std::string args = colon == std::string::npos ? std::string() : command.substr(colon + 1);
    const auto handleArg = [&] { return int(std::stoul(args.substr(0, 2), nullptr, 16)); };
    const auto phsr = [&](const std::vector<int> &handles) {
        std::string out = devices::wire::hex(std::uint32_t(handles.size()), 2);
        for (int h : handles)
            out += devices::wire::hex(std::uint32_t(h), 2) + "001";
        return out;
    };
    if (verb == "INIT" || verb == "COMM" || verb == "TSTOP") {
        if (verb == "COMM")
            m_comm = args;
        if (verb == "TSTOP")
            m_tracking = false;
        send(ndi::reply("OKAY"));
    } else if (verb == "PHSR") {
        std::vector<int> list;
        for (int h : kHandles) {
            const bool initialised = std::count(m_initialised.begin(), m_initialised.end(), h) > 0;
            const bool enabled = std::count(m_enabled.begin(), m_enabled.end(), h) > 0;
            if ((args == "02" && !initialised) || (args == "03" && initialised && !enabled))
                list.push_back(h);
        }
        send(ndi::reply(phsr(args == "01" ? std::vector<int>{} : list)));
    } else if (verb == "PINIT") {
        m_initialised.push_back(handleArg());
        send(ndi::reply("OKAY"));
    } else if (verb == "PENA") {
        m_enabled.push_back(handleArg());
        send(ndi::reply("OKAY"));
    } else if (verb == "TSTART") {
        m_tracking = true;
        send(ndi::reply("OKAY"));
    } else if (verb == "TX" || verb == "BX") {
        if (!m_tracking) {
            send(ndi::reply("ERROR0C")); // not in tracking mode
            return;
        }
        if (verb == "TX") {
            send(ndi::reply(ndi::encodeTx(frame())));
        } else {
            const auto bytes = ndi::encodeBx(frame());
            send(std::string(bytes.begin(), bytes.end()));
        }
    } else {
        send(ndi::reply("ERROR01")); // invalid command
    }
}

void AuroraFirmware::run()
{
    std::string partial;
    while (!m_stop) {
        m_pty.waitReadable(1);
        const std::string bytes = m_pty.read();
        const std::lock_guard lock(m_mutex);
        for (const char c : bytes) {
            if (c == '\0') { // the emulator's BREAK: a reset to 9600 baud, nothing enabled
                partial.clear();
                if (m_deaf)
                    continue;
                m_initialised.clear();
                m_enabled.clear();
                m_tracking = false;
                m_comm.clear();
                send("RESETBE6F\r");
            } else if (c == '\r') {
                if (!m_deaf)
                    handle(partial);
                partial.clear();
            } else if (partial.size() < 128) {
                partial.push_back(c);
            }
        }
    }
}

} // namespace coil::test
