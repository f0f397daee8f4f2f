// SPDX-License-Identifier: BSD-3-Clause
#include "meshreader.h"

#include "filebytes.h"

#include "core/format.h"
#include "polydatafile.h"

#include <exception>

namespace coil::anatomy {

namespace {

detail::PolyDataFormat toDetail(PolyDataMeshReader::Format format)
{
    switch (format) {
    case PolyDataMeshReader::Format::Stl: return detail::PolyDataFormat::Stl;
    case PolyDataMeshReader::Format::Ply: return detail::PolyDataFormat::Ply;
    case PolyDataMeshReader::Format::Obj: return detail::PolyDataFormat::Obj;
    case PolyDataMeshReader::Format::Vtp: return detail::PolyDataFormat::Vtp;
    case PolyDataMeshReader::Format::LegacyVtk: return detail::PolyDataFormat::LegacyVtk;
    }
    return detail::PolyDataFormat::Vtp;
}

} // namespace

std::string_view PolyDataMeshReader::formatName() const
{
    switch (m_format) {
    case Format::Stl: return "STL surface (.stl)";
    case Format::Ply: return "PLY surface (.ply)";
    case Format::Obj: return "Wavefront OBJ surface (.obj)";
    case Format::Vtp: return "VTK XML poly data (.vtp)";
    case Format::LegacyVtk: return "VTK legacy poly data (.vtk)";
    }
    return "surface";
}

bool PolyDataMeshReader::canRead(const std::string &path) const
{
    const std::string ext = lowerExtension(path);
    switch (m_format) {
    case Format::Stl: return ext == ".stl";
    case Format::Ply: return ext == ".ply";
    case Format::Obj: return ext == ".obj";
    case Format::Vtp: return ext == ".vtp";
    case Format::LegacyVtk: return ext == ".vtk";
    }
    return false;
}

Result<SurfaceMesh> PolyDataMeshReader::read(const std::string &path, const AnatomyOptions &options) const
{
    try {
        return readMesh(path, options);
    } catch (const std::exception &e) {
        return Error{path + ": could not be read: " + e.what()};
    }
}

Result<SurfaceMesh> PolyDataMeshReader::readMesh(const std::string &path, const AnatomyOptions &options) const
{
    auto file = detail::readPolyDataFile(path, toDetail(m_format));
    if (!file)
        return Error{file.error()};
    Eigen::Matrix4d toLpsMm = Eigen::Matrix4d::Identity();
    if (file.value().source.system == CoordinateSystem::RAS)
        toLpsMm.diagonal() << -1.0, -1.0, 1.0, 1.0;
    auto surface = detail::extractSurface(file.value().data, toLpsMm, options.maxTriangles, path);
    if (!surface)
        return Error{surface.error()};
    SurfaceMesh mesh;
    mesh.verticesLpsMm = std::move(surface.value().verticesLpsMm);
    mesh.triangles = std::move(surface.value().triangles);
    mesh.warnings = std::move(surface.value().warnings);
    mesh.source = file.value().source;
    mesh.formatName = std::string(formatName());
    return mesh;
}

const std::vector<std::unique_ptr<MeshReader>> &meshReaders()
{
    static const auto readers = [] {
        using F = PolyDataMeshReader::Format;
        std::vector<std::unique_ptr<MeshReader>> all;
        for (const F format : {F::Stl, F::Ply, F::Obj, F::Vtp, F::LegacyVtk})
            all.push_back(std::make_unique<PolyDataMeshReader>(format));
        all.push_back(std::make_unique<VolumeSurfaceReader>());
        return all;
    }();
    return readers;
}

std::string anatomyFilePatterns()
{
    return "*.stl *.ply *.obj *.vtp *.vtk *.nrrd *.nhdr *.mha *.mhd *.nii *.nii.gz";
}

Result<SurfaceMesh> readAnatomy(const std::string &path, const AnatomyOptions &options)
{
    for (const auto &reader : meshReaders())
        if (reader->canRead(path))
            return reader->read(path, options);
    std::string known;
    for (const auto &reader : meshReaders())
        known += (known.empty() ? "" : ", ") + std::string(reader->formatName());
    const std::string ext = lowerExtension(path);
    return Error{path + ": " + (ext.empty() ? std::string("has no extension") : quote(ext, '\'') + " is not an anatomy format")
                 + "; expected one of: " + known};
}

} // namespace coil::anatomy
