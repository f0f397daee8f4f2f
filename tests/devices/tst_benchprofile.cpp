// SPDX-License-Identifier: BSD-3-Clause
#include "devices/benchprofile.h"
#include "devices/deviceregistry.h"

#include <QTemporaryDir>

#include <gtest/gtest.h>

#include <cstring>

#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>

using namespace coil::devices;

namespace {

QByteArray defaultProfileJson()
{
    QFile file(QStringLiteral(COILPILOT_SOURCE_DIR "/resources/profiles/sim.json"));
    EXPECT_TRUE(file.open(QIODevice::ReadOnly));
    return file.readAll();
}

/// The default profile with one field replaced: "limits.maxPressureKPa" → value.
/// The default profile with one more field in one of its sections.
QByteArray withNewField(const char *section, const QByteArray &field)
{
    QByteArray json = defaultProfileJson();
    const QByteArray opening = QByteArray("\"") + section + "\": {";
    const qsizetype at = json.indexOf(opening);
    EXPECT_GE(at, 0) << section;
    json.insert(at + opening.size(), " " + field + ",");
    return json;
}

/// sim.json's balloon with one more field, from sim.json without its stiction band and play
/// (the fields a calibration writes), so that those can be given anew.
QByteArray withBalloonField(const QByteArray &field)
{
    QByteArray json = defaultProfileJson();
    const QByteArray band = R"(, "stictionBelowKPa": 4.9, "stictionExponent": [2.55, 2.5, 2.5], "playMm": 0.09, "stictionPlayMm": [2.82, 2.81, 2.85])";
    EXPECT_GE(json.indexOf(band), 0) << "sim.json's band";
    json.replace(band, "");
    const QByteArray opening = "\"balloon\": {";
    json.insert(json.indexOf(opening) + opening.size(), " " + field + ",");
    return json;
}

QByteArray withField(const char *section, const char *key, const QByteArray &value)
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
    EXPECT_EQ(p.geometry.chamberOffsetMm, (std::array<double, 3>{6.0, 6.0, 6.0}));
    EXPECT_DOUBLE_EQ(p.sim.tracker.noiseMm, 0.3);
    EXPECT_DOUBLE_EQ(p.planner.firstGoalSettleS, 0.725);
    EXPECT_DOUBLE_EQ(p.planner.tipFilterTimeConstantS, 0.404);
    EXPECT_DOUBLE_EQ(p.sim.tracker.latencyMs, 25.0);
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
         "limits.trackerTimeoutMs must be a number from 10 to 250, got \"fast\""},
        {withField("planner", "gainTimeConstantS", "0"), "planner.gainTimeConstantS must be a number from 0.001 to 10, got 0"},
        {withField("planner", "gainTimeConstantS", "-0.5"), "planner.gainTimeConstantS must be a number from 0.001"},
        {withField("planner", "tipFilterTimeConstantS", "-1"), "planner.tipFilterTimeConstantS must be a number from 0 to 60, got -1"},
        {withField("planner", "firstGoalSettleS", "\"NaN\""), "planner.firstGoalSettleS must be a number from 0 to 60, got \"NaN\""},
        {withField("planner", "maxChamberSpeedMmPerS", "0"), "planner.maxChamberSpeedMmPerS must be a number from 0.1 to 1000, got 0"},
        {withField("tracker", "latencyMs", "-25"), "sim.tracker.latencyMs must be a number from 0 to 1000, got -25"},
        {withField("balloon", "balloonsPerStack", "20.5"), "balloon.balloonsPerStack must be a whole number"},
        {withField("trackerToBase", "translationMm", "[0, 0]"),
         "trackerToBase.translationMm must be an array of 3 numbers"},
        {withField("trackerToBase", "rotationQuaternionWxyz", "[1, 1, 0, 0]"),
         "trackerToBase.rotationQuaternionWxyz must be a unit quaternion"},
        {withField("tracker", "noiseMm", "-1"), "sim.tracker.noiseMm must be a number from 0 to 10"},
        {withField("plate", "normal", "[0, 0, 0]"), "sim.plate.normal must not be the zero vector"},
        {withField("pressure", "driver", "\"\""), "devices.pressure.driver must name a driver"},
        {QByteArray("{\"schema\": 1, \"limts\": {}}"), "limts is not a known field"},
        // Issue 28: a Cyrillic look-alike key printed the same as the real one.
        {QByteArray("{\"schema\": 1, \"lim\xd1\x96ts\": {}}"), "\"lim\xd1\x96ts\" (with U+0456, not ASCII) is not a known field"},
        {QByteArray("{\"schema\": 1, \"devices\": {\"tracker\": {\"driver\": \"sim\"}}}"),
         "devices.pressure is missing"},
        {QByteArray("{\"schema\": 3}"), "schema must be a number from 1 to 2"},
        {QByteArray("{\"schema\": 1, "), "bench.json: line 1, column 15: the document ends inside an object"},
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

