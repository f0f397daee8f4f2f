// SPDX-License-Identifier: BSD-3-Clause
#include "core/model/benchfit.h"
#include "core/model/workspace.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

using namespace coil;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
/// Where a mounting's translation error is judged: the middle of the tip's workspace in {B}.
const Eigen::Vector3d kWorkspaceMm(0.0, 0.0, 32.0);

/// A bench as devices/sim/simbench.cpp makes it, at the steady state of each hold: per-chamber
/// constants off nominal, a tracker mounted where the profile does not say, the films
/// sticking below 5 kPa (effective p = 5 (p/5)^2.5), the stack's play (2 mm in the stiction
/// band, 0.15 mm above, on the side the chamber came from), the pressure sensor's and the
/// tracker's noise averaged over the hold.
struct Plant {
    BalloonParams balloon;
    RobotGeometry geometry;
    Eigen::Isometry3d trackerToBase = Eigen::Isometry3d::Identity();
    double stictionBelowKPa = 5.0;
    double stictionExponent = 2.5;
    double playBandMm = 2.0;
    double playAboveMm = 0.15;
    double trackerNoiseMm = 0.3;     ///< per axis per frame
    double pressureNoiseKPa = 0.15;  ///< per sample
    int frames = 20;                 ///< tracker frames per hold (40 Hz, 0.5 s)
    double pressureSamplesPerFrame = 2.5; ///< telemetry at 100 Hz, the tracker at 40 Hz
    double overshoot = 0.0;          ///< the pump's overshoot past a new set point, of the step
    bool recordOvershoot = false;    ///< the holds say how far it went (approachExtremeKPa)
};

/// The profile's mounting, as resources/profiles/sim.json has it: the field generator 200 mm
/// above the base, facing down (turned a little about its axis, so that no axis is trivial).
Eigen::Isometry3d believedMounting()
{
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = (Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitX())
                  * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ())).toRotationMatrix();
    t.translation() = Eigen::Vector3d(0.0, 0.0, 200.0);
    return t;
}

/// The believed mounting off by `mm` and `deg` about axes that do not line up with {B}'s.
Eigen::Isometry3d offMounting(const Eigen::Isometry3d &believed, double mm, double deg)
{
    Eigen::Isometry3d error = Eigen::Isometry3d::Identity();
    error.linear() = Eigen::AngleAxisd(deg * kDeg, Eigen::Vector3d(0.3, -0.8, 0.52).normalized()).toRotationMatrix();
    error.translation() = mm * Eigen::Vector3d(0.6, 0.48, -0.64).normalized();
    return error * believed;
}

/// The default test plant: c × (1.04, 1.07, 1.01), ℓ0 × (0.97, 0.95, 1.02), d × 1.03, the
/// mounting 3 mm and 2° from the believed one.
Plant defaultPlant()
{
    Plant plant;
    const std::array<double, 3> cScale{1.04, 1.07, 1.01}, lScale{0.97, 0.95, 1.02};
    for (int i = 0; i < 3; ++i) {
        plant.balloon.openEndCorrection[i] *= cScale[i];
        plant.balloon.deflatedLengthMm[i] *= lScale[i];
    }
    plant.balloon.maxPressureKPa = 150.0;
    for (double &d : plant.geometry.chamberOffsetMm)
        d *= 1.03;
    plant.trackerToBase = offMounting(believedMounting(), 3.0, 2.0);
    return plant;
}

Plant noiseFree(Plant plant)
{
    plant.playBandMm = plant.playAboveMm = 0.0;
    plant.trackerNoiseMm = plant.pressureNoiseKPa = 0.0;
    plant.stictionBelowKPa = 0.0;
    return plant;
}

class Bench {
public:
    Bench(const Plant &plant, unsigned seed)
        : m_plant(plant), m_balloon(BalloonModel::create(plant.balloon).value())
        , m_kinematics(Kinematics::create(plant.geometry).value()), m_rng(seed)
    {
    }

    /// The plant's static length of chamber i: the stiction band flattens the curve.
    double staticLengthMm(int i, double kPa) const
    {
        const double ps = m_plant.stictionBelowKPa;
        const double p = std::max(kPa, 0.0);
        const double effective = (ps > 0.0 && p < ps) ? ps * std::pow(p / ps, m_plant.stictionExponent) : p;
        return m_balloon.lengthMmClamped(i, effective);
    }

    /// The plant's tool tip in {B} at steady pressures, without the play (to choose poses).
    Eigen::Vector3d staticTipMm(const Eigen::Vector3d &p) const
    {
        return m_kinematics.toolTip({staticLengthMm(0, p(0)), staticLengthMm(1, p(1)), staticLengthMm(2, p(2))})
            .positionMm;
    }

    /// Holds the pressures (commanded = true) until steady: each stack follows its static
    /// length through its play, as SimBench::advance does.
    BenchObservation hold(const Eigen::Vector3d &p, int group)
    {
        Eigen::Vector3d lengths;
        BenchObservation o;
        for (int i = 0; i < 3; ++i) {
            auto follow = [&](double kPa) {
                const double ps = m_plant.stictionBelowKPa;
                const double target = staticLengthMm(i, kPa);
                const double band = ps > 0.0 ? std::clamp(1.0 - kPa / ps, 0.0, 1.0) : 0.0;
                double play = m_plant.playAboveMm + (m_plant.playBandMm - m_plant.playAboveMm) * band;
                play *= std::min(1.0, kPa / 0.5);
                m_playLengthMm(i) = std::clamp(m_playLengthMm(i), target - 0.5 * play, target + 0.5 * play);
                m_playLengthMm(i) = std::max(m_playLengthMm(i), m_balloon.minLengthMm(i));
            };
            if (m_plant.overshoot > 0.0 && std::abs(p(i) - m_previousCommand(i)) > 0.5) {
                const double extreme = p(i) + m_plant.overshoot * (p(i) - m_previousCommand(i));
                follow(std::max(extreme, 0.0));
                if (m_plant.recordOvershoot)
                    o.approachExtremeKPa(i) = extreme;
            }
            follow(p(i));
            lengths(i) = m_playLengthMm(i);
        }
        o.frames = m_plant.frames;
        o.group = group;
        o.rising = (p - m_previousCommand).sum() >= 0.0;
        m_previousCommand = p;
        const double pressureSigma
            = m_plant.pressureNoiseKPa / std::sqrt(m_plant.pressureSamplesPerFrame * m_plant.frames);
        for (int i = 0; i < 3; ++i)
            o.pressuresKPa(i) = p(i) + pressureSigma * m_normal(m_rng);
        const double tipSigma = m_plant.trackerNoiseMm / std::sqrt(double(o.frames));
        o.tipTrackerMm = m_plant.trackerToBase.inverse() * m_kinematics.toolTip(lengths).positionMm
                         + tipSigma * Eigen::Vector3d(m_normal(m_rng), m_normal(m_rng), m_normal(m_rng));
        return o;
    }

