// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "devices/motionstage.h"
#include "devices/posetracker.h"
#include "devices/pressurecontroller.h"
#include "devices/torquehandle.h"

namespace coil::devices {

class SimBench;

/// The simulated bench's devices: thin views of one SimBench, which they advance to the
/// time they are polled at. Threads as their interfaces say.
class SimPressureController final : public PressureController {
public:
    explicit SimPressureController(SimBench &bench);
    void setSetpoints(const Eigen::Vector3d &pressuresKPa) override;
    void sendHeartbeat(std::uint32_t sequence) override;
    void vent() override;
    void clearFault() override;
    void emergencyStop() override;
    PressureTelemetry telemetry() const override;

protected:
    Status onConnect() override;
    void onPoll(Timestamp now) override;

private:
    SimBench &m_bench;
};

class SimPoseTracker final : public PoseTracker {
public:
    explicit SimPoseTracker(SimBench &bench);
    std::vector<std::string> tools() const override;
    ToolPose latest(const std::string &tool) const override;
    double nominalRateHz() const override;

protected:
    Status onConnect() override;
    void onPoll(Timestamp now) override;

private:
    SimBench &m_bench;
    Timestamp m_now{};
};

class SimTorqueHandle final : public TorqueHandle {
public:
    explicit SimTorqueHandle(SimBench &bench);
    std::vector<TorqueSample> takeSamples() override;
    double batteryPercent() const override;
    std::uint64_t lostSamples() const override { return 0; }

protected:
    Status onConnect() override;
    void onPoll(Timestamp now) override;

private:
    SimBench &m_bench;
};

class SimMotionStage final : public MotionStage {
public:
    explicit SimMotionStage(SimBench &bench);
    StagePose latest() const override;

protected:
    Status onConnect() override;
    void onPoll(Timestamp now) override;

private:
    SimBench &m_bench;
};

} // namespace coil::devices
