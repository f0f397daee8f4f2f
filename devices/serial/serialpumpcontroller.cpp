// SPDX-License-Identifier: BSD-3-Clause
#include "serialpumpcontroller.h"

#include "serialport.h"

#include "devices/settingtext.h"

#include "core/format.h"

#include <QElapsedTimer>
#include <QSerialPort>

#include <unistd.h>

#include <cmath>

namespace coil::devices {

namespace {

constexpr auto kSetpointRefresh = std::chrono::milliseconds(100);
constexpr double kSetpointResolutionKPa = 0.01;

} // namespace

Result<SerialPumpController::Settings> SerialPumpController::settingsFrom(const QJsonObject &json)
{
    Settings s;
    for (auto it = json.begin(); it != json.end(); ++it) {
        const QString key = it.key();
        if (key == QLatin1String("driver"))
            continue;
        const auto integer = [&](int lo, int hi) -> Result<int> {
            const double v = it.value().toDouble(std::nan(""));
            if (!it.value().isDouble() || v != std::floor(v) || v < lo || v > hi)
                return Error{format("{}: must be a whole number from {} to {}, got {}", fieldName("devices.pressure", key), lo,
                                    hi, shownValue(it.value()))};
            return int(v);
        };
        if (key == QLatin1String("port")) {
            if (!it.value().isString() || it.value().toString().isEmpty())
                return Error{"devices.pressure.port: must name the serial port, for example \"/dev/ttyACM0\", got "
                             + shownValue(it.value())};
            s.port = it.value().toString();
        } else if (key == QLatin1String("baud")) {
            auto v = integer(1200, 4000000);
            if (!v)
                return Error{v.error()};
            s.baud = v.value();
        } else if (key == QLatin1String("telemetryRateHz")) {
            auto v = integer(10, 1000);
            if (!v)
                return Error{v.error()};
            s.telemetryRateHz = v.value();
        } else if (key == QLatin1String("handshakeMs")) {
            auto v = integer(50, 5000);
            if (!v)
                return Error{v.error()};
            s.handshakeMs = v.value();
        } else if (key == QLatin1String("silenceMs")) {
            auto v = integer(20, 250); // the loop holds at 250 ms of silence whatever this says
            if (!v)
                return Error{v.error()};
            s.silenceMs = v.value();
        } else {
            return Error{format("{}: not a setting of the serial pump controller (port, baud, "
                                "telemetryRateHz, handshakeMs, silenceMs)",
                                fieldName("devices.pressure", key))};
        }
    }
    if (s.port.isEmpty())
        return Error{"devices.pressure.port: missing; it names the serial port, for example \"/dev/ttyACM0\""};
    return s;
}

SerialPumpController::SerialPumpController(Settings settings)
    : PressureController("pump controller " + settings.port.toStdString()), m_settings(std::move(settings))
{
}

SerialPumpController::~SerialPumpController()
{
    onDisconnect();
}

Status SerialPumpController::onConnect()
{
    onDisconnect();
    auto port = openSerialPort(m_settings.port, m_settings.baud);
    if (!port)
        return Error{port.error()};
    m_port = std::move(port).value();
    m_partial.clear();
    m_overlong = false;

    // HELLO, repeated with back-off (a controller that has just enumerated may still be
    // booting) until its identity comes or the handshake time is over.
    QElapsedTimer clock;
    clock.start();
    std::optional<pump::Report> identity;
    int wait = 20;
    while (!identity && clock.elapsed() < m_settings.handshakeMs) {
        send({pump::Command::Kind::Hello});
        const qint64 until = std::min<qint64>(clock.elapsed() + wait, m_settings.handshakeMs);
        while (!identity && clock.elapsed() < until) {
            m_port->waitForReadyRead(int(std::max<qint64>(1, until - clock.elapsed())));
            if (!readLines([&](std::string_view line) {
                    auto r = pump::parseReport(line);
                    if (r && r.value().kind == pump::Report::Kind::Identity)
                        identity = r.value();
                }))
                break;
        }
        wait *= 2;
    }
    if (!identity) {
        onDisconnect();
        return Error{format("no identity from {} within {} ms (is it the pump controller, and powered?)",
                            m_settings.port.toStdString(), m_settings.handshakeMs)};
    }
    if (identity->detail != "3") {
        onDisconnect();
        return Error{format("{} has {} channels, not 3", m_settings.port.toStdString(), identity->detail)};
    }
    m_stats.firmware = identity->word;
    m_stats.firstRefusal.clear();
    pump::Command rate{pump::Command::Kind::Rate};
    rate.value = m_settings.telemetryRateHz;
    send(rate);
    for (int ch = 1; ch <= 3; ++ch) {
        pump::Command enable{pump::Command::Kind::Enable};
        enable.channel = ch;
        enable.value = 1;
        send(enable);
    }
    {
        const std::lock_guard lock(m_fdMutex);
        m_fd = int(m_port->handle());
    }
    m_lastSent = Eigen::Vector3d::Constant(-1.0);
    m_heardAnything = false;
    return {};
}

void SerialPumpController::onDisconnect()
{
    {
        const std::lock_guard lock(m_fdMutex);
        m_fd = -1;
    }
    if (m_port) {
        m_port->close();
        m_port.reset();
    }
}

void SerialPumpController::send(const pump::Command &command)
{
    if (!m_port)
        return;
    const std::string line = pump::formatCommand(command) + "\n";
    m_port->write(line.data(), qint64(line.size()));
    m_port->flush(); // as much as the port takes now; the rest goes on the next flush
}

bool SerialPumpController::readLines(const std::function<void(std::string_view)> &line)
{
    if (!m_port)
        return false;
    m_port->waitForReadyRead(0); // reads what the driver holds; never waits
    const QByteArray bytes = m_port->readAll();
    if (m_port->error() == QSerialPort::ResourceError || !m_port->isOpen())
        return false;
    for (const char c : bytes) {
        if (c == '\n') {
            if (m_overlong) {
                ++m_stats.lines;
                ++m_stats.badLines;
                m_stats.lastProblem = format("a line over {} bytes, dropped", pump::kMaxLineBytes);
            } else {
                ++m_stats.lines;
                line(m_partial);
            }
            m_partial.clear();
            m_overlong = false;
            continue;
        }
        if (m_overlong)
            continue;
        if (m_partial.size() >= pump::kMaxLineBytes) {
            m_overlong = true; // garbage without an end: drop it as it comes, never buffer it
            m_partial.clear();
            continue;
        }
        m_partial.push_back(c);
    }
    return true;
}

void SerialPumpController::handle(std::string_view line, Timestamp now)
{
    m_lastLineAt = now;
    m_heardAnything = true;
    auto report = pump::parseReport(line);
    if (!report) {
        ++m_stats.badLines;
        m_stats.lastProblem = report.error();
        return;
    }
    const pump::Report &r = report.value();
    switch (r.kind) {
    case pump::Report::Kind::Telemetry:
        ++m_stats.telemetryFrames;
        m_telemetry.time = now;
        for (std::size_t i = 0; i < 3; ++i)
            m_telemetry.chambers[i] = r.telemetry.chambers[i];
        m_telemetry.state = r.telemetry.state;
        ++m_telemetry.sequence;
        break;
    case pump::Report::Kind::Error:
        ++m_stats.refusals;
        m_stats.lastProblem = "the controller refused: ERR " + r.word + " " + r.detail;
        if (m_stats.firstRefusal.empty())
            m_stats.firstRefusal = m_stats.lastProblem;
        break;
    case pump::Report::Kind::Event: ++m_stats.events; break;
    case pump::Report::Kind::Identity:
    case pump::Report::Kind::Ack: break;
    }
}

void SerialPumpController::onPoll(Timestamp now)
{
    m_now = now;
    if (m_estopRequested.exchange(false))
        send({pump::Command::Kind::EStop}); // once more, in order, after the direct write
    const bool linkUp = readLines([&](std::string_view line) { handle(line, now); });
    if (!linkUp) {
        const std::string why = m_port ? m_port->errorString().toStdString() : std::string("closed");
        onDisconnect();
        reportFault("the USB link to the pump controller is gone (" + why + ")");
        return;
    }
    if (!m_heardAnything) {
        m_lastLineAt = now; // the clock of silence starts with the first poll
        m_heardAnything = true;
    } else if (now - m_lastLineAt > std::chrono::milliseconds(m_settings.silenceMs)) {
        reportFault(format("the pump controller has said nothing for {} ms", m_settings.silenceMs));
        return;
    }
    m_port->flush();
}

void SerialPumpController::setSetpoints(const Eigen::Vector3d &pressuresKPa)
{
    // Sent when they change, and again every 100 ms; the firmware refuses what is above
    // its ceiling (ERR, FAULT) — the engine clamps before it sends.
    const bool changed = (pressuresKPa - m_lastSent).cwiseAbs().maxCoeff() >= kSetpointResolutionKPa;
    if (!changed && m_now - m_lastSentAt < kSetpointRefresh)
        return;
    for (int ch = 0; ch < 3; ++ch) {
        pump::Command sp{pump::Command::Kind::Setpoint};
        sp.channel = ch + 1;
        sp.value = pressuresKPa(ch);
        send(sp);
    }
    m_lastSent = pressuresKPa;
    m_lastSentAt = m_now;
}

void SerialPumpController::sendHeartbeat(std::uint32_t sequence)
{
    pump::Command hb{pump::Command::Kind::Heartbeat};
    hb.sequence = sequence;
    send(hb);
}

void SerialPumpController::vent()
{
    send({pump::Command::Kind::Vent});
}

void SerialPumpController::clearFault()
{
    send({pump::Command::Kind::Clear});
    m_lastSent = Eigen::Vector3d::Constant(-1.0);
}

void SerialPumpController::emergencyStop()
{
    // Straight to the port from whichever thread: a leading newline ends any line the
    // control thread had half written (the firmware answers that one with ERR).
    static constexpr char kLine[] = "\nESTOP\n";
    {
        const std::lock_guard lock(m_fdMutex);
        if (m_fd >= 0) {
            const ssize_t written = ::write(m_fd, kLine, sizeof kLine - 1);
            (void)written; // a lost link is found by the next poll; the flag below repeats it
        }
    }
    m_estopRequested = true;
}

} // namespace coil::devices
