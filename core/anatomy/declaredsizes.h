// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// VTK's readers trust the counts a file declares: a 178-byte legacy file that declares a
// billion points makes VTK allocate 24 GB, and a legacy POLYGONS line with a billion cells
// crashes it. These checks read the counts before VTK does and refuse any that exceed what
// the file can hold, or the documented caps below, so that peak memory stays bounded
// whatever a file says. VTK-free, so that they can be fuzzed (tests/fuzz).

#include "core/result.h"

#include <cstdint>
#include <istream>
#include <string>

namespace coil::anatomy {

/// The caps on what a poly data file may declare: at 4 million points and cells a mesh's
/// arrays take under 400 MB in VTK, which keeps any import's peak under 1 GB. CT surfaces
/// are 0.1–1 million triangles; landmark sets are tens of points.
inline constexpr std::uint64_t kMaxDeclaredPoints = 4'000'000;
inline constexpr std::uint64_t kMaxDeclaredCells = 4'000'000;
/// Connectivity entries (a triangle has 3, plus an offset or a count).
inline constexpr std::uint64_t kMaxDeclaredCellIds = 20'000'000;
/// Components × tuples of any one data array.
inline constexpr std::uint64_t kMaxDeclaredValues = 40'000'000;

enum class DeclaringFormat {
    VtkXml,    ///< .vtp: NumberOfPoints="…" and friends in the XML, up to <AppendedData>
    VtkLegacy, ///< .vtk: POINTS n type, POLYGONS n size, POINT_DATA n, FIELD arrays, …
    Ply,       ///< .ply: "element vertex n" lines up to end_header
};

/// Reads `in` (the whole file, `fileBytes` long) and checks every count it declares. The
/// error names `path`, the declaration (with its line for the line-based formats) and the
/// limit it broke. Reads in bounded chunks: memory use is independent of the file.
Status checkDeclaredSizes(std::istream &in, std::uint64_t fileBytes, DeclaringFormat format,
                          const std::string &path);

} // namespace coil::anatomy
