// SPDX-License-Identifier: BSD-3-Clause
#include "core/procedure/anchormedium.h"

#include "core/format.h"

#include <algorithm>
#include <cctype>
#include <string>

namespace coil {

const char *toString(AnchorMedium medium)
{
    switch (medium) {
    case AnchorMedium::EF30: return "ef30";
    case AnchorMedium::Tissue: return "tissue";
    }
    return "?";
}

Result<AnchorMedium> parseAnchorMedium(std::string_view text)
{
    std::string lower(text);
    std::transform(lower.begin(), lower.end(), lower.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    if (lower == "ef30")
        return AnchorMedium::EF30;
    if (lower == "tissue")
        return AnchorMedium::Tissue;
    return Error{format("unknown anchor medium {}: expected \"ef30\" or \"tissue\"", quote(text))};
}

MediumPreset mediumPreset(AnchorMedium medium)
{
    switch (medium) {
    case AnchorMedium::EF30: return {2.5, 1.23, 0.5};
    case AnchorMedium::Tissue: return {4.2, 2.55, 0.5};
    }
    return {};
}

} // namespace coil