TEST(BenchProfile, ARepeatedFieldIsRefusedWhereItIsNotTheLastOneRead)
{
    // "maxPressureKPa": 1, "maxPressureKPa": 100 used to run at 100 kPa: the last one won.
    QByteArray ceiling = defaultProfileJson();
    ceiling.replace("\"maxPressureKPa\": 100,", "\"maxPressureKPa\": 1, \"maxPressureKPa\": 100,");
    auto twice = parseBenchProfile(ceiling, "bench.json");
    ASSERT_FALSE(twice.ok());
    EXPECT_EQ(twice.error(), "bench.json: line 12, column 26: limits: the member \"maxPressureKPa\" appears twice");

    QByteArray limits = defaultProfileJson();
    limits.replace("\"tools\":", "\"limits\": {\"maxPressureKPa\": 100},\n  \"tools\":");
    auto block = parseBenchProfile(limits, "bench.json");
    ASSERT_FALSE(block.ok());
    EXPECT_EQ(block.error(), "bench.json: line 19, column 3: the member \"limits\" appears twice");

    QByteArray pressure = defaultProfileJson();
    pressure.replace("\"tracker\": { \"driver\": \"sim\" },",
                     "\"tracker\": { \"driver\": \"sim\" },\n    \"pressure\": { \"driver\": \"serial\", \"port\": \"/dev/ttyACM0\" },");
    auto role = parseBenchProfile(pressure, "bench.json");
    ASSERT_FALSE(role.ok());
    EXPECT_EQ(role.error(), "bench.json: line 24, column 5: devices: the member \"pressure\" appears twice");
}

TEST(BenchProfile, WhatQtWouldReadTheStrictReaderRefusesToo)
{
    QByteArray comma = defaultProfileJson();
    comma.replace("\"standOffMm\": 8 }", "\"standOffMm\": 8, }");
    auto trailing = parseBenchProfile(comma, "bench.json");
    ASSERT_FALSE(trailing.ok());
    EXPECT_EQ(trailing.error().rfind("bench.json: line 20, column ", 0), 0u) << trailing.error();
    EXPECT_NE(trailing.error().find("plate: expected a quoted member name"), std::string::npos) << trailing.error();

    auto nan = parseBenchProfile(withField("limits", "maxPressureKPa", "NaN"), "bench.json");
    ASSERT_FALSE(nan.ok());
    EXPECT_NE(nan.error().find("bench.json: line 12, column 23: limits.maxPressureKPa: expected a value, found 'NaN'"),
              std::string::npos)
        << nan.error();
}

TEST(BenchProfile, TheTipAndTheReferenceAreTwoSensors)
{
    // The trace would follow the plate and report each goal reached.
    auto same = parseBenchProfile(withField("tools", "tip", "\"Plate\""), "bench.json");
    ASSERT_FALSE(same.ok());
    EXPECT_EQ(same.error(),
              "bench.json: tools.tip and tools.reference are both \"Plate\": the tip and the plate need two sensors");
}

