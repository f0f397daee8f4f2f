// SPDX-License-Identifier: BSD-3-Clause
#include "coordinatesystem.h"

#include <algorithm>
#include <cctype>
#include <string>

namespace coil::anatomy {

const char *toString(CoordinateSystem system)
{
    return system == CoordinateSystem::LPS ? "LPS" : "RAS";
}

std::optional<CoordinateSystem> parseCoordinateSystem(std::string_view text)
{
    std::string upper(text);
    std::transform(upper.begin(), upper.end(), upper.begin(),
                   [](unsigned char c) { return char(std::toupper(c)); });
    if (upper == "LPS")
        return CoordinateSystem::LPS;
    if (upper == "RAS")
        return CoordinateSystem::RAS;
    return std::nullopt;
}

} // namespace coil::anatomy
