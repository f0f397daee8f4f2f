// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// GCC 12's libstdc++ has no <format>; this is the small part of it that messages need:
// each "{}" is replaced by the next argument as an ostream prints it (doubles with six
// significant digits). And quote(), the one way a message shows a value the user gave.

#include <cstddef>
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

/// How many characters of a value a message shows.
inline constexpr std::size_t kQuotedChars = 60;

/// `text` between two `mark`s, for a message that shows a value the user gave. A
/// longer text than kQuotedChars characters (UTF-8 code points) is cut there, at a character
/// boundary, and followed by an ellipsis and its full length — `"aaaa…" (10485760
/// characters)` — so that a 10 MB field or a 309-digit number cannot make a 10 MB message.
/// Control characters are shown as '?' so that the message stays on one line.
/// (Not "quoted": std::quoted would win overload resolution for a std::string argument.)
inline std::string quote(std::string_view text, char mark = '"')
{
    const auto isLead = [](char c) { return (static_cast<unsigned char>(c) & 0xC0) != 0x80; };
    std::string out(1, mark);
    std::size_t shown = 0;
    std::size_t i = 0;
    for (; i < text.size(); ++i) {
        const char c = text[i];
        if (isLead(c) && shown++ == kQuotedChars)
            break;
        const auto u = static_cast<unsigned char>(c);
        out += (u < 0x20 || u == 0x7F) ? '?' : c;
    }
    if (i == text.size())
        return out + mark;
    std::size_t length = shown - 1;
    for (; i < text.size(); ++i)
        length += isLead(text[i]) ? 1 : 0;
    return out + "…" + mark + " (" + std::to_string(length) + " characters)";
}

} // namespace coil