TEST(BenchProfile, TwoDevicesOnOneSerialPortAreRefused)
{
    QByteArray json = defaultProfileJson();
    json.replace("\"pressure\": { \"driver\": \"sim\" }", "\"pressure\": { \"driver\": \"serial\", \"port\": \"/dev/ttyACM0\" }");
    json.replace("\"torque\": { \"driver\": \"sim\" }", "\"torque\": { \"driver\": \"serial\", \"port\": \"/dev/ttyACM0\" }");
    auto shared = parseBenchProfile(json, "bench.json");
    ASSERT_FALSE(shared.ok());
    EXPECT_EQ(shared.error(), "bench.json: devices.pressure.port and devices.torque.port are both \"/dev/ttyACM0\": "
                              "one serial port cannot serve two devices");
    json.replace("\"torque\": { \"driver\": \"serial\", \"port\": \"/dev/ttyACM0\" }",
                 "\"torque\": { \"driver\": \"serial\", \"port\": \"/dev/ttyACM1\" }");
    EXPECT_TRUE(parseBenchProfile(json, "bench.json").ok());
}

TEST(BenchProfile, ValuesInTheirRangesThatMakeNoSenseTogetherAreRefused)
{
    // Issue 28: a normal of 1e300, a tracker kilometres away, torque pairs of 1e300 and a
    // schema-1 latency converted to 10 s were all taken.
    struct Case {
        QByteArray json;
        std::string says;
    };
    // A schema-1 profile (its latency in frames) at 1 Hz: 10 frames are 10 s.
    QFile old(QStringLiteral(COILPILOT_SOURCE_DIR "/tests/data/profiles/registered.json"));
    ASSERT_TRUE(old.open(QIODevice::ReadOnly));
    QByteArray schema1 = old.readAll();
    ASSERT_TRUE(schema1.contains("\"latencyFrames\": 1,"));
    schema1.replace("\"latencyFrames\": 1,", "\"latencyFrames\": 10,");
    schema1.replace("\"rateHz\": 40,", "\"rateHz\": 1,");
    QJsonObject profile = QJsonDocument::fromJson(defaultProfileJson()).object();
    QJsonObject torque = profile.value(QStringLiteral("torqueCalibration")).toObject();
    torque[QStringLiteral("pairsCountsNmm")] = QJsonArray{QJsonArray{512.0, 0.0}, QJsonArray{1e300, 1e300},
                                                          QJsonArray{530.0, 1.0}};
    profile[QStringLiteral("torqueCalibration")] = torque;
    const QByteArray hugeTorquePair = QJsonDocument(profile).toJson();
    const Case cases[] = {
        {withField("plate", "normal", "[1e300, 0, 1e300]"), "sim.plate.normal is no direction"},
        {withField("trackerToBase", "translationMm", "[3000000, 0, 0]"), "trackerToBase.translationMm is 3e+06 mm from the base"},
        {hugeTorquePair, "torqueCalibration.pairsCountsNmm[1] is [1e+300, 1e+300]"},
        {withField("tracker", "latencyMs", "80"), "sim.tracker.latencyMs 80 ms and its frame period 25 ms (40 Hz) reach "
                                                  "limits.trackerTimeoutMs 100 ms"},
    };
    for (const Case &c : cases) {
        SCOPED_TRACE(c.says);
        auto parsed = parseBenchProfile(c.json, "bench.json");
        ASSERT_FALSE(parsed.ok());
        EXPECT_NE(parsed.error().find(c.says), std::string::npos) << parsed.error();
    }
    auto parsed = parseBenchProfile(schema1, "bench.json");
    ASSERT_FALSE(parsed.ok());
    EXPECT_NE(parsed.error().find("sim.tracker.latencyFrames 10 at 1 Hz is 10000 ms: more than 1000 ms"), std::string::npos)
        << parsed.error();
    // The default bench is well inside every one of these.
    EXPECT_TRUE(parseBenchProfile(defaultProfileJson(), "bench.json").ok());
}

TEST(BenchProfile, AValueOutOfRangeIsQuotedToItsLastDigit)
{
    // Issue 28: 100.00000000001 was quoted as "got 100".
    auto parsed = parseBenchProfile(withField("limits", "maxPressureKPa", "100.00000000001"), "bench.json");
    ASSERT_FALSE(parsed.ok());
    EXPECT_NE(parsed.error().find("100.00000000001"), std::string::npos) << parsed.error();
}

