// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// GCC 12's libstdc++ has no <format>; this is the small part of it that messages need:
// each "{}" is replaced by the next argument as an ostream prints it (doubles with six
// significant digits).

#include <sstream>
#include <string>
#include <string_view>

namespace coil {

namespace detail {

inline void formatRest(std::ostringstream &out, std::string_view pattern)
{
    out << pattern;
}

template <typename First, typename... Rest>
void formatRest(std::ostringstream &out, std::string_view pattern, const First &first,
                const Rest &...rest)
{
    const auto at = pattern.find("{}");
    if (at == std::string_view::npos) {
        out << pattern;
        return;
    }
    out << pattern.substr(0, at) << first;
    formatRest(out, pattern.substr(at + 2), rest...);
}

} // namespace detail

template <typename... Args>
std::string format(std::string_view pattern, const Args &...args)
{
    std::ostringstream out;
    detail::formatRest(out, pattern, args...);
    return out.str();
}

} // namespace coil
