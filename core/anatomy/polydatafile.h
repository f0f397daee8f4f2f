// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// Internal to the anatomy target (it names VTK types): reads one poly data file with VTK's
// own reader for its format, after checking that the content is what the name says.

#include "coordinatesystem.h"

#include "core/result.h"

#include <Eigen/Core>

#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <cstdint>
#include <optional>
#include <vector>
#include <string>

namespace coil::anatomy::detail {

enum class PolyDataFormat { Vtp, LegacyVtk, Stl, Ply, Obj };

struct PolyDataFile {
    vtkSmartPointer<vtkPolyData> data;
    SourceConvention source; ///< from the file's SPACE tag; LPS (not stated) when absent
};

/// `format` from the extension; the bytes are sniffed before VTK sees them. Errors name the
/// file and say what it is not.
Result<PolyDataFile> readPolyDataFile(const std::string &path, PolyDataFormat format);

/// Triangles of `data` (triangulated, and decimated above `maxTriangles`), each vertex
/// mapped by `toLpsMm` (a 4x4 affine from the data's coordinates to LPS mm).
struct Surface {
    std::vector<Eigen::Vector3d> verticesLpsMm;
    std::vector<std::uint32_t> triangles;
    std::vector<std::string> warnings;
};
Result<Surface> extractSurface(vtkPolyData *data, const Eigen::Matrix4d &toLpsMm, std::size_t maxTriangles,
                               const std::string &path);

/// "SPACE=RAS" / "SPACE=LPS" anywhere in a header or comment, as 3D Slicer writes it.
std::optional<CoordinateSystem> spaceTag(const std::string &text);

} // namespace coil::anatomy::detail
