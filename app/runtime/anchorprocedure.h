// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "core/procedure/anchormedium.h"
#include "core/procedure/deploymentmonitor.h"
#include "core/procedure/loadingcheck.h"
#include "core/loopstate.h"
#include "core/procedure/procedure.h"
#include "core/procedure/torquecalibration.h"
#include "devices/devicetypes.h"

#include <Eigen/Geometry>

#include <cmath>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace coil::devices {
class SimBench;
}

namespace coil::app {

class ControlEngine;

/// One anchor as the procedure saw it.
struct AnchorRecord {
    int anchor = 0;
    int target = 0;
    double preloadNmm = 0.0;       ///< the filtered torque the loading reached
    double peakNmm = 0.0;          ///< deployment torque peak
    double releaseAfterS = 0.0;    ///< from the start of deployment to the self-release
    Timestamp implantedAt{};
    /// Where the coil went in, in the plate's frame {S}, from the tracked tip.
    Eigen::Vector3d anchorPlateMm = Eigen::Vector3d::Zero();
    double trackedErrorMm = 0.0;   ///< its distance from the target in the plate's plane
    // Ground truth when the bench is simulated (NaN otherwise).
    double trueErrorMm = std::nan("");
    double contactForceMeanN = std::nan(""); ///< over Contact and Implant
    double contactForceMaxN = std::nan("");
};

/// The anchor procedure (DESIGN.md, Runtime): per anchor Load → Navigate → Contact →
/// Implant → Verify, with the conditions of each step checked here and each transition
/// confirmed on the state machine and announced on the message channel:
/// - Ready: every device streaming, the loop not in a safety state, chambers vented;
/// - Planned: the plate tracked, its targets known, a torque handle present;
/// - Load: the preload is watched (LoadingCheck); Navigate needs it reached;
/// - Navigate: the closed loop drives to the anchor's projected target; on arrival it
///   hands over to Manual, which confirms Contact;
/// - Implant: only in contact with the plate; the self-release (DeploymentMonitor)
///   confirms Verify and "anchor implanted";
/// - the next anchor, or Done, only once the tip is retracted from the plate.
/// A safety state of the loop, or Abort, puts the procedure in SafeHold.
///
/// Owned and ticked by ControlEngine, on its thread; no clock of its own.
class AnchorProcedure {
public:
    using Post = std::function<void(Severity, const char *cause, std::string text)>;

    AnchorProcedure(AnchorMedium medium, int anchorsPlanned, Post post);

    /// The operator asks for the next state; the error says why not.
    Status request(ProcedureState to, ControlEngine &engine, Timestamp now);
    /// Abort: SafeHold, and the loop stops moving.
    void abort(ControlEngine &engine, Timestamp now, const std::string &cause);
    /// After the loop's tick: torque samples, confirmations, safety.
    void tick(ControlEngine &engine, Timestamp now, const std::vector<devices::TorqueSample> &torque,
              devices::SimBench *sim);

    /// The simulated bench the procedure's steps act on (the anchor in the driver, then on
    /// the tissue); null on a real bench, where the operator's hands do that.
    void setSimulation(devices::SimBench *sim) { m_sim = sim; }
    Status setMedium(AnchorMedium medium);
    /// The handle's calibration (Hall counts → torque) from the profile; without one the
    /// handle's own estimate is used.
    void setCalibration(std::optional<TorqueCalibration> calibration) { m_calibration = std::move(calibration); }
    const std::optional<TorqueCalibration> &calibration() const { return m_calibration; }
    Status setAnchorsPlanned(int anchors);

    const ProcedureStateMachine &machine() const { return m_machine; }
    ProcedureState state() const { return m_machine.state(); }
    AnchorMedium medium() const { return m_medium; }
    int anchorsPlanned() const { return m_anchorsPlanned; }
    int targetOf(int anchor, int targets) const { return targets > 0 ? anchor % targets : -1; }
    const std::vector<AnchorRecord> &anchors() const { return m_anchors; }
    double torqueNmm() const { return m_torqueNmm; }
    bool preloadReached() const { return m_loading && m_loading->preloadReached(); }
    /// Fills the procedure's part of a sample (state, anchor, torque, anchors now).
    void describe(LoopSample &sample, const Eigen::Isometry3d &plateToBase) const;

    /// Implant only with the tip this close to the target across the plate (the paper's
    /// worst anchor was 2.92 mm off).
    static constexpr double kMaxImplantOffsetMm = 3.0;
    /// Retracted means at least this far from the plate.
    static constexpr double kRetractedGapMm = 3.0;

private:
    void enter(ProcedureState to, Timestamp now, const std::string &cause, devices::SimBench *sim);
    void recordImplant(ControlEngine &engine, Timestamp now, devices::SimBench *sim);

    ProcedureStateMachine m_machine;
    AnchorMedium m_medium;
    int m_anchorsPlanned;
    Post m_post;
    std::optional<TorqueCalibration> m_calibration;
    std::optional<LoadingCheck> m_loading;
    std::optional<DeploymentMonitor> m_deployment;
    Timestamp m_deploymentStart{};
    double m_torqueNmm = 0.0;
    std::vector<AnchorRecord> m_anchors;
    // Over Contact and Implant, for the anchor's record.
    double m_forceSumN = 0.0;
    double m_forceMaxN = 0.0;
    long m_forceSamples = 0;
    Eigen::Vector3d m_tipPlateSumMm = Eigen::Vector3d::Zero();
    long m_tipPlateSamples = 0;
    bool m_warnedOvershoot = false;
    bool m_warnedNoEngagement = false;
    devices::SimBench *m_sim = nullptr;
};

} // namespace coil::app
