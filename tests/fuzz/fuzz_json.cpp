// SPDX-License-Identifier: BSD-3-Clause
#include "core/json.h"

#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    auto doc = coil::json::parse(std::string_view(reinterpret_cast<const char *>(data), size));
    // Every refusal says why, in one line of bounded length (the path and values are capped).
    if (!doc.ok() && (doc.error().empty() || doc.error().find('\n') != std::string::npos || doc.error().size() > 400))
        __builtin_trap();
    return 0;
}
