// SPDX-License-Identifier: BSD-3-Clause
// CT volumes surfaced for display: VTK reads the voxels; the voxel-to-patient geometry comes
// from the header, because VTK 9.1's NRRD and MetaImage readers keep spacing and origin but
// drop the direction cosines, and a CT's axes are often not the patient's.

#include "filebytes.h"
#include "meshreader.h"
#include "polydatafile.h"
#include "vtkerrors.h"

#include "core/format.h"

#include <vtkDataArray.h>
#include <vtkExecutive.h>
#include <vtkFlyingEdges3D.h>
#include <vtkImageData.h>
#include <vtkImageShrink3D.h>
#include <vtkMatrix4x4.h>
#include <vtkMetaImageReader.h>
#include <vtkNIFTIImageReader.h>
#include <vtkNew.h>
#include <vtkNrrdReader.h>
#include <vtkPointData.h>

#include <algorithm>
#include <exception>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

namespace coil::anatomy {

namespace {

constexpr std::uintmax_t kMaxVolumeBytes = 2048ull * 1024 * 1024;
// Larger volumes are averaged down before surfacing: a display mesh needs no more.
constexpr int kMaxSurfacedDimension = 256;

enum class VolumeFormat { Nrrd, Meta, Nifti };

std::optional<VolumeFormat> volumeFormat(const std::string &ext)
{
    if (ext == ".nrrd" || ext == ".nhdr")
        return VolumeFormat::Nrrd;
    if (ext == ".mha" || ext == ".mhd")
        return VolumeFormat::Meta;
    if (ext == ".nii" || ext == ".nii.gz")
        return VolumeFormat::Nifti;
    return std::nullopt;
}

std::string trimmed(std::string s)
{
    const auto first = s.find_first_not_of(" \t\r");
    const auto last = s.find_last_not_of(" \t\r");
    return first == std::string::npos ? std::string() : s.substr(first, last - first + 1);
}

/// Header lines "key<sep>value" up to the first blank line (NRRD) or the data file line
/// (MetaImage), keys as written.
std::map<std::string, std::string> headerFields(const std::string &path, char separator)
{
    std::ifstream in(path, std::ios::binary);
    std::map<std::string, std::string> fields;
    std::string line;
    for (int n = 0; n < 512 && std::getline(in, line); ++n) {
        line = trimmed(line);
        if (line.empty())
            break;
        const auto at = line.find(separator);
        if (at == std::string::npos || line[0] == '#')
            continue;
        std::string key = trimmed(line.substr(0, at));
        std::string value = line.substr(at + 1);
        if (!value.empty() && value[0] == '=')
            value.erase(0, 1); // NRRD key/value pairs use ":="
        fields[key] = trimmed(value);
        if (key == "ElementDataFile")
            break;
    }
    return fields;
}

std::vector<double> numbers(std::string text)
{
    for (char &c : text)
        if (c == '(' || c == ')' || c == ',')
            c = ' ';
    std::istringstream in(text);
    std::vector<double> out;
    double v = 0.0;
    while (in >> v)
        out.push_back(v);
    return out;
}

struct Geometry {
    Eigen::Matrix4d indexToLpsMm = Eigen::Matrix4d::Identity();
    SourceConvention source;
};

// A display surface needs no more; larger volumes are refused before VTK allocates them.
constexpr double kMaxVoxels = 1024.0 * 1024.0 * 1024.0;

Status checkVoxelCount(const std::string &path, const std::vector<double> &sizes, const char *field)
{
    double voxels = 1.0;
    for (double d : sizes)
        voxels *= d;
    if (sizes.empty() || !(voxels >= 1.0))
        return {};
    if (voxels > kMaxVoxels)
        return Error{format("{}: {} declares {} voxels; volumes up to {} are surfaced", path, field, voxels, kMaxVoxels)};
    return {};
}

Result<Geometry> nrrdGeometry(const std::string &path)
{
    const auto fields = headerFields(path, ':');
    if (const auto it = fields.find("sizes"); it != fields.end())
        if (auto ok = checkVoxelCount(path, numbers(it->second), "NRRD 'sizes'"); !ok)
            return Error{ok.error()};
    Geometry g;
    Eigen::Matrix3d directions = Eigen::Matrix3d::Identity();
    Eigen::Vector3d origin = Eigen::Vector3d::Zero();
    if (const auto it = fields.find("space"); it != fields.end()) {
        const std::string &space = it->second;
        if (space == "left-posterior-superior" || space == "LPS")
            g.source = {CoordinateSystem::LPS, true};
        else if (space == "right-anterior-superior" || space == "RAS")
            g.source = {CoordinateSystem::RAS, true};
        else
            return Error{format("{}: NRRD space {} is not one this reader takes (LPS or RAS)", path, quote(space, '\''))};
    }
    if (const auto it = fields.find("space directions"); it != fields.end()) {
        const auto v = numbers(it->second);
        if (v.size() != 9)
            return Error{format("{}: NRRD 'space directions' has {} numbers; a 3D volume needs three vectors "
                                "(a 4D or multi-component volume cannot be surfaced)", path, v.size())};
        for (int c = 0; c < 3; ++c)
            directions.col(c) << v[std::size_t(3 * c)], v[std::size_t(3 * c + 1)], v[std::size_t(3 * c + 2)];
    } else if (const auto it = fields.find("spacings"); it != fields.end()) {
        const auto v = numbers(it->second);
        if (v.size() == 3)
            directions = Eigen::Vector3d(v[0], v[1], v[2]).asDiagonal();
    }
    if (const auto it = fields.find("space origin"); it != fields.end()) {
        const auto v = numbers(it->second);
        if (v.size() != 3)
            return Error{format("{}: NRRD 'space origin' is {}; expected (x,y,z)", path, quote(it->second, '\''))};
        origin << v[0], v[1], v[2];
    }
    g.indexToLpsMm.topLeftCorner<3, 3>() = directions;
    g.indexToLpsMm.topRightCorner<3, 1>() = origin;
    if (g.source.system == CoordinateSystem::RAS)
        g.indexToLpsMm.topRows<2>() *= -1.0;
    return g;
}

Result<Geometry> metaGeometry(const std::string &path)
{
    const auto fields = headerFields(path, '=');
    if (const auto it = fields.find("DimSize"); it != fields.end())
        if (auto ok = checkVoxelCount(path, numbers(it->second), "MetaImage DimSize"); !ok)
            return Error{ok.error()};
    Geometry g;
    // MetaImage from ITK is in LPS physical space; AnatomicalOrientation describes the
    // voxel axes, not the space, so it does not change the convention.
    g.source = {CoordinateSystem::LPS, false};
    Eigen::Matrix3d directions = Eigen::Matrix3d::Identity();
    Eigen::Vector3d spacing = Eigen::Vector3d::Ones();
    Eigen::Vector3d origin = Eigen::Vector3d::Zero();
    for (const char *key : {"TransformMatrix", "Rotation", "Orientation"})
        if (const auto it = fields.find(key); it != fields.end()) {
            const auto v = numbers(it->second);
            if (v.size() != 9)
                return Error{format("{}: MetaImage {} has {} numbers; expected 9", path, key, v.size())};
            // Stored as the direction of each voxel axis in turn.
            for (int c = 0; c < 3; ++c)
                directions.col(c) << v[std::size_t(3 * c)], v[std::size_t(3 * c + 1)], v[std::size_t(3 * c + 2)];
            break;
        }
    if (const auto it = fields.find("ElementSpacing"); it != fields.end()) {
        const auto v = numbers(it->second);
        if (v.size() == 3)
            spacing << v[0], v[1], v[2];
    }
    for (const char *key : {"Offset", "Origin", "Position"})
        if (const auto it = fields.find(key); it != fields.end()) {
            const auto v = numbers(it->second);
            if (v.size() == 3)
                origin << v[0], v[1], v[2];
            break;
        }
    g.indexToLpsMm.topLeftCorner<3, 3>() = directions * spacing.asDiagonal();
    g.indexToLpsMm.topRightCorner<3, 1>() = origin;
    return g;
}

Status sniffVolume(const std::string &path, VolumeFormat format, const std::string &ext)
{
    std::ifstream in(path, std::ios::binary);
    char start[352] = {};
    in.read(start, sizeof start);
    const auto got = std::size_t(in.gcount());
    switch (format) {
    case VolumeFormat::Nrrd:
        if (got < 8 || std::strncmp(start, "NRRD000", 7) != 0)
            return Error{path + ": is not a NRRD file (expected 'NRRD000' at the start)"};
        return {};
    case VolumeFormat::Meta: {
        const std::string text(start, got);
        if (text.find('=') == std::string::npos
            || !(text.starts_with("ObjectType") || text.starts_with("NDims") || text.starts_with("Comment")))
            return Error{path + ": is not a MetaImage file (expected 'ObjectType = Image' or 'NDims = 3' first)"};
        return {};
    }
    case VolumeFormat::Nifti:
        if (ext == ".nii.gz") {
            if (got < 2 || static_cast<unsigned char>(start[0]) != 0x1f || static_cast<unsigned char>(start[1]) != 0x8b)
                return Error{path + ": is not gzip-compressed (expected a .nii.gz)"};
            return {};
        }
        std::int32_t size = 0;
        if (got >= 4)
            std::memcpy(&size, start, 4);
        if (size != 348 && size != 540 && size != 0x5c010000 && size != 0x1c020000)
            return Error{path + ": is not a NIfTI file (its header size is not 348 or 540)"};
        return {};
    }
    return {};
}

double otsuThreshold(vtkDataArray *scalars)
{
    // Float CTs often hold NaN outside the field of view: finite voxels only.
    double range[2];
    scalars->GetFiniteRange(range, 0);
    if (!std::isfinite(range[0]) || !std::isfinite(range[1]) || !(range[1] > range[0]))
        return std::isfinite(range[0]) ? range[0] : 0.0;
    constexpr int kBins = 256;
    std::vector<double> histogram(kBins, 0.0);
    const vtkIdType n = scalars->GetNumberOfTuples();
    const double scale = (kBins - 1) / (range[1] - range[0]);
    double counted = 0.0;
    for (vtkIdType i = 0; i < n; ++i) {
        const double v = scalars->GetComponent(i, 0);
        if (!std::isfinite(v))
            continue;
        histogram[std::size_t(std::clamp((v - range[0]) * scale, 0.0, double(kBins - 1)))] += 1.0;
        counted += 1.0;
    }
    double sumAll = 0.0;
    for (int b = 0; b < kBins; ++b)
        sumAll += b * histogram[std::size_t(b)];
    double weightBelow = 0.0, sumBelow = 0.0, best = -1.0;
    int bestBin = 0;
    for (int b = 0; b < kBins; ++b) {
        weightBelow += histogram[std::size_t(b)];
        const double weightAbove = counted - weightBelow;
        if (weightBelow == 0.0 || weightAbove == 0.0)
            continue;
        sumBelow += b * histogram[std::size_t(b)];
        const double meanBelow = sumBelow / weightBelow;
        const double meanAbove = (sumAll - sumBelow) / weightAbove;
        const double between = weightBelow * weightAbove * (meanBelow - meanAbove) * (meanBelow - meanAbove);
        if (between > best) {
            best = between;
            bestBin = b;
        }
    }
    return range[0] + (bestBin + 0.5) / scale;
}

} // namespace

bool VolumeSurfaceReader::canRead(const std::string &path) const
{
    return volumeFormat(lowerExtension(path)).has_value();
}

Result<SurfaceMesh> VolumeSurfaceReader::read(const std::string &path, const AnatomyOptions &options) const
{
    // VTK may throw (a bad_alloc on a hostile header): an error here, never on the caller.
    try {
        return readVolume(path, options);
    } catch (const std::exception &e) {
        return Error{path + ": could not be read: " + e.what()};
    }
}

Result<SurfaceMesh> VolumeSurfaceReader::readVolume(const std::string &path, const AnatomyOptions &options) const
{
    const std::string ext = lowerExtension(path);
    const auto volume = volumeFormat(ext);
    if (!volume)
        return Error{path + ": not a volume format"};
    if (auto ok = checkReadableFile(path, kMaxVolumeBytes); !ok)
        return Error{ok.error()};
    if (auto ok = sniffVolume(path, *volume, ext); !ok)
        return Error{ok.error()};

    detail::VtkMessages messages;
    vtkSmartPointer<vtkImageData> image;
    Geometry geometry;
    auto run = [&](auto &reader) {
        reader->SetFileName(path.c_str());
        reader->Update();
        image = reader->GetOutput();
    };
    switch (*volume) {
    case VolumeFormat::Nrrd: {
        auto g = nrrdGeometry(path);
        if (!g)
            return Error{g.error()};
        geometry = g.value();
        vtkNew<vtkNrrdReader> reader;
        run(reader);
        break;
    }
    case VolumeFormat::Meta: {
        auto g = metaGeometry(path);
        if (!g)
            return Error{g.error()};
        geometry = g.value();
        vtkNew<vtkMetaImageReader> reader;
        run(reader);
        break;
    }
    case VolumeFormat::Nifti: {
        vtkNew<vtkNIFTIImageReader> reader;
        run(reader);
        if (!messages.hasError() && image) {
            // The sform (or qform) maps VTK's data coordinates, spacing and origin applied,
            // to RAS.
            vtkMatrix4x4 *m = reader->GetSFormMatrix() ? reader->GetSFormMatrix() : reader->GetQFormMatrix();
            Eigen::Matrix4d toRas = Eigen::Matrix4d::Identity();
            if (m)
                for (int r = 0; r < 4; ++r)
                    for (int c = 0; c < 4; ++c)
                        toRas(r, c) = m->GetElement(r, c);
            Eigen::Matrix4d dataFromIndex = Eigen::Matrix4d::Identity();
            double spacing[3], origin[3];
            image->GetSpacing(spacing);
            image->GetOrigin(origin);
            for (int a = 0; a < 3; ++a) {
                dataFromIndex(a, a) = spacing[a];
                dataFromIndex(a, 3) = origin[a];
            }
            Eigen::Matrix4d rasToLps = Eigen::Matrix4d::Identity();
            rasToLps.diagonal() << -1.0, -1.0, 1.0, 1.0;
            geometry.indexToLpsMm = rasToLps * toRas * dataFromIndex;
            geometry.source = {CoordinateSystem::RAS, m != nullptr};
        }
        break;
    }
    }
    if (messages.hasError() || messages.hasWarning())
        return Error{path + ": VTK could not read it: " + messages.first()};
    int dims[3] = {0, 0, 0};
    if (image)
        image->GetDimensions(dims);
    if (!image || !image->GetPointData()->GetScalars() || dims[0] < 2 || dims[1] < 2 || dims[2] < 2)
        return Error{format("{}: is not a 3D volume (dimensions {} x {} x {})", path, dims[0], dims[1], dims[2])};
    if (image->GetNumberOfScalarComponents() != 1)
        return Error{format("{}: has {} components per voxel; a CT volume has one", path,
                            image->GetNumberOfScalarComponents())};

    // Surface in voxel index space; the header's geometry then places it.
    vtkNew<vtkImageData> indexed;
    indexed->ShallowCopy(image);
    indexed->SetSpacing(1.0, 1.0, 1.0);
    indexed->SetOrigin(0.0, 0.0, 0.0);
    vtkSmartPointer<vtkImageData> surfaced = indexed;
    std::vector<std::string> warnings;
    const int largest = std::max({dims[0], dims[1], dims[2]});
    if (largest > kMaxSurfacedDimension) {
        const int factor = (largest + kMaxSurfacedDimension - 1) / kMaxSurfacedDimension;
        vtkNew<vtkImageShrink3D> shrink;
        shrink->SetInputData(indexed);
        shrink->SetShrinkFactors(factor, factor, factor);
        shrink->AveragingOn();
        shrink->Update();
        surfaced = shrink->GetOutput();
        warnings.push_back(format("{}: averaged {}x{}x{} voxels down by {} for display", path, dims[0], dims[1],
                                  dims[2], factor));
    }
    const double iso = options.isoValue ? *options.isoValue : otsuThreshold(surfaced->GetPointData()->GetScalars());
    vtkNew<vtkFlyingEdges3D> surface;
    surface->SetInputData(surfaced);
    surface->SetValue(0, iso);
    surface->ComputeNormalsOff();
    surface->ComputeGradientsOff();
    surface->ComputeScalarsOff();
    surface->Update();
    if (messages.hasError())
        return Error{path + ": " + messages.first()};
    if (surface->GetOutput()->GetNumberOfPolys() == 0) {
        double range[2];
        surfaced->GetPointData()->GetScalars()->GetRange(range, 0);
        return Error{coil::format("{}: no surface at iso-value {} (the volume's values run from {} to {})", path, iso,
                                  range[0], range[1])};
    }
    auto extracted = detail::extractSurface(surface->GetOutput(), geometry.indexToLpsMm, options.maxTriangles, path);
    if (!extracted)
        return Error{extracted.error()};
    SurfaceMesh mesh;
    mesh.verticesLpsMm = std::move(extracted.value().verticesLpsMm);
    mesh.triangles = std::move(extracted.value().triangles);
    mesh.warnings = std::move(warnings);
    mesh.warnings.insert(mesh.warnings.end(), extracted.value().warnings.begin(), extracted.value().warnings.end());
    mesh.warnings.push_back(coil::format("{}: surfaced at iso-value {}", path, iso));
    mesh.source = geometry.source;
    mesh.formatName = std::string(formatName());
    return mesh;
}

} // namespace coil::anatomy
