// SPDX-License-Identifier: BSD-3-Clause
#include "replaydevices.h"

#include <algorithm>

namespace coil::devices {

Result<BenchProfile> replayProfile(const SessionReader &session)
{
    const std::string name = session.path().toStdString();
    auto profile = parseBenchProfile(QByteArray::fromStdString(session.info().profileJson), name + ": meta.profile");
    if (!profile)
        return Error{profile.error()};
    BenchProfile p = std::move(profile).value();
    p.plate.targetsMm = session.info().plateTargetsMm;
    std::map<std::string, DeviceSpec> devices;
    for (const char *role : {"pressure", "tracker", "torque"}) {
        const bool recorded = std::any_of(session.deviceChanges().begin(), session.deviceChanges().end(),
                                          [&](const DeviceChange &c) { return c.role == role; });
        if (recorded)
            devices[role] = DeviceSpec{"replay", QJsonObject{{QStringLiteral("session"), session.path()}}};
    }
    if (!devices.count("pressure") || !devices.count("tracker"))
        return Error{name + ": the session has no pressure controller or no tracker to replay"};
    p.devices = std::move(devices);
    p.name = "Replay of " + name;
    return p;
}

std::optional<std::string> recordedFault(const SessionReader &session, const std::string &role, Timestamp now)
{
    for (const DeviceChange &c : session.deviceChanges()) {
        if (c.time > now)
            break;
        if (c.role == role && c.state == DeviceState::Fault)
            return "recorded fault: " + c.reason;
    }
    return std::nullopt;
}

namespace {

Status connectReplay(const SessionReader &session, const char *role)
{
    // A session recorded without this device cannot play it.
    for (const DeviceChange &c : session.deviceChanges())
        if (c.role == role)
            return {};
    return Error{session.path().toStdString() + ": the session has no " + role + " device"};
}

} // namespace

ReplayPressureController::ReplayPressureController(SessionReader &session)
    : PressureController("replay pressure controller"), m_session(session)
{
}

Status ReplayPressureController::onConnect()
{
    return connectReplay(m_session, "pressure");
}

void ReplayPressureController::onPoll(Timestamp now)
{
    if (auto fault = recordedFault(m_session, "pressure", now)) {
        reportFault(*fault);
        return;
    }
    auto t = m_session.telemetryAt(now);
    if (!t) {
        reportFault(t.error());
        return;
    }
    if (t.value())
        m_telemetry = *t.value();
}

ReplayPoseTracker::ReplayPoseTracker(SessionReader &session) : PoseTracker("replay tracker"), m_session(session) {}

Status ReplayPoseTracker::onConnect()
{
    return connectReplay(m_session, "tracker");
}

ToolPose ReplayPoseTracker::latest(const std::string &tool) const
{
    const auto it = m_poses.find(tool);
    return it != m_poses.end() ? it->second : ToolPose{};
}

void ReplayPoseTracker::onPoll(Timestamp now)
{
    if (auto fault = recordedFault(m_session, "tracker", now)) {
        reportFault(*fault);
        return;
    }
    for (const std::string &tool : m_session.tools()) {
        auto pose = m_session.poseAt(tool, now);
        if (!pose) {
            reportFault(pose.error());
            return;
        }
        if (pose.value())
            m_poses[tool] = *pose.value();
        else
            m_poses.erase(tool);
    }
}

ReplayTorqueHandle::ReplayTorqueHandle(SessionReader &session) : TorqueHandle("replay torque handle"), m_session(session)
{
}

Status ReplayTorqueHandle::onConnect()
{
    return connectReplay(m_session, "torque");
}

std::vector<TorqueSample> ReplayTorqueHandle::takeSamples()
{
    std::vector<TorqueSample> out;
    out.swap(m_pending);
    return out;
}

void ReplayTorqueHandle::onPoll(Timestamp now)
{
    if (auto fault = recordedFault(m_session, "torque", now)) {
        reportFault(*fault);
        return;
    }
    // The first poll takes what the loop took up to now; later ones what came since. A
    // jump back in time (a seek) starts afresh from there.
    const Timestamp after = m_lastPoll && *m_lastPoll <= now ? *m_lastPoll : Timestamp(now.count() - 1);
    auto samples = m_session.torqueIn(after, now);
    auto battery = m_session.batteryAt(now);
    if (!samples || !battery) {
        reportFault(!samples ? samples.error() : battery.error());
        return;
    }
    m_lastPoll = now;
    m_battery = battery.value();
    m_pending.insert(m_pending.end(), samples.value().begin(), samples.value().end());
}

} // namespace coil::devices