    /// The lead's actuator sweep: all chambers together up and down (a few holds below
    /// 5 kPa for the figures), then each chamber alone from the bias and back.
    std::vector<BenchObservation> actuatorSweep(double maxKPa = 60.0, double biasKPa = 9.0, int levels = 12)
    {
        std::vector<BenchObservation> out;
        auto all = [](double p) { return Eigen::Vector3d::Constant(p); };
        std::vector<double> up;
        for (int j = 0; j < levels; ++j) // evenly in p^(1/3), as the stroke is
            up.push_back(std::pow(std::cbrt(5.0) + (std::cbrt(maxKPa) - std::cbrt(5.0)) * j / (levels - 1), 3.0));
        for (double p : {1.0, 2.0, 3.0, 4.0})
            out.push_back(hold(all(p), 0));
        for (double p : up)
            out.push_back(hold(all(p), 0));
        for (auto it = up.rbegin() + 1; it != up.rend(); ++it)
            out.push_back(hold(all(*it), 0));
        for (double p : {4.0, 3.0, 2.0, 1.0})
            out.push_back(hold(all(p), 0));
        for (int i = 0; i < 3; ++i) {
            Eigen::Vector3d p = all(biasKPa);
            out.push_back(hold(p, i + 1));
            for (int j = 1; j < levels; ++j) {
                p(i) = biasKPa + (maxKPa - biasKPa) * j / (levels - 1);
                out.push_back(hold(p, i + 1));
            }
            for (int j = levels - 2; j >= 0; --j) {
                p(i) = biasKPa + (maxKPa - biasKPa) * j / (levels - 1);
                out.push_back(hold(p, i + 1));
            }
        }
        return out;
    }

    /// The lead's tracker poses: pressures spread over [bias, K] per chamber, the tip below
    /// the plate (z ≤ 38 mm in {B}).
    std::vector<BenchObservation> trackerPoses(int count, double maxKPa = 60.0, double biasKPa = 9.0)
    {
        std::vector<BenchObservation> out;
        std::uniform_real_distribution<double> u(biasKPa, maxKPa);
        while (int(out.size()) < count) {
            const Eigen::Vector3d p(u(m_rng), u(m_rng), u(m_rng));
            if (staticTipMm(p).z() > 38.0)
                continue;
            out.push_back(hold(p, int(out.size())));
        }
        return out;
    }

private:
    Plant m_plant;
    BalloonModel m_balloon;
    Kinematics m_kinematics;
    std::mt19937 m_rng;
    std::normal_distribution<double> m_normal{0.0, 1.0};
    Eigen::Vector3d m_playLengthMm = m_balloon.minLengthsMm();
    Eigen::Vector3d m_previousCommand = Eigen::Vector3d::Zero();
};

struct ConstantErrors {
    double cPercent = 0, l0Mm = 0, dPercent = 0;
};

ConstantErrors errorsOf(const ActuatorConstants &fit, const Plant &plant)
{
    const ActuatorConstants truth = actuatorConstants(plant.balloon, plant.geometry);
    ConstantErrors e;
    for (int i = 0; i < 3; ++i) {
        e.cPercent = std::max(e.cPercent, 100.0 * std::abs(fit.openEndCorrection[i] / truth.openEndCorrection[i] - 1.0));
        e.l0Mm = std::max(e.l0Mm, std::abs(fit.deflatedLengthMm[i] - truth.deflatedLengthMm[i]));
    }
    e.dPercent = 100.0 * std::abs(fit.chamberOffsetMm / truth.chamberOffsetMm - 1.0);
    return e;
}

} // namespace

TEST(BenchFit, ActuatorConstantsRoundTripThroughTheModel)
{
    BalloonParams balloon;
    RobotGeometry geometry;
    geometry.chamberOffsetMm = {5.0, 6.0, 7.0};
    ActuatorConstants k = actuatorConstants(balloon, geometry);
    EXPECT_DOUBLE_EQ(k.chamberOffsetMm, 6.0);
    EXPECT_EQ(k.openEndCorrection, balloon.openEndCorrection);
    k.openEndCorrection = {0.4, 0.42, 0.44};
    k.deflatedLengthMm = {9.5, 10.0, 10.5};
    k.chamberOffsetMm = 6.2;
    applyActuatorConstants(k, balloon, geometry);
    EXPECT_EQ(balloon.openEndCorrection, k.openEndCorrection);
    EXPECT_EQ(balloon.deflatedLengthMm, k.deflatedLengthMm);
    for (double d : geometry.chamberOffsetMm)
        EXPECT_EQ(d, 6.2);
}

