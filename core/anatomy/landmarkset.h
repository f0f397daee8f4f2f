// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "coordinatesystem.h"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace coil::anatomy {

/// Landmarks as imported: converted to LPS millimetres (the CT frame {CT}) whatever the
/// file's own convention, which is kept beside them.
struct LandmarkSet {
    std::vector<Eigen::Vector3d> pointsLpsMm;
    std::vector<std::string> labels;  ///< one per point; empty strings when the file has none
    SourceConvention source;          ///< the file's convention, and whether it said so
    std::string formatName;           ///< e.g. "3D Slicer markups (.mrk.json)"
    std::string curveType;            ///< markups type ("ClosedCurve", "Curve", "Fiducial") or empty
    std::vector<std::string> warnings; ///< points skipped and why, for the message channel
};

} // namespace coil::anatomy
