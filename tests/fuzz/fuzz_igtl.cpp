// SPDX-License-Identifier: BSD-3-Clause
// The OpenIGTLink frame parser the tracker reads its stream with, fed what a hostile peer
// might send. The first byte is not sent: its low bit says whether to give each header a
// right CRC-64, so that the version-2 layout and the contents are reached too.
#include "devices/igtl/igtlframe.h"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

using coil::devices::IgtlFrame;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    if (size == 0)
        return 0;
    const bool fixCrc = (data[0] & 1) != 0;
    std::string stream(reinterpret_cast<const char *>(data + 1), size - 1);
    // Read it as the tracker does: message after message until one is incomplete or the
    // stream is out of step.
    std::size_t at = 0;
    for (;;) {
        if (fixCrc && stream.size() - at >= coil::devices::kIgtlHeaderBytes) {
            std::uint64_t body = 0;
            for (int i = 0; i < 8; ++i)
                body = (body << 8) | std::uint8_t(stream[at + 42 + std::size_t(i)]);
            if (body <= stream.size() - at - coil::devices::kIgtlHeaderBytes) {
                const std::uint64_t crc = coil::devices::igtlCrc64(
                    std::string_view(stream).substr(at + coil::devices::kIgtlHeaderBytes, std::size_t(body)));
                for (int i = 0; i < 8; ++i)
                    stream[at + 50 + std::size_t(i)] = char(crc >> (56 - 8 * i));
            }
        }
        const std::string_view rest = std::string_view(stream).substr(at);
        const IgtlFrame f = coil::devices::parseIgtlFrame(rest);
        switch (f.outcome) {
        case IgtlFrame::Outcome::Incomplete:
            if (f.size != 0 || !f.tools.empty() || !f.points.empty())
                __builtin_trap();
            return 0;
        case IgtlFrame::Outcome::OutOfStep:
            if (f.error.empty() || f.error.size() > 200 || !f.tools.empty() || !f.points.empty())
                __builtin_trap();
            return 0;
        case IgtlFrame::Outcome::Refused:
            if (f.error.empty() || f.error.size() > 200 || !f.tools.empty() || !f.points.empty())
                __builtin_trap();
            break;
        case IgtlFrame::Outcome::Message:
            if (!f.error.empty())
                __builtin_trap();
            for (const auto &tool : f.tools) {
                // A pose that came through is finite, and a rotation; an unseen one says why.
                if (tool.seen && (!tool.pose.positionMm.allFinite() || std::abs(tool.pose.orientation.norm() - 1.0) > 1e-9))
                    __builtin_trap();
                if (!tool.seen && tool.status.empty())
                    __builtin_trap();
                for (char c : tool.name)
                    if (c < 0x20 || c > 0x7E)
                        __builtin_trap();
            }
            // POINT and POLYDATA points: never more than the cap, their names printable.
            if (f.points.size() > coil::devices::kIgtlMaxPoints || (!f.points.empty() && f.type != "POINT" && f.type != "POLYDATA"))
                __builtin_trap();
            for (const auto &point : f.points)
                for (char c : point.name)
                    if (c < 0x20 || c > 0x7E)
                        __builtin_trap();
            if (!f.tools.empty() && f.type != "TRANSFORM" && f.type != "POSITION" && f.type != "TDATA" && f.type != "QTDATA")
                __builtin_trap();
            break;
        }
        // A whole message takes at least its header and never more than there is.
        if (f.size < coil::devices::kIgtlHeaderBytes || f.size > rest.size())
            __builtin_trap();
        for (char c : f.type + f.device)
            if (c < 0x20 || c > 0x7E)
                __builtin_trap();
        at += f.size;
    }
}