TEST(BenchFit, PoseDifferenceIsTranslationAndAngle)
{
    const Eigen::Isometry3d a = believedMounting();
    const Eigen::Isometry3d b = offMounting(a, 3.0, 2.0);
    const PoseDifference d = poseDifference(a, b);
    EXPECT_NEAR(d.rotationDeg, 2.0, 1e-9);
    // The rotation is applied about {B}'s origin, so the tracker's origin, 200 mm off, moves more
    EXPECT_NEAR(d.translationMm, (b.translation() - a.translation()).norm(), 1e-12);
    EXPECT_GT(d.translationMm, 4.0);
    // while {B}'s origin moves by the 3 mm alone, and a point 100 mm along x by 3.5 mm more
    EXPECT_NEAR(poseDifference(b, a, Eigen::Vector3d::Zero()).translationMm, 3.0, 1e-9);
    EXPECT_NEAR(poseDifference(b, a, Eigen::Vector3d::Zero()).rotationDeg, 2.0, 1e-9);
    const Eigen::Vector3d x(100.0, 0.0, 0.0);
    EXPECT_NEAR(poseDifference(b, a, x).translationMm, (offMounting(Eigen::Isometry3d::Identity(), 3.0, 2.0) * x - x).norm(),
                1e-9);
    EXPECT_NEAR(poseDifference(a, a).rotationDeg, 0.0, 1e-6);
}

TEST(BenchFit, NoiseFreeHoldsAreFitExactly)
{
    // GIVEN a plant off nominal with no noise, no play and no stiction
    const Plant plant = noiseFree(defaultPlant());
    Bench bench(plant, 1);
    const auto holds = bench.actuatorSweep();
    // WHEN fitted from the nominal model and the believed mounting
    auto fit = fitBench(BalloonParams{}, RobotGeometry{}, believedMounting(), holds);
    ASSERT_TRUE(fit.ok()) << fit.error();
    // THEN the plant comes back to rounding, every residual zero
    const ConstantErrors e = errorsOf(fit.value().constants, plant);
    EXPECT_LT(e.cPercent, 1e-7);
    EXPECT_LT(e.l0Mm, 1e-8);
    EXPECT_LT(e.dPercent, 1e-7);
    const PoseDifference m = poseDifference(fit.value().trackerToBase, plant.trackerToBase);
    EXPECT_LT(m.translationMm, 1e-8);
    EXPECT_LT(m.rotationDeg, 1e-8);
    EXPECT_LT(fit.value().rmsMm, 1e-9);
    for (std::size_t k = 0; k < holds.size(); ++k) {
        if (fit.value().used[k]) {
            EXPECT_LT(fit.value().residualsMm[k], 1e-8) << "hold " << k;
        }
    }
    EXPECT_LT(fit.value().iterations, 30);
}

TEST(BenchFit, EqualPerChamberValuesReproduceTheScalarModel)
{
    // GIVEN a plant whose three chambers are alike (c = 0.43, ℓ0 = 9.6 mm, d = 6.1 mm), noise free
    Plant plant = noiseFree(defaultPlant());
    plant.balloon.openEndCorrection = {0.43, 0.43, 0.43};
    plant.balloon.deflatedLengthMm = {9.6, 9.6, 9.6};
    plant.geometry.chamberOffsetMm = {6.1, 6.1, 6.1};
    Bench bench(plant, 2);
    const auto holds = bench.actuatorSweep();
    auto fit = fitBench(BalloonParams{}, RobotGeometry{}, believedMounting(), holds);
    ASSERT_TRUE(fit.ok()) << fit.error();
    // THEN the three fitted chambers are equal, and the fitted model is the scalar model
    // ℓ(p) = n 1.324 c (p a⁴/(E h))^(1/3) + ℓ0 with the straight pose exact
    const ActuatorConstants &k = fit.value().constants;
    for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(k.openEndCorrection[i], 0.43, 1e-10);
        EXPECT_NEAR(k.deflatedLengthMm[i], 9.6, 1e-8);
    }
    EXPECT_NEAR(k.chamberOffsetMm, 6.1, 1e-8);
    BalloonParams fitted;
    RobotGeometry geometry;
    applyActuatorConstants(k, fitted, geometry);
    const BalloonModel model = BalloonModel::create(fitted).value();
    const Kinematics kinematics = Kinematics::create(geometry).value();
    const BalloonParams &b = fitted;
    for (double p : {5.0, 20.0, 60.0}) {
        const double scalar = b.balloonsPerStack * 1.324 * 0.43
                                  * std::cbrt(p / 1000.0 * std::pow(b.radiusMm, 4) / (b.youngsModulusNPerMm2 * b.filmThicknessMm))
                              + 9.6;
        const Eigen::Vector3d l = model.lengthsMmClamped(Eigen::Vector3d::Constant(p));
        for (int i = 0; i < 3; ++i)
            EXPECT_NEAR(l(i), scalar, 1e-8);
        const Eigen::Vector3d tip = kinematics.toolTip(l).positionMm;
        EXPECT_NEAR(tip.x(), 0.0, 1e-12);
        EXPECT_NEAR(tip.y(), 0.0, 1e-12);
        EXPECT_NEAR(tip.z(), scalar + geometry.toolGuideMm, 1e-8);
    }
}

TEST(BenchFit, ThePlayFollowsThePumpsOvershootWhenTheHoldsRecordIt)
{
    // GIVEN a noise-free plant with its play, and a pump that overshoots each new set point by
    // 5 % of the step: past the play where the curve is steep (a risen stack ends above its
    // curve, not below), within it where it is flat
    Plant plant = noiseFree(defaultPlant());
    plant.playAboveMm = 0.15;
    plant.overshoot = 0.05;
    Bench blind(plant, 11);
    auto unrecorded = fitBench(BalloonParams{}, RobotGeometry{}, believedMounting(), blind.actuatorSweep());
    ASSERT_TRUE(unrecorded.ok()) << unrecorded.error();
    plant.recordOvershoot = true;
    Bench bench(plant, 11);
    auto recorded = fitBench(BalloonParams{}, RobotGeometry{}, believedMounting(), bench.actuatorSweep());
    ASSERT_TRUE(recorded.ok()) << recorded.error();
    // THEN with the overshoot recorded the fit is exact; without it the play comes out too
    // small and the fit is not exact (an overshoot past the play on every step would be
    // absorbed whole, as a play of the other sign)
    EXPECT_LT(recorded.value().rmsMm, 1e-9);
    EXPECT_NEAR(recorded.value().playMm, 0.15, 1e-9);
    EXPECT_LT(errorsOf(recorded.value().constants, plant).l0Mm, 1e-8);
    EXPECT_LT(unrecorded.value().playMm, 0.1);
    EXPECT_GT(unrecorded.value().rmsMm, 1e-3);
}