TEST(BenchProfile, OnePortWrittenTwoWaysIsStillOnePort)
{
    // Issue 28: "/dev//ttyACM0" (or a by-id link) beside "/dev/ttyACM0" was taken as two ports.
    QTemporaryDir dir;
    const QString link = dir.filePath(QStringLiteral("usb-Teensy-if00"));
    ASSERT_TRUE(QFile::link(QStringLiteral("/dev/null"), link));
    const std::pair<QString, QString> cases[] = {{QStringLiteral("/dev/ttyACM0"), QStringLiteral("/dev//ttyACM0")},
                                                 {QStringLiteral("/dev/ttyACM0"), QStringLiteral("/dev/./ttyACM0")},
                                                 {QStringLiteral("/dev/null"), link}};
    for (const auto &[a, b] : cases) {
        SCOPED_TRACE(b.toStdString());
        const QByteArray pressure = QByteArray("\"pressure\": { \"driver\": \"serial\", \"port\": \"") + a.toUtf8() + "\" }";
        const QByteArray torque = QByteArray("\"torque\": { \"driver\": \"serial\", \"port\": \"") + b.toUtf8() + "\" }";
        QByteArray json = defaultProfileJson();
        json.replace("\"pressure\": { \"driver\": \"sim\" }", pressure);
        json.replace("\"torque\": { \"driver\": \"sim\" }", torque);
        auto shared = parseBenchProfile(json, "bench.json");
        ASSERT_FALSE(shared.ok());
        EXPECT_NE(shared.error().find("the same device: one serial port cannot serve two devices"), std::string::npos)
            << shared.error();
    }
}

TEST(BenchProfile, ADeviceSettingErrorNamesTheFileAndTheFieldOnce)
{
    struct Bad {
        const char *role;
        const char *device;
        const char *message;
    };
    const Bad cases[] = {
        {"torque", R"({ "driver": "ble", "address": "xyz" })",
         "bench.json: devices.torque.address: must be the handle's Bluetooth address, for example "
         "\"C4:4F:33:12:34:56\", got \"xyz\""},
        {"torque", R"({ "driver": "serial", "port": "/dev/rfcomm0", "baud": 7 })",
         "bench.json: devices.torque.baud: must be a whole number from 1200 to 4000000, got 7"},
        {"pressure", R"({ "driver": "serial" })",
         "bench.json: devices.pressure.port: missing; it names the serial port, for example \"/dev/ttyACM0\""},
        {"pressure", R"({ "driver": "serial", "port": "/dev/ttyACM0", "speed": 3 })",
         "bench.json: devices.pressure.speed: not a setting of the serial pump controller (port, baud, "
         "telemetryRateHz, handshakeMs, silenceMs)"},
        {"tracker", R"({ "driver": "aurora", "port": "/dev/ttyUSB0", "mode": "fast" })",
         "bench.json: devices.tracker.mode: must be \"bx\" (binary) or \"tx\" (text), got \"fast\""},
        {"tracker", R"({ "driver": "aurora", "port": "/dev/ttyUSB0", "tools": ["Tip", "Plate", "Tip"] })",
         "bench.json: devices.tracker.tools: \"Tip\" is listed twice"},
        {"tracker", R"({ "driver": "openigtlink", "port": 0 })",
         "bench.json: devices.tracker.port: must be a TCP port, 1 to 65535 (18944 is OpenIGTLink's), got 0"},
        {"tracker", R"({ "driver": "openigtlink", "tools": {"TipToTracker": "Tip", "PlateToTracker": "Tip"} })",
         "bench.json: devices.tracker.tools.TipToTracker: \"Tip\" is already the tool of \"PlateToTracker\""},
        {"tracker", R"({ "driver": "replay" })",
         "bench.json: devices.tracker.session: the replay driver needs the session file to play"},
    };
    for (const Bad &bad : cases) {
        QByteArray json = defaultProfileJson();
        const QByteArray simRole = QByteArray("\"") + bad.role + "\": { \"driver\": \"sim\" }";
        ASSERT_TRUE(json.contains(simRole)) << bad.role;
        json.replace(simRole, QByteArray(QByteArray("\"") + bad.role + "\": " + bad.device));
        const auto profile = parseBenchProfile(json, "bench.json");
        ASSERT_TRUE(profile.ok()) << profile.error();
        const auto bench = DeviceRegistry::instance().create(profile.value(), 1);
        ASSERT_FALSE(bench.ok()) << bad.device;
        EXPECT_EQ(bench.error(), bad.message);
    }
}

