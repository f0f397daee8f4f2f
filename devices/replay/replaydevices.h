// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "devices/benchprofile.h"
#include "devices/posetracker.h"
#include "devices/pressurecontroller.h"
#include "devices/session/sessionfile.h"
#include "devices/torquehandle.h"

#include <map>
#include <optional>

namespace coil::devices {

/// The replay devices: a recorded session played back as the devices it was recorded
/// from (PlusLib's saved-data source). Polled at session time t, each gives exactly what
/// the control loop read from the live device at t, so the loop cannot tell the two apart.
/// Commands (set points, vent, heartbeat, E-stop) reach no hardware and change nothing in
/// the recording. A device the recording shows failing fails at the same time, with the
/// same reason; a damaged file faults the device with the file's error.
///
/// Made by the registry for driver "replay" (settings: {"session": FILE}); the devices of
/// one bench share one SessionReader. Threads: the control thread, as the interfaces say.
class ReplayPressureController final : public PressureController {
public:
    explicit ReplayPressureController(SessionReader &session);
    void setSetpoints(const Eigen::Vector3d &) override {}
    void sendHeartbeat(std::uint32_t) override {}
    void vent() override {}
    void clearFault() override {}
    void emergencyStop() override {}
    PressureTelemetry telemetry() const override { return m_telemetry; }

protected:
    Status onConnect() override;
    void onPoll(Timestamp now) override;

private:
    SessionReader &m_session;
    PressureTelemetry m_telemetry;
};

class ReplayPoseTracker final : public PoseTracker {
public:
    explicit ReplayPoseTracker(SessionReader &session);
    std::vector<std::string> tools() const override { return m_session.tools(); }
    ToolPose latest(const std::string &tool) const override;
    double nominalRateHz() const override { return m_session.info().trackerRateHz; }

protected:
    Status onConnect() override;
    void onPoll(Timestamp now) override;

private:
    SessionReader &m_session;
    std::map<std::string, ToolPose> m_poses;
};

class ReplayTorqueHandle final : public TorqueHandle {
public:
    explicit ReplayTorqueHandle(SessionReader &session);
    std::vector<TorqueSample> takeSamples() override;
    double batteryPercent() const override { return m_battery; }
    std::uint64_t lostSamples() const override { return 0; }

protected:
    Status onConnect() override;
    void onPoll(Timestamp now) override;

private:
    SessionReader &m_session;
    std::optional<Timestamp> m_lastPoll;
    std::vector<TorqueSample> m_pending;
    double m_battery = 0.0;
};

/// The bench profile a session was recorded with, its devices replaced by the replay
/// drivers playing `session` (the motion stage, which the loop does not read, is left out).
Result<BenchProfile> replayProfile(const SessionReader &session);

/// The recorded fault of `role` at or before `now`, if the recording has one.
std::optional<std::string> recordedFault(const SessionReader &session, const std::string &role, Timestamp now);

} // namespace coil::devices
