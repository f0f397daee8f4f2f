// SPDX-License-Identifier: BSD-3-Clause
#include "sessionpoints.h"

#include <charconv>
#include <cmath>

namespace coil::devices {

std::string pointsText(const std::vector<Eigen::Vector3d> &points)
{
    std::string s;
    char buffer[32];
    for (const auto &p : points) {
        if (!s.empty())
            s += ';';
        for (int axis = 0; axis < 3; ++axis) {
            const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, p[axis]);
            if (axis > 0)
                s += ' ';
            s.append(buffer, ec == std::errc() ? end : buffer);
        }
    }
    return s;
}

std::optional<std::vector<Eigen::Vector3d>> pointsFromText(std::string_view text)
{
    std::vector<Eigen::Vector3d> out;
    while (!text.empty()) {
        const auto semicolon = text.find(';');
        std::string_view entry = text.substr(0, semicolon);
        text.remove_prefix(semicolon == std::string_view::npos ? text.size() : semicolon + 1);
        if (entry.empty())
            continue; // as written: "" is no points
        Eigen::Vector3d p;
        for (int axis = 0; axis < 3; ++axis) {
            const auto space = entry.find(' ');
            const std::string_view field = entry.substr(0, axis < 2 ? space : std::string_view::npos);
            if (field.empty() || (axis < 2 && space == std::string_view::npos))
                return std::nullopt;
            const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), p[axis]);
            if (ec != std::errc() || end != field.data() + field.size() || !std::isfinite(p[axis]))
                return std::nullopt;
            entry.remove_prefix(axis < 2 ? space + 1 : entry.size());
        }
        out.push_back(p);
    }
    return out;
}

} // namespace coil::devices
