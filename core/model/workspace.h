// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "core/model/balloon.h"
#include "core/model/kinematics.h"

#include <Eigen/Core>

#include <span>
#include <vector>

namespace coil {

/// Inverse kinematics of the tool tip by damped least squares within the chamber limits.
struct IkSolution {
    Eigen::Vector3d lengthsMm;
    double residualMm = 0.0; ///< distance left between the tip and the target
};
IkSolution solveToolTip(const Kinematics &kinematics, const BalloonModel &balloon,
                        const Eigen::Vector3d &targetMm, const Eigen::Vector3d &startLengthsMm);

/// Indices of the points (in {B}, mm) that the tool tip cannot reach within toleranceMm,
/// solving each from the previous solution as a path is followed.
std::vector<std::size_t> unreachablePoints(const Kinematics &kinematics, const BalloonModel &balloon,
                                           std::span<const Eigen::Vector3d> pointsMm,
                                           double toleranceMm = 0.05);

} // namespace coil
