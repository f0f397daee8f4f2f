// SPDX-License-Identifier: BSD-3-Clause
// A session's stored point lists as replay decodes them: whatever the bytes, refused whole
// or points that are all finite and that write back to text which reads back the same.
#include "devices/session/sessionpoints.h"

#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    using namespace coil::devices;
    const std::string_view text(reinterpret_cast<const char *>(data), size);
    const auto points = pointsFromText(text);
    if (!points)
        return 0;
    for (const auto &p : *points)
        if (!p.allFinite())
            __builtin_trap();
    const auto again = pointsFromText(pointsText(*points));
    if (!again || *again != *points)
        __builtin_trap();
    return 0;
}
