// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "devices/benchprofile.h"
#include "devices/devicetypes.h"
#include "devices/sim/simhandle.h"

#include "core/model/balloon.h"
#include "core/model/kinematics.h"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <atomic>
#include <deque>
#include <random>
#include <vector>

namespace coil::devices {

/// The simulated bench: one physics world behind the simulated pump controller, tracker,
/// torque handle and motile plate. It is deliberately not the controller's model: the
/// plant's c, ℓ0 and d differ from the nominal ones, the films stick below 5 kPa, the
/// syringe pumps have a flow limit and their own PID at 1 kHz, the pressure sensors and
/// the tracker are noisy, the tracker lags (latencyMs) and drops frames.
///
/// Seeded and deterministic; it advances only when told the time (advanceTo), so headless
/// runs go as fast as the CPU allows. Threads: the control thread, except
/// emergencyStop(), which is safe from any thread.
class SimBench {
public:
    /// The profile's nominal balloon and geometry, with the sim section's deviations.
    static Result<std::unique_ptr<SimBench>> create(const BenchProfile &profile, std::uint64_t seed);

    /// Steps the physics at the PID rate up to `now`. Earlier times are ignored.
    void advanceTo(Timestamp now);
    Timestamp now() const { return m_now; }

    // The pump controller's firmware side.
    /// Refuses (returns false, latches nothing) set points above the ceiling or not finite.
    bool setSetpoints(const Eigen::Vector3d &pressuresKPa);
    void heartbeat()
    {
        if (m_heartbeatsDropped)
            return;
        m_lastHeartbeat = m_now;
        ++m_heartbeats;
    }
    void vent();
    void clearFault();
    void emergencyStop() { m_estopRequested.store(true); }
    PressureTelemetry telemetry() const { return m_telemetry; }
    std::uint64_t heartbeatCount() const { return m_heartbeats; }
    /// Why the firmware latched FAULT: "ESTOP", "WATCHDOG"; empty when not in FAULT.
    const std::string &faultEvent() const { return m_faultEvent; }

    // The tracker and the plate.
    ToolPose trackerPose(const std::string &tool) const;
    StagePose platePose() const;
    const std::string &tipTool() const { return m_tipTool; }
    const std::string &referenceTool() const { return m_referenceTool; }
    double trackerRateHz() const { return m_params.tracker.rateHz; }
    double trackerLatencyS() const { return m_params.tracker.latencyMs * 1e-3; }

    // The handle: idle until an anchor procedure loads it. The operator's hands on it
    // (begin loading or deployment, turn, stop) are handle() commands: the simulated
    // operator, the console's sim controls, or a test.
    std::vector<TorqueSample> takeTorqueSamples();
    double batteryPercent() const { return m_handle.batteryPercent(); }
    SimHandle &handle() { return m_handle; }
    const SimHandle &handle() const { return m_handle; }

    // Ground truth, for reports and tests: never given to the control loop.
    Eigen::Vector3d trueLengthsMm() const;
    /// The tool tip where it is: the kinematics' tip, pushed back by the contact force
    /// through the SBA's compliance.
    Eigen::Vector3d trueToolTipBaseMm() const { return m_contact.tipMm; }
    /// The plate now (truth, no tracker noise or latency), {S} in {B}.
    Eigen::Isometry3d truePlateToBase() const { return plateToBaseAt(m_now); }
    /// The contact force between the tool tip and the plate, N (0 when apart).
    double contactForceN() const { return m_contact.forceN; }
    /// Where the tip touches, in the plate's frame {S} (mm; z is the indentation).
    Eigen::Vector3d contactPointPlateMm() const { return m_contact.pointPlateMm; }
    Eigen::Vector3d truePressuresKPa() const;
    const Kinematics &plantKinematics() const { return m_plantKinematics; }
    const BalloonModel &plantBalloon() const { return m_plantBalloon; }