TEST(BenchFit, ActuatorFitRecoversThePlantWithAMountingErrorOverSeeds)
{
    // GIVEN the default plant (per-chamber c and ℓ0 off by up to 7 % and 5 %, d by 3 %, the
    // mounting by 3 mm and 2°), the bench's noise, play and stiction, 24 seeds; the sweep from
    // a bias of 8 kPa to 60 kPa in 14 levels, 40 frames a hold (1 s at 40 Hz): 116 holds
    Plant plant = defaultPlant();
    plant.frames = 40;
    ConstantErrors worst;
    PoseDifference worstMounting;
    int maxIterations = 0;
    double worstCondition = 0.0, worstRms = 0.0, playSum = 0.0, worstPlay = 0.0;
    for (unsigned seed = 1; seed <= 24; ++seed) {
        Bench bench(plant, seed);
        const auto holds = bench.actuatorSweep(60.0, 8.0, 14);
        auto fit = fitBench(BalloonParams{}, RobotGeometry{}, believedMounting(), holds);
        ASSERT_TRUE(fit.ok()) << "seed " << seed << ": " << fit.error();
        const ConstantErrors e = errorsOf(fit.value().constants, plant);
        worst.cPercent = std::max(worst.cPercent, e.cPercent);
        worst.l0Mm = std::max(worst.l0Mm, e.l0Mm);
        worst.dPercent = std::max(worst.dPercent, e.dPercent);
        playSum += fit.value().playMm;
        worstPlay = std::max(worstPlay, std::abs(fit.value().playMm - plant.playAboveMm));
        const PoseDifference m = poseDifference(fit.value().trackerToBase, plant.trackerToBase, kWorkspaceMm);
        worstMounting.translationMm = std::max(worstMounting.translationMm, m.translationMm);
        worstMounting.rotationDeg = std::max(worstMounting.rotationDeg, m.rotationDeg);
        maxIterations = std::max(maxIterations, fit.value().iterations);
        worstCondition = std::max(worstCondition, fit.value().conditionNumber);
        worstRms = std::max(worstRms, fit.value().rmsMm);
        if (seed == 1)
            std::printf("seed 1: %d holds used of %zu; sigma c %.3f %% l0 %.4f mm d %.3f %%, mounting %.3f mm %.3f deg, "
                        "play %.3f mm\n",
                        fit.value().usedHolds, holds.size(),
                        100.0 * fit.value().constantsSigma.openEndCorrection[0] / fit.value().constants.openEndCorrection[0],
                        fit.value().constantsSigma.deflatedLengthMm[0],
                        100.0 * fit.value().constantsSigma.chamberOffsetMm / fit.value().constants.chamberOffsetMm,
                        fit.value().translationSigmaMm, fit.value().rotationSigmaDeg, fit.value().playMm);
    }
    std::printf("actuator fit over 24 seeds: max |c| %.3f %%, |l0| %.4f mm, |d| %.3f %%, mounting %.3f mm (at the "
                "workspace) %.3f deg, play mean %.4f mm (max off %.4f), RMS %.3f mm, %d iterations, condition %.1f\n",
                worst.cPercent, worst.l0Mm, worst.dPercent, worstMounting.translationMm, worstMounting.rotationDeg,
                playSum / 24, worstPlay, worstRms, maxIterations, worstCondition);
    // THEN within the bounds: c 1 % (with margin), ℓ0 0.1 mm (the worst of 72 chambers,
    // about 2.5 σ); the mounting, a nuisance here, to 0.3 mm at the workspace
    EXPECT_LT(worst.cPercent, 0.7);
    EXPECT_LT(worst.l0Mm, 0.1);
    EXPECT_LT(worst.dPercent, 0.7);
    EXPECT_LT(worstMounting.translationMm, 0.3);
    EXPECT_LT(worstMounting.rotationDeg, 0.5);
    EXPECT_NEAR(playSum / 24, plant.playAboveMm, 0.01); // the play, not ratcheted by the pressures' noise
    EXPECT_LT(maxIterations, 20);
}

TEST(BenchFit, TheMountingErrorBiasesTheConstantsUnlessItIsFitted)
{
    // GIVEN noise-free holds and the mounting off by 3 mm and 2°
    const Plant plant = noiseFree(defaultPlant());
    Bench bench(plant, 3);
    const auto holds = bench.actuatorSweep();
    BenchFitOptions actuatorOnly;
    actuatorOnly.fitMounting = false;
    auto biased = fitBench(BalloonParams{}, RobotGeometry{}, believedMounting(), holds, actuatorOnly);
    ASSERT_TRUE(biased.ok()) << biased.error();
    // THEN the constants alone cannot absorb it: ℓ0 off by more than the bound
    EXPECT_GT(errorsOf(biased.value().constants, plant).l0Mm, 0.1);
    EXPECT_GT(biased.value().rmsMm, 0.3);
    // and with the true mounting given, the constants alone are exact
    auto known = fitBench(BalloonParams{}, RobotGeometry{}, plant.trackerToBase, holds, actuatorOnly);
    ASSERT_TRUE(known.ok()) << known.error();
    EXPECT_LT(errorsOf(known.value().constants, plant).l0Mm, 1e-8);
}

TEST(BenchFit, StictionBandAndExcludedHoldsAreLeftOutButReported)
{
    Bench bench(defaultPlant(), 4);
    auto holds = bench.actuatorSweep();
    BenchFitOptions options;
    options.excluded.assign(holds.size(), false);
    options.excluded[20] = true;
    holds[20].tipTrackerMm += Eigen::Vector3d(0.0, 0.0, 25.0); // a bad hold, excluded
    auto fit = fitBench(BalloonParams{}, RobotGeometry{}, believedMounting(), holds, options);
    ASSERT_TRUE(fit.ok()) << fit.error();
    ASSERT_EQ(fit.value().residualsMm.size(), holds.size());
    EXPECT_FALSE(fit.value().used[20]);
    EXPECT_GT(fit.value().residualsMm[20], 20.0);
    int below = 0;
    for (std::size_t k = 0; k < holds.size(); ++k)
        if (holds[k].pressuresKPa.minCoeff() < 5.0) {
            EXPECT_FALSE(fit.value().used[k]);
            ++below;
        }
    EXPECT_GE(below, 8); // 1 to 4 kPa up and down, and the 5 kPa holds measured just below
    EXPECT_EQ(fit.value().usedHolds, int(holds.size()) - below - 1);
    EXPECT_LT(fit.value().rmsMm, 0.3);
}

