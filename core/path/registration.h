// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "core/result.h"

#include <Eigen/Geometry>

#include <vector>

namespace coil {

struct RegistrationOptions {
    /// Also fit a uniform scale (a similarity); otherwise rigid.
    bool withScale = false;
    /// Points left out of the fit (an outlier the operator chose); empty: none. Their
    /// residuals are still reported, as a check of the fit on points it did not see.
    std::vector<bool> excluded;
};

/// A paired-point registration `fromToTo` (e.g. ctToBase) and how well it fits.
struct Registration {
    Eigen::Affine3d fromToTo = Eigen::Affine3d::Identity();
    double scale = 1.0;
    std::vector<double> residualsMm; ///< |T(from_i) − to_i| for every pair, excluded ones too
    double freMm = 0.0;              ///< fiducial registration error: RMS over the pairs used
    int usedPoints = 0;
};

/// Least-squares rigid (or similarity) transform taking `from` onto `to`, pair by pair
/// (Umeyama 1991, closed form by SVD, never a reflection). Errors: unequal counts, fewer than
/// three pairs used, non-finite coordinates, or used points that are (nearly) collinear.
Result<Registration> registerPoints(const std::vector<Eigen::Vector3d> &from,
                                    const std::vector<Eigen::Vector3d> &to,
                                    const RegistrationOptions &options = {});

} // namespace coil