    // Faults a bench can have, for tests and demonstrations.
    void unplugPump() { m_pumpUnplugged = true; }
    void silenceTracker(bool silent = true) { m_trackerSilent = silent; }
    /// Heartbeats stop reaching the firmware (a stalled USB link): its watchdog trips.
    void dropHeartbeats(bool dropped = true) { m_heartbeatsDropped = dropped; }
    /// An outside load squeezing a chamber adds this much to its pressure.
    void setExternalPressure(int chamber, double kPa) { m_chambers.at(chamber).externalKPa = kPa; }
    void unplugHandle() { m_handleUnplugged = true; }
    /// The plate's reference sensor leaves the field (its poses MISSING); the tip stays seen.
    void hidePlate(bool hidden = true) { m_plateHidden = hidden; }
    /// The controller's pressure readings turn to NaN (a broken sensor or a garbled line).
    void corruptTelemetry() { m_telemetryCorrupt = true; }
    bool pumpUnplugged() const { return m_pumpUnplugged; }
    bool handleUnplugged() const { return m_handleUnplugged; }

private:
    SimBench(const BenchProfile &profile, const BalloonModel &plantBalloon,
             const Kinematics &plantKinematics, std::uint64_t seed);

    struct Chamber {
        double setpointKPa = 0.0;
        double pressureKPa = 0.0;
        double volumeUl = 0.0;
        double integral = 0.0;
        double playLengthMm = 0.0; ///< the hysteresis state
        double lengthMm = 0.0;
        double externalKPa = 0.0;
    };

    void step(double dt);
    double staticLengthMm(int chamber, double pressureKPa) const;
    double volumeOf(int chamber, double pressureKPa) const;
    double pressureOfVolume(int chamber, double volumeUl, double guessKPa) const;
    void captureTrackerFrame();
    void publishTrackerFrames();
    Eigen::Isometry3d plateToBaseAt(Timestamp t) const;
    void updateContact();

    SimParams m_params;
    SafetyLimits m_limits;
    BalloonModel m_plantBalloon;
    Kinematics m_plantKinematics;
    Eigen::Isometry3d m_baseToTracker;
    std::string m_tipTool;
    std::string m_referenceTool;
    std::mt19937_64 m_rng;
    std::normal_distribution<double> m_unitNormal{0.0, 1.0};
    std::uniform_real_distribution<double> m_unitUniform{0.0, 1.0};

    Timestamp m_now{};
    Timestamp m_step{};
    std::array<Chamber, 3> m_chambers{};
    PressureTelemetry m_telemetry;
    Timestamp m_nextTelemetry{};
    Timestamp m_lastHeartbeat{};
    std::uint64_t m_heartbeats = 0;
    PumpState m_pumpState = PumpState::Idle;
    std::string m_faultEvent;
    bool m_venting = false;
    std::atomic<bool> m_estopRequested{false};
    bool m_pumpUnplugged = false;
    bool m_heartbeatsDropped = false;
    bool m_handleUnplugged = false;
    bool m_telemetryCorrupt = false;

    /// Truth captured at each tracker frame, reported latencyMs later.
    struct Frame {
        Timestamp time;
        Eigen::Isometry3d tipToTracker;
        Eigen::Isometry3d plateToTracker;
    };
    std::deque<Frame> m_frames; ///< captured, not yet reported
    Frame m_newestFrame;         ///< the stage's pose: no tracker latency
    bool m_haveFrame = false;
    void publishTrackerFrame(const Frame &f);
    Timestamp m_nextFrame{};
    std::uint32_t m_frameNumber = 0;
    ToolPose m_tipPose;
    ToolPose m_platePose;
    bool m_trackerSilent = false;
    bool m_plateHidden = false;

    struct Contact {
        Eigen::Vector3d tipMm = Eigen::Vector3d::Zero();
        Eigen::Vector3d pointPlateMm = Eigen::Vector3d::Zero();
        double forceN = 0.0;
    };
    Contact m_contact;

    SimHandle m_handle;
};

} // namespace coil::devices
