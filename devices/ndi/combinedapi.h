// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "devices/devicetypes.h"

#include "core/result.h"

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace coil::devices::ndi {

/// NDI's Combined API as the Aurora speaks it over serial (protocols/ndi-combined-api.md):
/// framing with CRC-16/ARC, and the replies the console needs. Both directions, so that the
/// emulator in the tests uses the same definitions the driver does. No I/O here.

/// CRC-16/ARC (polynomial 0xA001 reflected, initial 0): "123456789" gives 0xBB3D.
std::uint16_t crc16(std::span<const std::uint8_t> bytes, std::uint16_t crc = 0);
std::uint16_t crc16(std::string_view text, std::uint16_t crc = 0);

/// "CMD:args" with its CRC and the carriage return: "TX:0001" → "TX:0001031A\r".
std::string command(std::string_view commandAndArgs);
/// A received command line (for the emulator): CRC checked and stripped; the error says why.
Result<std::string> checkedCommand(std::string_view line);

/// A text reply without its '\r': the payload, once its trailing four-hex CRC matches.
Result<std::string> checkedReply(std::string_view line);
/// The payload with its CRC and '\r' appended (for the emulator).
std::string reply(std::string_view payload);
/// "ERRORnn" → nn; nothing for any other payload.
std::optional<int> errorCode(std::string_view payload);

/// Port-status bits.
constexpr std::uint32_t kPortOccupied = 0x01;
constexpr std::uint32_t kPortOutOfVolume = 0x40;
constexpr std::uint32_t kPortPartlyOutOfVolume = 0x80;

/// One handle's part of a TX or BX reply.
struct HandleFrame {
    int handle = 0;
    PoseStatus status = PoseStatus::Missing;
    double q[4] = {1, 0, 0, 0}; ///< q0 qx qy qz
    double positionMm[3] = {0, 0, 0};
    double rmsError = 0.0;
    std::uint32_t portStatus = 0;
    std::uint32_t frame = 0;
};

struct TrackingFrame {
    std::vector<HandleFrame> handles;
    std::uint16_t systemStatus = 0;
};

/// A TX:0001 reply's payload (after checkedReply). A valid transform whose port says it is
/// out of volume is reported OutOfVolume: never as a fresh, valid pose.
Result<TrackingFrame> parseTx(std::string_view payload);
std::string encodeTx(const TrackingFrame &frame); ///< the payload, for the emulator

/// The length a BX reply will have, from its first six bytes once they are there (its
/// header CRC checked); nothing while fewer have arrived; an error for a bad header.
Result<std::optional<std::size_t>> bxLength(std::span<const std::uint8_t> bytes);
/// A whole BX:0001 reply: header, body and body CRC checked.
Result<TrackingFrame> parseBx(std::span<const std::uint8_t> bytes);
std::vector<std::uint8_t> encodeBx(const TrackingFrame &frame);

/// A PHSR reply: (handle, status) pairs.
Result<std::vector<std::pair<int, int>>> parsePhsr(std::string_view payload);

} // namespace coil::devices::ndi
