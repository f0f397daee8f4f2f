// SPDX-License-Identifier: BSD-3-Clause
#include "core/model/balloon.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace coil;

namespace {

BalloonModel defaultModel()
{
    auto model = BalloonModel::create(BalloonParams{});
    EXPECT_TRUE(model.ok());
    return model.value();
}

} // namespace

TEST(Balloon, MatchesThePaperFormulaWrittenOut)
{
    const BalloonModel model = defaultModel();
    for (double pKPa : {0.5, 5.0, 37.0, 100.0}) {
        // d(p) = 1.324 c cbrt(p a^4 / (E h)), p in N/mm^2; l = n d + l0.
        const double p = pKPa / 1000.0;
        const double d = 1.324 * 0.41 * std::cbrt(p * 256.0 / (13.4 * 0.038));
        EXPECT_NEAR(model.lengthMm(0, pKPa).value(), 20.0 * d + 10.0, 1e-12) << pKPa;
    }
}

TEST(Balloon, DefaultStrokeIsAboutFortyMillimetresAtTheCeiling)
{
    const BalloonModel model = defaultModel();
    EXPECT_DOUBLE_EQ(model.lengthMm(0, 0.0).value(), 10.0);
    EXPECT_NEAR(model.strokeMm(0), 40.0, 0.2); // c = 0.41 gives 97.7 c = 40.08 mm
    EXPECT_DOUBLE_EQ(model.maxLengthMm(0), model.lengthMm(0, 100.0).value());
}

TEST(Balloon, InverseIsExactOverTheWholeRange)
{
    const BalloonModel model = defaultModel();
    for (int i = 0; i <= 1000; ++i) {
        const double p = 100.0 * i / 1000.0;
        const double length = model.lengthMm(0, p).value();
        EXPECT_NEAR(model.pressureKPa(0, length).value(), p, 1e-9 * (1.0 + p));
    }
}

TEST(Balloon, ConfigurableConstantsChangeTheCurve)
{
    BalloonParams params;
    params.openEndCorrection.fill(0.3);
    params.balloonsPerStack = 10;
    params.deflatedLengthMm.fill(12.0);
    const auto model = BalloonModel::create(params);
    ASSERT_TRUE(model.ok());
    const double expected = 12.0 + 10 * 1.324 * 0.3 * std::cbrt(0.1 * 256.0 / (13.4 * 0.038));
    EXPECT_NEAR(model.value().maxLengthMm(0), expected, 1e-12);
}

TEST(Balloon, RejectsOutOfRangeAndNonFiniteInput)
{
    const BalloonModel model = defaultModel();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (double p : {-0.1, 100.5, nan, std::numeric_limits<double>::infinity()}) {
        const auto length = model.lengthMm(0, p);
        ASSERT_FALSE(length.ok()) << p;
        EXPECT_NE(length.error().find("kPa"), std::string::npos);
    }
    for (double l : {9.99, 50.2, nan}) {
        const auto pressure = model.pressureKPa(0, l);
        ASSERT_FALSE(pressure.ok()) << l;
        EXPECT_NE(pressure.error().find("mm"), std::string::npos);
    }
}

TEST(Balloon, BadParametersNameTheField)
{
    BalloonParams params;
    params.filmThicknessMm = 0.0;
    auto model = BalloonModel::create(params);
    ASSERT_FALSE(model.ok());
    EXPECT_NE(model.error().find("filmThicknessMm"), std::string::npos);

    params = {};
    params.balloonsPerStack = 0;
    model = BalloonModel::create(params);
    ASSERT_FALSE(model.ok());
    EXPECT_NE(model.error().find("balloonsPerStack"), std::string::npos);
}

TEST(Balloon, ClampedVariantsStayInRange)
{
    const BalloonModel model = defaultModel();
    EXPECT_DOUBLE_EQ(model.lengthMmClamped(0, -5.0), model.minLengthMm(0));
    EXPECT_DOUBLE_EQ(model.lengthMmClamped(0, 500.0), model.maxLengthMm(0));
    EXPECT_DOUBLE_EQ(model.pressureKPaClamped(0, 0.0), 0.0);
    EXPECT_DOUBLE_EQ(model.pressureKPaClamped(0, 99.0), 100.0);
}

