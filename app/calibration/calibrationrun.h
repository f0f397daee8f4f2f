// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// A bench calibration's motion: holds at planned pressures, one after another, each waited
// out and then averaged, with what the bench gives collected as BenchObservations. The
// same run drives `coilpilot calibrate` in virtual time and the console's wizards on the
// control thread.

#include "core/model/benchfit.h"
#include "core/loopstate.h"
#include "core/path/tissue.h"
#include "devices/benchprofile.h"

#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace coil::app {

class ControlEngine;

/// One planned hold: the pressures to hold, and the sweep or pose it belongs to.
struct PlannedHold {
    Eigen::Vector3d pressuresKPa = Eigen::Vector3d::Zero();
    int group = 0;      ///< actuator: 0 all together, 1–3 chamber i alone, 4–6 the other two; tracker: the pose
    bool rising = true; ///< on the way up
    bool pose = false;  ///< a tracker pose (one of its own), not a step of a sweep
};

/// The sweep of an actuator calibration (the paper's protocol, Fig. 3c, and more): all chambers
/// together from deflated (vented) up to maxKPa and down again, with holds at 1–4 kPa in the
/// stiction band for its figures; then each chamber alone from biasKPa to maxKPa and back, the
/// other two held at biasKPa, above the stiction band, so that every such hold is one the model
/// can be fitted to; then each pair of chambers together the same way, the third at biasKPa.
/// The pairs bend the robot the other way: with them the chambers' constants part from the
/// tracker's tilt (ℓ0 comes out within 0.04 mm, without them 0.2; README, Calibration). Groups:
/// 0 all together, 1–3 chamber i alone, 4–6 all but chamber i − 3.
std::vector<PlannedHold> actuatorSweepPlan(double maxKPa, double biasKPa);

/// The poses of a tracker calibration: `poses` pressure triples in [biasKPa, maxKPa], each the
/// one that most sharpens the registration (core's trackerPosePressures), among those whose
/// tip the nominal model keeps `clearMm` from the tissue when it is known. Empty when too few
/// poses qualify.
std::vector<PlannedHold> trackerPosePlan(int poses, double maxKPa, double biasKPa, const devices::BenchProfile &profile,
                                         const SweptSurface &tissue, double clearMm);

/// What is lost of a plan to the tissue: the holds whose tip, as the nominal model places
/// it, comes within `clearMm` of the swept volume are dropped, and with them the rest of
/// that sweep's way up (a sweep never jumps past the tissue). One note per shortened sweep.
struct ClearedPlan {
    std::vector<PlannedHold> holds;
    std::vector<std::string> notes;
};
ClearedPlan clearOfTissue(const std::vector<PlannedHold> &plan, const devices::NominalModel &model,
                          const SweptSurface &tissue, double clearMm);

/// How a hold is waited out and averaged. A hold's mean tip has the tracker's noise over
/// √frames: the frames are what the fit's accuracy is bought with (core/model/benchfit.h).
struct HoldTiming {
    double settleS = 0.1;              ///< after the set points arrive and the pressures agree
    double averageS = 0.3;             ///< then at least this long, and
    int minFrames = 24;                ///< at least this many tracker frames
    double pressureToleranceKPa = 0.6; ///< measured against set, each chamber
    double maxHoldS = 6.0;             ///< a hold that has not settled by then ends the run
    double ventedAverageS = 0.3;       ///< a vented hold (every set point 0) averages at least this long

    /// The actuator sweep's small steps settle within 0.1 s: 21 frames a hold. The two vented
    /// holds are averaged for 8 s each: they are the one pose whose lengths are known (ℓ0,i)
    /// without the model, and what pins ℓ0 against the tracker's mounting (the fit weighs a
    /// hold by its frames). Over 30 benches drawn at random (tst_calibration) the worst ℓ0
    /// went from 0.165 mm (24 frames, vented holds like any other; 4 beyond 0.1 mm) to
    /// 0.095 mm, in 111–114 s at 40 Hz; more frames a hold or more holds miss the 2 minutes.
    static HoldTiming actuator() { return {0.1, 0.3, 21, 0.6, 6.0, 8.0}; }
    /// A tracker pose is a jump across the workspace: 2 s to settle, 80 frames.
    static HoldTiming tracker() { return {2.0, 0.3, 80, 0.6, 8.0, 0.3}; }
};