TEST(BenchFit, TheStictionBandIsFoundWhereTheFilmsStickAndNotWhereTheyDoNot)
{
    // GIVEN noise-free sweeps of a plant without a band, and of one sticking below 4 kPa
    // (effective p = 4 (p/4)^2)
    for (const double ps : {0.0, 4.0}) {
        Plant plant = noiseFree(defaultPlant());
        plant.stictionBelowKPa = ps;
        plant.stictionExponent = 2.0;
        Bench bench(plant, 2);
        const auto holds = bench.actuatorSweep();
        auto fit = fitBench(BalloonParams{}, RobotGeometry{}, believedMounting(), holds);
        ASSERT_TRUE(fit.ok()) << fit.error();
        // WHEN the band is fitted to the sweep of all chambers together
        const auto band = fitStictionBand(BalloonParams{}, RobotGeometry{}, fit.value(), holds);
        ASSERT_TRUE(band.ok()) << band.error();
        // 1–4 kPa up and down, and the holds of all chambers together up to 12 kPa
        EXPECT_EQ(band.value().holds, std::count_if(holds.begin(), holds.end(), [](const BenchObservation &o) {
                      return o.group == 0 && o.pressuresKPa.maxCoeff() < 12.0;
                  }));
        EXPECT_GE(band.value().holds, 12);
        for (std::size_t i = 0; i < 3; ++i) {
            if (ps == 0.0) {
                // THEN a plant that does not stick gets no band
                EXPECT_EQ(band.value().belowKPa[i], 0.0) << i;
                EXPECT_LT(band.value().rmsMm[i], 1e-6) << i;
            } else {
                // THEN the band comes back to the search's step (0.1 kPa, 0.05)
                EXPECT_NEAR(band.value().belowKPa[i], 4.0, 0.051) << i;
                EXPECT_NEAR(band.value().exponent[i], 2.0, 0.026) << i;
                EXPECT_LT(band.value().rmsMm[i], 0.05 * band.value().rmsWithoutMm[i]) << i;
            }
        }
    }
    // AND too few holds in the band is said, naming the count
    const auto holds = Bench(noiseFree(defaultPlant()), 3).actuatorSweep();
    auto fit = fitBench(BalloonParams{}, RobotGeometry{}, believedMounting(), holds);
    ASSERT_TRUE(fit.ok()) << fit.error();
    const std::vector<BenchObservation> three(holds.begin(), holds.begin() + 3);
    const auto refused = fitStictionBand(BalloonParams{}, RobotGeometry{}, fit.value(), three);
    ASSERT_FALSE(refused.ok());
    EXPECT_NE(refused.error().find("3 holds of all chambers together below 12 kPa, 4 needed"), std::string::npos)
        << refused.error();
}

TEST(BenchFit, RefusesBadInputNamingIt)
{
    Bench bench(defaultPlant(), 5);
    auto holds = bench.actuatorSweep();
    const BalloonParams nominal;
    const RobotGeometry geometry;

    auto nanHolds = holds;
    nanHolds[30].tipTrackerMm.y() = std::nan("");
    auto nan = fitBench(nominal, geometry, believedMounting(), nanHolds);
    ASSERT_FALSE(nan.ok());
    EXPECT_NE(nan.error().find("hold 31"), std::string::npos) << nan.error();
    EXPECT_NE(nan.error().find("tipTrackerMm"), std::string::npos) << nan.error();

    auto nanPressure = holds;
    nanPressure[2].pressuresKPa(1) = std::numeric_limits<double>::infinity();
    auto inf = fitBench(nominal, geometry, believedMounting(), nanPressure);
    ASSERT_FALSE(inf.ok());
    EXPECT_NE(inf.error().find("hold 3: pressuresKPa"), std::string::npos) << inf.error();

    std::vector<BenchObservation> few(holds.begin() + 8, holds.begin() + 12); // 4 holds, 13 parameters
    auto tooFew = fitBench(nominal, geometry, believedMounting(), few);
    ASSERT_FALSE(tooFew.ok());
    EXPECT_NE(tooFew.error().find("4 holds are used"), std::string::npos) << tooFew.error();
    EXPECT_NE(tooFew.error().find("at least 5"), std::string::npos) << tooFew.error();

    // Three alike chambers only ever together: no bend, so nothing says d.
    Plant alike = noiseFree(defaultPlant());
    alike.balloon.openEndCorrection = {0.42, 0.42, 0.42};
    alike.balloon.deflatedLengthMm = {9.8, 9.8, 9.8};
    Bench straightBench(alike, 5);
    std::vector<BenchObservation> together;
    for (const auto &h : straightBench.actuatorSweep())
        if (h.group == 0)
            together.push_back(h);
    BenchFitOptions noMounting;
    noMounting.fitMounting = false;
    auto straight = fitBench(nominal, geometry, alike.trackerToBase, together, noMounting);
    ASSERT_FALSE(straight.ok());
    EXPECT_NE(straight.error().find("do not determine"), std::string::npos) << straight.error();
    EXPECT_NE(straight.error().find("chamberOffsetMm"), std::string::npos) << straight.error();

    BenchFitOptions flags;
    flags.excluded = {true, false};
    auto mismatch = fitBench(nominal, geometry, believedMounting(), holds, flags);
    ASSERT_FALSE(mismatch.ok());
    EXPECT_NE(mismatch.error().find("2 exclusion flags"), std::string::npos) << mismatch.error();

    BalloonParams bad;
    bad.openEndCorrection[2] = -0.4;
    auto badNominal = fitBench(bad, geometry, believedMounting(), holds);
    ASSERT_FALSE(badNominal.ok());
    EXPECT_NE(badNominal.error().find("openEndCorrection of chamber 3"), std::string::npos) << badNominal.error();
}

