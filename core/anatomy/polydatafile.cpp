// SPDX-License-Identifier: BSD-3-Clause
#include "polydatafile.h"

#include "declaredsizes.h"
#include "filebytes.h"
#include "vtkerrors.h"

#include "core/path/closedspline.h"
#include "core/format.h"

#include <vtkAbstractArray.h>
#include <vtkCellArray.h>
#include <vtkCellArrayIterator.h>
#include <vtkPoints.h>
#include <vtkMassProperties.h>
#include <vtkBinnedDecimation.h>
#include <vtkTriangleFilter.h>
#include <vtkExecutive.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkOBJReader.h>
#include <vtkPLYReader.h>
#include <vtkPolyDataReader.h>
#include <vtkSTLReader.h>
#include <vtkStringArray.h>
#include <vtkXMLPolyDataReader.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace coil::anatomy::detail {

namespace {

constexpr std::uintmax_t kMaxPolyDataBytes = 1024ull * 1024 * 1024;

std::string head(const std::string &path, std::size_t bytes)
{
    std::ifstream in(path, std::ios::binary);
    std::string out(bytes, '\0');
    in.read(out.data(), std::streamsize(bytes));
    out.resize(std::size_t(in.gcount()));
    return out;
}

std::string describeStart(const std::string &bytes)
{
    std::string shown;
    for (const char c : bytes.substr(0, 16))
        shown += (static_cast<unsigned char>(c) >= 0x20 && static_cast<unsigned char>(c) < 0x7f) ? c : '.';
    return "it starts with '" + shown + "'";
}

Status sniff(const std::string &path, PolyDataFormat format, std::uintmax_t size)
{
    const std::string start = head(path, 4096);
    std::size_t first = start.find_first_not_of(" \t\r\n");
    const std::string body = first == std::string::npos ? std::string() : start.substr(first);
    switch (format) {
    case PolyDataFormat::Vtp:
        if (!(body.starts_with("<?xml") || body.starts_with("<VTKFile")))
            return Error{path + ": is not a VTK XML file (" + describeStart(start) + ")"};
        if (body.find("type=\"PolyData\"") == std::string::npos)
            return Error{path + ": is a VTK XML file but not PolyData (expected <VTKFile type=\"PolyData\">)"};
        return {};
    case PolyDataFormat::LegacyVtk:
        if (!start.starts_with("# vtk DataFile Version"))
            return Error{path + ": is not a legacy VTK file (expected '# vtk DataFile Version'; "
                         + describeStart(start) + ")"};
        return {};
    case PolyDataFormat::Stl: {
        if (size >= 84) {
            std::uint32_t triangles = 0;
            std::memcpy(&triangles, start.data() + 80, 4);
            if (84 + 50 * std::uintmax_t(triangles) == size) {
                if (triangles == 0)
                    return Error{path + ": is a binary STL with no triangles"};
                if (triangles > kMaxDeclaredCells)
                    return Error{coil::format("{}: holds {} triangles, more than the {} CoilPilot reads", path, triangles,
                                        kMaxDeclaredCells)};
                return {};
            }
        }
        if (body.starts_with("solid") && start.find("facet") != std::string::npos)
            return {};
        return Error{path + ": is not an STL file (neither a binary STL of matching size nor ASCII 'solid ... facet'; "
                     + describeStart(start) + ")"};
    }
    case PolyDataFormat::Ply:
        if (!start.starts_with("ply\n") && !start.starts_with("ply\r\n"))
            return Error{path + ": is not a PLY file (expected 'ply' on the first line; " + describeStart(start) + ")"};
        return {};
    case PolyDataFormat::Obj:
        if (start.find('\0') != std::string::npos)
            return Error{path + ": is a binary file, not a Wavefront OBJ"};
        return {};
    }
    return {};
}

} // namespace

