// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "handlepayload.h"

#include "devices/torquehandle.h"

#include <QJsonObject>
#include <QString>

#include <memory>

class QSerialPort;

namespace coil::devices {

/// The torque handle's serial fallback (an RFCOMM device or USB): the Bluetooth payload in
/// frames of 0xA5 0x5A, payload, CRC-16/ARC (protocols/torque-handle.md). Polls never wait;
/// corrupt frames and noise are counted and skipped; sequence gaps are lost samples; a
/// handle silent for `silenceMs` or a port that goes away is a Fault. Threads: the control
/// thread, which also makes the port (in connect()).
class SerialTorqueHandle final : public TorqueHandle {
public:
    struct Settings {
        QString port;
        qint32 baud = 115200;
        int silenceMs = 500;
    };
    /// From `devices.torque`: `port` (required), `baud`, `silenceMs`; errors name the field.
    static Result<Settings> settingsFrom(const QJsonObject &json);

    explicit SerialTorqueHandle(Settings settings);
    ~SerialTorqueHandle() override;

    std::vector<TorqueSample> takeSamples() override;
    double batteryPercent() const override { return m_battery; }
    std::uint64_t lostSamples() const override { return m_loss.lost(); }
    std::uint64_t corruptFrames() const { return m_deframer.corruptFrames(); }
    std::uint64_t droppedBytes() const { return m_deframer.droppedBytes(); }
    LinkHealth linkHealth() const override
    {
        return {m_deframer.corruptFrames(), m_loss.lost(), 0,
                m_deframer.droppedBytes() ? std::to_string(m_deframer.droppedBytes()) + " bytes of noise skipped" : std::string()};
    }

protected:
    Status onConnect() override;
    void onDisconnect() override;
    void onPoll(Timestamp now) override;

private:
    Settings m_settings;
    std::unique_ptr<QSerialPort> m_port;
    handle::Deframer m_deframer;
    handle::LossCounter m_loss;
    std::vector<TorqueSample> m_samples;
    double m_battery = 0.0;
    Timestamp m_lastSampleAt{};
    bool m_started = false;
};

} // namespace coil::devices
