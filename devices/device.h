// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "devicetypes.h"

#include "core/result.h"

#include <cstdint>
#include <string>

namespace coil::devices {

/// What a device's link refused or lost, for `coilpilot probe` and the devices panel.
struct LinkHealth {
    std::uint64_t corrupt = 0; ///< frames or lines refused: a wrong CRC, garbled, truncated, noise
    std::uint64_t lost = 0;    ///< frames that never came: sequence gaps, requests left unanswered
    std::uint64_t refused = 0; ///< commands the device refused (ERR, ERRORnn)
    std::string lastProblem;
    std::uint64_t disconnects = 0; ///< links that went down while streaming (a connection lost), dialled again
    /// Tracker: poses the sender marked not seen (invalid, missing, out of view): dropouts,
    /// not poses to steer by.
    std::uint64_t unseen = 0;
};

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
    /// Its link's counts since connect(); all zero for a device without a wire.
    virtual LinkHealth linkHealth() const { return {}; }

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
