// SPDX-License-Identifier: BSD-3-Clause
#include "simdevices.h"

#include "simbench.h"

namespace coil::devices {

SimPressureController::SimPressureController(SimBench &bench)
    : PressureController("sim pump controller"), m_bench(bench)
{
}

Status SimPressureController::onConnect()
{
    if (m_bench.pumpUnplugged())
        return Error{"no reply to HELLO (USB link down)"};
    return {};
}

void SimPressureController::onPoll(Timestamp now)
{
    m_bench.advanceTo(now);
    if (m_bench.pumpUnplugged())
        reportFault("USB link lost: no telemetry from the pump controller");
}

void SimPressureController::setSetpoints(const Eigen::Vector3d &pressuresKPa)
{
    // The firmware refuses what is above its ceiling or sent in FAULT; the engine clamps
    // before it sends and sees FAULT in the telemetry.
    (void)m_bench.setSetpoints(pressuresKPa);
}

void SimPressureController::sendHeartbeat(std::uint32_t)
{
    if (!m_bench.pumpUnplugged())
        m_bench.heartbeat();
}

void SimPressureController::vent()
{
    m_bench.vent();
}

void SimPressureController::clearFault()
{
    m_bench.clearFault();
}

void SimPressureController::emergencyStop()
{
    m_bench.emergencyStop();
}

PressureTelemetry SimPressureController::telemetry() const
{
    return m_bench.telemetry();
}

SimPoseTracker::SimPoseTracker(SimBench &bench) : PoseTracker("sim EM tracker"), m_bench(bench) {}

Status SimPoseTracker::onConnect()
{
    return {};
}

void SimPoseTracker::onPoll(Timestamp now)
{
    m_bench.advanceTo(now);
    m_now = now;
}

std::vector<std::string> SimPoseTracker::tools() const
{
    return {m_bench.tipTool(), m_bench.referenceTool()};
}

ToolPose SimPoseTracker::latest(const std::string &tool) const
{
    // A silent tracker's last pose is old news: never report it as valid (the interface's
    // rule), whatever the caller does about age. Old is three frames past its report: a
    // pose is reported the tracker's latency after its capture (pose.time), so that a late
    // tracker (60 Hz, 75 ms: 4.5 frames) is not silent.
    ToolPose pose = m_bench.trackerPose(tool);
    const double frameS = 1.0 / m_bench.trackerRateHz();
    if (pose.valid() && seconds(m_now - pose.time) > m_bench.trackerLatencyS() + 3.0 * frameS)
        pose.status = PoseStatus::Missing;
    return pose;
}

double SimPoseTracker::nominalRateHz() const
{
    return m_bench.trackerRateHz();
}

SimTorqueHandle::SimTorqueHandle(SimBench &bench) : TorqueHandle("sim torque handle"), m_bench(bench) {}

Status SimTorqueHandle::onConnect()
{
    return {};
}

void SimTorqueHandle::onPoll(Timestamp now)
{
    m_bench.advanceTo(now);
    if (m_bench.handleUnplugged())
        reportFault("Bluetooth link lost: no samples from the handle");
}

std::vector<TorqueSample> SimTorqueHandle::takeSamples()
{
    return m_bench.takeTorqueSamples();
}

double SimTorqueHandle::batteryPercent() const
{
    return m_bench.batteryPercent();
}

SimMotionStage::SimMotionStage(SimBench &bench) : MotionStage("sim motile plate"), m_bench(bench) {}

Status SimMotionStage::onConnect()
{
    return {};
}

void SimMotionStage::onPoll(Timestamp now)
{
    m_bench.advanceTo(now);
}

StagePose SimMotionStage::latest() const
{
    return m_bench.platePose();
}

} // namespace coil::devices
