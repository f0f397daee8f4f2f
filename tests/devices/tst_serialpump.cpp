// SPDX-License-Identifier: BSD-3-Clause
// The serial pump-controller driver against the firmware's emulator over a
// pseudo-terminal: the real QSerialPort, the real line protocol, real time.
#include "drivertest.h"
#include "emulators/pumpfirmware.h"

#include "devices/deviceregistry.h"
#include "devices/serial/pumpprotocol.h"
#include "devices/serial/serialpumpcontroller.h"

#include <QCoreApplication>
#include <QJsonDocument>
#include <QJsonObject>

#include <gtest/gtest.h>

#include <clocale>
#include <functional>
#include <thread>

using namespace coil;
using namespace coil::devices;
using namespace std::chrono_literals;

namespace {

using test::kStall;
using test::now;

/// The control loop in miniature: polls every millisecond and, when asked, feeds the
/// watchdog every 50 ms, until `done` or `limit`. Returns the longest poll.
struct Loop {
    SerialPumpController &pump;
    bool heartbeats = true;
    std::uint32_t sequence = 0;
    Timestamp longestPoll{};

    bool runUntil(const std::function<bool()> &done, std::chrono::milliseconds limit)
    {
        auto nextBeat = std::chrono::steady_clock::now();
        test::Poller poller{pump, [&] {
            if (heartbeats && std::chrono::steady_clock::now() >= nextBeat) {
                pump.sendHeartbeat(++sequence);
                nextBeat += 50ms;
            }
        }};
        const bool reached = poller.runUntil(done, limit);
        longestPoll = std::max(longestPoll, poller.longestPoll);
        return reached;
    }
    void run(std::chrono::milliseconds time) { runUntil({}, time); }
};

SerialPumpController::Settings settingsFor(const test::PumpFirmware &firmware)
{
    SerialPumpController::Settings s;
    s.port = QString::fromStdString(firmware.portName());
    return s;
}

} // namespace

TEST(PumpProtocol, TelemetryAndCommandsReadBackWhatWasWritten)
{
    pump::Telemetry t;
    t.controllerMs = 123456;
    t.chambers = {{{12.5, 13.0, 150.0}, {0.0, 0.0, 0.0}, {99.99, 100.0, 1199.9}}};
    t.state = PumpState::Run;
    const std::string line = pump::formatTelemetry(t);
    EXPECT_EQ(line, "TEL,123456,12.50,0.00,99.99,13.00,0.00,100.00,150.0,0.0,1199.9,RUN");
    auto back = pump::parseReport(line + "\r");
    ASSERT_TRUE(back) << back.error();
    EXPECT_EQ(back.value().telemetry.chambers[2].measuredKPa, 99.99);
    EXPECT_EQ(back.value().telemetry.state, PumpState::Run);

    pump::Command sp{pump::Command::Kind::Setpoint};
    sp.channel = 2;
    sp.value = 42.125;
    EXPECT_EQ(pump::formatCommand(sp), "SP 2 42.125");
    auto parsed = pump::parseCommand("SP 2 42.125");
    ASSERT_TRUE(parsed);
    EXPECT_EQ(parsed.value().value, 42.125);
}

TEST(PumpProtocol, TheWireIsTheSameWhateverTheLocale)
{
    // QCoreApplication sets the C locale from the environment; printf would then write
    // decimal commas. The codec must not.
    const char *german = std::setlocale(LC_ALL, "de_DE.UTF-8");
    if (!german)
        german = std::setlocale(LC_ALL, "C.UTF-8");
    pump::Command sp{pump::Command::Kind::Setpoint};
    sp.channel = 1;
    sp.value = 1.5;
    EXPECT_EQ(pump::formatCommand(sp), "SP 1 1.500");
    EXPECT_TRUE(pump::parseReport("TEL,1,1.50,0,0,0,0,0,0,0,0,IDLE"));
    std::setlocale(LC_ALL, "C");
}

TEST(PumpProtocol, ALargeNumberIsWrittenAsANumberNotNan)
{
    // Found by fuzz_pump: a gain of 8.9e82 needs 83 digits in fixed notation; the codec's
    // 64-byte buffer made to_chars fail and "nan" went on the wire.
    auto pid = pump::parseCommand("PID 1 250.0000 600.0000 0" + std::string(83, '8') + ".0000");
    ASSERT_TRUE(pid) << pid.error();
    const std::string written = pump::formatCommand(pid.value());
    EXPECT_EQ(written.find("nan"), std::string::npos) << written;
    auto again = pump::parseCommand(written);
    ASSERT_TRUE(again) << again.error();
    EXPECT_EQ(again.value().gains[2], pid.value().gains[2]);
}

