// SPDX-License-Identifier: BSD-3-Clause
#include "core/json.h"

#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    auto doc = coil::json::parse(std::string_view(reinterpret_cast<const char *>(data), size));
    if (!doc.ok() && doc.error().empty())
        __builtin_trap(); // every refusal must say why
    return 0;
}
