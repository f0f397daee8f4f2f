// SPDX-License-Identifier: BSD-3-Clause
#include "devices/benchprofile.h"
#include "devices/deviceregistry.h"

#include <gtest/gtest.h>

#include <QFile>

using namespace coil::devices;

namespace {

QByteArray defaultProfileJson()
{
    QFile file(QStringLiteral(COILPILOT_SOURCE_DIR "/resources/profiles/sim.json"));
    EXPECT_TRUE(file.open(QIODevice::ReadOnly));
    return file.readAll();
}

/// The default profile with one field replaced: "limits.maxPressureKPa" → value.
QByteArray withField(const char *section, const char *key, const char *value)
{
    QByteArray json = defaultProfileJson();
    const QByteArray pattern = QByteArray(QByteArray("\"") + key + "\":");
    const qsizetype sectionAt = json.indexOf(QByteArray(QByteArray("\"") + section + "\""));
    const qsizetype at = json.indexOf(pattern, sectionAt);
    EXPECT_GE(at, 0) << key;
    qsizetype end = at + pattern.size();
    while (json[end] == ' ')
        ++end;
    if (json[end] == '[')
        end = json.indexOf(']', end) + 1;
    else
        while (end < json.size() && json[end] != ',' && json[end] != '}' && json[end] != '\n')
            ++end;
    json.replace(at, end - at, QByteArray(pattern + " " + value));
    return json;
}

} // namespace

TEST(BenchProfile, DefaultProfileParses)
{
    const auto profile = parseBenchProfile(defaultProfileJson(), "sim.json");
    ASSERT_TRUE(profile.ok()) << profile.error();
    const BenchProfile &p = profile.value();
    EXPECT_EQ(p.name, "Simulated bench");
    EXPECT_EQ(p.devices.at("pressure").driver, "sim");
    EXPECT_DOUBLE_EQ(p.limits.maxPressureKPa, 100.0);
    EXPECT_DOUBLE_EQ(p.limits.trackerTimeoutMs, 100.0);
    EXPECT_DOUBLE_EQ(p.geometry.chamberOffsetMm, 6.0);
    EXPECT_DOUBLE_EQ(p.sim.tracker.noiseMm, 0.3);
    EXPECT_EQ(p.planner.firstGoalSettleSteps, 30);
    // The field generator 200 mm above the base, looking down.
    EXPECT_LT((p.trackerToBase * Eigen::Vector3d(0, 0, 150) - Eigen::Vector3d(0, 0, 50)).norm(), 1e-9);
}

TEST(BenchProfile, ErrorsNameTheField)
{
    struct Bad {
        QByteArray json;
        const char *message;
    };
    const Bad cases[] = {
        {withField("limits", "maxPressureKPa", "250"),
         "bench.json: limits.maxPressureKPa must be a number from 1 to 100, got 250"},
        {withField("limits", "trackerTimeoutMs", "\"fast\""),
         "limits.trackerTimeoutMs must be a number from 10 to 100, got \"fast\""},
        {withField("planner", "gain", "1.5"), "planner.gain must be a number from 0.01 to 0.99"},
        {withField("balloon", "balloonsPerStack", "20.5"), "balloon.balloonsPerStack must be a whole number"},
        {withField("trackerToBase", "translationMm", "[0, 0]"),
         "trackerToBase.translationMm must be an array of 3 numbers"},
        {withField("trackerToBase", "rotationQuaternionWxyz", "[1, 1, 0, 0]"),
         "trackerToBase.rotationQuaternionWxyz must be a unit quaternion"},
        {withField("tracker", "noiseMm", "-1"), "sim.tracker.noiseMm must be a number from 0 to 10"},
        {withField("plate", "normal", "[0, 0, 0]"), "sim.plate.normal must not be the zero vector"},
        {withField("pressure", "driver", "\"\""), "devices.pressure.driver must name a driver"},
        {QByteArray("{\"schema\": 1, \"limts\": {}}"), "limts is not a known field"},
        {QByteArray("{\"schema\": 1, \"devices\": {\"tracker\": {\"driver\": \"sim\"}}}"),
         "devices.pressure is missing"},
        {QByteArray("{\"schema\": 2}"), "schema must be a number from 1 to 1"},
        {QByteArray("{\"schema\": 1, "), "bench.json: not valid JSON at byte"},
        {QByteArray("[1, 2]"), "a bench profile is a JSON object"},
    };
    for (const Bad &bad : cases) {
        const auto profile = parseBenchProfile(bad.json, "bench.json");
        ASSERT_FALSE(profile.ok()) << bad.message;
        EXPECT_NE(profile.error().find(bad.message), std::string::npos) << profile.error();
    }
    QByteArray misspelt = defaultProfileJson();
    misspelt.replace("\"trackerTimeoutMs\"", "\"trackerTimoutMs\"");
    const auto profile = parseBenchProfile(misspelt, "bench.json");
    ASSERT_FALSE(profile.ok());
    EXPECT_NE(profile.error().find("limits.trackerTimoutMs is not a known field"), std::string::npos)
        << profile.error();
}

TEST(BenchProfile, MissingFileAndUnknownDriver)
{
    const auto missing = loadBenchProfile(QStringLiteral("/nonexistent/bench.json"));
    ASSERT_FALSE(missing.ok());
    EXPECT_NE(missing.error().find("/nonexistent/bench.json: no such file"), std::string::npos);

    const auto profile = parseBenchProfile(withField("pressure", "driver", "\"teensy\""), "bench.json");
    ASSERT_TRUE(profile.ok()) << profile.error();
    const auto bench = DeviceRegistry::instance().create(profile.value(), 1);
    ASSERT_FALSE(bench.ok());
    EXPECT_NE(bench.error().find("devices.pressure.driver \"teensy\" is not available (this build has: replay, serial, sim)"),
              std::string::npos)
        << bench.error();
}

