// SPDX-License-Identifier: BSD-3-Clause
#include "core/model/kinematics.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <numbers>
#include <random>

using namespace coil;

namespace {

constexpr double kPi = std::numbers::pi;

Kinematics defaultKinematics()
{
    auto k = Kinematics::create(RobotGeometry{});
    EXPECT_TRUE(k.ok());
    return k.value();
}

/// DESIGN.md's trigonometric form, written out independently of the bending-vector code.
/// Valid only away from the straight pose.
Pose referenceToolTip(const Eigen::Vector3d &l, double d, double guide)
{
    const double sum = l.sum();
    const double root = std::sqrt(l.squaredNorm() - l(0) * l(1) - l(0) * l(2) - l(1) * l(2));
    const double kappa = 2.0 * root / (d * sum);
    double sinSum = 0.0, cosSum = 0.0;
    for (int i = 0; i < 3; ++i) {
        sinSum += l(i) * std::sin(2.0 * kPi * i / 3.0);
        cosSum += l(i) * std::cos(2.0 * kPi * i / 3.0);
    }
    const double phi = std::atan2(-sinSum, -cosSum);
    const double theta = kappa * sum / 3.0;
    Pose pose;
    pose.positionMm = Eigen::Vector3d((1 - std::cos(theta)) / kappa * std::cos(phi),
                                      (1 - std::cos(theta)) / kappa * std::sin(phi),
                                      std::sin(theta) / kappa);
    pose.rotation = (Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitZ())
                     * Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitY())
                     * Eigen::AngleAxisd(-phi, Eigen::Vector3d::UnitZ()))
                        .toRotationMatrix();
    pose.positionMm += guide * pose.rotation.col(2);
    return pose;
}

Eigen::Vector3d randomLengths(std::mt19937_64 &rng)
{
    std::uniform_real_distribution<double> length(10.0, 50.0);
    return {length(rng), length(rng), length(rng)};
}

} // namespace

TEST(Kinematics, StraightPoseIsExactAndFinite)
{
    const Kinematics k = defaultKinematics();
    for (double l : {10.0, 23.5, 50.0}) {
        const Eigen::Vector3d lengths = Eigen::Vector3d::Constant(l);
        const Pose tip = k.toolTip(lengths);
        EXPECT_EQ(tip.positionMm, Eigen::Vector3d(0.0, 0.0, l + 6.0));
        EXPECT_TRUE(tip.rotation.isIdentity(0.0));
        const ArcParams arc = k.arc(lengths);
        EXPECT_EQ(arc.curvaturePerMm, 0.0);
        EXPECT_EQ(arc.bendAngleRad, 0.0);

        Eigen::Vector3d p;
        Eigen::Matrix3d j;
        k.toolTipWithJacobian(lengths, p, j);
        EXPECT_TRUE(j.allFinite());
        EXPECT_EQ(p, tip.positionMm);
        // Straight: an equal change of all three lengths moves the tip along z only, one for one.
        EXPECT_EQ(j * Eigen::Vector3d::Ones(), Eigen::Vector3d(0.0, 0.0, 1.0));
    }
}

TEST(Kinematics, MatchesTheTrigonometricFormAwayFromStraight)
{
    const Kinematics k = defaultKinematics();
    std::mt19937_64 rng(7);
    for (int n = 0; n < 2000; ++n) {
        const Eigen::Vector3d l = randomLengths(rng);
        if ((l.array() - l.mean()).abs().maxCoeff() < 0.5)
            continue; // the trigonometric form divides by κ
        const Pose expected = referenceToolTip(l, 6.0, 6.0);
        const Pose actual = k.toolTip(l);
        EXPECT_LT((actual.positionMm - expected.positionMm).norm(), 1e-9) << l.transpose();
        EXPECT_LT((actual.rotation - expected.rotation).norm(), 1e-12) << l.transpose();
        Eigen::Vector3d p;
        Eigen::Matrix3d j;
        k.toolTipWithJacobian(l, p, j);
        EXPECT_LT((p - expected.positionMm).norm(), 1e-9);
    }
}

