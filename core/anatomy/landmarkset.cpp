// SPDX-License-Identifier: BSD-3-Clause
#include "landmarkset.h"

#include "core/format.h"
#include "core/path/closedspline.h"

#include <cmath>

namespace coil::anatomy {

Status checkLandmarkSet(const LandmarkSet &set, const std::string &source)
{
    if (set.pointsLpsMm.size() > kMaxLandmarks)
        return Error{format("{}: has {} points, more than the {} a landmark set may have", source,
                            set.pointsLpsMm.size(), kMaxLandmarks)};
    static constexpr const char *kAxis[3] = {"x", "y", "z"};
    for (std::size_t i = 0; i < set.pointsLpsMm.size(); ++i) {
        const Eigen::Vector3d &p = set.pointsLpsMm[i];
        for (int axis = 0; axis < 3; ++axis) {
            if (std::isfinite(p[axis]) && std::abs(p[axis]) <= kMaxLandmarkCoordinateMm)
                continue;
            const std::string label = i < set.labels.size() && !set.labels[i].empty()
                                          ? format(" \"{}\"", set.labels[i].substr(0, 60))
                                          : std::string();
            return Error{format("{}: point {}{}: {} is {} mm, beyond ±{} mm: not a coordinate in mm", source, i + 1,
                                label, kAxis[axis], p[axis], kMaxLandmarkCoordinateMm)};
        }
    }
    return {};
}

} // namespace coil::anatomy
