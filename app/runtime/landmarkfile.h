// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "core/anatomy/landmarkset.h"
#include "core/path/closedspline.h"
#include "core/result.h"

#include <Eigen/Geometry>

#include <QString>

#include <vector>

namespace coil::app {

/// Reads landmarks in any format the anatomy readers take (3D Slicer .mrk.json and .fcsv,
/// VTK .vtp/.vtk, x,y,z .csv), from a file or a Qt resource (":/..."; text formats only).
/// Points come back in LPS (the CT frame). Errors name the file and the place.
Result<anatomy::LandmarkSet> readLandmarkFile(const QString &path);

/// The least an annulus may measure across (its two farthest landmarks); a tricuspid
/// annulus is 25 to 50 mm across, a phantom's 10 or more.
inline constexpr double kMinAnnulusAcrossMm = 5.0;
/// The widest spacing of a traced path's goals. Goals farther apart are passed at speed
/// rather than settled on: the error at each grows with the spacing (on the sample annulus,
/// median 0.12 mm at 0.15 mm apart, 0.17 at 0.5, 0.49 at 1.25, 0.99 at 2.5).
inline constexpr double kMaxGoalSpacingMm = 0.5;

/// Landmarks and the closed path fitted through them, both in the robot's base frame.
struct FittedPath {
    std::vector<Eigen::Vector3d> landmarksMm;
    std::vector<Eigen::Vector3d> pathMm; ///< equally spaced in arc length
    double curveLengthMm = 0.0;          ///< the spline's arc length, not the polygon's through pathMm
    anatomy::LandmarkSet imported;       ///< as read (CT frame), with its labels and warnings
};

/// Reads a landmark file, maps it into the base frame with `ctToBase` (the registration;
/// identity when the landmarks are already in the base frame), fits the closed spline and
/// resamples it to `points`. Errors name the file.
Result<FittedPath> fitLandmarkFile(const QString &path, int points, KnotSpacing spacing = KnotSpacing::Uniform,
                                   const Eigen::Affine3d &ctToBase = Eigen::Affine3d::Identity());

/// The same, for landmarks already read.
Result<FittedPath> fitLandmarks(anatomy::LandmarkSet landmarks, const std::string &source, int points,
                                KnotSpacing spacing = KnotSpacing::Uniform,
                                const Eigen::Affine3d &ctToBase = Eigen::Affine3d::Identity());

} // namespace coil::app
