// SPDX-License-Identifier: BSD-3-Clause
#include "handlepayload.h"

#include "devices/ndi/combinedapi.h"
#include "devices/wirebytes.h"

#include "core/format.h"

#include <cstring>

namespace coil::devices::handle {

namespace {

constexpr std::uint8_t kHeader[2] = {0xA5, 0x5A};
constexpr std::size_t kFrameBytes = 2 + kPayloadBytes + 2;

} // namespace

Result<std::vector<Payload>> decode(std::span<const std::uint8_t> bytes)
{
    if (bytes.size() != kPayloadBytes && bytes.size() != 2 * kPayloadBytes)
        return Error{format("a handle notification of {} bytes (a sample is {}, two are {})", bytes.size(),
                            kPayloadBytes, 2 * kPayloadBytes)};
    std::vector<Payload> out;
    for (std::size_t at = 0; at < bytes.size(); at += kPayloadBytes) {
        Payload p;
        p.ms = wire::readLittle<std::uint32_t>(bytes, at);
        p.sequence = wire::readLittle<std::uint16_t>(bytes, at + 4);
        p.raw = wire::readLittle<std::uint16_t>(bytes, at + 6);
        p.torqueNmm = wire::readLittle<float>(bytes, at + 8);
        p.battery = bytes[at + 12];
        p.flags = bytes[at + 13];
        if (p.battery > 100)
            return Error{format("the battery reads {} %", int(p.battery))};
        out.push_back(p);
    }
    return out;
}

std::vector<std::uint8_t> encode(const Payload &p)
{
    std::vector<std::uint8_t> out;
    wire::appendLittle(out, p.ms);
    wire::appendLittle(out, p.sequence);
    wire::appendLittle(out, p.raw);
    wire::appendLittle(out, p.torqueNmm);
    out.push_back(p.battery);
    out.push_back(p.flags);
    return out;
}

std::vector<std::uint8_t> frame(const Payload &p)
{
    std::vector<std::uint8_t> out = encode(p);
    const std::uint16_t crc = ndi::crc16(std::span(out));
    out.insert(out.begin(), {kHeader[0], kHeader[1]});
    wire::appendLittle(out, crc);
    return out;
}

std::vector<Payload> Deframer::push(std::span<const std::uint8_t> bytes)
{
    std::vector<Payload> out;
    for (const std::uint8_t b : bytes) {
        m_buffer.push_back(b);
        // Hold only what can still be a frame's beginning.
        if (m_buffer.size() == 1 && m_buffer[0] != kHeader[0]) {
            ++m_dropped;
            m_buffer.clear();
            continue;
        }
        if (m_buffer.size() == 2 && m_buffer[1] != kHeader[1]) {
            ++m_dropped;
            m_buffer.erase(m_buffer.begin());
            if (m_buffer[0] != kHeader[0]) {
                ++m_dropped;
                m_buffer.clear();
            }
            continue;
        }
        if (m_buffer.size() < kFrameBytes)
            continue;
        const auto payload = std::span(m_buffer).subspan(2, kPayloadBytes);
        const auto crc = wire::readLittle<std::uint16_t>(std::span(m_buffer), 2 + kPayloadBytes);
        auto decoded = crc == ndi::crc16(payload) ? decode(payload) : Result<std::vector<Payload>>(Error{"CRC"});
        if (decoded) {
            out.push_back(decoded.value().front());
            m_buffer.clear();
        } else {
            // Not a frame after all: count it, and look for a header inside what was held.
            ++m_corrupt;
            std::vector<std::uint8_t> rest(m_buffer.begin() + 1, m_buffer.end());
            m_buffer.clear();
            const auto again = push(rest);
            out.insert(out.end(), again.begin(), again.end());
        }
    }
    return out;
}

bool LossCounter::accept(std::uint16_t sequence)
{
    if (m_last) {
        const auto gap = std::uint16_t(sequence - *m_last);
        if (gap == 0) {
            ++m_repeats; // the same sample again
            return false;
        }
        if (gap >= 0x8000) {
            ++m_restarts; // backwards: the handle started counting again
            m_last = sequence;
            return true;
        }
        m_lost += gap - 1u;
    }
    m_last = sequence;
    return true;
}

} // namespace coil::devices::handle
