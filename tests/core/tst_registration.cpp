// SPDX-License-Identifier: BSD-3-Clause
#include "core/path/registration.h"

#include <gtest/gtest.h>

#include <random>

using namespace coil;

namespace {

std::vector<Eigen::Vector3d> cloud(std::mt19937 &rng, int n)
{
    std::uniform_real_distribution<double> u(-30.0, 30.0);
    std::vector<Eigen::Vector3d> out;
    for (int i = 0; i < n; ++i)
        out.emplace_back(u(rng), u(rng), u(rng));
    return out;
}

Eigen::Affine3d randomRigid(std::mt19937 &rng)
{
    std::normal_distribution<double> g(0.0, 1.0);
    const Eigen::Quaterniond q = Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized();
    Eigen::Affine3d t = Eigen::Affine3d::Identity();
    t.linear() = q.toRotationMatrix();
    t.translation() = Eigen::Vector3d(g(rng), g(rng), g(rng)) * 50.0;
    return t;
}

} // namespace

TEST(Registration, RecoversARigidTransformExactly)
{
    std::mt19937 rng(7);
    for (int trial = 0; trial < 200; ++trial) {
        const auto from = cloud(rng, 3 + trial % 12);
        const Eigen::Affine3d truth = randomRigid(rng);
        std::vector<Eigen::Vector3d> to;
        for (const auto &p : from)
            to.push_back(truth * p);
        auto reg = registerPoints(from, to);
        ASSERT_TRUE(reg.ok()) << reg.error();
        EXPECT_LT((reg.value().fromToTo.matrix() - truth.matrix()).norm(), 1e-9);
        EXPECT_LT(reg.value().freMm, 1e-9);
        EXPECT_NEAR(reg.value().fromToTo.linear().determinant(), 1.0, 1e-12);
    }
}

TEST(Registration, RecoversScaleOnlyWhenAsked)
{
    std::mt19937 rng(11);
    const auto from = cloud(rng, 8);
    const Eigen::Affine3d truth = randomRigid(rng);
    std::vector<Eigen::Vector3d> to;
    for (const auto &p : from)
        to.push_back(truth * (1.05 * p));
    RegistrationOptions similarity;
    similarity.withScale = true;
    auto scaled = registerPoints(from, to, similarity);
    ASSERT_TRUE(scaled.ok());
    EXPECT_NEAR(scaled.value().scale, 1.05, 1e-12);
    EXPECT_LT(scaled.value().freMm, 1e-9);
    auto rigid = registerPoints(from, to);
    ASSERT_TRUE(rigid.ok());
    EXPECT_EQ(rigid.value().scale, 1.0);
    EXPECT_GT(rigid.value().freMm, 0.1); // a rigid fit cannot absorb 5 % of scale
}

TEST(Registration, FreMatchesTheResidualsAndLeavingOutAnOutlierFixesTheFit)
{
    // GIVEN six fiducials with 0.2 mm noise, one of them mislocated by 6 mm
    std::mt19937 rng(3);
    std::normal_distribution<double> noise(0.0, 0.2);
    const auto from = cloud(rng, 6);
    const Eigen::Affine3d truth = randomRigid(rng);
    std::vector<Eigen::Vector3d> to;
    for (const auto &p : from)
        to.push_back(truth * p + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
    to[4] += Eigen::Vector3d(6.0, 0.0, 0.0);
    auto all = registerPoints(from, to);
    ASSERT_TRUE(all.ok());
    double sum = 0.0;
    for (double r : all.value().residualsMm)
        sum += r * r;
    EXPECT_NEAR(all.value().freMm, std::sqrt(sum / 6.0), 1e-12);
    // WHEN the outlier is left out
    RegistrationOptions options;
    options.excluded = {false, false, false, false, true, false};
    auto clean = registerPoints(from, to, options);
    ASSERT_TRUE(clean.ok());
    // THEN the FRE drops to the noise, and the outlier's own residual shows its 6 mm.
    EXPECT_EQ(clean.value().usedPoints, 5);
    EXPECT_LT(clean.value().freMm, 0.5);
    EXPECT_GT(all.value().freMm, 1.5);
    EXPECT_NEAR(clean.value().residualsMm[4], 6.0, 1.0);
    EXPECT_LT((clean.value().fromToTo.translation() - truth.translation()).norm(), 0.6);
}

TEST(Registration, NeverReturnsAReflection)
{
    // Mirrored points: the best proper rotation, not the reflection that fits exactly.
    const std::vector<Eigen::Vector3d> from{{0, 0, 0}, {10, 0, 0}, {0, 10, 0}, {0, 0, 10}};
    std::vector<Eigen::Vector3d> to;
    for (const auto &p : from)
        to.emplace_back(-p.x(), p.y(), p.z());
    auto reg = registerPoints(from, to);
    ASSERT_TRUE(reg.ok());
    EXPECT_NEAR(reg.value().fromToTo.linear().determinant(), 1.0, 1e-12);
    EXPECT_GT(reg.value().freMm, 1.0);
}

TEST(Registration, RefusesWhatCannotBeRegistered)
{
    const std::vector<Eigen::Vector3d> three{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    auto unequal = registerPoints(three, {{0, 0, 0}, {1, 0, 0}});
    ASSERT_FALSE(unequal.ok());
    EXPECT_NE(unequal.error().find("3 points to register onto 2"), std::string::npos);

    const std::vector<Eigen::Vector3d> line{{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {5, 5, 5}};
    auto collinear = registerPoints(line, line);
    ASSERT_FALSE(collinear.ok());
    EXPECT_NE(collinear.error().find("collinear"), std::string::npos);

    RegistrationOptions options;
    options.excluded = {true, false, false};
    auto tooFew = registerPoints(three, three, options);
    ASSERT_FALSE(tooFew.ok());
    EXPECT_NE(tooFew.error().find("2 pairs are used"), std::string::npos);

    auto nan = registerPoints({{0, 0, 0}, {1, 0, 0}, {0, std::nan(""), 0}}, three);
    ASSERT_FALSE(nan.ok());
    EXPECT_NE(nan.error().find("pair 3"), std::string::npos);
}
