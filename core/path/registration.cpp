// SPDX-License-Identifier: BSD-3-Clause
#include "core/path/registration.h"

#include "core/format.h"

#include <Eigen/SVD>

#include <cmath>

namespace coil {

Result<Registration> registerPoints(const std::vector<Eigen::Vector3d> &from,
                                    const std::vector<Eigen::Vector3d> &to,
                                    const RegistrationOptions &options)
{
    if (from.size() != to.size())
        return Error{format("{} points to register onto {}: the pairs must match one to one", from.size(), to.size())};
    if (!options.excluded.empty() && options.excluded.size() != from.size())
        return Error{format("{} exclusion flags for {} pairs", options.excluded.size(), from.size())};
    for (std::size_t i = 0; i < from.size(); ++i)
        if (!from[i].allFinite() || !to[i].allFinite())
            return Error{format("pair {} has a coordinate that is not a finite number", i + 1)};

    auto used = [&](std::size_t i) { return options.excluded.empty() || !options.excluded[i]; };
    int n = 0;
    Eigen::Vector3d meanFrom = Eigen::Vector3d::Zero(), meanTo = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < from.size(); ++i)
        if (used(i)) {
            meanFrom += from[i];
            meanTo += to[i];
            ++n;
        }
    if (n < 3)
        return Error{format("{} pairs are used; a registration needs at least 3", n)};
    meanFrom /= n;
    meanTo /= n;

    Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
    double varianceFrom = 0.0;
    for (std::size_t i = 0; i < from.size(); ++i)
        if (used(i)) {
            const Eigen::Vector3d a = from[i] - meanFrom, b = to[i] - meanTo;
            covariance += b * a.transpose();
            varianceFrom += a.squaredNorm();
        }
    covariance /= n;
    varianceFrom /= n;

    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(covariance, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Eigen::Vector3d sigma = svd.singularValues();
    // Collinear points leave a rotation about their line undetermined: the second singular
    // value of the cross-covariance vanishes.
    if (!(sigma(0) > 0.0) || sigma(1) < 1e-6 * sigma(0))
        return Error{"the points used are collinear (or all at one place): their rotation is undetermined"};

    Eigen::Vector3d signs(1.0, 1.0, 1.0);
    if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0.0)
        signs(2) = -1.0; // the closest rotation, not a reflection
    const Eigen::Matrix3d rotation = svd.matrixU() * signs.asDiagonal() * svd.matrixV().transpose();
    const double scale = options.withScale ? sigma.dot(signs) / varianceFrom : 1.0;

    Registration out;
    out.scale = scale;
    out.fromToTo.linear() = scale * rotation;
    out.fromToTo.translation() = meanTo - scale * rotation * meanFrom;
    out.usedPoints = n;
    double sum = 0.0;
    for (std::size_t i = 0; i < from.size(); ++i) {
        const double r = (out.fromToTo * from[i] - to[i]).norm();
        out.residualsMm.push_back(r);
        if (used(i))
            sum += r * r;
    }
    out.freMm = std::sqrt(sum / n);
    return out;
}

} // namespace coil
