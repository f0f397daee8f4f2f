// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// GCC 12's libstdc++ has no <format>; this is the small part of it that messages need:
// each "{}" is replaced by the next argument as an ostream prints it (doubles with six
// significant digits). And quote(), the one way a message shows a value the user gave.
// Numbers are written in the C locale whatever the process's: Qt sets the environment's
// (LC_NUMERIC=de_DE writes "14,5" through printf and std::to_string), and files and
// messages must not change with it.

#include <charconv>
#include <cstddef>
#include <locale>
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
    out.imbue(std::locale::classic());
    detail::formatRest(out, pattern, args...);
    return out.str();
}

/// `value` with `digits` after the point ("-1.3327000"), in the C locale.
inline std::string fixed(double value, int digits)
{
    char text[400]; // 1e308 written out whole, and the digits
    const auto [end, ec] = std::to_chars(text, text + sizeof text, value, std::chars_format::fixed, digits);
    return ec == std::errc{} ? std::string(text, end) : std::string("nan");
}

/// A duration for a message, to 0.01 s, or to 0.1 s from 10 s on ("2.35", "113.4"), in the C locale.
inline std::string fixedSeconds(double valueS)
{
    return fixed(valueS, valueS > -10.0 && valueS < 10.0 ? 2 : 1);
}

/// `value` in the shortest form that reads back exactly ("0.1", "1e+300"), in the C locale.
inline std::string number(double value)
{
    char text[64];
    const auto [end, ec] = std::to_chars(text, text + sizeof text, value);
    return ec == std::errc{} ? std::string(text, end) : std::string("nan");
}

/// How many characters of a value a message shows.
inline constexpr std::size_t kQuotedChars = 60;

/// `text` between two `mark`s, for a message that shows a value the user gave. A text
/// longer than kQuotedChars characters (UTF-8 code points) is cut there, at a character
/// boundary, and followed by an ellipsis and its full length — `"aaaa…" (10485760
/// characters)` — so that a 10 MB field or a 309-digit number cannot make a 10 MB message.
/// Control characters, and bytes that are not UTF-8 (each one character), are shown as '?',
/// so that the message stays one line of text.
/// (Not "quoted": std::quoted would win overload resolution for a std::string argument.)
inline std::string quote(std::string_view text, char mark = '"')
{
    const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(text[i]); };
    std::string out(1, mark);
    std::size_t characters = 0;
    for (std::size_t i = 0; i < text.size(); ++characters) {
        const unsigned char u = byte(i);
        std::size_t length = u >= 0xC2 && u <= 0xDF ? 2 : u >= 0xE0 && u <= 0xEF ? 3 : u >= 0xF0 && u <= 0xF4 ? 4 : 1;
        for (std::size_t k = 1; k < length; ++k) {
            if (i + k >= text.size() || (byte(i + k) & 0xC0) != 0x80) {
                length = 1; // a sequence cut short: its first byte is one bad character
                break;
            }
        }
        if (characters < kQuotedChars) {
            if (length > 1)
                out.append(text, i, length);
            else
                out += (u >= 0x20 && u < 0x7F) ? char(u) : '?'; // control, or not UTF-8
        }
        i += length == 1 && u >= 0x80 ? 1 : length;
    }
    if (characters <= kQuotedChars)
        return out + mark;
    return out + "…" + mark + " (" + std::to_string(characters) + " characters)";
}

} // namespace coil
