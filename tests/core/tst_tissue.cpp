// SPDX-License-Identifier: BSD-3-Clause
// The tissue's swept volume and a path's clearance from it.
#include "core/path/tissue.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

using namespace coil;

namespace {

/// A plate beating along `normal` around `centre` with `strokeMm` peak to peak, seen at
/// `rateHz` for `spanS` with `noiseMm` of tracker noise.
std::vector<PlateObservation> beatingPlate(const Eigen::Vector3d &centre, const Eigen::Vector3d &normal,
                                           double strokeMm, double rateHz, double spanS, double noiseMm = 0.0,
                                           unsigned seed = 1)
{
    std::mt19937 rng(seed);
    std::normal_distribution<double> noise(0.0, noiseMm > 0.0 ? noiseMm : 1.0);
    std::vector<PlateObservation> out;
    for (int k = 0; k <= int(spanS * rateHz); ++k) {
        const double t = k / rateHz;
        Eigen::Vector3d o = centre + normal * (0.5 * strokeMm * std::sin(2.0 * std::numbers::pi * t));
        if (noiseMm > 0.0)
            o += noiseMm * Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
        out.push_back({t, o, normal});
    }
    return out;
}

} // namespace

TEST(Tissue, TheSweptVolumeSpansTheObservedStroke)
{
    const Eigen::Vector3d normal(0, 0, -1);
    const auto seen = beatingPlate({0, 0, 46}, normal, 8.0, 40.0, 2.0);
    const SweptSurface s = sweptSurface(seen);
    ASSERT_TRUE(s.valid);
    EXPECT_NEAR(s.observedS, 2.0, 1e-12);
    EXPECT_NEAR(s.normal.dot(normal), 1.0, 1e-12);
    // n·x runs from -50 (deepest, z = 50) to -42 (nearest the robot, z = 42).
    EXPECT_NEAR(s.nearMm, -42.0, 0.02);
    EXPECT_NEAR(s.farMm, -50.0, 0.02);
    EXPECT_NEAR(clearanceMm(s, {0, 0, 38}), 4.0, 0.02);
    EXPECT_LT(clearanceMm(s, {5, 5, 44}), 0.0);
}

TEST(Tissue, NoiseWidensTheSlabOnAverageAndNeverNarrowsItByMuch)
{
    const auto clean = sweptSurface(beatingPlate({0, 0, 46}, {0, 0, -1}, 8.0, 40.0, 2.0));
    double widened = 0.0;
    for (unsigned seed = 1; seed <= 50; ++seed) {
        const auto noisy = sweptSurface(beatingPlate({0, 0, 46}, {0, 0, -1}, 8.0, 40.0, 2.0, 0.3, seed));
        // The raw extremes of 80 noisy poses: the one nearest the robot is rarely below the truth.
        EXPECT_GE(noisy.nearMm, clean.nearMm - 0.3) << "seed " << seed;
        EXPECT_LE(noisy.farMm, clean.farMm + 0.3) << "seed " << seed;
        widened += (noisy.nearMm - clean.nearMm) + (clean.farMm - noisy.farMm);
    }
    EXPECT_GT(widened / 50.0, 0.1);
}

TEST(Tissue, NothingObservedIsNotASurface)
{
    EXPECT_FALSE(sweptSurface({}).valid);
    std::vector<PlateObservation> bad{{0.0, Eigen::Vector3d::Constant(std::nan("")), {0, 0, -1}}};
    EXPECT_FALSE(sweptSurface(bad).valid);
}

TEST(Tissue, ClassesByMargin)
{
    EXPECT_EQ(classifyClearance(2.5, 2.0), ClearanceClass::Clear);
    EXPECT_EQ(classifyClearance(2.0, 2.0), ClearanceClass::Clear);
    EXPECT_EQ(classifyClearance(1.99, 2.0), ClearanceClass::WithinMargin);
    EXPECT_EQ(classifyClearance(0.0, 2.0), ClearanceClass::WithinMargin);
    EXPECT_EQ(classifyClearance(-0.1, 2.0), ClearanceClass::Inside);
    EXPECT_EQ(classifyClearance(std::nan(""), 2.0), ClearanceClass::Inside);
}

TEST(Tissue, APathTooCloseNamesItsFirstAndWorstPointsAndTheirLandmarks)
{
    const SweptSurface s = sweptSurface(beatingPlate({0, 0, 46}, {0, 0, -1}, 8.0, 40.0, 2.0));
    // A circle of radius 12 tilted so that it rises from z = 36 (x = -12) to 43 (x = 12).
    std::vector<Eigen::Vector3d> path, landmarks;
    for (int i = 0; i < 200; ++i) {
        const double a = 2.0 * std::numbers::pi * i / 200.0;
        path.push_back({12.0 * std::cos(a), 12.0 * std::sin(a), 39.5 + 3.5 * std::cos(a)});
    }
    for (int k = 0; k < 10; ++k)
        landmarks.push_back(path[std::size_t(k * 20)]);
    const PathClearance c = checkPathClearance(s, path, landmarks, 2.0);
    EXPECT_FALSE(c.clear());
    EXPECT_GT(c.inside, 0u);
    EXPECT_GE(c.tooClose, c.inside);
    EXPECT_EQ(c.first.point, 0u); // the path starts at its highest point
    EXPECT_EQ(c.worst.point, 0u);
    EXPECT_TRUE(c.worst.haveLandmark);
    EXPECT_EQ(c.worst.landmark, 0u);
    EXPECT_NEAR(c.minClearanceMm, -1.0, 0.02);
    const std::string text = describe(c, path.size());
    EXPECT_NE(text.find("point 1 (nearest landmark 1)"), std::string::npos) << text;
    EXPECT_NE(text.find("inside it"), std::string::npos) << text;

    // Lower by 4 mm it stands 3 mm clear everywhere.
    for (auto &p : path)
        p.z() -= 4.0;
    const PathClearance lower = checkPathClearance(s, path, landmarks, 2.0);
    EXPECT_TRUE(lower.clear()) << describe(lower, path.size());
    EXPECT_NEAR(lower.minClearanceMm, 3.0, 0.02);
}

TEST(Tissue, AStandOffMovesThePathAwayOnlyAsFarAsNeeded)
{
    const SweptSurface s = sweptSurface(beatingPlate({0, 0, 46}, {0, 0, -1}, 8.0, 40.0, 2.0));
    std::vector<Eigen::Vector3d> path{{0, 0, 43}, {5, 0, 40}, {0, 5, 39}};
    const double shift = standOffShiftMm(s, path, 3.0);
    EXPECT_NEAR(shift, 4.0, 0.02); // the highest point, 1 mm inside, to 3 mm clear
    for (auto &p : path)
        p += s.normal * shift;
    EXPECT_NEAR(checkPathClearance(s, path, {}, 2.0).minClearanceMm, 3.0, 0.02);
    // Already clear: never moved toward the tissue.
    EXPECT_EQ(standOffShiftMm(s, path, 1.0), 0.0);
}