std::optional<CoordinateSystem> spaceTag(const std::string &text)
{
    const auto at = text.find("SPACE=");
    if (at == std::string::npos)
        return std::nullopt;
    return parseCoordinateSystem(text.substr(at + 6, 3));
}

Result<PolyDataFile> readPolyDataFile(const std::string &path, PolyDataFormat format)
{
    if (auto ok = checkReadableFile(path, kMaxPolyDataBytes); !ok)
        return Error{ok.error()};
    std::error_code ec;
    const auto size = std::filesystem::file_size(path, ec);
    if (auto ok = sniff(path, format, size); !ok)
        return Error{ok.error()};
    // VTK allocates what a header declares before it reads a byte of data: check first.
    if (format == PolyDataFormat::Vtp || format == PolyDataFormat::LegacyVtk || format == PolyDataFormat::Ply) {
        std::ifstream in(path, std::ios::binary);
        const auto declaring = format == PolyDataFormat::Vtp         ? DeclaringFormat::VtkXml
                               : format == PolyDataFormat::LegacyVtk ? DeclaringFormat::VtkLegacy
                                                                     : DeclaringFormat::Ply;
        if (auto ok = checkDeclaredSizes(in, size, declaring, path); !ok)
            return Error{ok.error()};
    }

    VtkMessages messages;
    PolyDataFile out;
    std::optional<CoordinateSystem> tagged;
    auto run = [&](auto &reader) {
        reader->SetFileName(path.c_str());
        reader->Update();
        out.data = reader->GetOutput();
    };
    switch (format) {
    case PolyDataFormat::Vtp: {
        vtkNew<vtkXMLPolyDataReader> reader;
        run(reader);
        if (out.data && out.data->GetFieldData())
            if (auto *space = vtkStringArray::SafeDownCast(out.data->GetFieldData()->GetAbstractArray("SPACE"));
                space && space->GetNumberOfValues() > 0)
                tagged = parseCoordinateSystem(space->GetValue(0));
        break;
    }
    case PolyDataFormat::LegacyVtk: {
        vtkNew<vtkPolyDataReader> reader;
        reader->SetFileName(path.c_str());
        if (!reader->IsFilePolyData())
            return Error{path + ": is a legacy VTK file but not POLYDATA"};
        run(reader);
        if (reader->GetHeader())
            tagged = spaceTag(reader->GetHeader());
        break;
    }
    case PolyDataFormat::Stl: {
        vtkNew<vtkSTLReader> reader;
        run(reader);
        if (reader->GetHeader())
            tagged = spaceTag(reader->GetHeader());
        break;
    }
    case PolyDataFormat::Ply: {
        vtkNew<vtkPLYReader> reader;
        run(reader);
        if (auto *comments = reader->GetComments())
            for (vtkIdType i = 0; i < comments->GetNumberOfValues() && !tagged; ++i)
                tagged = spaceTag(comments->GetValue(i));
        break;
    }
    case PolyDataFormat::Obj: {
        vtkNew<vtkOBJReader> reader;
        run(reader);
        if (reader->GetComment())
            tagged = spaceTag(reader->GetComment());
        break;
    }
    }
    // A reader's warning means it read less than the file declares (truncated data).
    if (messages.hasError() || messages.hasWarning())
        return Error{path + ": VTK could not read it: " + messages.first()};
    if (!out.data || out.data->GetNumberOfPoints() == 0)
        return Error{path + ": holds no points"};
    if (tagged)
        out.source = {*tagged, true};
    return out;
}

} // namespace coil::anatomy::detail