TEST(Kinematics, ArcParametersFollowTheChamberLengths)
{
    const Kinematics k = defaultKinematics();
    // Chamber 1 (at +x) longer than the others bends the robot toward −x.
    const ArcParams arc = k.arc({30.0, 25.0, 25.0});
    EXPECT_NEAR(arc.arcLengthMm, 80.0 / 3.0, 1e-12);
    EXPECT_NEAR(std::abs(arc.bendingPlaneRad), kPi, 1e-12);
    EXPECT_LT(k.toolTip({30.0, 25.0, 25.0}).positionMm.x(), 0.0);
    // l_i = s (1 − κ d cos(β_i − φ)) recovers each chamber length.
    std::mt19937_64 rng(11);
    for (int n = 0; n < 200; ++n) {
        const Eigen::Vector3d l = randomLengths(rng);
        const ArcParams a = k.arc(l);
        for (int i = 0; i < 3; ++i) {
            const double li = a.arcLengthMm
                              * (1.0 - a.curvaturePerMm * 6.0
                                           * std::cos(2.0 * kPi * i / 3.0 - a.bendingPlaneRad));
            EXPECT_NEAR(li, l(i), 1e-9);
        }
    }
}

TEST(Kinematics, JacobianMatchesFiniteDifferences)
{
    const Kinematics k = defaultKinematics();
    std::mt19937_64 rng(2024);
    std::vector<Eigen::Vector3d> configs;
    for (int n = 0; n < 4000; ++n)
        configs.push_back(randomLengths(rng));
    // Exactly equal, nearly equal, and on both sides of the series switch at θ = 0.5.
    for (double l : {10.0, 30.0, 50.0}) {
        configs.push_back(Eigen::Vector3d::Constant(l));
        configs.push_back({l, l + 1e-9, l});
        configs.push_back({l + 2e-7, l, l - 1e-7});
    }
    for (double theta : {0.4999999, 0.5, 0.5000001}) {
        // ω = −(2/(3d)) Σ l_i (cos β_i, sin β_i); lengthening chamber 1 alone by Δ gives θ = 2Δ/(3d).
        const double delta = theta * 3.0 * 6.0 / 2.0;
        configs.push_back({20.0 + delta, 20.0, 20.0});
    }

    const double h = 1e-5;
    double worst = 0.0;
    for (const auto &l : configs) {
        Eigen::Vector3d tip;
        Eigen::Matrix3d analytic;
        k.toolTipWithJacobian(l, tip, analytic);
        ASSERT_TRUE(analytic.allFinite());
        Eigen::Matrix3d numeric;
        for (int i = 0; i < 3; ++i) {
            Eigen::Vector3d plus = l, minus = l;
            plus(i) += h;
            minus(i) -= h;
            numeric.col(i) = (k.toolTip(plus).positionMm - k.toolTip(minus).positionMm) / (2 * h);
        }
        worst = std::max(worst, (analytic - numeric).cwiseAbs().maxCoeff());
        EXPECT_LT((analytic - numeric).cwiseAbs().maxCoeff(), 1e-6) << l.transpose();
    }
    RecordProperty("worstJacobianError", ::testing::PrintToString(worst));
}

TEST(Kinematics, SeriesAndClosedFormAgreeAtTheSwitch)
{
    const Kinematics k = defaultKinematics();
    const double delta = 0.5 * 3.0 * 6.0 / 2.0;
    const Pose below = k.toolTip({20.0 + delta - 1e-9, 20.0, 20.0});
    const Pose above = k.toolTip({20.0 + delta + 1e-9, 20.0, 20.0});
    EXPECT_LT((below.positionMm - above.positionMm).norm(), 1e-8);
}