TEST(PumpProtocol, BadLinesSayWhatIsWrong)
{
    const std::pair<const char *, const char *> cases[] = {
        {"TEL,1,2,3", "has 4 fields, not 12"},
        {"TEL,1,x,0,0,0,0,0,0,0,0,RUN", "p1 is 'x'"},
        {"TEL,1,0,0,nan,0,0,0,0,0,0,RUN", "p3 is 'nan'"},
        {"TEL,-5,0,0,0,0,0,0,0,0,0,RUN", "the time is '-5'"},
        // Issue 28: a pump reporting 1e308 kPa passed probe.
        {"TEL,1,1e308,0,0,0,0,0,0,0,0,RUN", "p1 is '1e308' kPa, beyond any reading (-110 to 1000 kPa)"},
        {"TEL,1,0,-200,0,0,0,0,0,0,0,RUN", "p2 is '-200' kPa"},
        {"TEL,1,0,0,0,0,0,5000,0,0,0,RUN", "sp3 is '5000' kPa"},
        {"TEL,1,0,0,0,0,0,0,0,0,1e9,RUN", "v3 is '1e9' µL"},
        {"TEL,1,0,0,0,0,0,0,0,0,0,BUSY", "'BUSY', not IDLE"},
        {"ID pump 1.0 3", "not a coilpump identity"},
        {"\x01\x02zz", "not a controller report"},
        {"", "an empty line"},
    };
    for (const auto &[line, why] : cases) {
        auto r = pump::parseReport(line);
        ASSERT_FALSE(r) << line;
        EXPECT_NE(r.error().find(why), std::string::npos) << line << " → " << r.error();
    }
    EXPECT_FALSE(pump::parseReport(std::string(200, 'A')));
    EXPECT_FALSE(pump::parseCommand("SP 4 10"));
    EXPECT_FALSE(pump::parseCommand("SP 1 ten"));
    EXPECT_FALSE(pump::parseCommand("HB"));
    EXPECT_FALSE(pump::parseCommand("FIRE 1"));
}

TEST(SerialPump, SettingsComeFromTheProfileAndErrorsNameTheField)
{
    EXPECT_NE(SerialPumpController::settingsFrom({}).error().find("devices.pressure.port"), std::string::npos);
    const auto json = [](const char *text) { return QJsonDocument::fromJson(QByteArray(text)).object(); };
    const QJsonObject bad = json(R"({"driver": "serial", "port": "/dev/ttyACM0", "baud": "fast"})");
    EXPECT_NE(SerialPumpController::settingsFrom(bad).error().find("devices.pressure.baud"), std::string::npos);
    const QJsonObject unknown = json(R"({"driver": "serial", "port": "/dev/ttyACM0", "speed": 9600})");
    EXPECT_NE(SerialPumpController::settingsFrom(unknown).error().find("devices.pressure.speed"), std::string::npos);
    const QJsonObject good = json(R"({"driver": "serial", "port": "/dev/ttyACM0", "telemetryRateHz": 200})");
    auto s = SerialPumpController::settingsFrom(good);
    ASSERT_TRUE(s) << s.error();
    EXPECT_EQ(s.value().telemetryRateHz, 200);
    EXPECT_TRUE(std::find(DeviceRegistry::instance().drivers("pressure").begin(),
                          DeviceRegistry::instance().drivers("pressure").end(),
                          "serial") != DeviceRegistry::instance().drivers("pressure").end());
}

TEST(SerialPump, HandshakeSetpointsAndTelemetry)
{
    test::PumpFirmware firmware;
    SerialPumpController pump(settingsFor(firmware));
    ASSERT_TRUE(pump.connect()) << firmware.portName();
    EXPECT_EQ(pump.stats().firmware, "1.4.0");
    pump.start();
    Loop loop{pump};
    loop.runUntil([&] {
        pump.setSetpoints({10.0, 20.0, 30.0});
        const auto t = pump.telemetry();
        return std::abs(t.chambers[2].measuredKPa - 30.0) < 0.5 && std::abs(t.chambers[0].measuredKPa - 10.0) < 0.5;
    }, 2000ms);
    const PressureTelemetry t = pump.telemetry();
    EXPECT_EQ(t.state, PumpState::Run);
    EXPECT_NEAR(t.chambers[0].measuredKPa, 10.0, 0.5);
    EXPECT_NEAR(t.chambers[1].measuredKPa, 20.0, 0.5);
    EXPECT_NEAR(t.chambers[2].setpointKPa, 30.0, 1e-9);
    EXPECT_GT(t.chambers[2].volumeUl, 300.0);
    EXPECT_GT(pump.stats().telemetryFrames, 5u);
    EXPECT_EQ(pump.stats().badLines, 0u);
    EXPECT_EQ(pump.state(), DeviceState::Streaming);
    EXPECT_LT(loop.longestPoll, kStall);
}

