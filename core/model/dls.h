// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <Eigen/Core>

#include <array>

namespace coil {

/// Damped least squares with adaptive damping (Nakamura & Hanafusa; Chiaverini): the
/// damping λ is zero while the smallest singular value σmin of J stays above
/// `singularThreshold` and grows to `maxDamping` as σmin falls to zero.
struct DlsConfig {
    double singularThreshold = 0.05; ///< σ0, in J's units (mm per mm)
    double maxDamping = 0.1;         ///< λmax, in J's units
    double maxStepMm = 0.5;          ///< the largest change of any one chamber in one step
};

struct DlsStep {
    Eigen::Vector3d deltaMm = Eigen::Vector3d::Zero();
    std::array<bool, 3> atLimit{};   ///< chambers dropped from the solve, held at a limit
    double damping = 0.0;            ///< λ used
    bool clamped = false;            ///< the step was scaled down to maxStepMm
};

/// One step Δq that moves the tip by about `errorMm` (Δq ≈ J⁺ e), with q + Δq kept
/// within [qMin, qMax]: a chamber that would cross its limit is set on the limit, dropped
/// from the solve, and the rest solved again for what remains of the error. The step is
/// scaled so that no chamber moves more than maxStepMm.
DlsStep dampedLeastSquaresStep(const Eigen::Matrix3d &jacobian, const Eigen::Vector3d &errorMm,
                               const Eigen::Vector3d &qMm, const Eigen::Vector3d &qMinMm,
                               const Eigen::Vector3d &qMaxMm, const DlsConfig &config);

} // namespace coil