TEST(Balloon, EachChamberHasItsOwnCorrectionAndDeflatedLength)
{
    BalloonParams params;
    params.openEndCorrection = {0.40, 0.41, 0.43};
    params.deflatedLengthMm = {9.5, 10.0, 10.4};
    const auto model = BalloonModel::create(params);
    ASSERT_TRUE(model.ok());
    for (int i = 0; i < 3; ++i) {
        BalloonParams one;
        one.openEndCorrection.fill(params.openEndCorrection[i]);
        one.deflatedLengthMm.fill(params.deflatedLengthMm[i]);
        const BalloonModel single = BalloonModel::create(one).value();
        for (double p : {0.0, 3.0, 27.0, 100.0}) {
            EXPECT_DOUBLE_EQ(model.value().lengthMm(i, p).value(), single.lengthMm(0, p).value()) << i << " " << p;
            const double l = single.lengthMm(0, p).value();
            EXPECT_DOUBLE_EQ(model.value().pressureKPa(i, l).value(), single.pressureKPa(0, l).value());
        }
        EXPECT_DOUBLE_EQ(model.value().minLengthsMm()(i), params.deflatedLengthMm[i]);
        EXPECT_DOUBLE_EQ(model.value().maxLengthsMm()(i), single.maxLengthMm(0));
    }
    const Eigen::Vector3d p(4.0, 20.0, 60.0);
    const Eigen::Vector3d l = model.value().lengthsMmClamped(p);
    EXPECT_LT((model.value().pressuresKPaClamped(l) - p).norm(), 1e-9);
    EXPECT_DOUBLE_EQ(model.value().maxStrokeMm(), model.value().strokeMm(2));
}

TEST(Balloon, ABadChamberValueNamesTheChamber)
{
    BalloonParams params;
    params.deflatedLengthMm[1] = -1.0;
    const auto model = BalloonModel::create(params);
    ASSERT_FALSE(model.ok());
    EXPECT_NE(model.error().find("deflatedLengthMm of chamber 2"), std::string::npos) << model.error();
}

TEST(Balloon, AStictionBandFlattensTheCurveBelowItsPressureAndInvertsExactly)
{
    // GIVEN each chamber's own band (issue 35: a calibration measures them per chamber)
    BalloonParams params;
    params.stictionBelowKPa = {4.0, 7.0, 10.0};
    params.stictionExponent = {2.0, 2.5, 3.5};
    const BalloonModel band = BalloonModel::create(params).value();
    const BalloonModel plain = defaultModel();
    for (int i = 0; i < 3; ++i) {
        const double ps = params.stictionBelowKPa[std::size_t(i)];
        // THEN above the band it is the films' law, at its edge it is continuous, below it
        // the stack is shorter (it sticks), deflated it is ℓ0
        EXPECT_DOUBLE_EQ(band.lengthMmClamped(i, ps + 5.0), plain.lengthMmClamped(i, ps + 5.0));
        EXPECT_NEAR(band.lengthMmClamped(i, ps * (1.0 - 1e-9)), plain.lengthMmClamped(i, ps), 1e-6);
        EXPECT_LT(band.lengthMmClamped(i, 0.5 * ps), plain.lengthMmClamped(i, 0.5 * ps) - 0.5);
        EXPECT_DOUBLE_EQ(band.lengthMmClamped(i, 0.0), params.deflatedLengthMm[std::size_t(i)]);
        // and the inverse gives back the pressure, in the band and above it
        for (double p : {0.05, 0.3 * ps, 0.99 * ps, ps, 1.5 * ps, 60.0, 100.0})
            EXPECT_NEAR(band.pressureKPaClamped(i, band.lengthMmClamped(i, p)), p, 1e-9 * std::max(1.0, p))
                << "chamber " << i + 1 << " at " << p << " kPa";
    }
}

TEST(Balloon, RefusesABandPastTheCeilingOrAnExponentBelowOne)
{
    BalloonParams params;
    params.stictionBelowKPa = {5.0, 5.0, 150.0};
    auto model = BalloonModel::create(params);
    ASSERT_FALSE(model.ok());
    EXPECT_NE(model.error().find("stictionBelowKPa of chamber 3"), std::string::npos) << model.error();
    params.stictionBelowKPa = {5.0, 5.0, 5.0};
    params.stictionExponent = {1.0, 0.5, 1.0};
    model = BalloonModel::create(params);
    ASSERT_FALSE(model.ok());
    EXPECT_NE(model.error().find("stictionExponent of chamber 2"), std::string::npos) << model.error();
}

TEST(Balloon, PlayIsItsOwnAboveTheBandAndGrowsToTheBandsAtZero)
{
    BalloonParams params;
    params.stictionBelowKPa = {8.0, 8.0, 0.0};
    params.playMm = {0.1, 0.2, 0.3};
    params.stictionPlayMm = {2.0, 1.0, 5.0};
    const BalloonModel model = BalloonModel::create(params).value();
    EXPECT_DOUBLE_EQ(model.playMm(0, 30.0), 0.1);
    EXPECT_DOUBLE_EQ(model.playMm(0, 8.0), 0.1);
    EXPECT_DOUBLE_EQ(model.playMm(0, 4.0), 0.1 + 0.5 * (2.0 - 0.1));
    EXPECT_DOUBLE_EQ(model.playMm(0, 0.0), 2.0);
    EXPECT_DOUBLE_EQ(model.playMm(1, 0.0), 1.0);
    EXPECT_DOUBLE_EQ(model.playMm(2, 0.0), 0.3); // no band: the play above it everywhere
    params.playMm = {0.1, -0.1, 0.1};
    const auto bad = BalloonModel::create(params);
    ASSERT_FALSE(bad.ok());
    EXPECT_NE(bad.error().find("playMm and stictionPlayMm of chamber 2"), std::string::npos) << bad.error();
}

