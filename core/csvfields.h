// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// Comma-separated text as the landmark and the torque-pair readers take it: a spreadsheet's
// UTF-8 byte-order mark skipped, blank lines and `#` comments passed over, each line split at
// every comma with blanks and a carriage return trimmed.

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

/// The lines of a text that hold data, one at a time: `while (lines.next()) { lines.fields() … }`.
/// The text must outlive it.
class CsvLines {
public:
    explicit CsvLines(std::string_view text)
        : m_text(text.substr(0, 3) == "\xEF\xBB\xBF" ? text.substr(3) : text)
    {
    }

    /// Moves to the next line that is neither blank nor a comment; false at the end.
    bool next()
    {
        while (m_start < m_text.size()) {
            auto end = m_text.find('\n', m_start);
            if (end == std::string_view::npos)
                end = m_text.size();
            m_line = trimmedField(m_text.substr(m_start, end - m_start));
            m_start = end + 1;
            ++m_lineNumber;
            if (m_line.empty() || m_line.front() == '#')
                continue;
            m_fields = csvFields(m_line);
            return true;
        }
        return false;
    }

    std::string_view line() const { return m_line; }
    std::size_t lineNumber() const { return m_lineNumber; } ///< 1-based, blank and comment lines counted
    const std::vector<std::string_view> &fields() const { return m_fields; }

private:
    std::string_view m_text;
    std::size_t m_start = 0;
    std::size_t m_lineNumber = 0;
    std::string_view m_line;
    std::vector<std::string_view> m_fields;
};

} // namespace coil
