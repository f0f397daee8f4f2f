// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// A bench calibration's motion: holds at planned pressures, one after another, each waited
// out and then averaged, with what the bench gives collected as BenchObservations. The
// same run drives `coilpilot calibrate` in virtual time and the console's wizards on the
// control thread.

#include "core/benchfit.h"
#include "core/loopstate.h"
#include "core/tissue.h"
#include "devices/benchprofile.h"

#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace coil::app {

class ControlEngine;

/// One planned hold: the pressures to hold, and the sweep or pose it belongs to.
struct PlannedHold {
    Eigen::Vector3d pressuresKPa = Eigen::Vector3d::Zero();
    int group = 0;      ///< actuator: 0 all chambers together, i = 1..3 chamber i alone; tracker: the pose
    bool rising = true; ///< on the way up
};

/// The sweep of an actuator calibration (the paper's protocol, Fig. 3c): all chambers
/// together up to maxKPa and down again, with holds at 1–4 kPa in the stiction band for its
/// figures; then each chamber alone from biasKPa to maxKPa and back, the other two held at
/// biasKPa, above the stiction band, so that every hold of the single-chamber sweeps is one
/// the model can be fitted to.
std::vector<PlannedHold> actuatorSweepPlan(double maxKPa, double biasKPa);

/// The poses of a tracker calibration: `poses` pressure triples in [biasKPa, maxKPa],
/// chosen from seeded candidates so that the model's tips spread over the workspace
/// (farthest-point selection) and stay `clearMm` from the tissue when it is known.
std::vector<PlannedHold> trackerPosePlan(int poses, double maxKPa, double biasKPa, std::uint64_t seed,
                                         const devices::NominalModel &model, const SweptSurface &tissue,
                                         double clearMm);

/// What is lost of a plan to the tissue: the holds whose tip, as the nominal model places
/// it, comes within `clearMm` of the swept volume are dropped, and with them the rest of
/// that sweep's way up (a sweep never jumps past the tissue). One note per shortened sweep.
struct ClearedPlan {
    std::vector<PlannedHold> holds;
    std::vector<std::string> notes;
};
ClearedPlan clearOfTissue(const std::vector<PlannedHold> &plan, const devices::NominalModel &model,
                          const SweptSurface &tissue, double clearMm);

/// How a hold is waited out and averaged.
struct HoldTiming {
    double settleS = 0.25;             ///< after the set points arrive and the pressures agree
    double averageS = 0.3;             ///< then at least this long, and
    int minFrames = 12;                ///< at least this many tracker frames
    double pressureToleranceKPa = 0.6; ///< measured against set, each chamber
    double maxHoldS = 6.0;             ///< a hold that has not settled by then ends the run
};

/// The run. Call tick() after every ControlEngine::tick(), on the same thread. It moves the
/// robot only through requestSetpoints() (the ceiling, the rate limit and every other safety
/// rule stay the engine's), never in Auto, and ends — nothing half-done is kept as a result —
/// on an E-stop or SafeHold, a refused set point, a tracker outage or a hold that will not
/// settle. Before the first hold it watches the plate long enough to know its swept volume
/// and drops the holds that would come too close (clearOfTissue, with an allowance for the
/// model's error); while holding, a tracked tip within limits.minTissueClearanceMm of the
/// volume ends that sweep's way up.
class CalibrationRun {
public:
    /// How far, beyond limits.minTissueClearanceMm, a planned tip must stay from the swept
    /// volume: the nominal model's error before calibration.
    static constexpr double kModelAllowanceMm = 3.0;

    /// The plan is made once the tissue is known (the tracker's poses are chosen clear of it).
    using PlanMaker = std::function<std::vector<PlannedHold>(const SweptSurface &tissue)>;
    CalibrationRun(PlanMaker plan, const devices::BenchProfile &profile, HoldTiming timing = {});

    void tick(ControlEngine &engine, Timestamp now);

    bool done() const { return m_phase == Phase::Done; }
    bool failed() const { return m_phase == Phase::Failed; }
    bool finished() const { return done() || failed(); }
    const std::string &failure() const { return m_failure; }
    /// Sweeps shortened by the tissue, holds dropped: for the report and the summary.
    const std::vector<std::string> &notes() const { return m_notes; }
    const std::vector<BenchObservation> &observations() const { return m_observations; }
    /// The plan as it is run (after clearOfTissue); empty until the plate has been watched.
    const std::vector<PlannedHold> &plan() const { return m_plan; }
    std::size_t holdIndex() const { return m_hold; }
    /// Bench time since the first tick, s.
    double benchTimeS() const { return m_benchTimeS; }
    /// The tissue was known and checked (false: no plate tracked; say so).
    bool clearanceChecked() const { return m_clearanceChecked; }

private:
    enum class Phase { Watching, Moving, Settling, Averaging, Done, Failed };
    void fail(ControlEngine &engine, const std::string &why);
    void startHold(ControlEngine &engine);
    void nextHold(ControlEngine &engine);
    std::string holdName() const;

    PlanMaker m_makePlan;
    std::vector<PlannedHold> m_plan;
    devices::BenchProfile m_profile;
    HoldTiming m_timing;
    Eigen::Isometry3d m_baseToTracker;
    Phase m_phase = Phase::Watching;
    std::string m_failure;
    std::vector<std::string> m_notes;
    std::vector<BenchObservation> m_observations;
    std::size_t m_hold = 0;
    bool m_clearanceChecked = false;

    double m_startS = -1.0;
    double m_benchTimeS = 0.0;
    double m_phaseStartS = 0.0;
    double m_holdStartS = 0.0;
    double m_lastFrameS = -1.0; ///< when the newest tip frame counted was taken
    double m_lastFreshS = 0.0;  ///< when a fresh tip frame was last seen
    Eigen::Vector3d m_tipSum = Eigen::Vector3d::Zero();
    Eigen::Vector3d m_pressureSum = Eigen::Vector3d::Zero();
    int m_frames = 0;
    int m_pressureTicks = 0;
};

/// The pressure the other chambers hold while one is swept alone, and a tracker pose's
/// least: above the stiction band. The CLI and the console's wizards alike.
inline constexpr double kCalibrationBiasKPa = 8.0;
/// A tracker pose's highest chamber pressure (or the ceiling, if that is lower).
inline constexpr double kTrackerPoseMaxKPa = 60.0;
/// An actuator sweep's top must leave this much of the curve above the stiction band.
inline constexpr double kMinActuatorSweepKPa = 2.0 * kCalibrationBiasKPa;

/// The actuator calibration's plan, as `coilpilot calibrate actuator` and File → Calibrate →
/// Actuator run it: actuatorSweepPlan(maxKPa, kCalibrationBiasKPa), whatever the tissue
/// (clearOfTissue trims it).
CalibrationRun::PlanMaker actuatorPlanMaker(double maxKPa);
/// The tracker calibration's plan, as `coilpilot calibrate tracker` and File → Calibrate →
/// Tracker run it: `poses` poses of trackerPosePlan up to kTrackerPoseMaxKPa (or the
/// ceiling), clear of the tissue by limits.minTissueClearanceMm + the model allowance. The
/// error: the profile's nominal model does not build.
Result<CalibrationRun::PlanMaker> trackerPlanMaker(const devices::BenchProfile &profile, int poses,
                                                   std::uint64_t seed);

} // namespace coil::app