TEST(BenchProfile, RegistryBuildsTheSimulatedBench)
{
    const auto profile = parseBenchProfile(defaultProfileJson(), "sim.json");
    ASSERT_TRUE(profile.ok());
    auto bench = DeviceRegistry::instance().create(profile.value(), 7);
    ASSERT_TRUE(bench.ok()) << bench.error();
    EXPECT_TRUE(bench.value().pressure && bench.value().tracker && bench.value().torque && bench.value().stage);
    EXPECT_TRUE(bench.value().sim);
    EXPECT_EQ(bench.value().all().size(), 4u);
    for (Device *d : bench.value().all()) {
        EXPECT_TRUE(d->connect().ok());
        d->start();
        EXPECT_EQ(d->state(), DeviceState::Streaming);
        d->stop();
        EXPECT_EQ(d->state(), DeviceState::Connected);
        d->disconnect();
        EXPECT_EQ(d->state(), DeviceState::Disconnected);
    }
}

TEST(BenchProfile, CtToBaseIsIdentityUnlessTheProfileSaysAndRoundTrips)
{
    auto plain = parseBenchProfile(defaultProfileJson(), "sim.json");
    ASSERT_TRUE(plain.ok()) << plain.error();
    EXPECT_TRUE(plain.value().ctToBase.matrix().isIdentity(0.0));

    // GIVEN a similarity (30° about z, a translation, 2 % of scale)
    Eigen::Affine3d t = Eigen::Affine3d::Identity();
    t.linear() = 1.02 * Eigen::AngleAxisd(M_PI / 6, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    t.translation() = Eigen::Vector3d(40, -25, -60);
    // WHEN it is written into the profile and the profile is read back
    auto written = withCtToBase(defaultProfileJson(), t, "sim.json");
    ASSERT_TRUE(written.ok()) << written.error();
    auto back = parseBenchProfile(written.value(), "registered.json");
    ASSERT_TRUE(back.ok()) << back.error();
    // THEN the same transform comes back and nothing else changed
    EXPECT_LT((back.value().ctToBase.matrix() - t.matrix()).norm(), 1e-9);
    EXPECT_EQ(back.value().name, plain.value().name);
    EXPECT_EQ(back.value().plate.targetsMm.size(), plain.value().plate.targetsMm.size());
    EXPECT_LT((back.value().trackerToBase.matrix() - plain.value().trackerToBase.matrix()).norm(), 1e-12);

    Eigen::Affine3d huge = Eigen::Affine3d::Identity();
    huge.linear() *= 3.0;
    auto refused = withCtToBase(defaultProfileJson(), huge, "sim.json");
    ASSERT_FALSE(refused.ok());
    EXPECT_NE(refused.error().find("scale"), std::string::npos) << refused.error();
    auto broken = withCtToBase(QByteArray("{\"schema\": 1, \"colour\": 3}"), t, "odd.json");
    ASSERT_FALSE(broken.ok());
    EXPECT_NE(broken.error().find("odd.json"), std::string::npos) << broken.error();
}

TEST(BenchProfile, CtToBaseNeedsAUnitQuaternionAndASaneScale)
{
    QByteArray json = defaultProfileJson();
    json.replace("\"tools\":", "\"ctToBase\": {\"translationMm\": [1, 2, 3], \"rotationQuaternionWxyz\": [2, 0, 0, 0]},\n  \"tools\":");
    auto bad = parseBenchProfile(json, "bench.json");
    ASSERT_FALSE(bad.ok());
    EXPECT_NE(bad.error().find("ctToBase.rotationQuaternionWxyz must be a unit quaternion"), std::string::npos)
        << bad.error();
    json = defaultProfileJson();
    json.replace("\"tools\":", "\"ctToBase\": {\"scale\": 7},\n  \"tools\":");
    auto scaled = parseBenchProfile(json, "bench.json");
    ASSERT_FALSE(scaled.ok());
    EXPECT_NE(scaled.error().find("ctToBase.scale"), std::string::npos) << scaled.error();
}

TEST(BenchProfile, TorqueCalibrationPairsMustFitAMonotonicCurve)
{
    auto plain = parseBenchProfile(defaultProfileJson(), "sim.json");
    ASSERT_TRUE(plain.ok()) << plain.error();
    EXPECT_EQ(plain.value().torqueCalibration.pairs.size(), 13u);
    QByteArray json = defaultProfileJson();
    const qsizetype at = json.indexOf("\"torqueCalibration\"");
    const qsizetype end = json.indexOf('}', at) + 1;
    json.replace(at, end - at,
                 "\"torqueCalibration\": {\"degree\": 2, \"pairsCountsNmm\": [[512, 0], [540, 2], [530, 4], [512, 6]]}");
    auto bad = parseBenchProfile(json, "bench.json");
    ASSERT_FALSE(bad.ok());
    EXPECT_NE(bad.error().find("bench.json: torqueCalibration: "), std::string::npos) << bad.error();
    json.replace("[[512, 0], [540, 2], [530, 4], [512, 6]]", "[[512, 0], [\"x\", 2]]");
    auto text = parseBenchProfile(json, "bench.json");
    ASSERT_FALSE(text.ok());
    EXPECT_NE(text.error().find("torqueCalibration.pairsCountsNmm[1] must be [counts, N·mm]"), std::string::npos)
        << text.error();
}
