// SPDX-License-Identifier: BSD-3-Clause
// The model's online adaptation (core/model/adaptation.h) against plants it was not given:
// chambers off in gain and ℓ0 each by its own amount, readings with noise, outliers, a
// plant that leaves the model, the stiction band.
#include "core/model/adaptation.h"

#include <gtest/gtest.h>

#include <random>

using namespace coil;

namespace {

constexpr double kDt = 1.0 / 40.0;

struct Plant {
    BalloonModel nominal = BalloonModel::create(BalloonParams{}).value();
    Kinematics kinematics = Kinematics::create(RobotGeometry{}).value();
    std::array<double, 3> gain{0.85, 1.15, 1.0};
    std::array<double, 3> shiftMm{0.6, -0.9, 0.3};

    Eigen::Vector3d tipMm(const Eigen::Vector3d &p) const
    {
        Eigen::Vector3d l;
        for (int i = 0; i < 3; ++i)
            l(i) = nominal.minLengthMm(i) + shiftMm[i] + gain[i] * (nominal.lengthMmClamped(i, p(i)) - nominal.minLengthMm(i));
        return kinematics.toolTip(l).positionMm;
    }
};

AdaptationConfig enabled()
{
    AdaptationConfig c;
    c.enabled = true;
    return c;
}

/// Pressures moving as a trace moves them: each chamber a slow sinusoid of its own phase,
/// above the stiction band.
Eigen::Vector3d tracePressures(double t)
{
    return {30.0 + 15.0 * std::sin(0.9 * t), 30.0 + 15.0 * std::sin(0.9 * t + 2.1), 30.0 + 15.0 * std::sin(0.9 * t + 4.2)};
}

} // namespace

TEST(Adaptation, LearnsEachChambersGainAndShiftFromATrace)
{
    // GIVEN a plant whose chambers are off the model each by its own gain and ℓ0 shift
    const Plant plant;
    const AdaptedModel model(plant.nominal, plant.kinematics, enabled());
    ModelEstimate e(enabled());
    std::mt19937_64 rng(35);
    std::normal_distribution<double> noise(0.0, 0.3);
    const Eigen::Vector3d atStart = tracePressures(0.0);
    const double startErrorMm = (model.tipMm(e, atStart) - plant.tipMm(atStart)).norm();
    // WHEN 30 s of readings (0.3 mm noise) come in at 40 Hz
    for (int k = 0; k < 1200; ++k) {
        const Eigen::Vector3d p = tracePressures(k * kDt);
        const Eigen::Vector3d reading = plant.tipMm(p) + Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
        EXPECT_NE(model.update(e, reading, p, 0.3, kDt, true), UpdateOutcome::Lost) << "at reading " << k;
    }
    // THEN the adapted model puts the tip within 0.25 mm of the plant's over the whole range
    // of the trace (the nominal model: 15 mm off), and the gains are each chamber's own
    double worstMm = 0.0;
    for (double t = 0.0; t < 7.0; t += 0.05)
        worstMm = std::max(worstMm, (model.tipMm(e, tracePressures(t)) - plant.tipMm(tracePressures(t))).norm());
    EXPECT_GT(startErrorMm, 10.0);
    EXPECT_LT(worstMm, 0.25) << "the nominal model was " << startErrorMm << " mm off";
    for (int i = 0; i < 3; ++i)
        EXPECT_NEAR(e.gain(i), plant.gain[i], 0.05) << "chamber " << i + 1;
    EXPECT_LT(e.offsetMm().norm(), 0.5);
}

TEST(Adaptation, StaysWithinPhysicalBounds)
{
    // GIVEN a plant whose chamber 1 strokes 3 times the model's (no balloon does)
    Plant plant;
    plant.gain = {3.0, 1.0, 1.0};
    const AdaptationConfig config = enabled();
    const AdaptedModel model(plant.nominal, plant.kinematics, config);
    ModelEstimate e(config);
    for (int k = 0; k < 800; ++k) {
        const Eigen::Vector3d p = tracePressures(k * kDt);
        (void)model.update(e, plant.tipMm(p), p, 0.3, kDt, true);
        // THEN at every reading the estimate is within its bounds
        for (int i = 0; i < 3; ++i) {
            ASSERT_GE(e.gain(i), config.minGain);
            ASSERT_LE(e.gain(i), config.maxGain);
            ASSERT_LE(std::abs(e.shiftMm(i)), config.maxShiftFraction * plant.nominal.minLengthMm(i) + 1e-12);
        }
        ASSERT_LE(e.offsetMm().cwiseAbs().maxCoeff(), config.maxOffsetMm + 1e-12);
    }
}

