// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "devicetypes.h"

#include "core/result.h"

#include <string>

namespace coil::devices {

/// Base of every device. One non-virtual lifecycle — connect, start, stop, disconnect —
/// over protected hooks, so that every driver moves through the same states.
///
/// Threads: a device belongs to the thread that polls it (the control thread); every
/// member is called from that thread only, unless its comment says otherwise. A device
/// never starts a thread or reads a clock: poll() tells it the time.
class Device {
public:
    virtual ~Device() = default;
    Device(const Device &) = delete;
    Device &operator=(const Device &) = delete;

    /// Opens the link. Disconnected → Connected; the error names the device and the reason.
    Status connect();
    /// Connected → Streaming: data starts to flow.
    void start();
    /// Streaming → Connected.
    void stop();
    /// Any state → Disconnected.
    void disconnect();

    /// Brings the device up to `now`: reads what arrived on the link, or advances the
    /// simulation. Called every control tick while Connected or Streaming.
    void poll(Timestamp now);

    DeviceState state() const { return m_state; }
    const std::string &name() const { return m_name; }
    /// Why the device went to Fault, for a person.
    const std::string &faultReason() const { return m_faultReason; }

protected:
    explicit Device(std::string name) : m_name(std::move(name)) {}

    virtual Status onConnect() = 0;
    virtual void onStart() {}
    virtual void onStop() {}
    virtual void onDisconnect() {}
    virtual void onPoll(Timestamp now) = 0;

    /// For implementations: the link or the device failed.
    void reportFault(std::string reason);

private:
    std::string m_name;
    std::string m_faultReason;
    DeviceState m_state = DeviceState::Disconnected;
};

} // namespace coil::devices