/// The holds of a sweep from stictionBelowKPa up are the fit's; below, the figures'. A hold
/// with a chamber in that band creeps by nature: it is recorded as it is, not judged steady.
inline constexpr double kStictionBelowKPa = 5.0;

/// A hold's frames spread wider than this (RMS about their mean) are not a steady tip:
/// an EM tracker's noise is 0.2–0.6 mm.
inline constexpr double kMaxHoldSpreadMm = 2.0;
/// The least drift between a hold's halves that counts as the tip moving.
inline constexpr double kMinHoldDriftMm = 0.05;
/// Why the tips of a hold's frames (in their order) are not a steady hold: a noise (from
/// successive frames) above kMaxHoldSpreadMm, or the second half's mean moved from the
/// first's by more than four times what that noise allows. Empty when steady.
std::string unsteadyHold(const std::vector<Eigen::Vector3d> &tipsMm);

/// The run. Call tick() after every ControlEngine::tick(), on the same thread. It moves the
/// robot only through requestSetpoints() (the ceiling, the rate limit and every other safety
/// rule stay the engine's), never in Auto, and ends — nothing half-done is kept as a result —
/// on an E-stop or SafeHold, a refused set point, a tracker outage or a hold that will not
/// settle. A hold is judged by its frames: captured after it settled, enough of them, and
/// steady (unsteadyHold); an unsteady one is averaged once again, then ends the run. Before the first hold it watches the plate long enough to know its swept volume
/// and drops the holds that would come too close (clearOfTissue, with an allowance for the
/// model's error, against the plate placed relative to the tracked tip); while holding, a
/// tracked tip within limits.minTissueClearanceMm of the volume ends that sweep's way up.
class CalibrationRun {
public:
    /// How far, beyond limits.minTissueClearanceMm, a planned tip must stay from the swept
    /// volume: the nominal model's error before calibration.
    static constexpr double kModelAllowanceMm = 3.0;
    /// The same for a tracker pose: a jump to the far corners of the workspace, where an
    /// uncalibrated model is off most (3 mm at 60 kPa for a chamber 6 % longer than its model).
    static constexpr double kPoseAllowanceMm = 6.0;

    /// The plan is made once the tissue is known (the tracker's poses are chosen clear of it).
    using PlanMaker = std::function<std::vector<PlannedHold>(const SweptSurface &tissue)>;
    /// `enough`: the run is done once it has this many holds (0: the whole plan). A tracker
    /// calibration plans spare poses, for those the tissue leaves out. A run with a `kind`
    /// ("actuator", "tracker") notes its holds when it is done (a "calibration" event,
    /// cause "holds", holdsJson()), so that its session alone gives its figures again.
    CalibrationRun(PlanMaker plan, const devices::BenchProfile &profile, HoldTiming timing = {},
                   std::size_t enough = 0, std::string kind = {});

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
    /// Whether `s` brings a tracker frame not counted yet (its capture time moved on); if so,
    /// it is counted from now on.
    bool newFrame(const LoopSample &s, double nowS, bool fresh);
    void finish(ControlEngine &engine);
    /// Averaging (again) from now: the hold's frames and telemetry so far are dropped.
    void startAveraging();
    /// Leaves out the hold in hand (and, in a sweep, the rest of its way up), saying why.
    void dropHold(ControlEngine &engine, const char *why);
    std::string holdName() const;

    PlanMaker m_makePlan;
    std::string m_kind;
    std::vector<PlannedHold> m_plan;
    devices::BenchProfile m_profile;
    std::optional<devices::NominalModel> m_model; ///< once the plate has been watched
    HoldTiming m_timing;
    std::size_t m_enough = 0;
    Eigen::Isometry3d m_baseToTracker;
    Phase m_phase = Phase::Watching;
    std::string m_failure;
    std::vector<std::string> m_notes;
    std::vector<BenchObservation> m_observations;
    std::size_t m_hold = 0;
    bool m_clearanceChecked = false;
    bool m_guardTripped = false; ///< the tracked tip came too close; cleared when it is clear again

