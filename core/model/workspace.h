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
/// The same within stack lengths [minLengthsMm, maxLengthsMm] (an adapted model's reach).
IkSolution solveToolTip(const Kinematics &kinematics, const Eigen::Vector3d &minLengthsMm,
                        const Eigen::Vector3d &maxLengthsMm, const Eigen::Vector3d &targetMm,
                        const Eigen::Vector3d &startLengthsMm);

/// Indices of the points (in {B}, mm) that the tool tip cannot reach within toleranceMm,
/// solving each from the previous solution as a path is followed.
std::vector<std::size_t> unreachablePoints(const Kinematics &kinematics, const BalloonModel &balloon,
                                           std::span<const Eigen::Vector3d> pointsMm,
                                           double toleranceMm = 0.05);
/// The same within stack lengths [minLengthsMm, maxLengthsMm].
std::vector<std::size_t> unreachablePoints(const Kinematics &kinematics, const Eigen::Vector3d &minLengthsMm,
                                           const Eigen::Vector3d &maxLengthsMm,
                                           std::span<const Eigen::Vector3d> pointsMm, double toleranceMm = 0.05);

/// A run of consecutive path points (indices first..last) at which one chamber's pressure
/// is below its stiction band (BalloonModel::stictionBandKPa), the lowest
/// pressure it needs there.
struct BandStretch {
    std::size_t first = 0;
    std::size_t last = 0;
    int chamber = 0;   ///< 0, 1, 2
    double lowestKPa = 0.0;
    double bandKPa = 0.0;
};
/// The stretches of the path that need a chamber in its band, in path order (per chamber),
/// from the nominal model's inverse kinematics followed along the path. Unreachable points
/// are left out (unreachablePoints says where they are). `atLeastKPa`: the band the
/// controller assumes where the model's is narrower (AdaptationConfig::stictionBelowKPa).
std::vector<BandStretch> stictionBandStretches(const Kinematics &kinematics, const BalloonModel &balloon,
                                               std::span<const Eigen::Vector3d> pointsMm,
                                               double atLeastKPa = kDefaultStictionBelowKPa);

} // namespace coil
