// SPDX-License-Identifier: BSD-3-Clause
#include "serialtorquehandle.h"

#include "devices/serial/serialport.h"
#include "devices/settingtext.h"

#include "core/format.h"

#include <QSerialPort>

#include <cmath>

namespace coil::devices {

Result<SerialTorqueHandle::Settings> SerialTorqueHandle::settingsFrom(const QJsonObject &json)
{
    Settings s;
    for (auto it = json.begin(); it != json.end(); ++it) {
        const std::string key = it.key().toStdString();
        const QJsonValue v = it.value();
        const auto whole = [&](double lo, double hi) {
            return v.isDouble() && v.toDouble() == std::floor(v.toDouble()) && v.toDouble() >= lo && v.toDouble() <= hi;
        };
        if (key == "driver")
            continue;
        if (key == "port") {
            if (!v.isString() || v.toString().isEmpty())
                return Error{"devices.torque.port: must name the serial port, for example \"/dev/rfcomm0\", got "
                             + shownValue(v)};
            s.port = v.toString();
        } else if (key == "baud") {
            if (!whole(1200, 4000000))
                return Error{"devices.torque.baud: must be a whole number from 1200 to 4000000, got " + shownValue(v)};
            s.baud = qint32(v.toDouble());
        } else if (key == "silenceMs") {
            if (!whole(50, 5000))
                return Error{"devices.torque.silenceMs: must be a whole number from 50 to 5000, got " + shownValue(v)};
            s.silenceMs = int(v.toDouble());
        } else {
            return Error{fieldName("devices.torque", it.key()) + ": not a setting of the serial handle (port, baud, silenceMs)"};
        }
    }
    if (s.port.isEmpty())
        return Error{"devices.torque.port: missing; it names the serial port, for example \"/dev/rfcomm0\""};
    return s;
}

SerialTorqueHandle::SerialTorqueHandle(Settings settings)
    : TorqueHandle("torque handle " + settings.port.toStdString()), m_settings(std::move(settings))
{
}

SerialTorqueHandle::~SerialTorqueHandle()
{
    onDisconnect();
}

Status SerialTorqueHandle::onConnect()
{
    onDisconnect();
    auto port = openSerialPort(m_settings.port, m_settings.baud, QIODevice::ReadOnly);
    if (!port)
        return Error{port.error()};
    m_port = std::move(port).value();
    m_deframer = {};
    m_started = false;
    return {};
}

void SerialTorqueHandle::onDisconnect()
{
    if (m_port) {
        m_port->close();
        m_port.reset();
    }
}

void SerialTorqueHandle::onPoll(Timestamp now)
{
    if (!m_port)
        return;
    m_port->waitForReadyRead(0);
    const QByteArray bytes = m_port->readAll();
    if (m_port->error() == QSerialPort::ResourceError || !m_port->isOpen()) {
        const std::string why = m_port->errorString().toStdString();
        onDisconnect();
        return reportFault("the serial link to the handle is gone (" + why + ")");
    }
    for (const handle::Payload &p :
         m_deframer.push(std::span(reinterpret_cast<const std::uint8_t *>(bytes.data()), std::size_t(bytes.size())))) {
        if (!m_loss.accept(p.sequence))
            continue;
        m_samples.push_back({now, double(p.torqueNmm), int(p.raw), p.sequence});
        m_battery = p.battery;
        m_lastSampleAt = now;
    }
    if (!m_started) {
        m_started = true;
        m_lastSampleAt = now; // the clock of silence starts with the first poll
    } else if (now - m_lastSampleAt > std::chrono::milliseconds(m_settings.silenceMs)) {
        reportFault(format("the handle has sent nothing for {} ms", m_settings.silenceMs));
    }
}

std::vector<TorqueSample> SerialTorqueHandle::takeSamples()
{
    return std::exchange(m_samples, {});
}

} // namespace coil::devices