TEST(Adaptation, FrozenReadingsChangeNothingButTheUncertainty)
{
    const Plant plant;
    const AdaptedModel model(plant.nominal, plant.kinematics, enabled());
    ModelEstimate e(enabled());
    const Eigen::Vector3d p = tracePressures(0.0);
    (void)model.update(e, plant.tipMm(p), p, 0.3, kDt, true);
    const ModelEstimate before = e;
    // WHEN readings 5 mm off come in held back (in contact, say)
    for (int k = 0; k < 100; ++k)
        EXPECT_EQ(model.update(e, plant.tipMm(p) + Eigen::Vector3d(5.0, 0.0, 0.0), p, 0.3, kDt, false),
                  UpdateOutcome::Frozen);
    // THEN the estimate is as it was; only its covariance has grown
    EXPECT_EQ(e.theta, before.theta);
    EXPECT_GT(e.covariance.trace(), before.covariance.trace());
}

TEST(Adaptation, OneWildReadingMovesTheEstimateLittle)
{
    const Plant plant;
    const AdaptedModel model(plant.nominal, plant.kinematics, enabled());
    ModelEstimate e(enabled());
    for (int k = 0; k < 400; ++k) {
        const Eigen::Vector3d p = tracePressures(k * kDt);
        (void)model.update(e, plant.tipMm(p), p, 0.3, kDt, true);
    }
    const Eigen::Vector3d p = tracePressures(400 * kDt);
    const Eigen::Vector3d before = model.tipMm(e, p);
    // WHEN one reading is 60 mm off (a reflection, a swapped tool)
    EXPECT_EQ(model.update(e, plant.tipMm(p) + Eigen::Vector3d(0.0, 60.0, 0.0), p, 0.3, kDt, true),
              UpdateOutcome::Outlier);
    // THEN the model's tip moves by well under a millimetre
    EXPECT_LT((model.tipMm(e, p) - before).norm(), 0.5);
}

TEST(Adaptation, APlantThatLeavesTheModelIsLostNotFollowed)
{
    // GIVEN an estimate that has learnt the plant
    const Plant plant;
    const AdaptationConfig config = enabled();
    const AdaptedModel model(plant.nominal, plant.kinematics, config);
    ModelEstimate e(config);
    int k = 0;
    for (; k < 400; ++k) {
        const Eigen::Vector3d p = tracePressures(k * kDt);
        (void)model.update(e, plant.tipMm(p), p, 0.3, kDt, true);
    }
    // WHEN the tip jumps 25 mm off and stays (a sensor come loose). The supervision can
    // only tell a fault from model error beyond what the estimate is still unsure of
    // (maxBiasMm plus three of its predicted σ, some 5 mm after 10 s of learning).
    double lostAfterS = -1.0;
    for (int j = 0; j < 200 && lostAfterS < 0.0; ++j, ++k) {
        const Eigen::Vector3d p = tracePressures(k * kDt);
        if (model.update(e, plant.tipMm(p) + Eigen::Vector3d(25.0, 0.0, 0.0), p, 0.3, kDt, true) == UpdateOutcome::Lost)
            lostAfterS = (j + 1) * kDt;
    }
    // THEN the model is lost after maxLargeInnovationS, not adapted to the jump
    EXPECT_GT(lostAfterS, config.maxLargeInnovationS - 2 * kDt);
    EXPECT_LT(lostAfterS, config.maxLargeInnovationS + 0.5);
}

TEST(Adaptation, AChamberInTheStictionBandKeepsItsGain)
{
    const Plant plant;
    const AdaptedModel model(plant.nominal, plant.kinematics, enabled());
    ModelEstimate e(enabled());
    // WHEN chamber 1 stays at 2 kPa (in the band) while the others move
    for (int k = 0; k < 400; ++k) {
        Eigen::Vector3d p = tracePressures(k * kDt);
        p(0) = 2.0 + 0.5 * std::sin(k * 0.3);
        (void)model.update(e, plant.tipMm(p), p, 0.3, kDt, true);
    }
    // THEN its gain is not learnt from the band
    EXPECT_DOUBLE_EQ(e.gain(0), 1.0);
}