namespace coil::anatomy::detail {

Result<Surface> extractSurface(vtkPolyData *data, const Eigen::Matrix4d &toLpsMm, std::size_t maxTriangles,
                               const std::string &path)
{
    VtkMessages messages;
    vtkSmartPointer<vtkPolyData> mesh = data;
    Surface out;
    if (mesh->GetNumberOfStrips() > 0 || mesh->GetPolys()->IsHomogeneous() != 3) {
        vtkNew<vtkTriangleFilter> triangulate;
        triangulate->SetInputData(mesh);
        triangulate->PassVertsOff();
        triangulate->PassLinesOff();
        triangulate->Update();
        mesh = triangulate->GetOutput();
    }
    if (std::size_t(mesh->GetNumberOfPolys()) > maxTriangles) {
        // Vertex clustering: linear time (a 2-million-triangle CT surface in a fraction of a
        // second), where edge-collapse decimation takes many seconds. The grid is refined
        // until the result fits.
        const auto before = mesh->GetNumberOfPolys();
        double bounds[6];
        mesh->GetBounds(bounds);
        // A clustered surface has about two triangles per occupied cell, and the surface
        // occupies about area / cell² cells: size the cells from the area. The grid is
        // bounded so that the clustering's per-cell storage stays small.
        vtkNew<vtkMassProperties> mass;
        mass->SetInputData(mesh);
        const double area = std::max(mass->GetSurfaceArea(), 1e-9);
        double cell = std::sqrt(2.0 * area / double(maxTriangles));
        vtkSmartPointer<vtkPolyData> reduced;
        for (int attempt = 0; attempt < 4; ++attempt) {
            int divisions[3];
            for (int a = 0; a < 3; ++a)
                divisions[a] = std::clamp(int((bounds[2 * a + 1] - bounds[2 * a]) / cell) + 1, 2, 256);
            vtkNew<vtkBinnedDecimation> cluster;
            cluster->SetInputData(mesh);
            cluster->AutoAdjustNumberOfDivisionsOff();
            cluster->SetNumberOfDivisions(divisions);
            cluster->SetPointGenerationModeToBinAverages();
            cluster->ProducePointDataOff();
            cluster->Update();
            reduced = cluster->GetOutput();
            const auto after = double(reduced->GetNumberOfPolys());
            if (after <= double(maxTriangles))
                break;
            cell *= 1.05 * std::sqrt(after / double(maxTriangles));
        }
        mesh = reduced;
        out.warnings.push_back(format("{}: reduced from {} to {} triangles for display", path, before,
                                      mesh->GetNumberOfPolys()));
    }
    if (messages.hasError())
        return Error{path + ": " + messages.first()};
    if (mesh->GetNumberOfPolys() == 0)
        return Error{path + ": holds no surface (no triangles or polygons)"};

    vtkPoints *points = mesh->GetPoints();
    out.verticesLpsMm.resize(std::size_t(points->GetNumberOfPoints()));
    for (vtkIdType i = 0; i < points->GetNumberOfPoints(); ++i) {
        double p[3];
        points->GetPoint(i, p);
        const Eigen::Vector4d q = toLpsMm * Eigen::Vector4d(p[0], p[1], p[2], 1.0);
        if (!q.allFinite())
            return Error{format("{}: vertex {} is not finite", path, i)};
        if (q.head<3>().cwiseAbs().maxCoeff() > kMaxLandmarkCoordinateMm)
            return Error{format("{}: vertex {} ({}, {}, {}) is beyond ±{} mm: not a coordinate in mm", path, i,
                                q.x(), q.y(), q.z(), kMaxLandmarkCoordinateMm)};
        out.verticesLpsMm[std::size_t(i)] = q.head<3>();
    }
    out.triangles.reserve(std::size_t(mesh->GetNumberOfPolys()) * 3);
    auto cells = vtk::TakeSmartPointer(mesh->GetPolys()->NewIterator());
    for (cells->GoToFirstCell(); !cells->IsDoneWithTraversal(); cells->GoToNextCell()) {
        vtkIdType size = 0;
        const vtkIdType *ids = nullptr;
        cells->GetCurrentCell(size, ids);
        if (size != 3)
            continue; // degenerate polygons the triangle filter left
        for (int k = 0; k < 3; ++k)
            out.triangles.push_back(std::uint32_t(ids[k]));
    }
    return out;
}

} // namespace coil::anatomy::detail
