// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "app/runtime/realtime.h"
#include "devices/device.h"

#include <QString>

#include <string>
#include <vector>

namespace coil::devices {
struct Bench;
} // namespace coil::devices

namespace coil::app {

/// What one device delivered while probed.
struct DeviceProbe {
    std::string role; ///< "pressure", "tracker", "torque", "stage"
    std::string name;
    std::string connectError; ///< empty when it connected
    devices::DeviceState state = devices::DeviceState::Disconnected;
    std::string faultReason;
    double ratePerS = 0.0;
    std::string unit; ///< what the rate counts
    devices::LinkHealth health;
    /// Why it did not stream to the end, though it streamed: its link went down, or it
    /// delivered nothing during the last part of the probe. Empty when it streamed throughout.
    std::string stopped;
    /// Why it delivered nothing though it connected: nothing came, or (a tracker) no tool
    /// was seen, naming each tool's status; with damaged messages, how many. Empty otherwise.
    std::string silence;
    bool streamed() const
    {
        return connectError.empty() && state == devices::DeviceState::Streaming && ratePerS > 0.0 && stopped.empty();
    }
};

/// How the probe's own 1 ms polling loop kept time (the control loop's way: an absolute
/// clock, real-time scheduling where allowed): whether this computer can run the bench.
struct ProbeLoop {
    DeadlineFigures deadlines; ///< over the whole probe
    double worstGapMs = 0.0;   ///< the longest time between two polls
    RealtimeGrant realtime;
    /// Why the control loop would stop motion on this computer (ControlEngine's limits);
    /// empty when it would not.
    std::string tooLate;
};

/// One line for a person: "loop: 1000 Hz, late p50 0.01 / p99 0.05 / max 0.3 ms, …".
QString describe(const ProbeLoop &loop);

/// Connects every device of `bench`, streams for `seconds` (the pump controller's watchdog
/// fed, no set point sent), counts what each delivers, and disconnects them. A device whose
/// link went down, or that delivered nothing during the last quarter (at least 0.5 s), is
/// `stopped`: a server that dies mid-probe is not a device that streams. Runs on the
/// calling thread, processing its events (sockets connect in the event loop).
/// `loop`, when given, gets the polling loop's timing, judged by the control loop's limits
/// (the profile's heartbeat period); real-time scheduling is asked for (and given back) only then.
std::vector<DeviceProbe> probeBench(devices::Bench &bench, double seconds, double heartbeatPeriodMs = 50.0,
                                    ProbeLoop *loop = nullptr);

/// One line for a person: "pressure sim pump controller: streaming, 100.0 telemetry frames/s, …".
QString describe(const DeviceProbe &probe);

} // namespace coil::app
