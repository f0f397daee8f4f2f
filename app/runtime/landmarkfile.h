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