TEST(SerialPump, NoIdentityIsAnErrorNamingThePort)
{
    test::PumpFirmware firmware;
    firmware.setSilent(true);
    SerialPumpController pump(settingsFor(firmware));
    const auto started = std::chrono::steady_clock::now();
    const Status s = pump.connect();
    ASSERT_FALSE(s);
    EXPECT_NE(s.error().find(firmware.portName()), std::string::npos) << s.error();
    EXPECT_NE(s.error().find("no identity"), std::string::npos) << s.error();
    EXPECT_LT(std::chrono::steady_clock::now() - started, 1s); // bounded: the handshake time
    EXPECT_EQ(pump.state(), DeviceState::Disconnected);

    SerialPumpController nowhere({QStringLiteral("/dev/coilpilot-no-such-port")});
    const Status missing = nowhere.connect();
    ASSERT_FALSE(missing);
    EXPECT_NE(missing.error().find("cannot open /dev/coilpilot-no-such-port"), std::string::npos) << missing.error();
}

TEST(SerialPump, TheWatchdogLatchesFaultWhenTheHeartbeatStopsAndClearingMovesNothing)
{
    test::PumpFirmware firmware;
    SerialPumpController pump(settingsFor(firmware));
    ASSERT_TRUE(pump.connect());
    pump.start();
    Loop loop{pump};
    pump.setSetpoints({25.0, 25.0, 25.0});
    loop.run(300ms);
    ASSERT_EQ(firmware.state(), PumpState::Run);
    EXPECT_GT(firmware.heartbeats(), 3);

    // The PC stops talking (hung): after 500 ms the controller latches FAULT on its own.
    loop.heartbeats = false;
    loop.runUntil([&] { return pump.telemetry().state == PumpState::Fault; }, 1500ms);
    EXPECT_EQ(firmware.watchdogTrips(), 1);
    EXPECT_EQ(pump.telemetry().state, PumpState::Fault);

    // CLEAR: the set points become the pressures held, so nothing moves.
    loop.heartbeats = true;
    const auto held = firmware.pressuresKPa();
    pump.clearFault();
    loop.runUntil([&] { return pump.telemetry().state == PumpState::Run; }, 1000ms);
    EXPECT_EQ(pump.telemetry().state, PumpState::Run);
    for (int i = 0; i < 3; ++i)
        EXPECT_NEAR(firmware.setpointsKPa()[std::size_t(i)], held[std::size_t(i)], 0.5);
}

TEST(SerialPump, ASetpointAboveTheCeilingIsRefusedAndLatchesFault)
{
    test::PumpFirmware firmware;
    SerialPumpController pump(settingsFor(firmware));
    ASSERT_TRUE(pump.connect());
    pump.start();
    Loop loop{pump};
    pump.setSetpoints({120.0, 10.0, 10.0});
    loop.runUntil([&] { return pump.stats().refusals > 0; }, 1000ms);
    ASSERT_GE(pump.stats().refusals, 1u);
    EXPECT_NE(pump.stats().firstRefusal.find("ERR 3"), std::string::npos) << pump.stats().firstRefusal;
    loop.runUntil([&] { return pump.telemetry().state == PumpState::Fault; }, 1000ms);
    EXPECT_EQ(pump.telemetry().state, PumpState::Fault);
    EXPECT_LT(firmware.setpointsKPa()[0], 100.0); // refused, not clipped to the ceiling and run
}