    double m_startS = -1.0;
    double m_benchTimeS = 0.0;
    double m_phaseStartS = 0.0;
    double m_holdStartS = 0.0;
    double m_lastFrameS = -1.0; ///< when the newest tip frame counted was taken
    Eigen::Vector3d m_fromKPa = Eigen::Vector3d::Zero();   ///< the previous hold's set points
    Eigen::Vector3d m_smoothedKPa = Eigen::Vector3d::Zero(); ///< the measured pressures, smoothed
    Eigen::Vector3d m_extremeKPa = Eigen::Vector3d::Zero();  ///< their extreme on the way in
    double m_lastFreshS = 0.0;  ///< when a fresh tip frame was last seen
    Eigen::Vector3d m_watchTipSum = Eigen::Vector3d::Zero();   ///< the tracked tip in {B} while watching
    Eigen::Vector3d m_watchKPaSum = Eigen::Vector3d::Zero();   ///< and the measured pressures meanwhile
    int m_watchFrames = 0;
    bool m_averagedAgain = false; ///< the hold was unsteady once: a second time ends the run
    std::vector<Eigen::Vector3d> m_holdTips; ///< the hold's tracked tips in {T}, in order
    Eigen::Vector3d m_pressureSum = Eigen::Vector3d::Zero(); ///< over the telemetry frames of the hold
    Timestamp m_lastTelemetry{};                             ///< the newest telemetry frame taken
    int m_pressureFrames = 0; ///< telemetry frames summed
};

/// The pressure the other chambers hold while one is swept alone, and a tracker pose's
/// least: above the stiction band. The CLI and the console's wizards alike.
inline constexpr double kCalibrationBiasKPa = 8.0;
/// A tracker pose's highest chamber pressure (or the ceiling, if that is lower).
inline constexpr double kTrackerPoseMaxKPa = 60.0;
/// An actuator sweep's top must leave this much of the curve above the stiction band.
inline constexpr double kMinActuatorSweepKPa = 2.0 * kCalibrationBiasKPa;

/// How a calibration is run: its plan, its holds' timing, and how many holds are enough.
struct CalibrationSetup {
    CalibrationRun::PlanMaker plan;
    HoldTiming timing;
    std::size_t enough = 0; ///< 0: the whole plan
    std::string kind;       ///< "actuator" or "tracker"
};

/// A calibration's holds as its session keeps them: {"kind": …, "holds": [{"pressuresKPa",
/// "tipTrackerMm", "frames", "group", "rising", "approachExtremeKPa" (a chamber's null when
/// not recorded), "deflated"}]}. Numbers are written to round-trip exactly.
std::string holdsJson(const std::string &kind, const std::vector<BenchObservation> &holds);
struct RecordedHolds {
    std::string kind;
    std::vector<BenchObservation> holds;
};
/// The holds back from holdsJson(); the error names what is wrong with them.
Result<RecordedHolds> holdsFromJson(const std::string &json);

/// The actuator calibration, as `coilpilot calibrate actuator` and File → Calibrate → Actuator
/// run it: actuatorSweepPlan(maxKPa, kCalibrationBiasKPa), whatever the tissue (clearOfTissue
/// trims it), with HoldTiming::actuator().
CalibrationSetup actuatorCalibrationSetup(double maxKPa);
/// The tracker calibration, as `coilpilot calibrate tracker` and File → Calibrate → Tracker run
/// it: half as many poses again of trackerPosePlan as spares, up to kTrackerPoseMaxKPa (or the
/// ceiling), clear of the tissue by limits.minTissueClearanceMm + kPoseAllowanceMm, with
/// HoldTiming::tracker(); done at `poses` poses.
CalibrationSetup trackerCalibrationSetup(const devices::BenchProfile &profile, int poses);

} // namespace coil::app
