// SPDX-License-Identifier: BSD-3-Clause
#include "core/model/dls.h"
#include "core/model/kinematics.h"

#include <gtest/gtest.h>

#include <Eigen/LU>

using namespace coil;

namespace {

Eigen::Matrix3d jacobianAt(const Eigen::Vector3d &lengths)
{
    const auto k = Kinematics::create(RobotGeometry{}).value();
    Eigen::Vector3d tip;
    Eigen::Matrix3d j;
    k.toolTipWithJacobian(lengths, tip, j);
    return j;
}

const Eigen::Vector3d kMin = Eigen::Vector3d::Constant(10.0);
const Eigen::Vector3d kMax = Eigen::Vector3d::Constant(50.0);

} // namespace

TEST(Dls, WellConditionedSmallStepIsTheInverse)
{
    const Eigen::Vector3d q(30.0, 27.0, 33.0);
    const Eigen::Matrix3d j = jacobianAt(q);
    const Eigen::Vector3d e(0.05, -0.03, 0.02);
    const DlsStep step = dampedLeastSquaresStep(j, e, q, kMin, kMax, DlsConfig{});
    EXPECT_EQ(step.damping, 0.0);
    EXPECT_FALSE(step.clamped);
    EXPECT_LT((step.deltaMm - j.inverse() * e).norm(), 1e-12);
    EXPECT_LT((j * step.deltaMm - e).norm(), 1e-12);
}

TEST(Dls, LargeStepIsScaledAlongItsDirection)
{
    const Eigen::Vector3d q(30.0, 30.0, 30.0);
    const Eigen::Matrix3d j = jacobianAt(q);
    const Eigen::Vector3d e(8.0, 0.0, 0.0);
    DlsConfig config;
    config.maxStepMm = 0.25;
    const DlsStep step = dampedLeastSquaresStep(j, e, q, kMin, kMax, config);
    EXPECT_TRUE(step.clamped);
    EXPECT_NEAR(step.deltaMm.cwiseAbs().maxCoeff(), 0.25, 1e-12);
    const Eigen::Vector3d full = j.inverse() * e;
    EXPECT_LT((step.deltaMm.normalized() - full.normalized()).norm(), 1e-12);
}

TEST(Dls, ChamberAtItsLimitIsDroppedAndTheRestSolvedAgain)
{
    // Chamber 1 sits on its upper limit; the error asks for more of it and for motion that
    // the other two can partly provide.
    const Eigen::Vector3d q(50.0, 40.0, 42.0);
    const Eigen::Matrix3d j = jacobianAt(q);
    const Eigen::Vector3d wantAll(0.2, 0.05, -0.1);
    const Eigen::Vector3d e = j * wantAll;
    const DlsStep step = dampedLeastSquaresStep(j, e, q, kMin, kMax, DlsConfig{});
    EXPECT_TRUE(step.atLimit[0]);
    EXPECT_FALSE(step.atLimit[1]);
    EXPECT_FALSE(step.atLimit[2]);
    EXPECT_EQ(step.deltaMm(0), 0.0);
    // The other two give the least-squares best for what is asked: compare with the
    // two-column normal equations solved directly.
    const Eigen::Matrix<double, 3, 2> j2 = j.rightCols<2>();
    const Eigen::Vector2d best = (j2.transpose() * j2).inverse() * j2.transpose() * e;
    EXPECT_LT((step.deltaMm.tail<2>() - best).norm(), 1e-12);
}

TEST(Dls, StepThatWouldCrossALimitStopsOnIt)
{
    const Eigen::Vector3d q(10.05, 30.0, 30.0);
    const Eigen::Matrix3d j = jacobianAt(q);
    const Eigen::Vector3d e = j * Eigen::Vector3d(-0.3, 0.1, 0.1);
    const DlsStep step = dampedLeastSquaresStep(j, e, q, kMin, kMax, DlsConfig{});
    EXPECT_TRUE(step.atLimit[0]);
    EXPECT_NEAR(q(0) + step.deltaMm(0), 10.0, 1e-12);
    EXPECT_TRUE(((q + step.deltaMm).array() >= kMin.array() - 1e-12).all());
}

TEST(Dls, DampingGrowsNearASingularJacobian)
{
    Eigen::Matrix3d j = Eigen::Matrix3d::Identity();
    j(2, 2) = 1e-4; // nearly singular along z
    const Eigen::Vector3d q = Eigen::Vector3d::Constant(30.0);
    const DlsStep step = dampedLeastSquaresStep(j, {0.0, 0.0, 0.1}, q, kMin, kMax, DlsConfig{});
    EXPECT_GT(step.damping, 0.09);
    EXPECT_TRUE(step.deltaMm.allFinite());
    // Undamped, the step would be 1000 mm; damped it stays small.
    EXPECT_LT(step.deltaMm.norm(), 0.5);

    Eigen::Matrix3d zero = Eigen::Matrix3d::Zero();
    const DlsStep none = dampedLeastSquaresStep(zero, {1.0, 1.0, 1.0}, q, kMin, kMax, DlsConfig{});
    EXPECT_TRUE(none.deltaMm.allFinite());
    EXPECT_EQ(none.deltaMm, Eigen::Vector3d::Zero());
}

TEST(Dls, AllChambersAtTheirLimitsGiveNoStep)
{
    const Eigen::Vector3d q = kMax;
    const Eigen::Matrix3d j = jacobianAt(q);
    const DlsStep step = dampedLeastSquaresStep(j, j * Eigen::Vector3d::Ones(), q, kMin, kMax,
                                                DlsConfig{});
    EXPECT_EQ(step.deltaMm, Eigen::Vector3d::Zero());
    EXPECT_TRUE(step.atLimit[0] && step.atLimit[1] && step.atLimit[2]);
}