TEST(SerialPump, EmergencyStopFromAnotherThreadReachesTheControllerWithoutThePoll)
{
    test::PumpFirmware firmware;
    SerialPumpController pump(settingsFor(firmware));
    ASSERT_TRUE(pump.connect());
    pump.start();
    Loop loop{pump};
    pump.setSetpoints({40.0, 40.0, 40.0});
    loop.run(200ms);
    ASSERT_EQ(firmware.state(), PumpState::Run);

    // The GUI thread presses E-STOP while the control thread is not polling at all.
    std::thread gui([&] { pump.emergencyStop(); });
    gui.join();
    const auto pressed = std::chrono::steady_clock::now();
    while (firmware.state() != PumpState::Fault && std::chrono::steady_clock::now() - pressed < 1s)
        std::this_thread::sleep_for(1ms);
    EXPECT_EQ(firmware.state(), PumpState::Fault);
    // Far inside the watchdog's 500 ms; the bound is loose for a shared machine, and no poll ran.
    EXPECT_LT(std::chrono::steady_clock::now() - pressed, 250ms);
    EXPECT_GE(firmware.estops(), 1);
    pump.emergencyStop(); // idempotent
    // Two direct lines, and the one sent in order by the next poll (the two requests made
    // before it are one): three ESTOPs reach the controller, each latching what is latched.
    loop.runUntil([&] { return pump.telemetry().state == PumpState::Fault && firmware.estops() >= 3; }, 1000ms);
    EXPECT_EQ(pump.telemetry().state, PumpState::Fault);
    EXPECT_EQ(firmware.estops(), 3);
}

TEST(SerialPump, BadWireDataIsCountedAndNeverStallsTheLoop)
{
    test::PumpFirmware firmware;
    SerialPumpController pump(settingsFor(firmware));
    ASSERT_TRUE(pump.connect());
    pump.start();
    Loop loop{pump};
    pump.setSetpoints({5.0, 5.0, 5.0});
    loop.run(100ms);
    const auto framesBefore = pump.stats().telemetryFrames;
    firmware.inject("\x01\x02\xffzz\n");                         // garbage
    firmware.inject("TEL,5,1.0,2.0\n");                          // truncated
    firmware.inject("TEL,5,1.0,x,0,0,0,0,0,0,0,RUN\n");          // not a number
    firmware.inject("TEL,5,1,1,1,1,1,1,1,1,1,BUSY\n");           // not a state
    firmware.inject(std::string(100000, 'A') + "\n");            // a line that never ends
    loop.run(300ms);
    EXPECT_EQ(pump.stats().badLines, 5u) << pump.stats().lastProblem;
    EXPECT_GT(pump.stats().telemetryFrames, framesBefore + 10); // the good lines still come
    EXPECT_EQ(pump.state(), DeviceState::Streaming);
    EXPECT_LT(loop.longestPoll, kStall) << "a poll took " << loop.longestPoll.count() / 1000 << " µs";
    EXPECT_EQ(pump.telemetry().state, PumpState::Run); // the bad frames changed nothing
}

TEST(SerialPump, ASilentControllerIsAFaultAndTheResetFindsItAgain)
{
    test::PumpFirmware firmware;
    SerialPumpController pump(settingsFor(firmware));
    ASSERT_TRUE(pump.connect());
    pump.start();
    Loop loop{pump};
    loop.run(100ms);
    firmware.setSilent(true);
    loop.runUntil([&] { return pump.state() == DeviceState::Fault; }, 1000ms);
    ASSERT_EQ(pump.state(), DeviceState::Fault);
    EXPECT_NE(pump.faultReason().find("said nothing for 250 ms"), std::string::npos) << pump.faultReason();

    // As the engine's reset does: disconnect, connect again, start.
    firmware.setSilent(false);
    pump.disconnect();
    ASSERT_TRUE(pump.connect());
    pump.start();
    loop.run(100ms);
    EXPECT_EQ(pump.state(), DeviceState::Streaming);
}

TEST(SerialPump, AnUnpluggedControllerIsAFaultNamingTheLink)
{
    test::PumpFirmware firmware;
    SerialPumpController pump(settingsFor(firmware));
    ASSERT_TRUE(pump.connect());
    pump.start();
    Loop loop{pump};
    loop.run(100ms);
    firmware.unplug();
    loop.runUntil([&] { return pump.state() == DeviceState::Fault; }, 1000ms);
    ASSERT_EQ(pump.state(), DeviceState::Fault);
    EXPECT_LT(loop.longestPoll, kStall);
    pump.emergencyStop(); // on a dead link: no crash, no wait
    EXPECT_FALSE(pump.connect()); // the port is gone: the reset says so and stays put
}

int main(int argc, char **argv)
{
    QCoreApplication app(argc, argv);
    ::testing::InitGoogleTest(&argc, argv);
    return RUN_ALL_TESTS();
}