TEST(BenchFit, RefusesAFitThatLeavesThePhysicalRange)
{
    // GIVEN holds of a stack that lengthens 2.6 times as the model says: c would be above 1
    Plant plant = noiseFree(defaultPlant());
    plant.balloon.openEndCorrection = {1.08, 1.08, 1.08};
    Bench bench(plant, 6);
    auto fit = fitBench(BalloonParams{}, RobotGeometry{}, believedMounting(), bench.actuatorSweep(40.0, 5.0));
    ASSERT_FALSE(fit.ok());
    EXPECT_NE(fit.error().find("physical range"), std::string::npos) << fit.error();
    EXPECT_NE(fit.error().find("openEndCorrection of chamber 1 came out 1.08"), std::string::npos) << fit.error();
}

TEST(BenchFit, FiguresOnAHandCheckableCase)
{
    // GIVEN the nominal model, the tracker at {B}, all chambers together (straight, so a
    // chamber's length is the tip's height less the guide): at 10, 20 and 40 kPa the tip
    // 1 mm above the model's, at 2 kPa 3 mm below it
    const BalloonParams nominal;
    const RobotGeometry geometry;
    const BalloonModel model = BalloonModel::create(nominal).value();
    const Eigen::Isometry3d identity = Eigen::Isometry3d::Identity();
    std::vector<BenchObservation> holds;
    for (const auto &[p, dz] : {std::pair{2.0, -3.0}, std::pair{10.0, 1.0}, std::pair{20.0, 1.0}, std::pair{40.0, 1.0}}) {
        BenchObservation o;
        o.pressuresKPa = Eigen::Vector3d::Constant(p);
        o.tipTrackerMm = Eigen::Vector3d(0.0, 0.0, model.lengthMmClamped(0, p) + geometry.toolGuideMm + dz);
        o.frames = 20;
        holds.push_back(o);
    }
    const ActuatorFigures f = actuatorFigures(nominal, geometry, identity, holds);
    ASSERT_EQ(f.measuredDisplacementMm.size(), 4u);
    const double stroke = (model.lengthMmClamped(0, 40.0) + 1.0) - (model.lengthMmClamped(0, 2.0) - 3.0);
    for (int i = 0; i < 3; ++i) {
        const ChamberErrorFigures &c = f.chambers[i];
        EXPECT_EQ(c.holdsAbove, 3);
        EXPECT_EQ(c.holdsBelow, 1);
        EXPECT_NEAR(c.maxAboveMm, 1.0, 1e-9);
        EXPECT_NEAR(c.rmsAboveMm, 1.0, 1e-9);
        EXPECT_NEAR(c.maxBelowMm, 3.0, 1e-9);
        EXPECT_NEAR(c.rmsBelowMm, 3.0, 1e-9);
        EXPECT_NEAR(c.strokeMm, stroke, 1e-9);
        EXPECT_NEAR(c.maxAbovePercent, 100.0 / stroke, 1e-9);
        EXPECT_NEAR(c.maxBelowPercent, 300.0 / stroke, 1e-9);
        EXPECT_NEAR(f.modelDisplacementMm[1](i), model.lengthMmClamped(i, 10.0) - 10.0, 1e-12);
        EXPECT_NEAR(f.measuredDisplacementMm[1](i), model.lengthMmClamped(i, 10.0) - 10.0 + 1.0, 1e-9);
        EXPECT_NEAR(f.measuredDisplacementMm[0](i), model.lengthMmClamped(i, 2.0) - 10.0 - 3.0, 1e-9);
    }
    // A NaN hold is left out of the figures
    holds[2].tipTrackerMm.x() = std::nan("");
    const ActuatorFigures g = actuatorFigures(nominal, geometry, identity, holds);
    EXPECT_TRUE(std::isnan(g.measuredDisplacementMm[2](0)));
    EXPECT_EQ(g.chambers[0].holdsAbove, 2);
}

TEST(BenchFit, FiguresOfTheFitAgainstTheNominalModel)
{
    // GIVEN the default plant's sweep: the nominal model is off by millimetres, the fitted
    // one by the bench's play and noise above 5 kPa; below it the stiction stays
    const Plant plant = defaultPlant();
    Bench bench(plant, 7);
    const auto holds = bench.actuatorSweep();
    auto fit = fitBench(BalloonParams{}, RobotGeometry{}, believedMounting(), holds);
    ASSERT_TRUE(fit.ok()) << fit.error();
    BalloonParams fitted;
    RobotGeometry geometry;
    applyActuatorConstants(fit.value().constants, fitted, geometry);
    const ActuatorFigures before = actuatorFigures(BalloonParams{}, RobotGeometry{}, believedMounting(), holds);
    const ActuatorFigures after = actuatorFigures(fitted, geometry, fit.value().trackerToBase, holds);
    for (int i = 0; i < 3; ++i) {
        std::printf("chamber %d: before max %.2f mm (%.2f %%) RMS %.2f mm above, max %.2f mm below; "
                    "after max %.2f mm (%.2f %%) RMS %.2f mm above, max %.2f mm below\n",
                    i + 1, before.chambers[i].maxAboveMm, before.chambers[i].maxAbovePercent,
                    before.chambers[i].rmsAboveMm, before.chambers[i].maxBelowMm, after.chambers[i].maxAboveMm,
                    after.chambers[i].maxAbovePercent, after.chambers[i].rmsAboveMm, after.chambers[i].maxBelowMm);
        EXPECT_GT(before.chambers[i].maxAboveMm, 1.0);
        EXPECT_LT(after.chambers[i].maxAboveMm, 0.5);
        EXPECT_LT(after.chambers[i].rmsAboveMm, 0.2);
        EXPECT_GT(after.chambers[i].maxBelowMm, 2.0); // the stiction band: the model does not hold there
        int below = 0;
        for (const auto &h : holds)
            below += h.pressuresKPa(i) < 5.0;
        EXPECT_EQ(after.chambers[i].holdsBelow, below);
        EXPECT_EQ(after.chambers[i].holdsAbove + below, int(holds.size()));
    }
}

