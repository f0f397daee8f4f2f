// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "core/result.h"

#include <Eigen/Core>

#include <array>
#include <vector>

namespace coil {

/// Geometry of the three-chamber SBA and its tool guide, in the base frame {B}: origin at
/// the centre of the SBA base, z along the axis at rest, x toward chamber 1. Chambers sit
/// at 0°, 120° and 240° about z.
struct RobotGeometry {
    std::array<double, 3> chamberOffsetMm{6.0, 6.0, 6.0}; ///< d_i, chamber i's axis to the robot's axis
    double toolGuideMm = 6.0;     ///< rigid guide beyond the SBA tip; the EM sensor at its end
};

/// Arc parameters of the constant-curvature backbone.
struct ArcParams {
    double arcLengthMm = 0.0;    ///< s, length of the central backbone
    double curvaturePerMm = 0.0; ///< κ ≥ 0
    double bendingPlaneRad = 0.0; ///< φ in (−π, π]; 0 when straight
    double bendAngleRad = 0.0;   ///< θ = κ s
};

/// A rigid pose in {B}: position in mm and rotation (columns are the frame's axes).
struct Pose {
    Eigen::Vector3d positionMm = Eigen::Vector3d::Zero();
    Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
};

/// What a view draws of the robot, all in {B}: the central backbone and the three chamber
/// centrelines sampled at the same fractions from base to SBA tip, and the tool tip.
struct RobotShape {
    std::vector<Pose> backbone;                     ///< frames along the backbone
    std::array<std::vector<Eigen::Vector3d>, 3> chambersMm; ///< chamber i at the same fractions
    Pose toolTip;
};

/// Constant-curvature kinematics of the SBA (Webster & Jones 2010) in the bending-vector
/// form: ℓi = s − d_i (ωx cos βi + ωy sin βi), so s and ω = θ (cos φ, sin φ) are linear
/// in the chamber lengths, with each chamber's own offset d_i; the map uses the
/// smooth functions (1 − cos θ)/θ² and sin θ/θ with series near θ = 0, so position and
/// Jacobian are exact and finite in the straight pose. Lengths in mm; the caller keeps
/// them positive (the planner checks them against the balloon model's range).
class Kinematics {
public:
    /// Checks the geometry; the message names the bad field.
    static Result<Kinematics> create(const RobotGeometry &geometry);

    const RobotGeometry &geometry() const { return m_geometry; }

    ArcParams arc(const Eigen::Vector3d &lengthsMm) const;

    /// Pose of the point `fraction` (0 base, 1 SBA tip) along the central backbone.
    Pose backbonePose(const Eigen::Vector3d &lengthsMm, double fraction) const;
    /// Pose of the SBA tip (the base of the tool guide).
    Pose sbaTip(const Eigen::Vector3d &lengthsMm) const { return backbonePose(lengthsMm, 1.0); }
    /// Pose of the tool tip: the end of the rigid tool guide, where the EM sensor sits.
    Pose toolTip(const Eigen::Vector3d &lengthsMm) const;

    /// Tool-tip position and its analytic Jacobian ∂tip/∂ℓ (mm per mm) in one pass.
    void toolTipWithJacobian(const Eigen::Vector3d &lengthsMm, Eigen::Vector3d &tipMm,
                             Eigen::Matrix3d &jacobian) const;

    /// Point on chamber `chamber` (0, 1, 2) at `fraction` along the stack, for drawing.
    Eigen::Vector3d chamberPointMm(const Eigen::Vector3d &lengthsMm, int chamber,
                                   double fraction) const;

    /// Backbone and chambers at `samples` ≥ 2 equal steps, and the tool tip, for drawing.
    RobotShape shape(const Eigen::Vector3d &lengthsMm, int samples) const;

private:
    Eigen::Vector3d chamberOffsetMm(int chamber) const;
    /// s and ω from the lengths, in differences from chamber 1's so that equal lengths give
    /// ω = 0 exactly, whatever the offsets.
    double arcLengthMm(const Eigen::Vector3d &lengthsMm) const;
    Eigen::Vector2d bend(const Eigen::Vector3d &lengthsMm) const;
    explicit Kinematics(const RobotGeometry &geometry);

    RobotGeometry m_geometry;
    Eigen::RowVector3d m_lengthsToArcLength; ///< s = this · ℓ (sums to 1)
    Eigen::Matrix<double, 2, 3> m_lengthsToBend; ///< ω = m_lengthsToBend · ℓ, rad per mm
};

} // namespace coil
