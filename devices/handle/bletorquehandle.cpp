// SPDX-License-Identifier: BSD-3-Clause
#include "bletorquehandle.h"

#include "devices/settingtext.h"

#include "core/format.h"

#include <QBluetoothAddress>
#include <QBluetoothDeviceInfo>
#include <QBluetoothLocalDevice>
#include <QBluetoothUuid>
#include <QLowEnergyController>
#include <QLowEnergyService>

#include <cmath>

namespace coil::devices {

namespace {

const QBluetoothUuid kService(QStringLiteral("6E400001-B5A3-F393-E0A9-E50E24DCCA9E"));
const QBluetoothUuid kTx(QStringLiteral("6E400003-B5A3-F393-E0A9-E50E24DCCA9E"));

} // namespace

Result<BleTorqueHandle::Settings> BleTorqueHandle::settingsFrom(const QJsonObject &json)
{
    Settings s;
    for (auto it = json.begin(); it != json.end(); ++it) {
        const std::string key = it.key().toStdString();
        const QJsonValue v = it.value();
        if (key == "driver")
            continue;
        if (key == "address") {
            if (!v.isString() || QBluetoothAddress(v.toString()).isNull())
                return Error{"devices.torque.address: must be the handle's Bluetooth address, for example "
                             "\"C4:4F:33:12:34:56\", got " + shownValue(v)};
            s.address = v.toString();
        } else if (key == "silenceMs") {
            if (!v.isDouble() || v.toDouble() != std::floor(v.toDouble()) || v.toDouble() < 50 || v.toDouble() > 5000)
                return Error{"devices.torque.silenceMs: must be a whole number from 50 to 5000, got " + shownValue(v)};
            s.silenceMs = int(v.toDouble());
        } else {
            return Error{fieldName("devices.torque", it.key()) + ": not a setting of the Bluetooth handle (address, silenceMs)"};
        }
    }
    if (s.address.isEmpty())
        return Error{"devices.torque.address: missing; it is the handle's Bluetooth address, for example "
                     "\"C4:4F:33:12:34:56\""};
    return s;
}

BleTorqueHandle::BleTorqueHandle(Settings settings)
    : TorqueHandle("torque handle " + settings.address.toStdString()), m_settings(std::move(settings))
{
}

BleTorqueHandle::~BleTorqueHandle()
{
    onDisconnect();
}

Status BleTorqueHandle::onConnect()
{
    onDisconnect();
    if (QBluetoothLocalDevice::allDevices().isEmpty())
        return Error{"no Bluetooth adapter on this computer (the handle's serial fallback is the driver \"serial\")"};
    m_failure.clear();
    m_connecting.reset();
    m_subscribed = false;
    m_started = false;
    m_controller.reset(QLowEnergyController::createCentral(QBluetoothDeviceInfo(QBluetoothAddress(m_settings.address), QString(), 0)));
    QLowEnergyController *c = m_controller.get();
    QObject::connect(c, &QLowEnergyController::connected, c, [c] { c->discoverServices(); });
    QObject::connect(c, &QLowEnergyController::discoveryFinished, c, [this, c] {
        m_service.reset(c->createServiceObject(kService));
        if (!m_service)
            return fail("the handle has no Nordic UART Service (" + kService.toString().toStdString() + ")");
        QLowEnergyService *s = m_service.get();
        QObject::connect(s, &QLowEnergyService::stateChanged, s, [this](QLowEnergyService::ServiceState state) {
            if (state == QLowEnergyService::RemoteServiceDiscovered)
                serviceReady();
        });
        QObject::connect(s, &QLowEnergyService::characteristicChanged, s,
                         [this](const QLowEnergyCharacteristic &ch, const QByteArray &value) {
                             if (ch.uuid() == kTx)
                                 receive(value, m_now);
                         });
        QObject::connect(s, &QLowEnergyService::errorOccurred, s, [this](QLowEnergyService::ServiceError e) {
            fail(format("the handle's service failed (Qt Bluetooth error {})", int(e)));
        });
        s->discoverDetails();
    });
    QObject::connect(c, &QLowEnergyController::errorOccurred, c, [this, c](QLowEnergyController::Error) {
        fail("Bluetooth: " + c->errorString().toStdString());
    });
    QObject::connect(c, &QLowEnergyController::disconnected, c, [this] { fail("the handle disconnected"); });
    c->connectToDevice();
    return {};
}

void BleTorqueHandle::serviceReady()
{
    const QLowEnergyCharacteristic tx = m_service->characteristic(kTx);
    if (!tx.isValid())
        return fail("the handle's service has no TX characteristic (" + kTx.toString().toStdString() + ")");
    const QLowEnergyDescriptor cccd = tx.descriptor(QBluetoothUuid::DescriptorType::ClientCharacteristicConfiguration);
    if (!cccd.isValid())
        return fail("the handle's TX characteristic cannot notify (no CCCD)");
    m_service->writeDescriptor(cccd, QLowEnergyCharacteristic::CCCDEnableNotification);
    m_subscribed = true;
}

void BleTorqueHandle::onDisconnect()
{
    m_service.reset();
    if (m_controller) {
        m_controller->disconnect(); // no more signals into this object
        m_controller->disconnectFromDevice();
        m_controller.reset();
    }
}

void BleTorqueHandle::receive(const QByteArray &value, Timestamp now)
{
    auto samples = handle::decode(std::span(reinterpret_cast<const std::uint8_t *>(value.constData()), std::size_t(value.size())));
    if (!samples) {
        ++m_corrupt;
        m_problem = samples.error();
        return;
    }
    for (const handle::Payload &p : samples.value()) {
        if (!m_loss.accept(p.sequence))
            continue;
        m_samples.push_back({now, double(p.torqueNmm), int(p.raw), p.sequence});
        m_battery = p.battery;
        m_lastSampleAt = now;
    }
}

void BleTorqueHandle::onPoll(Timestamp now)
{
    m_now = now;
    if (!m_failure.empty()) {
        const std::string why = m_failure;
        onDisconnect();
        return reportFault(why);
    }
    if (!m_subscribed) {
        // Connecting and discovering go on in the event loop, for a while.
        if (!m_connecting)
            m_connecting = now;
        else if (now - *m_connecting > std::chrono::seconds(10))
            reportFault("no connection to the handle within 10 s (is it on, and in range?)");
        return;
    }
    if (!m_started) {
        m_started = true;
        m_lastSampleAt = now;
    } else if (now - m_lastSampleAt > std::chrono::milliseconds(m_settings.silenceMs)) {
        reportFault(format("the handle has sent nothing for {} ms", m_settings.silenceMs));
    }
}

std::vector<TorqueSample> BleTorqueHandle::takeSamples()
{
    return std::exchange(m_samples, {});
}

} // namespace coil::devices