#include "core/model/workspace.h"

TEST(StictionBandStretches, NameTheGoalsThatNeedAChamberInItsBand)
{
    // GIVEN a path along which chamber 2 goes from 20 kPa down to 1 kPa and back
    const BalloonModel plain = defaultModel();
    const Kinematics kinematics = Kinematics::create(RobotGeometry{}).value();
    std::vector<Eigen::Vector3d> path;
    std::vector<double> chamber2;
    for (int k = 0; k <= 80; ++k) {
        const double p = 1.0 + 19.0 * std::abs(k - 40) / 40.0;
        chamber2.push_back(p);
        path.push_back(kinematics.toolTip(plain.lengthsMmClamped(Eigen::Vector3d(30.0, p, 25.0))).positionMm);
    }
    auto expected = [&](double band) {
        std::size_t first = path.size(), last = 0;
        for (std::size_t k = 0; k < path.size(); ++k)
            if (chamber2[k] < band) {
                first = std::min(first, k);
                last = k;
            }
        return std::pair{first, last};
    };
    // WHEN the model has no band: THEN the 5 kPa of DESIGN.md is the band
    auto stretches = stictionBandStretches(kinematics, plain, path);
    ASSERT_EQ(stretches.size(), 1u);
    EXPECT_EQ(stretches[0].chamber, 1);
    EXPECT_EQ(std::pair(stretches[0].first, stretches[0].last), expected(kDefaultStictionBelowKPa));
    EXPECT_NEAR(stretches[0].lowestKPa, 1.0, 0.05);
    // WHEN the model has its own band at 9 kPa: THEN that is the band
    BalloonParams params;
    params.stictionBelowKPa = {9.0, 9.0, 9.0};
    params.stictionExponent = {2.5, 2.5, 2.5};
    const BalloonModel band = BalloonModel::create(params).value();
    std::vector<Eigen::Vector3d> bandPath;
    for (double p : chamber2)
        bandPath.push_back(kinematics.toolTip(band.lengthsMmClamped(Eigen::Vector3d(30.0, p, 25.0))).positionMm);
    stretches = stictionBandStretches(kinematics, band, bandPath);
    ASSERT_EQ(stretches.size(), 1u);
    EXPECT_EQ(std::pair(stretches[0].first, stretches[0].last), expected(9.0));
    EXPECT_EQ(stretches[0].bandKPa, 9.0);
    // WHEN the model's band is narrower than the band the controller assumes (3 kPa against
    // 5): THEN the wider is the band, as the adaptation judges it (one rule,
    // BalloonModel::stictionBandKPa)
    params.stictionBelowKPa = {3.0, 3.0, 3.0};
    const BalloonModel narrow = BalloonModel::create(params).value();
    EXPECT_EQ(narrow.stictionBandKPa(1), kDefaultStictionBelowKPa);
    EXPECT_EQ(narrow.stictionBandKPa(1, 2.0), 3.0);
    EXPECT_EQ(band.stictionBandKPa(0, 5.0), 9.0);
    EXPECT_EQ(plain.stictionBandKPa(2, 0.0), 0.0); // no band anywhere
    std::vector<Eigen::Vector3d> narrowPath;
    for (double p : chamber2)
        narrowPath.push_back(kinematics.toolTip(narrow.lengthsMmClamped(Eigen::Vector3d(30.0, p, 25.0))).positionMm);
    stretches = stictionBandStretches(kinematics, narrow, narrowPath);
    ASSERT_EQ(stretches.size(), 1u);
    EXPECT_EQ(std::pair(stretches[0].first, stretches[0].last), expected(kDefaultStictionBelowKPa));
    EXPECT_EQ(stretches[0].bandKPa, kDefaultStictionBelowKPa);
    stretches = stictionBandStretches(kinematics, narrow, narrowPath, 2.0); // a profile assuming less
    ASSERT_EQ(stretches.size(), 1u);
    EXPECT_EQ(std::pair(stretches[0].first, stretches[0].last), expected(3.0));
    // AND a path clear of the band has no stretch
    EXPECT_TRUE(stictionBandStretches(kinematics, plain, std::vector<Eigen::Vector3d>(path.begin(), path.begin() + 5)).empty());
}