TEST(BenchFit, TrackerRegistrationIsExactWithNoiseFreePoses)
{
    const Plant plant = noiseFree(defaultPlant());
    Bench bench(plant, 8);
    const auto poses = bench.trackerPoses(20);
    auto reg = registerTracker(BalloonParams{}, RobotGeometry{}, believedMounting(), poses);
    ASSERT_TRUE(reg.ok()) << reg.error();
    const PoseDifference m = poseDifference(reg.value().trackerToBase, plant.trackerToBase);
    EXPECT_LT(m.translationMm, 1e-6);
    EXPECT_LT(m.rotationDeg, 1e-6);
    EXPECT_LT(reg.value().freMm, 1e-7);
    EXPECT_LT(reg.value().treMm, 1e-5);
    EXPECT_EQ(reg.value().usedPoses, 20);
    EXPECT_GT(reg.value().umeyamaFreMm, 0.3); // the rigid start alone carries the model's error
}

TEST(BenchFit, DesignedPosesAreSpreadOverTheWorkspaceBelowThePlate)
{
    const BalloonParams nominal;
    const RobotGeometry geometry;
    const auto pressures = trackerPosePressures(nominal, geometry, 20, 9.0, 60.0, 38.0);
    ASSERT_EQ(pressures.size(), 20u);
    const BalloonModel balloon = BalloonModel::create(nominal).value();
    const Kinematics kinematics = Kinematics::create(geometry).value();
    for (std::size_t k = 0; k < pressures.size(); ++k) {
        EXPECT_GE(pressures[k].minCoeff(), 9.0 - 1e-12);
        EXPECT_LE(pressures[k].maxCoeff(), 60.0 + 1e-12);
        EXPECT_LE(kinematics.toolTip(balloon.lengthsMmClamped(pressures[k])).positionMm.z(), 38.0);
        for (std::size_t j = 0; j < k; ++j)
            EXPECT_GT((pressures[k] - pressures[j]).norm(), 1.0) << k << " " << j;
    }
    EXPECT_TRUE(trackerPosePressures(nominal, geometry, 20, 9.0, 60.0, 10.0).empty()); // nothing that low
}

TEST(BenchFit, TrackerRegistrationIsNotBiasedByActuatorErrorOverSeeds)
{
    // GIVEN the default plant (c, ℓ0, d off by several %, per chamber), the mounting off by
    // 3 mm and 2°, the 20 designed poses of 80 frames each (2 s at 40 Hz), 24 seeds
    Plant plant = defaultPlant();
    plant.frames = 80;
    const auto pressures = trackerPosePressures(BalloonParams{}, RobotGeometry{}, 20, 9.0, 60.0, 38.0);
    ASSERT_EQ(pressures.size(), 20u);
    PoseDifference worst, worstRigid, worstRandom;
    double worstFre = 0.0, worstTre = 0.0, worstSigma = 0.0;
    int maxIterations = 0;
    for (unsigned seed = 1; seed <= 24; ++seed) {
        Bench bench(plant, 100 + seed);
        std::vector<BenchObservation> poses;
        for (const auto &p : pressures)
            poses.push_back(bench.hold(p, int(poses.size())));
        auto reg = registerTracker(BalloonParams{}, RobotGeometry{}, believedMounting(), poses);
        ASSERT_TRUE(reg.ok()) << "seed " << seed << ": " << reg.error();
        const PoseDifference m = poseDifference(reg.value().trackerToBase, plant.trackerToBase, kWorkspaceMm);
        worst.translationMm = std::max(worst.translationMm, m.translationMm);
        worst.rotationDeg = std::max(worst.rotationDeg, m.rotationDeg);
        worstFre = std::max(worstFre, reg.value().freMm);
        worstTre = std::max(worstTre, reg.value().treMm);
        worstSigma = std::max(worstSigma, reg.value().rotationSigmaDeg);
        maxIterations = std::max(maxIterations, reg.value().iterations);
        // What the mounting alone, on the nominal model, would have said
        BenchFitOptions mountingOnly;
        mountingOnly.fitActuator = false;
        auto rigid = fitBench(BalloonParams{}, RobotGeometry{}, believedMounting(), poses, mountingOnly);
        ASSERT_TRUE(rigid.ok()) << rigid.error();
        const PoseDifference r = poseDifference(rigid.value().trackerToBase, plant.trackerToBase, kWorkspaceMm);
        worstRigid.translationMm = std::max(worstRigid.translationMm, r.translationMm);
        worstRigid.rotationDeg = std::max(worstRigid.rotationDeg, r.rotationDeg);
        // and 20 random poses of the same frames
        auto random = registerTracker(BalloonParams{}, RobotGeometry{}, believedMounting(), bench.trackerPoses(20));
        ASSERT_TRUE(random.ok()) << random.error();
        const PoseDifference q = poseDifference(random.value().trackerToBase, plant.trackerToBase, kWorkspaceMm);
        worstRandom.translationMm = std::max(worstRandom.translationMm, q.translationMm);
        worstRandom.rotationDeg = std::max(worstRandom.rotationDeg, q.rotationDeg);
    }
    std::printf("tracker registration over 24 seeds, 20 poses x 80 frames: joint max %.3f mm (at the workspace) "
                "%.3f deg (predicted sigma <= %.3f deg, FRE <= %.3f mm, TRE <= %.3f mm, %d iterations); random poses "
                "%.3f mm %.3f deg; mounting-only %.3f mm %.3f deg\n",
                worst.translationMm, worst.rotationDeg, worstSigma, worstFre, worstTre, maxIterations,
                worstRandom.translationMm, worstRandom.rotationDeg, worstRigid.translationMm, worstRigid.rotationDeg);
    EXPECT_LT(worst.translationMm, 0.2);
    EXPECT_LT(worst.rotationDeg, 0.3);
    EXPECT_GT(worstRigid.rotationDeg, 1.0); // why the constants are fitted alongside
}

