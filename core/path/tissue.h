// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// Where the tissue is: the motile plate's surface over the motion the tracker has shown,
// and how far a path keeps from it. Pure functions of what the loop observed — never the
// simulator's truth.

#include <Eigen/Core>

#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace coil {

/// The plate's surface swept by the beat: a plane with unit normal `normal` (toward the
/// robot), whose offset n·x has been seen from `farMm` (deepest, away from the robot) to
/// `nearMm` (closest to the robot). The slab between them is the swept volume; a point's
/// clearance is how far it is on the robot's side of it.
struct SweptSurface {
    bool valid = false;
    Eigen::Vector3d normal{0.0, 0.0, -1.0};
    double nearMm = 0.0;
    double farMm = 0.0;
    Eigen::Vector3d centreMm = Eigen::Vector3d::Zero(); ///< the plate's mean origin, for drawing
    double observedS = 0.0; ///< the span of the observation
};

/// One pose of the plate as the tracker reported it, in {B}.
struct PlateObservation {
    double timeS = 0.0;
    Eigen::Vector3d originMm = Eigen::Vector3d::Zero();
    Eigen::Vector3d normal{0.0, 0.0, -1.0}; ///< the plate's z, toward the robot
};

/// The swept surface from the plate's observed poses (in time order): the mean normal,
/// and the raw extremes of the origin along it. Tracker noise widens the slab on average
/// (the extremes of many noisy poses); the clearance margin covers the rest. Not valid
/// without observations.
SweptSurface sweptSurface(std::span<const PlateObservation> observations);

/// The same volume moved by `byMm`.
SweptSurface shifted(SweptSurface tissue, const Eigen::Vector3d &byMm);

/// Signed distance of `pointMm` from the swept volume, on the robot's side: negative
/// inside the slab or beyond it.
double clearanceMm(const SweptSurface &tissue, const Eigen::Vector3d &pointMm);

enum class ClearanceClass {
    Clear,        ///< at least the margin from the swept volume
    WithinMargin, ///< closer than the margin, outside the swept volume
    Inside,       ///< inside the swept volume (or through the plate)
};
ClearanceClass classifyClearance(double clearanceMm, double marginMm);
const char *toString(ClearanceClass c);

/// A path point that comes too close, with the landmark nearest to it.
struct ClearanceFinding {
    std::size_t point = 0;       ///< 0-based path index
    double clearanceMm = 0.0;
    std::size_t landmark = 0;    ///< 0-based, the nearest landmark (valid when there are landmarks)
    bool haveLandmark = false;
};

/// A path against the swept surface grown by a margin.
struct PathClearance {
    double marginMm = 0.0;
    double minClearanceMm = 0.0;  ///< over every point
    std::size_t tooClose = 0;     ///< points closer than the margin (inside included)
    std::size_t inside = 0;       ///< points inside the swept volume
    ClearanceFinding first;       ///< the first point closer than the margin
    ClearanceFinding worst;       ///< the closest point
    bool clear() const { return tooClose == 0; }
};

/// Checks every path point; landmarks (may be empty) name where along the annulus the
/// findings are. An empty path is clear.
PathClearance checkPathClearance(const SweptSurface &tissue, std::span<const Eigen::Vector3d> pathMm,
                                 std::span<const Eigen::Vector3d> landmarksMm, double marginMm);

/// One sentence for a person: "12 of 500 path points come closer than 2 mm to the plate's
/// swept volume (1 inside it): the first is point 88 (nearest landmark 4), 1.2 mm clear; the
/// worst is point 101 (nearest landmark 4), 0.6 mm inside it".
std::string describe(const PathClearance &clearance, std::size_t pathSize);

/// How far to move a path along the surface normal (toward the robot) so that every
/// point stands at least `standOffMm` clear of the swept volume: 0 when it already does.
/// A path is never moved toward the tissue.
double standOffShiftMm(const SweptSurface &tissue, std::span<const Eigen::Vector3d> pathMm, double standOffMm);

} // namespace coil
