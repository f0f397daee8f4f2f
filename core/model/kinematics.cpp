// SPDX-License-Identifier: BSD-3-Clause
#include "core/model/kinematics.h"

#include "core/format.h"

#include <Eigen/Geometry>

#include <cmath>

namespace coil {

namespace {

// cos βi and sin βi for βi = 0°, 120°, 240°, written exactly so that equal lengths give a
// bending vector of exactly zero (cos(2π/3) in floating point is not exactly −1/2).
constexpr double kCosBeta[3] = {1.0, -0.5, -0.5};
constexpr double kSinBeta[3] = {0.0, 0.86602540378443864676, -0.86602540378443864676};

/// f(x) = (1 − cos θ)/θ², g(x) = sin θ/θ and their derivatives with respect to x = θ².
struct ArcFunctions {
    double f, g, df, dg;
};

ArcFunctions arcFunctions(double x)
{
    // Below θ = 0.5 the closed forms lose digits to cancellation (df divides by θ⁴); the
    // Taylor series, to x⁶, is exact to double precision there.
    if (x < 0.25) {
        const double f = 1.0 / 2 - x * (1.0 / 24 - x * (1.0 / 720 - x * (1.0 / 40320
                         - x * (1.0 / 3628800 - x * (1.0 / 479001600 - x / 87178291200.0)))));
        const double g = 1.0 - x * (1.0 / 6 - x * (1.0 / 120 - x * (1.0 / 5040
                         - x * (1.0 / 362880 - x * (1.0 / 39916800 - x / 6227020800.0)))));
        const double df = -1.0 / 24 + x * (2.0 / 720 - x * (3.0 / 40320 - x * (4.0 / 3628800
                          - x * (5.0 / 479001600 - x * 6.0 / 87178291200.0))));
        const double dg = -1.0 / 6 + x * (2.0 / 120 - x * (3.0 / 5040 - x * (4.0 / 362880
                          - x * (5.0 / 39916800 - x * 6.0 / 6227020800.0))));
        return {f, g, df, dg};
    }
    const double t = std::sqrt(x);
    const double s = std::sin(t);
    const double c = std::cos(t);
    return {(1.0 - c) / x, s / t, (t * s - 2.0 * (1.0 - c)) / (2.0 * x * x),
            (t * c - s) / (2.0 * x * t)};
}

/// Rotation of the arc's end frame: Rodrigues with rotation vector r = (−ωy, ωx, 0),
/// R = I + g [r]× + f [r]×², smooth in ω.
Eigen::Matrix3d arcRotation(const Eigen::Vector2d &bend, const ArcFunctions &a)
{
    Eigen::Matrix3d k;
    k << 0.0, 0.0, bend.x(), 0.0, 0.0, bend.y(), -bend.x(), -bend.y(), 0.0;
    return Eigen::Matrix3d::Identity() + a.g * k + a.f * (k * k);
}

} // namespace

Result<Kinematics> Kinematics::create(const RobotGeometry &geometry)
{
    for (int i = 0; i < 3; ++i) {
        if (!std::isfinite(geometry.chamberOffsetMm[i]) || geometry.chamberOffsetMm[i] <= 0.0)
            return Error{format("geometry chamberOffsetMm of chamber {} must be a positive number, got {}",
                                i + 1, geometry.chamberOffsetMm[i])};
    }
    if (!std::isfinite(geometry.toolGuideMm) || geometry.toolGuideMm < 0.0)
        return Error{format("geometry toolGuideMm must be zero or positive, got {}",
                            geometry.toolGuideMm)};
    return Kinematics(geometry);
}

Kinematics::Kinematics(const RobotGeometry &geometry)
    : m_geometry(geometry)
{
    // ℓ = A (s, ωx, ωy) with row i = (1, −d_i cos βi, −d_i sin βi); the chambers are never
    // collinear, so A is invertible. With equal offsets this is s = mean ℓ and
    // Σ ℓi (cos βi, sin βi) = −(3/2) d ω.
    const auto &d = geometry.chamberOffsetMm;
    if (d[0] == d[1] && d[1] == d[2]) {
        // Written out, so that an equal change of the three lengths is exactly an extension.
        for (int i = 0; i < 3; ++i) {
            m_lengthsToArcLength(i) = 1.0 / 3.0;
            m_lengthsToBend(0, i) = -2.0 / (3.0 * d[i]) * kCosBeta[i];
            m_lengthsToBend(1, i) = -2.0 / (3.0 * d[i]) * kSinBeta[i];
        }
        return;
    }
    Eigen::Matrix3d a;
    for (int i = 0; i < 3; ++i)
        a.row(i) << 1.0, -d[i] * kCosBeta[i], -d[i] * kSinBeta[i];
    const Eigen::Matrix3d inverse = a.inverse();
    m_lengthsToArcLength = inverse.row(0);
    m_lengthsToBend = inverse.bottomRows<2>();
}

double Kinematics::arcLengthMm(const Eigen::Vector3d &lengthsMm) const
{
    const Eigen::Vector3d relative = lengthsMm.array() - lengthsMm(0);
    return lengthsMm(0) + m_lengthsToArcLength.dot(relative);
}

Eigen::Vector2d Kinematics::bend(const Eigen::Vector3d &lengthsMm) const
{
    const Eigen::Vector3d relative = lengthsMm.array() - lengthsMm(0);
    return m_lengthsToBend * relative;
}

ArcParams Kinematics::arc(const Eigen::Vector3d &lengthsMm) const
{
    const double s = arcLengthMm(lengthsMm);
    const Eigen::Vector2d w = bend(lengthsMm);
    const double theta = w.norm();
    ArcParams arc;
    arc.arcLengthMm = s;
    arc.bendAngleRad = theta;
    arc.curvaturePerMm = s > 0.0 ? theta / s : 0.0;
    arc.bendingPlaneRad = theta > 0.0 ? std::atan2(w.y(), w.x()) : 0.0;
    return arc;
}

Pose Kinematics::backbonePose(const Eigen::Vector3d &lengthsMm, double fraction) const
{
    const double s = fraction * arcLengthMm(lengthsMm);
    const Eigen::Vector2d w = fraction * bend(lengthsMm);
    const ArcFunctions a = arcFunctions(w.squaredNorm());
    Pose pose;
    pose.positionMm = s * Eigen::Vector3d(a.f * w.x(), a.f * w.y(), a.g);
    pose.rotation = arcRotation(w, a);
    return pose;
}

Pose Kinematics::toolTip(const Eigen::Vector3d &lengthsMm) const
{
    Pose pose = sbaTip(lengthsMm);
    pose.positionMm += m_geometry.toolGuideMm * pose.rotation.col(2);
    return pose;
}

void Kinematics::toolTipWithJacobian(const Eigen::Vector3d &lengthsMm, Eigen::Vector3d &tipMm,
                                     Eigen::Matrix3d &jacobian) const
{
    const double s = arcLengthMm(lengthsMm);
    const double guide = m_geometry.toolGuideMm;
    const Eigen::Vector2d w = bend(lengthsMm);
    const double x = w.squaredNorm();
    const ArcFunctions a = arcFunctions(x);

    // tip = s (f ωx, f ωy, g) + L (g ωx, g ωy, 1 − x f), L the guide length.
    const double lateral = s * a.f + guide * a.g;
    tipMm << lateral * w.x(), lateral * w.y(), s * a.g + guide * (1.0 - x * a.f);

    const Eigen::Vector3d dTipDs(a.f * w.x(), a.f * w.y(), a.g);
    const double dLateralDx = s * a.df + guide * a.dg;
    Eigen::Matrix<double, 3, 2> dTipDw;
    for (int j = 0; j < 2; ++j) {
        dTipDw(0, j) = 2.0 * dLateralDx * w.x() * w(j);
        dTipDw(1, j) = 2.0 * dLateralDx * w.y() * w(j);
        dTipDw(2, j) = 2.0 * w(j) * (s * a.dg - guide * (a.f + x * a.df));
    }
    dTipDw(0, 0) += lateral;
    dTipDw(1, 1) += lateral;

    jacobian = dTipDw * m_lengthsToBend + dTipDs * m_lengthsToArcLength;
}

Eigen::Vector3d Kinematics::chamberOffsetMm(int chamber) const
{
    return {m_geometry.chamberOffsetMm[chamber] * kCosBeta[chamber],
            m_geometry.chamberOffsetMm[chamber] * kSinBeta[chamber], 0.0};
}

Eigen::Vector3d Kinematics::chamberPointMm(const Eigen::Vector3d &lengthsMm, int chamber,
                                           double fraction) const
{
    const Pose pose = backbonePose(lengthsMm, fraction);
    return pose.positionMm + pose.rotation * chamberOffsetMm(chamber);
}

RobotShape Kinematics::shape(const Eigen::Vector3d &lengthsMm, int samples) const
{
    RobotShape shape;
    const int n = std::max(samples, 2);
    shape.backbone.reserve(n);
    for (auto &chamber : shape.chambersMm)
        chamber.reserve(n);
    for (int i = 0; i < n; ++i) {
        const Pose pose = backbonePose(lengthsMm, double(i) / (n - 1));
        shape.backbone.push_back(pose);
        for (int c = 0; c < 3; ++c)
            shape.chambersMm[c].push_back(pose.positionMm + pose.rotation * chamberOffsetMm(c));
    }
    shape.toolTip = toolTip(lengthsMm);
    return shape;
}

} // namespace coil
