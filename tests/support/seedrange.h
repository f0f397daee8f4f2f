// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// The seeds a seeded test runs: its own range, or the one an environment variable gives as
// "N" or "FIRST-LAST" (to re-run a failing seed, or to run many more than the suite does).

#include <cstdint>
#include <cstdlib>
#include <string>
#include <utility>

namespace coil::testing {

inline std::pair<std::uint64_t, std::uint64_t> seedRange(const char *variable, std::uint64_t first, std::uint64_t last)
{
    const char *value = std::getenv(variable);
    if (!value || !*value)
        return {first, last};
    const std::string text(value);
    const auto dash = text.find('-');
    const std::uint64_t from = std::stoull(text.substr(0, dash));
    return {from, dash == std::string::npos ? from : std::stoull(text.substr(dash + 1))};
}

} // namespace coil::testing
