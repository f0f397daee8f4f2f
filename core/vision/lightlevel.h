// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

namespace coil::vision {

/// The light an 8-bit grey level stands for, 0..1, on the sRGB curve that every ordinary
/// JPEG and PNG is encoded with. A test of how much darker one thing is than another ("a
/// dot darker than the plate by a quarter") is a ratio of light: on encoded levels the same
/// dot is a third as dark again (0.75 of the light is 0.88 of the level), and the test then
/// depends on the camera's curve.
inline double lightOfLevel(double level)
{
    const double v = std::clamp(level / 255.0, 0.0, 1.0);
    return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
}

/// lightOfLevel at each 8-bit level.
inline const std::array<double, 256> &lightOfLevels()
{
    static const std::array<double, 256> table = [] {
        std::array<double, 256> t{};
        for (int i = 0; i < 256; ++i)
            t[static_cast<std::size_t>(i)] = lightOfLevel(i);
        return t;
    }();
    return table;
}

} // namespace coil::vision
