// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// The fields of one line of comma-separated text, as the landmark and the torque-pair
// readers take them: split at every comma, blanks and a carriage return trimmed.

#include <string_view>
#include <vector>

namespace coil {

inline std::string_view trimmedField(std::string_view s)
{
    const auto first = s.find_first_not_of(" \t\r");
    if (first == std::string_view::npos)
        return {};
    const auto last = s.find_last_not_of(" \t\r");
    return s.substr(first, last - first + 1);
}

inline std::vector<std::string_view> csvFields(std::string_view line)
{
    std::vector<std::string_view> fields;
    std::size_t start = 0;
    while (true) {
        const auto comma = line.find(',', start);
        fields.push_back(trimmedField(line.substr(start, comma - start)));
        if (comma == std::string_view::npos)
            return fields;
        start = comma + 1;
    }
}

} // namespace coil
