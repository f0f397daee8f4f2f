// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace coil {

/// Whether `bytes` are text in a wide Unicode encoding (UTF-16 or UTF-32, with a
/// byte-order mark, or without one as ASCII text with zero bytes between its letters), and
/// which: "UTF-16 (little-endian)" and so on. Every text reader here reads UTF-8; a file
/// saved as "Unicode" by Windows tools is UTF-16, and is named so rather than "binary".
inline std::optional<std::string> wideTextEncoding(std::string_view bytes)
{
    auto starts = [&](std::string_view mark) { return bytes.substr(0, mark.size()) == mark; };
    using namespace std::string_view_literals;
    if (starts("\xFF\xFE\0\0"sv))
        return "UTF-32 (little-endian)";
    if (starts("\0\0\xFE\xFF"sv))
        return "UTF-32 (big-endian)";
    if (starts("\xFF\xFE"sv))
        return "UTF-16 (little-endian)";
    if (starts("\xFE\xFF"sv))
        return "UTF-16 (big-endian)";
    // Without a mark: printable ASCII in every 2nd or 4th byte and zero bytes between.
    const std::size_t n = std::min<std::size_t>(bytes.size(), 256) / 4 * 4;
    if (n < 8)
        return std::nullopt;
    auto pattern = [&](std::size_t width, std::size_t at) {
        for (std::size_t i = 0; i < n; ++i) {
            const unsigned char c = static_cast<unsigned char>(bytes[i]);
            if ((i % width == at) != (c != 0) || (i % width == at && c > 0x7E))
                return false;
        }
        return true;
    };
    if (pattern(4, 0))
        return "UTF-32 (little-endian)";
    if (pattern(4, 3))
        return "UTF-32 (big-endian)";
    if (pattern(2, 0))
        return "UTF-16 (little-endian)";
    if (pattern(2, 1))
        return "UTF-16 (big-endian)";
    return std::nullopt;
}

/// "is UTF-16 (little-endian) text; save it as UTF-8", for a message after a file's name.
inline std::optional<std::string> wideTextProblem(std::string_view bytes)
{
    if (auto encoding = wideTextEncoding(bytes))
        return "is " + *encoding + " text; CoilPilot reads UTF-8 (save it as UTF-8)";
    return std::nullopt;
}

/// `text` for one line of a table or a message: each control character (a newline, a bell,
/// an escape sequence's ESC) becomes '?'. Labels in files people send are shown this way.
inline std::string printableLine(std::string_view text)
{
    std::string out(text);
    for (char &c : out)
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7F)
            c = '?';
    return out;
}

} // namespace coil