TEST(BenchProfile, AHugeValueMakesAShortMessageThatStillNamesTheField)
{
    const std::string big(10 * 1024 * 1024, 'a');
    struct Case {
        QByteArray json;
        const char *field;
    };
    const Case cases[] = {
        {withField("limits", "maxPressureKPa", ("\"" + big + "\"").c_str()), "limits.maxPressureKPa"},
        {withField("limits", "maxPressureKPa", ("1" + std::string(309, '0')).c_str()), "limits.maxPressureKPa"},
        {withField("limits", "maxPressureKPa", ("1" + std::string(308, '0')).c_str()), "limits.maxPressureKPa"},
        {withField("geometry", "chamberOffsetMm", ("\"" + big + "\"").c_str()), "geometry.chamberOffsetMm"},
        {withField("plate", "standOffMm", "1, \"" + QByteArray::fromStdString(big) + "\": 2"), "plate"},
    };
    for (const Case &c : cases) {
        const auto profile = parseBenchProfile(c.json, "bench.json");
        ASSERT_FALSE(profile.ok()) << c.field;
        EXPECT_LT(profile.error().size(), 300u) << profile.error().substr(0, 400);
        EXPECT_EQ(profile.error().rfind("bench.json: ", 0), 0u) << profile.error().substr(0, 400);
        EXPECT_NE(profile.error().find(c.field), std::string::npos) << profile.error().substr(0, 400);
    }
    // A device setting: the registry's message is as short.
    QByteArray json = defaultProfileJson();
    json.replace("\"torque\": { \"driver\": \"sim\" }",
                 QByteArray::fromStdString("\"torque\": { \"driver\": \"ble\", \"address\": \"" + big + "\" }"));
    const auto profile = parseBenchProfile(json, "bench.json");
    ASSERT_TRUE(profile.ok()) << profile.error().substr(0, 400);
    const auto bench = DeviceRegistry::instance().create(profile.value(), 1);
    ASSERT_FALSE(bench.ok());
    EXPECT_LT(bench.error().size(), 300u) << bench.error().substr(0, 400);
    EXPECT_NE(bench.error().find("bench.json: devices.torque.address: "), std::string::npos);
    EXPECT_NE(bench.error().find("(10485760 characters)"), std::string::npos);
}

namespace {

QByteArray registeredJson()
{
    QFile file(QStringLiteral(COILPILOT_SOURCE_DIR "/tests/data/profiles/registered.json"));
    EXPECT_TRUE(file.open(QIODevice::ReadOnly));
    return file.readAll();
}

} // namespace

