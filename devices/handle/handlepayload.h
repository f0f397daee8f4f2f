// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "core/result.h"

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace coil::devices::handle {

/// The torque handle's sample (protocols/torque-handle.md), 14 bytes little-endian, the
/// same over Bluetooth LE and the serial fallback.
struct Payload {
    std::uint32_t ms = 0;
    std::uint16_t sequence = 0;
    std::uint16_t raw = 0;      ///< Hall ADC counts
    float torqueNmm = 0.0f;     ///< the handle's own estimate; NaN when uncalibrated
    std::uint8_t battery = 0;   ///< %
    std::uint8_t flags = 0;
};
constexpr std::size_t kPayloadBytes = 14;

/// One or two samples (a notification may pack two); an error names what is wrong.
Result<std::vector<Payload>> decode(std::span<const std::uint8_t> bytes);
std::vector<std::uint8_t> encode(const Payload &p);

/// The serial fallback's frame: 0xA5 0x5A, the payload, CRC-16/ARC of the payload
/// (little-endian). The page does not say what the CRC covers; the payload is what varies.
std::vector<std::uint8_t> frame(const Payload &p);

/// Cuts a serial byte stream into samples: resynchronises on the header after garbage,
/// refuses frames whose CRC does not match, never holds more than one frame's bytes.
class Deframer {
public:
    /// Feeds bytes; returns the whole, sound samples they complete.
    std::vector<Payload> push(std::span<const std::uint8_t> bytes);
    std::uint64_t corruptFrames() const { return m_corrupt; }
    std::uint64_t droppedBytes() const { return m_dropped; }

private:
    std::vector<std::uint8_t> m_buffer;
    std::uint64_t m_corrupt = 0;
    std::uint64_t m_dropped = 0;
};

/// Counts samples lost in transit from the 16-bit sequence numbers (wrapping); the same
/// number again is a repeat (dropped), one that goes backwards a restart, not a loss.
class LossCounter {
public:
    /// False for a sample to ignore (a repeat of one already seen).
    bool accept(std::uint16_t sequence);
    std::uint64_t lost() const { return m_lost; }
    std::uint64_t repeats() const { return m_repeats; }
    std::uint64_t restarts() const { return m_restarts; }

private:
    std::optional<std::uint16_t> m_last;
    std::uint64_t m_lost = 0;
    std::uint64_t m_repeats = 0;
    std::uint64_t m_restarts = 0;
};

} // namespace coil::devices::handle
