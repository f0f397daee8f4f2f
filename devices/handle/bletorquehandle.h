// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "handlepayload.h"

#include "devices/torquehandle.h"

#include <QByteArray>
#include <QJsonObject>
#include <QString>

#include <memory>
#include <optional>
#include <string>

class QLowEnergyController;
class QLowEnergyService;

namespace coil::devices {

/// The torque handle over Bluetooth LE (protocols/torque-handle.md): Qt Bluetooth as a
/// central — connect to the handle's address, discover the Nordic UART Service, enable
/// notifications on its TX characteristic through the CCCD — and every notification
/// (one 14-byte sample, or two) decoded by the same payload code as the serial fallback:
/// sequence gaps are lost samples, a notification of another size is counted corrupt.
/// The connection progresses in the control thread's event loop; a link error, a lost
/// connection or `silenceMs` without a notification is a Fault.
class BleTorqueHandle final : public TorqueHandle {
public:
    struct Settings {
        QString address;   ///< "C4:4F:33:12:34:56"
        int silenceMs = 500;
    };
    /// From `devices.torque`: `address` (required), `silenceMs`; errors name the field.
    static Result<Settings> settingsFrom(const QJsonObject &json);

    explicit BleTorqueHandle(Settings settings);
    ~BleTorqueHandle() override;

    std::vector<TorqueSample> takeSamples() override;
    double batteryPercent() const override { return m_battery; }
    std::uint64_t lostSamples() const override { return m_loss.lost(); }
    LinkHealth linkHealth() const override { return {m_corrupt, m_loss.lost(), 0, m_problem}; }

    /// One notification's value, as Qt hands it over (public for the tests: no Bluetooth
    /// controller is needed to check what is done with the bytes).
    void receive(const QByteArray &value, Timestamp now);
    bool subscribed() const { return m_subscribed; }

protected:
    Status onConnect() override;
    void onDisconnect() override;
    void onPoll(Timestamp now) override;

private:
    void fail(const std::string &why) { m_failure = why; }
    void serviceReady();

    Settings m_settings;
    std::unique_ptr<QLowEnergyController> m_controller;
    std::unique_ptr<QLowEnergyService> m_service;
    handle::LossCounter m_loss;
    std::vector<TorqueSample> m_samples;
    double m_battery = 0.0;
    std::uint64_t m_corrupt = 0;
    std::string m_problem;
    std::string m_failure; ///< set by a Qt signal, reported by the next poll
    bool m_subscribed = false;
    std::optional<Timestamp> m_connecting; ///< when the first poll found it still connecting
    Timestamp m_now{};
    Timestamp m_lastSampleAt{};
    bool m_started = false;
};

} // namespace coil::devices