TEST(BenchProfile, Schema1CountsOfFramesAreConvertedToTimesAt40Hz)
{
    // GIVEN a schema-1 profile: gain 0.5, weight 0.06, 0.5 mm a step, 30 steps, 1 frame
    const QByteArray json = registeredJson();
    ASSERT_TRUE(json.contains("\"schema\": 1")) << "the fixture must stay a schema-1 profile";
    ASSERT_TRUE(json.contains("\"firstGoalSettleSteps\": 30"));
    const auto profile = parseBenchProfile(json, "registered.json");
    ASSERT_TRUE(profile.ok()) << profile.error();
    const coil::PlannerConfig &p = profile.value().planner;
    // THEN τ = −1/(f·ln(1 − w)) at f = 40 Hz, so that one 40 Hz frame weighs as before
    EXPECT_NEAR(p.gainTimeConstantS, -1.0 / (40.0 * std::log(0.5)), 1e-15);
    EXPECT_NEAR(coil::stepFraction(p.gainTimeConstantS, 0.025), 0.5, 1e-15);
    EXPECT_NEAR(p.tipFilterTimeConstantS, -1.0 / (40.0 * std::log(0.94)), 1e-15);
    EXPECT_NEAR(coil::stepFraction(p.tipFilterTimeConstantS, 0.025), 0.06, 1e-15);
    EXPECT_DOUBLE_EQ(p.maxChamberSpeedMmPerS, 20.0);
    EXPECT_DOUBLE_EQ(p.firstGoalSettleS, 29.0 / 40.0); // 30 steps in a row span 29 intervals
    // AND the simulated tracker's latency of 1 frame is one frame at its own rate
    EXPECT_DOUBLE_EQ(profile.value().sim.tracker.latencyMs, 1000.0 / profile.value().sim.tracker.rateHz);
    // AND weight 1 is no filter, 1 step no settling
    QByteArray unfiltered = json;
    unfiltered.replace("\"tipFilterWeight\": 0.06", "\"tipFilterWeight\": 1");
    unfiltered.replace("\"firstGoalSettleSteps\": 30", "\"firstGoalSettleSteps\": 1");
    const auto bare = parseBenchProfile(unfiltered, "registered.json");
    ASSERT_TRUE(bare.ok()) << bare.error();
    EXPECT_EQ(bare.value().planner.tipFilterTimeConstantS, 0.0);
    EXPECT_EQ(bare.value().planner.firstGoalSettleS, 0.0);
}

TEST(BenchProfile, OldAndNewFieldsForTheSameSettingAreRefusedNamingBoth)
{
    struct Bad {
        QByteArray json;
        const char *message;
    };
    QByteArray both1 = registeredJson();
    both1.replace("\"tipFilterWeight\": 0.06", "\"tipFilterWeight\": 0.06, \"tipFilterTimeConstantS\": 0.4");
    QByteArray both2 = defaultProfileJson();
    both2.replace("\"gainTimeConstantS\": 0.036", "\"gainTimeConstantS\": 0.036, \"gain\": 0.5");
    QByteArray old2 = defaultProfileJson();
    old2.replace("\"firstGoalSettleS\": 0.725", "\"firstGoalSettleSteps\": 30");
    QByteArray oldLatency2 = defaultProfileJson();
    oldLatency2.replace("\"latencyMs\": 25", "\"latencyFrames\": 1");
    QByteArray new1 = registeredJson();
    new1.replace("\"maxStepMm\": 0.5", "\"maxChamberSpeedMmPerS\": 20");
    QByteArray schema3 = defaultProfileJson();
    schema3.replace("\"schema\": 2", "\"schema\": 3");
    const Bad cases[] = {
        {both1, "registered.json: planner.tipFilterWeight and planner.tipFilterTimeConstantS both set the same thing"},
        {both2, "planner.gain and planner.gainTimeConstantS both set the same thing: give only planner.gainTimeConstantS"},
        {old2, "planner.firstGoalSettleSteps is a schema-1 field: a schema-2 profile gives planner.firstGoalSettleS"},
        {oldLatency2, "sim.tracker.latencyFrames is a schema-1 field: a schema-2 profile gives sim.tracker.latencyMs"},
        {new1, "planner.maxChamberSpeedMmPerS needs \"schema\": 2"},
        {schema3, "schema must be a number from 1 to 2, got 3"},
    };
    for (const Bad &c : cases) {
        const auto profile = parseBenchProfile(c.json, "registered.json");
        ASSERT_FALSE(profile.ok()) << c.message;
        EXPECT_NE(profile.error().find(c.message), std::string::npos) << profile.error();
    }
}

