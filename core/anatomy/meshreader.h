// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "coordinatesystem.h"

#include "core/result.h"

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace coil::anatomy {

/// An anatomy surface for display, in LPS millimetres (the CT frame).
struct SurfaceMesh {
    std::vector<Eigen::Vector3d> verticesLpsMm;
    std::vector<std::uint32_t> triangles; ///< three vertex indices per triangle
    SourceConvention source;
    std::string formatName;
    std::vector<std::string> warnings; ///< e.g. reduced for display
    std::size_t triangleCount() const { return triangles.size() / 3; }
};

struct AnatomyOptions {
    /// Volumes: the surface's iso-value in the volume's units (HU for CT). Unset: Otsu's
    /// threshold of the volume's histogram.
    std::optional<double> isoValue;
    /// Meshes with more triangles are reduced for display by vertex clustering (the scene
    /// draws every triangle).
    std::size_t maxTriangles = 60'000;
};

/// One anatomy format. canRead() looks at the name; read() checks the content, and returns
/// a whole mesh or an error. Stateless; any thread.
class MeshReader {
public:
    virtual ~MeshReader() = default;
    virtual std::string_view formatName() const = 0;
    virtual bool canRead(const std::string &path) const = 0;
    virtual Result<SurfaceMesh> read(const std::string &path, const AnatomyOptions &options) const = 0;
};

/// A surface file read with VTK's reader for its format: STL, PLY, OBJ, VTK XML (.vtp) or
/// legacy (.vtk) poly data. The convention comes from the SPACE tag 3D Slicer writes into
/// each of these; LPS when absent. (One class: the formats differ only in VTK's reader.)
class PolyDataMeshReader final : public MeshReader {
public:
    enum class Format { Stl, Ply, Obj, Vtp, LegacyVtk };
    explicit PolyDataMeshReader(Format format) : m_format(format) {}
    std::string_view formatName() const override;
    bool canRead(const std::string &path) const override;
    Result<SurfaceMesh> read(const std::string &path, const AnatomyOptions &options) const override;

private:
    Result<SurfaceMesh> readMesh(const std::string &path, const AnatomyOptions &options) const;
    Format m_format;
};

/// A CT volume (.nrrd, .nhdr, .mha, .mhd, .nii, .nii.gz) surfaced at an iso-value with flying
/// edges. Voxel-to-patient geometry from the header: NRRD space/space directions/space origin,
/// MetaImage Offset/TransformMatrix/ElementSpacing (LPS), NIfTI sform or qform (RAS).
class VolumeSurfaceReader final : public MeshReader {
public:
    std::string_view formatName() const override { return "CT volume (.nrrd, .mha, .nii)"; }
    bool canRead(const std::string &path) const override;
    Result<SurfaceMesh> read(const std::string &path, const AnatomyOptions &options) const override;

private:
    Result<SurfaceMesh> readVolume(const std::string &path, const AnatomyOptions &options) const;
};

const std::vector<std::unique_ptr<MeshReader>> &meshReaders();

/// Reads an anatomy mesh or volume with the reader for its name.
Result<SurfaceMesh> readAnatomy(const std::string &path, const AnatomyOptions &options = {});

/// The file dialog filter for every anatomy format.
std::string anatomyFilePatterns();

} // namespace coil::anatomy
