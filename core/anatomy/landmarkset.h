// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "coordinatesystem.h"

#include "core/result.h"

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

/// Landmark sets are tens of points; a point set of a million (a dense curve, a model's
/// points) is still read, in about 0.5 s and 100 MB. More than 2^20 is not a set of landmarks.
inline constexpr std::size_t kMaxLandmarks = 1u << 20;

/// The limits every landmark reader applies to what it returns: at most kMaxLandmarks
/// points, each finite and within ±100 m (kMaxLandmarkCoordinateMm) on every axis — beyond that a
/// coordinate is a unit or typing mistake, and the spline's arithmetic would overflow. The
/// error names `source`, the point (1-based, with its label) and the value.
Status checkLandmarkSet(const LandmarkSet &set, const std::string &source);

} // namespace coil::anatomy