TEST(BenchProfile, ChamberConstantsAreANumberOrAnArrayOfThree)
{
    auto profile = parseBenchProfile(withField("balloon", "openEndCorrection", "[0.40, 0.41, 0.43]"), "bench.json");
    ASSERT_TRUE(profile.ok()) << profile.error();
    EXPECT_EQ(profile.value().balloon.openEndCorrection, (std::array<double, 3>{0.40, 0.41, 0.43}));
    profile = parseBenchProfile(withField("balloon", "deflatedLengthMm", "9.5"), "bench.json");
    ASSERT_TRUE(profile.ok()) << profile.error();
    EXPECT_EQ(profile.value().balloon.deflatedLengthMm, (std::array<double, 3>{9.5, 9.5, 9.5}));
    profile = parseBenchProfile(withField("geometry", "chamberOffsetMm", "[5.9, 6.0, 6.1]"), "bench.json");
    ASSERT_TRUE(profile.ok()) << profile.error();
    EXPECT_EQ(profile.value().geometry.chamberOffsetMm, (std::array<double, 3>{5.9, 6.0, 6.1}));
    profile = parseBenchProfile(withField("plant", "deflatedLengthScale", "[0.97, 1.0, 1.02]"), "bench.json");
    ASSERT_TRUE(profile.ok()) << profile.error();
    EXPECT_EQ(profile.value().sim.plant.deflatedLengthScale, (std::array<double, 3>{0.97, 1.0, 1.02}));
    // The stiction band of the controller's model (issue 35): none unless given.
    profile = parseBenchProfile(withBalloonField("\"playMm\": 0"), "bench.json");
    ASSERT_TRUE(profile.ok()) << profile.error();
    EXPECT_EQ(profile.value().balloon.stictionBelowKPa, (std::array<double, 3>{0.0, 0.0, 0.0}));
    EXPECT_EQ(profile.value().balloon.stictionPlayMm, (std::array<double, 3>{0.0, 0.0, 0.0}));
    profile = parseBenchProfile(withBalloonField("\"stictionBelowKPa\": [4.5, 6, 9.5]"), "bench.json");
    ASSERT_TRUE(profile.ok()) << profile.error();
    EXPECT_EQ(profile.value().balloon.stictionBelowKPa, (std::array<double, 3>{4.5, 6.0, 9.5}));

    profile = parseBenchProfile(withBalloonField("\"playMm\": [0.1, 0.2, 0.15], \"stictionPlayMm\": 2"), "bench.json");
    ASSERT_TRUE(profile.ok()) << profile.error();
    EXPECT_EQ(profile.value().balloon.playMm, (std::array<double, 3>{0.1, 0.2, 0.15}));
    EXPECT_EQ(profile.value().balloon.stictionPlayMm, (std::array<double, 3>{2.0, 2.0, 2.0}));
    // The model's adaptation: on unless a profile turns it off.
    EXPECT_TRUE(profile.value().planner.adaptation.enabled);
    profile = parseBenchProfile(withNewField("planner", "\"adaptation\": {\"enabled\": false, \"modelNoiseMm\": 1.5}"),
                                "bench.json");
    ASSERT_TRUE(profile.ok()) << profile.error();
    EXPECT_FALSE(profile.value().planner.adaptation.enabled);
    EXPECT_EQ(profile.value().planner.adaptation.modelNoiseMm, 1.5);

    const std::pair<QByteArray, std::string> bad[] = {
        {withNewField("planner", "\"adaptation\": {\"enabled\": 1}"), "planner.adaptation.enabled must be true or false, got 1"},
        {withNewField("planner", "\"adaptation\": {\"enable\": true}"), "planner.adaptation.enable"},
        {withBalloonField("\"stictionPlayMm\": 12"), "balloon.stictionPlayMm must be a number from 0 to 10, got 12"},
        {withBalloonField("\"stictionBelowKPa\": [5, 5, -1]"),
         "balloon.stictionBelowKPa[2] (chamber 3) must be a number from 0 to 50, got -1"},
        {withBalloonField("\"stictionExponent\": 0.5"), "balloon.stictionExponent must be a number from 1 to 6, got 0.5"},
        {withField("balloon", "openEndCorrection", "[0.40, 0.41]"),
         "balloon.openEndCorrection must be an array of 3 numbers, got an array of 2"},
        {withField("balloon", "openEndCorrection", "[0.40, 0.41, 0.42, 0.43]"), "balloon.openEndCorrection must be an array of 3"},
        {withField("balloon", "deflatedLengthMm", "[10, \"x\", 10]"), "balloon.deflatedLengthMm[1] must be a number, got \"x\""},
        {withField("balloon", "deflatedLengthMm", "[10, 10, 1e308]"),
         "balloon.deflatedLengthMm[2] (chamber 3) must be a number from 0.5 to 200, got 1e+308"},
        {withField("geometry", "chamberOffsetMm", "[6, 0, 6]"), "geometry.chamberOffsetMm[1] (chamber 2) must be a number from 1 to 30, got 0"},
        {withField("plant", "openEndCorrectionScale", "[1, 1]"), "sim.plant.openEndCorrectionScale must be an array of 3"},
        {withField("balloon", "openEndCorrection", "[]"), "balloon.openEndCorrection must be an array of 3"},
    };
    for (const auto &[json, message] : bad) {
        const auto p = parseBenchProfile(json, "bench.json");
        ASSERT_FALSE(p.ok()) << message;
        EXPECT_NE(p.error().find(message), std::string::npos) << p.error();
        EXPECT_EQ(p.error().rfind("bench.json: ", 0), 0u) << p.error();
    }
}

