// SPDX-License-Identifier: BSD-3-Clause
#include "core/anatomy/landmarkreader.h"

#include <cmath>
#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    const std::string_view text(reinterpret_cast<const char *>(data), size);
    auto set = coil::anatomy::MarkupsJsonReader::parse(text, "fuzz.mrk.json");
    // Whatever comes in: an error that names the file, or at least three finite points.
    if (!set.ok() && set.error().rfind("fuzz.mrk.json: ", 0) != 0)
        __builtin_trap();
    if (set.ok()) {
        if (set.value().pointsLpsMm.size() < 3 || set.value().labels.size() != set.value().pointsLpsMm.size())
            __builtin_trap();
        for (const auto &p : set.value().pointsLpsMm)
            if (!p.allFinite())
                __builtin_trap();
    }
    return 0;
}
