// SPDX-License-Identifier: BSD-3-Clause
#include "core/model/dls.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

namespace coil {

DlsStep dampedLeastSquaresStep(const Eigen::Matrix3d &jacobian, const Eigen::Vector3d &errorMm,
                               const Eigen::Vector3d &qMm, const Eigen::Vector3d &qMinMm,
                               const Eigen::Vector3d &qMaxMm, const DlsConfig &config)
{
    DlsStep step;
    const Eigen::Matrix3d normal = jacobian.transpose() * jacobian;

    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen;
    eigen.computeDirect(normal, Eigen::EigenvaluesOnly);
    const double sigmaMin = std::sqrt(std::max(eigen.eigenvalues()(0), 0.0));
    if (sigmaMin < config.singularThreshold) {
        const double r = sigmaMin / config.singularThreshold;
        step.damping = config.maxDamping * std::sqrt(1.0 - r * r);
    }
    const double damping2 = step.damping * step.damping;

    // Each pass solves (JᵀJ + λ²I) Δq = Jᵀ e' over the free chambers, with the held ones
    // fixed on their limit and their motion taken out of e'. At most three chambers can
    // be dropped, so four passes always end.
    for (int pass = 0; pass < 4; ++pass) {
        Eigen::Vector3d fixedDelta = Eigen::Vector3d::Zero();
        for (int i = 0; i < 3; ++i) {
            if (step.atLimit[i])
                fixedDelta(i) = step.deltaMm(i);
        }
        const Eigen::Vector3d residual = errorMm - jacobian * fixedDelta;
        Eigen::Matrix3d lhs = normal + damping2 * Eigen::Matrix3d::Identity();
        Eigen::Vector3d rhs = jacobian.transpose() * residual;
        for (int i = 0; i < 3; ++i) {
            if (!step.atLimit[i])
                continue;
            lhs.row(i).setZero();
            lhs.col(i).setZero();
            lhs(i, i) = 1.0;
            rhs(i) = 0.0;
        }
        Eigen::Vector3d free = lhs.ldlt().solve(rhs);
        if (!free.allFinite())
            free.setZero();

        const double largest = free.cwiseAbs().maxCoeff();
        step.clamped = largest > config.maxStepMm;
        if (step.clamped)
            free *= config.maxStepMm / largest;

        bool newLimit = false;
        for (int i = 0; i < 3; ++i) {
            if (step.atLimit[i])
                continue;
            step.deltaMm(i) = free(i);
            const double target = qMm(i) + free(i);
            if (target > qMaxMm(i) || target < qMinMm(i)) {
                step.atLimit[i] = true;
                step.deltaMm(i) = std::clamp(target, qMinMm(i), qMaxMm(i)) - qMm(i);
                newLimit = true;
            }
        }
        if (!newLimit)
            break;
    }
    return step;
}

} // namespace coil
