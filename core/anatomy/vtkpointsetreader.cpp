// SPDX-License-Identifier: BSD-3-Clause
#include "filebytes.h"
#include "landmarkreader.h"
#include "polydatafile.h"

#include "core/format.h"

#include <vtkPoints.h>

#include <cmath>

namespace coil::anatomy {

bool VtkPointSetReader::canRead(const std::string &path) const
{
    const std::string ext = lowerExtension(path);
    return ext == ".vtp" || ext == ".vtk";
}

Result<LandmarkSet> VtkPointSetReader::read(const std::string &path) const
{
    const bool xml = lowerExtension(path) == ".vtp";
    auto file = detail::readPolyDataFile(path, xml ? detail::PolyDataFormat::Vtp : detail::PolyDataFormat::LegacyVtk);
    if (!file)
        return Error{file.error()};
    vtkPoints *points = file.value().data->GetPoints();
    const vtkIdType count = points->GetNumberOfPoints();
    if (count < 3)
        return Error{format("{}: has {} points; at least 3 are needed", path, count)};
    if (std::size_t(count) > kMaxLandmarks)
        return Error{format("{}: has {} points, more than the {} a landmark set may have", path, count,
                            kMaxLandmarks)};

    LandmarkSet set;
    set.formatName = xml ? "VTK XML poly data (.vtp)" : "VTK legacy poly data (.vtk)";
    set.source = file.value().source;
    set.pointsLpsMm.resize(std::size_t(count));
    set.labels.assign(std::size_t(count), std::string());
    for (vtkIdType i = 0; i < count; ++i) {
        double p[3];
        points->GetPoint(i, p);
        if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
            return Error{format("{}: point {} is not finite ({}, {}, {})", path, i, p[0], p[1], p[2])};
        set.pointsLpsMm[std::size_t(i)] = toLps(Eigen::Vector3d(p[0], p[1], p[2]), set.source.system);
    }
    if (auto ok = checkLandmarkSet(set, path); !ok)
        return Error{ok.error()};
    return set;
}
} // namespace coil::anatomy
