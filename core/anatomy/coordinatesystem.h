// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <Eigen/Core>

#include <optional>
#include <string_view>

namespace coil::anatomy {

/// The patient coordinate convention a file was written in. CoilPilot works in LPS (as
/// DICOM and the CT frame do); 3D Slicer's scene is RAS. The two differ by the sign of x
/// and y.
enum class CoordinateSystem { LPS, RAS };

const char *toString(CoordinateSystem system);

/// "LPS" / "RAS" in any case, as 3D Slicer writes them; nullopt for anything else.
std::optional<CoordinateSystem> parseCoordinateSystem(std::string_view text);

/// A point in `from` expressed in LPS (the conversion is its own inverse).
inline Eigen::Vector3d toLps(const Eigen::Vector3d &point, CoordinateSystem from)
{
    return from == CoordinateSystem::LPS ? point : Eigen::Vector3d(-point.x(), -point.y(), point.z());
}

/// Where a file's convention came from: the file said so, or nothing did and the format's
/// default was assumed (RAS for .fcsv, as Slicer reads old files; LPS for the other formats).
struct SourceConvention {
    CoordinateSystem system = CoordinateSystem::LPS;
    bool stated = false;
};

} // namespace coil::anatomy