TEST(Kinematics, BackboneAndChambersAreConsistent)
{
    const Kinematics k = defaultKinematics();
    const Eigen::Vector3d l(34.0, 28.0, 31.0);
    const RobotShape shape = k.shape(l, 21);
    const auto &backbone = shape.backbone;
    ASSERT_EQ(backbone.size(), 21u);
    EXPECT_EQ(backbone.front().positionMm, Eigen::Vector3d::Zero());
    EXPECT_LT((backbone[20].positionMm - k.sbaTip(l).positionMm).norm(), 1e-12);
    EXPECT_LT((shape.toolTip.positionMm - k.toolTip(l).positionMm).norm(), 1e-12);
    // The rigid guide is exactly toolGuideMm long.
    EXPECT_NEAR((shape.toolTip.positionMm - backbone[20].positionMm).norm(), 6.0, 1e-12);
    // Each chamber's samples sit the chamber offset from the backbone, across it.
    for (int c = 0; c < 3; ++c)
        EXPECT_NEAR((shape.chambersMm[c][10] - backbone[10].positionMm).norm(), 6.0, 1e-12);
    // Each chamber's curve is as long as its chamber (sum of short chords).
    for (int c = 0; c < 3; ++c) {
        double length = 0.0;
        const int steps = 4000;
        for (int i = 0; i < steps; ++i)
            length += (k.chamberPointMm(l, c, double(i + 1) / steps)
                       - k.chamberPointMm(l, c, double(i) / steps)).norm();
        EXPECT_NEAR(length, l(c), 1e-5) << c;
        EXPECT_NEAR(k.chamberPointMm(l, c, 0.0).norm(), 6.0, 1e-12);
    }
}

TEST(Kinematics, BadGeometryNamesTheField)
{
    auto k = Kinematics::create({.chamberOffsetMm = {6.0, 0.0, 6.0}, .toolGuideMm = 6.0});
    ASSERT_FALSE(k.ok());
    EXPECT_NE(k.error().find("chamberOffsetMm of chamber 2"), std::string::npos) << k.error();
    k = Kinematics::create({.chamberOffsetMm = {6.0, 6.0, 6.0}, .toolGuideMm = std::nan("")});
    ASSERT_FALSE(k.ok());
    EXPECT_NE(k.error().find("toolGuideMm"), std::string::npos);
}

TEST(Kinematics, EachChamberHasItsOwnOffset)
{
    const RobotGeometry geometry{.chamberOffsetMm = {5.6, 6.0, 6.5}, .toolGuideMm = 6.0};
    const Kinematics k = Kinematics::create(geometry).value();
    std::mt19937_64 rng(5);
    for (int n = 0; n < 500; ++n) {
        const Eigen::Vector3d l = randomLengths(rng);
        // Every chamber lies at its own offset: l_i = s (1 − κ d_i cos(β_i − φ)).
        const ArcParams a = k.arc(l);
        for (int i = 0; i < 3; ++i) {
            const double li = a.arcLengthMm
                              * (1.0 - a.curvaturePerMm * geometry.chamberOffsetMm[i]
                                           * std::cos(2.0 * kPi * i / 3.0 - a.bendingPlaneRad));
            EXPECT_NEAR(li, l(i), 1e-9) << i;
        }
        // And the Jacobian is still the derivative.
        Eigen::Vector3d tip;
        Eigen::Matrix3d analytic;
        k.toolTipWithJacobian(l, tip, analytic);
        EXPECT_LT((tip - k.toolTip(l).positionMm).norm(), 1e-9);
        for (int i = 0; i < 3; ++i) {
            Eigen::Vector3d plus = l, minus = l;
            plus(i) += 1e-5;
            minus(i) -= 1e-5;
            const Eigen::Vector3d numeric = (k.toolTip(plus).positionMm - k.toolTip(minus).positionMm) / 2e-5;
            EXPECT_LT((analytic.col(i) - numeric).cwiseAbs().maxCoeff(), 1e-6);
        }
    }
    // Equal lengths are straight, exactly, whatever the offsets.
    const Pose straight = k.toolTip(Eigen::Vector3d::Constant(20.0));
    EXPECT_EQ(straight.positionMm, Eigen::Vector3d(0.0, 0.0, 26.0));
    EXPECT_TRUE(straight.rotation.isIdentity(0.0));
}

TEST(Kinematics, EqualOffsetsGivenPerChamberAreTheSharedOffset)
{
    const Kinematics shared = defaultKinematics();
    const Kinematics perChamber = Kinematics::create({.chamberOffsetMm = {6.0, 6.0, 6.0}, .toolGuideMm = 6.0}).value();
    std::mt19937_64 rng(9);
    for (int n = 0; n < 100; ++n) {
        const Eigen::Vector3d l = randomLengths(rng);
        EXPECT_EQ(shared.toolTip(l).positionMm, perChamber.toolTip(l).positionMm);
    }
}
