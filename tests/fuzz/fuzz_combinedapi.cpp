// SPDX-License-Identifier: BSD-3-Clause
#include "devices/ndi/combinedapi.h"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

using namespace coil::devices;
using namespace coil::devices::ndi;

namespace {

// Every refusal says why, in one bounded line (it is counted and logged per reply).
void checkRefusal(const std::string &error)
{
    if (error.empty() || error.size() > 400 || error.find('\n') != std::string::npos)
        __builtin_trap();
}

// A frame the driver takes: only a valid pose carries numbers, and those are finite.
void checkFrame(const TrackingFrame &frame)
{
    for (const HandleFrame &h : frame.handles) {
        for (double v : h.q)
            if (!std::isfinite(v))
                __builtin_trap();
        for (double v : h.positionMm)
            if (!std::isfinite(v))
                __builtin_trap();
        if (!std::isfinite(h.rmsError))
            __builtin_trap();
        if (h.status == PoseStatus::Valid && (h.portStatus & kPortOutOfVolume))
            __builtin_trap(); // out of volume is never a fresh, valid pose
    }
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    const std::string_view text(reinterpret_cast<const char *>(data), size);
    const std::span<const std::uint8_t> bytes(data, size);

    // Text replies: the framing, then a TX or PHSR payload (the CRC skipped, so that the
    // fuzzer reaches the payload parsers).
    if (auto payload = checkedReply(text); !payload.ok())
        checkRefusal(payload.error());
    if (auto command = checkedCommand(text); !command.ok())
        checkRefusal(command.error());
    (void)errorCode(text);
    if (auto tx = parseTx(text); !tx.ok()) {
        checkRefusal(tx.error());
    } else {
        checkFrame(tx.value());
        // What the emulator writes, the driver reads back, handle for handle.
        auto again = parseTx(encodeTx(tx.value()));
        if (!again.ok() || again.value().handles.size() != tx.value().handles.size()
            || again.value().systemStatus != tx.value().systemStatus)
            __builtin_trap();
    }
    if (auto phsr = parsePhsr(text); !phsr.ok())
        checkRefusal(phsr.error());

    // Binary replies: the header and the body, as they arrive and whole.
    if (auto length = bxLength(bytes); !length.ok())
        checkRefusal(length.error());
    if (auto bx = parseBx(bytes); !bx.ok()) {
        checkRefusal(bx.error());
    } else {
        checkFrame(bx.value());
        auto again = parseBx(encodeBx(bx.value()));
        if (!again.ok() || again.value().handles.size() != bx.value().handles.size())
            __builtin_trap();
    }
    // The input as a BX body, framed with both CRCs right, so that the body parser is
    // reached without the fuzzer having to find two CRCs.
    if (size <= 0xFFFF) {
        std::vector<std::uint8_t> framed{0xC4, 0xA5, std::uint8_t(size & 0xFF), std::uint8_t(size >> 8)};
        const std::uint16_t headerCrc = crc16(std::span<const std::uint8_t>(framed));
        framed.push_back(std::uint8_t(headerCrc & 0xFF));
        framed.push_back(std::uint8_t(headerCrc >> 8));
        framed.insert(framed.end(), data, data + size);
        const std::uint16_t bodyCrc = crc16(bytes);
        framed.push_back(std::uint8_t(bodyCrc & 0xFF));
        framed.push_back(std::uint8_t(bodyCrc >> 8));
        if (auto bx = parseBx(framed); !bx.ok()) {
            checkRefusal(bx.error());
        } else {
            checkFrame(bx.value());
            auto again = parseBx(encodeBx(bx.value()));
            if (!again.ok() || again.value().handles.size() != bx.value().handles.size())
                __builtin_trap();
        }
    }
    return 0;
}
