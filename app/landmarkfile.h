// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "core/closedspline.h"
#include "core/result.h"

#include <Eigen/Core>

#include <QString>

#include <vector>

namespace coil::app {

/// Reads landmarks (x,y,z rows in mm) from a file or a Qt resource path. Errors name the
/// file: "annulus.csv: line 7: y is 'abc', not a number".
Result<std::vector<Eigen::Vector3d>> readLandmarkFile(const QString &path);

/// Landmarks and the closed path fitted through them.
struct FittedPath {
    std::vector<Eigen::Vector3d> landmarksMm;
    std::vector<Eigen::Vector3d> pathMm; ///< equally spaced in arc length
};

/// Reads a landmark file, fits the closed spline and resamples it to `points`. Errors
/// name the file.
Result<FittedPath> fitLandmarkFile(const QString &path, int points,
                                   KnotSpacing spacing = KnotSpacing::Uniform);

} // namespace coil::app