TEST(BenchProfile, TheSimulatorHasItsOwnTrueTrackerMounting)
{
    QByteArray json = defaultProfileJson();
    auto base = parseBenchProfile(json, "sim.json");
    ASSERT_TRUE(base.ok()) << base.error();
    EXPECT_FALSE(base.value().sim.trackerToBase.has_value());
    QJsonObject root = QJsonDocument::fromJson(json).object();
    QJsonObject sim = root.value(QStringLiteral("sim")).toObject();
    sim.insert(QStringLiteral("trackerToBase"), QJsonObject{{QStringLiteral("translationMm"), QJsonArray{3.0, 0.0, 0.0}},
                                            {QStringLiteral("rotationQuaternionWxyz"), QJsonArray{1.0, 0.0, 0.0, 0.0}}});
    root.insert(QStringLiteral("sim"), sim);
    auto withTruth = parseBenchProfile(QJsonDocument(root).toJson(), "sim.json");
    ASSERT_TRUE(withTruth.ok()) << withTruth.error();
    ASSERT_TRUE(withTruth.value().sim.trackerToBase.has_value());
    EXPECT_EQ(withTruth.value().sim.trackerToBase->translation(), Eigen::Vector3d(3.0, 0.0, 0.0));
    EXPECT_EQ(withTruth.value().trackerToBase.translation(), base.value().trackerToBase.translation());
}

TEST(BenchProfile, WithSectionsReplacesSectionsAndNeverWritesAProfileThatWouldNotLoad)
{
    const QByteArray json = defaultProfileJson();
    QJsonObject balloon = QJsonDocument::fromJson(json).object().value(QStringLiteral("balloon")).toObject();
    balloon.insert(QStringLiteral("openEndCorrection"), QJsonArray{0.42, 0.43, 0.44});
    const auto out = withSections(json, QJsonObject{{QStringLiteral("balloon"), balloon}}, "new.json");
    ASSERT_TRUE(out.ok()) << out.error();
    const auto parsed = parseBenchProfile(out.value(), "new.json");
    ASSERT_TRUE(parsed.ok()) << parsed.error();
    EXPECT_EQ(parsed.value().balloon.openEndCorrection, (std::array<double, 3>{0.42, 0.43, 0.44}));
    EXPECT_EQ(parsed.value().name, parseBenchProfile(json, "sim.json").value().name);

    balloon.insert(QStringLiteral("openEndCorrection"), QJsonArray{0.42, 0.43});
    const auto bad = withSections(json, QJsonObject{{QStringLiteral("balloon"), balloon}}, "new.json");
    ASSERT_FALSE(bad.ok());
    EXPECT_NE(bad.error().find("balloon.openEndCorrection"), std::string::npos) << bad.error();
}