TEST(BenchFit, LeaveOneOutTreSinglesOutABadPose)
{
    // GIVEN the 20 designed poses of 40 frames, pose 8 tracked 3 mm off (a field distortion)
    Plant plant = defaultPlant();
    plant.frames = 40;
    Bench bench(plant, 9);
    std::vector<BenchObservation> poses;
    for (const auto &p : trackerPosePressures(BalloonParams{}, RobotGeometry{}, 20, 9.0, 60.0, 38.0))
        poses.push_back(bench.hold(p, int(poses.size())));
    ASSERT_EQ(poses.size(), 20u);
    poses[7].tipTrackerMm += Eigen::Vector3d(2.0, -2.0, 1.0);
    auto reg = registerTracker(BalloonParams{}, RobotGeometry{}, believedMounting(), poses);
    ASSERT_TRUE(reg.ok()) << reg.error();
    std::vector<double> others;
    for (int k = 0; k < 20; ++k)
        if (k != 7)
            others.push_back(reg.value().looTreMm[k]);
    std::sort(others.begin(), others.end());
    const double median = others[others.size() / 2];
    std::printf("LOO TRE: bad pose %.2f mm, others median %.2f mm max %.2f mm\n", reg.value().looTreMm[7], median,
                others.back());
    EXPECT_GT(reg.value().looTreMm[7], 2.0);
    EXPECT_GT(reg.value().looTreMm[7], 2.5 * others.back());
    // Excluding it restores the fit, and its LOO TRE is then NaN
    std::vector<bool> excluded(20, false);
    excluded[7] = true;
    auto without = registerTracker(BalloonParams{}, RobotGeometry{}, believedMounting(), poses, excluded);
    ASSERT_TRUE(without.ok()) << without.error();
    EXPECT_TRUE(std::isnan(without.value().looTreMm[7]));
    EXPECT_EQ(without.value().usedPoses, 19);
    EXPECT_GT(without.value().residualsMm[7], 2.0);
    // An excluded pose that the tracker lost (NaN, no frames) is no reason to refuse
    poses[7].tipTrackerMm = Eigen::Vector3d::Constant(std::nan(""));
    poses[7].frames = 0;
    auto lost = registerTracker(BalloonParams{}, RobotGeometry{}, believedMounting(), poses, excluded);
    ASSERT_TRUE(lost.ok()) << lost.error();
    EXPECT_TRUE(std::isnan(lost.value().residualsMm[7]));
    EXPECT_LT(poseDifference(lost.value().trackerToBase, without.value().trackerToBase, kWorkspaceMm).translationMm, 1e-6);
    const PoseDifference m = poseDifference(without.value().trackerToBase, plant.trackerToBase, kWorkspaceMm);
    EXPECT_LT(m.translationMm, 0.3);
    EXPECT_LT(m.rotationDeg, 0.3);
}

TEST(BenchFit, TrackerRegistrationRefusals)
{
    Bench bench(defaultPlant(), 10);
    const auto poses = bench.trackerPoses(20);
    const BalloonParams nominal;
    const RobotGeometry geometry;

    const std::vector<BenchObservation> five(poses.begin(), poses.begin() + 5);
    auto fewPoses = registerTracker(nominal, geometry, believedMounting(), five);
    ASSERT_FALSE(fewPoses.ok());
    EXPECT_NE(fewPoses.error().find("5 usable poses"), std::string::npos) << fewPoses.error();
    EXPECT_NE(fewPoses.error().find("at least 6"), std::string::npos) << fewPoses.error();

    std::vector<bool> excluded(20, true);
    for (int k = 0; k < 6; ++k)
        excluded[k] = k != 3;
    excluded.assign(20, true);
    for (int k = 0; k < 5; ++k)
        excluded[k] = false;
    auto fewUsed = registerTracker(nominal, geometry, believedMounting(), poses, excluded);
    ASSERT_FALSE(fewUsed.ok());
    EXPECT_NE(fewUsed.error().find("15 excluded"), std::string::npos) << fewUsed.error();

    auto dropped = poses;
    dropped[12].frames = 4;
    auto dropout = registerTracker(nominal, geometry, believedMounting(), dropped);
    ASSERT_FALSE(dropout.ok());
    EXPECT_NE(dropout.error().find("pose 13: 4 tracker frames"), std::string::npos) << dropout.error();

    auto nanPoses = poses;
    nanPoses[5].tipTrackerMm.z() = std::nan("");
    auto nan = registerTracker(nominal, geometry, believedMounting(), nanPoses);
    ASSERT_FALSE(nan.ok());
    EXPECT_NE(nan.error().find("pose 6"), std::string::npos) << nan.error();
    EXPECT_NE(nan.error().find("finite"), std::string::npos) << nan.error();

    // Coplanar: the model tips on a circle of 10 mm at z = 36 mm, reached by inverse kinematics
    const BalloonModel balloon = BalloonModel::create(nominal).value();
    const Kinematics kinematics = Kinematics::create(geometry).value();
    std::vector<BenchObservation> flat;
    for (int k = 0; k < 12; ++k) {
        const double a = 2.0 * std::numbers::pi * k / 12.0;
        const Eigen::Vector3d target(10.0 * std::cos(a), 10.0 * std::sin(a), 36.0);
        const IkSolution ik = solveToolTip(kinematics, balloon, target, Eigen::Vector3d::Constant(30.0));
        ASSERT_LT(ik.residualMm, 1e-6) << k;
        BenchObservation o;
        o.pressuresKPa = balloon.pressuresKPaClamped(ik.lengthsMm);
        o.tipTrackerMm = believedMounting().inverse() * target;
        o.frames = 20;
        flat.push_back(o);
    }
    auto coplanar = registerTracker(nominal, geometry, believedMounting(), flat);
    ASSERT_FALSE(coplanar.ok());
    EXPECT_NE(coplanar.error().find("nearly coplanar"), std::string::npos) << coplanar.error();
}
