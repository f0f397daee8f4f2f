// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// Bench calibration of the SBA (issue 19): the balloon constants and the chamber offset from
// a pressure sweep with the tip tracked (the paper's Fig. 3c), and the tracker's mounting
// (trackerToBase) from tracked poses. Frames: {B} the robot's base (kinematics.h), {T} the
// tracker's; trackerToBase takes {T} coordinates to {B}. Lengths in mm, pressures in kPa.
//
// Both fits are one least-squares problem: the model tip FK(ℓ(p)) in {B} against the tracked
// tip mapped into {B}, over the actuator constants (c_i, ℓ0,i, d) and the mounting (6 DOF).
// The actuator fit takes the mounting along as a nuisance, and the tracker registration takes
// the actuator constants along, so that neither calibration's error biases the other.

#include "core/model/balloon.h"
#include "core/model/kinematics.h"
#include "core/result.h"

#include <Eigen/Geometry>

#include <array>
#include <functional>
#include <limits>
#include <vector>

namespace coil {

/// What a bench calibration fits: per-chamber balloon constants and one chamber offset d.
struct ActuatorConstants {
    std::array<double, 3> openEndCorrection{};  ///< c_i
    std::array<double, 3> deflatedLengthMm{};   ///< ℓ0,i
    double chamberOffsetMm = 0.0;               ///< d, the same for the three chambers
};
/// The constants a model has; d = the mean of the geometry's three offsets.
ActuatorConstants actuatorConstants(const BalloonParams &, const RobotGeometry &);
/// Writes c_i and ℓ0,i into the balloon parameters and d into all three offsets.
void applyActuatorConstants(const ActuatorConstants &, BalloonParams &, RobotGeometry &);

/// One steady hold on the bench: what a real bench gives (never simulator truth).
struct BenchObservation {
    Eigen::Vector3d pressuresKPa = Eigen::Vector3d::Zero(); ///< measured, mean over the hold
    Eigen::Vector3d tipTrackerMm = Eigen::Vector3d::Zero(); ///< tracked tool tip in {T}, mean over the hold
    int frames = 0;                ///< tracker frames averaged
    int group = 0;                 ///< actuator sweep: 0 all chambers together, 1..3 chamber i alone; tracker: the pose index
    bool rising = true;            ///< on the way up (the sweeps' hysteresis)
    /// Per chamber, the measured pressure farthest past this hold's that the chamber reached on
    /// its way here (the pump's overshoot: the maximum after a rise, the minimum after a
    /// fall), or NaN if not recorded. The play follows the whole way: an overshoot larger than
    /// the play leaves a risen stack above its curve, not below. Take it from smoothed
    /// telemetry (the maximum of raw samples is biased by the sensor's noise).
    Eigen::Vector3d approachExtremeKPa = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
    /// Taken vented (every set point 0, every chamber measured below kDeflatedBelowKPa): the
    /// stacks at their deflated lengths ℓ0,i, exactly, whatever the sensors' noise says. The fit
    /// uses it although it is below the stiction band: it is the one pose where the lengths are
    /// known without the model's cube root, and it ties each ℓ0,i to the stroke.
    bool deflated = false;
};

/// A vented chamber reads below this (the sensor's noise is 0.15 kPa).
inline constexpr double kDeflatedBelowKPa = 0.5;

struct BenchFitOptions {
    bool fitActuator = true;       ///< c_i, ℓ0,i, d
    bool fitMounting = true;       ///< trackerToBase (6 DOF)
    double stictionBelowKPa = 5.0; ///< holds with any chamber below this are left out of the fit (deflated holds excepted)
    std::vector<bool> excluded;    ///< per observation; empty: none
    /// The stacks' play (hysteresis) h above the stiction band, a backlash about ℓ_i(p_i): a
    /// chamber's length stays put until its model length moves more than h/2 past it, so it
    /// sits h/2 below the curve after a rise and h/2 above after a fall. Taken through the
    /// holds in their order, so `holds` must be in the order they were taken (excluded and
    /// stiction-band holds too: they are history). A chamber whose pressure moves by no more
    /// than kPlayStillKPa between holds has not moved (its hold-mean pressure's noise).
    /// Off: h = 0.
    bool fitPlay = true;
    int maxIterations = 200;       ///< Levenberg–Marquardt iterations before "no convergence"
};

/// The parameter scales of the fit: one unit of each scaled parameter is the calibration's
/// target accuracy for it (issue 19), so that the standard errors below read as fractions of
/// the target and the Jacobian's condition number compares like with like.
inline constexpr double kOpenEndCorrectionUnit = 0.01; ///< 1 % of the nominal c_i
inline constexpr double kDeflatedLengthUnitMm = 0.1;
inline constexpr double kChamberOffsetUnit = 0.01;     ///< 1 % of the nominal d
inline constexpr double kTranslationUnitMm = 0.3;
inline constexpr double kRotationUnitDeg = 0.3;
inline constexpr double kPlayUnitMm = 0.05;
/// Far above the noise of a hold's mean pressure (0.15 kPa sensor noise over ≥ 50 samples:
/// 0.02 kPa) and below any step a sweep or a pose change makes.
inline constexpr double kPlayStillKPa = 0.3;

struct BenchFit {
    ActuatorConstants constants;
    Eigen::Isometry3d trackerToBase = Eigen::Isometry3d::Identity();
    std::vector<double> residualsMm; ///< |model tip − trackerToBase·tracked| per observation, all of them
    std::vector<bool> used;          ///< in the fit (not excluded, not in the stiction band)
    double rmsMm = 0.0;              ///< over the used ones
    int iterations = 0;
    int usedHolds = 0;
    /// Identifiability at the solution: the condition number of the Jacobian in the scaled
    /// parameters (units above), over the parameters fitted.
    double conditionNumber = 0.0;
    /// One standard error of each fitted value, from the residuals' RMS and (JᵀJ)⁻¹ (the
    /// Gauss–Newton covariance; zero where not fitted). Correlated model error (the play)
    /// makes these optimistic; they say which parameter the holds determine worst.
    ActuatorConstants constantsSigma;
    double translationSigmaMm = 0.0; ///< the largest of the three axes'
    double rotationSigmaDeg = 0.0;   ///< the largest of the three axes'
    double playMm = 0.0;             ///< h, fitted (fitPlay), else 0
    double playSigmaMm = 0.0;
};
/// Least squares (Levenberg–Marquardt, scaled parameters) of the model tip FK(ℓ(p) ± h/2) against
/// trackerToBase · tracked tip over the used holds, each weighted by √frames (its mean's noise:
/// all 1 if a hold has none). Starts from the given nominal constants (d: the mean of the
/// geometry's offsets) and mounting; the rotation is updated
/// about the tips' centroid so that it does not trade against the translation. The tool guide
/// and the films' shared constants (a, h, E, n) are known, not fitted. Errors (message names
/// the value): too few used holds for the parameters fitted, non-finite input, holds that do
/// not determine a parameter (named), no convergence, a fit that leaves the physical range
/// (c in (0,1], ℓ0 > 0, d > 0).
Result<BenchFit> fitBench(const BalloonParams &nominal, const RobotGeometry &geometry,
                          const Eigen::Isometry3d &trackerToBase, const std::vector<BenchObservation> &holds,
                          const BenchFitOptions &options = {});

/// The paper's Fig. 3c figures for one model: per chamber, the chamber's length from the
/// tracked tip (inverse kinematics with `geometry` and `trackerToBase`, without the balloon
/// model's length limits) against the model's ℓ_i(p_i); errors above and below
/// stictionBelowKPa (of that chamber's pressure), in mm and in % of the chamber's stroke over
/// the holds (the range of its length from the tip over all the holds, the same whichever
/// model is judged, so that the figures before and after a fit compare).
struct ChamberErrorFigures {
    double maxAboveMm = 0, rmsAboveMm = 0, maxAbovePercent = 0, rmsAbovePercent = 0;
    double maxBelowMm = 0, rmsBelowMm = 0, maxBelowPercent = 0, rmsBelowPercent = 0;
    int holdsAbove = 0, holdsBelow = 0;
    double strokeMm = 0;           ///< the range the percentages are of
};
struct ActuatorFigures {
    std::array<ChamberErrorFigures, 3> chambers;
    std::vector<Eigen::Vector3d> measuredDisplacementMm; ///< per hold, per chamber: ℓ_i(from the tip) − ℓ0,i
    std::vector<Eigen::Vector3d> modelDisplacementMm;    ///< per hold, per chamber: ℓ_i(p_i) − ℓ0,i
};
/// Holds whose tip the kinematics cannot reach (or that are not finite) get NaN
/// displacements and stay out of the figures.
ActuatorFigures actuatorFigures(const BalloonParams &, const RobotGeometry &, const Eigen::Isometry3d &trackerToBase,
                                const std::vector<BenchObservation> &holds, double stictionBelowKPa = 5.0);

/// The films' stiction band of each chamber (balloon.stictionBelowKPa, stictionExponent) and
/// the stacks' play in it (stictionPlayMm), as a sweep of all chambers together through the
/// band shows them: below p_s the stack responds to σ(p) = p_s (p/p_s)^e instead of p, and
/// sits half its play below that curve on the way up and above it on the way down.
struct StictionBandFit {
    std::array<double, 3> belowKPa{};   ///< p_s; 0: no band found (the stack follows the model)
    std::array<double, 3> exponent{1.0, 1.0, 1.0};
    std::array<double, 3> playMm{};     ///< above the band (the fit's h, given)
    std::array<double, 3> bandPlayMm{}; ///< at 0 kPa, growing linearly from playMm at p_s
    std::array<double, 3> rmsMm{};      ///< the band holds' length residual with the band
    std::array<double, 3> rmsWithoutMm{}; ///< and without it (the model's own curve and play)
    int holds = 0;                      ///< the sweep's holds the band was fitted to
};
/// Fits each chamber's band to the holds of the sweep of all chambers together (group 0)
/// below `upToKPa`, with the fitted constants and mounting (fitBench's): each hold's chamber
/// lengths from its tracked tip by inverse kinematics, against ℓ_i(σ(p)) ∓ play/2. p_s is
/// searched over 1.5–12 kPa and e over 1–5, the play in the band in closed form for each.
/// A chamber whose best exponent is below 1.1, or whose band explains less than 10 % of the
/// residual, gets no band. Errors name what is missing: fewer than 4 such holds, or a tip
/// the kinematics cannot reach.
Result<StictionBandFit> fitStictionBand(const BalloonParams &nominal, const RobotGeometry &geometry, const BenchFit &fit,
                                        const std::vector<BenchObservation> &holds, double upToKPa = 12.0);

/// Tracker-to-robot registration from N poses: Umeyama (registerPoints) of the tracked tips
/// onto the nominal model's tips for a start (or the guess, if it fits the model better), then
/// one joint Levenberg–Marquardt fit of the mounting with the actuator constants (fitBench with
/// both on), so that model error (c, ℓ0, d off by a few %) is absorbed by the constants and
/// does not bias the mounting. Per-pose residuals, FRE, leave-one-out TRE (the joint fit again
/// without pose k, the error at k).
struct TrackerRegistration {
    Eigen::Isometry3d trackerToBase = Eigen::Isometry3d::Identity();
    ActuatorConstants constants;        ///< as fitted alongside
    std::vector<double> residualsMm;    ///< per pose, excluded ones too
    std::vector<double> looTreMm;       ///< per pose; NaN for excluded poses
    double freMm = 0, treMm = 0;        ///< RMS over the used poses
    int usedPoses = 0;
    double umeyamaFreMm = 0;            ///< the rigid start's FRE with the nominal model, for comparison
    double spreadMm = 0;                ///< the model tips' smallest principal spread (RMS off their best plane)
    double rotationSigmaDeg = 0;        ///< the joint fit's predicted 1σ of the mounting (BenchFit's)
    double translationSigmaMm = 0;      ///< (about the tips' centroid)
    double playMm = 0;                  ///< the play fitted alongside
    int iterations = 0;                 ///< of the joint fit
};
/// The smallest principal spread (RMS distance from the best-fit plane) the used poses' model
/// tips must have; below it registerTracker refuses them as nearly coplanar (why 1 mm: benchfit.cpp).
inline constexpr double kMinPoseSpreadMm = 1.0;
inline constexpr int kMinTrackerPoses = 6;
inline constexpr int kMinFramesPerPose = 10;
/// Refuses (message says why, naming the pose where it applies): fewer than 6 usable poses
/// (not excluded, no chamber below 5 kPa); poses nearly coplanar (kMinPoseSpreadMm); a pose
/// with fewer than 10 frames; non-finite input.
Result<TrackerRegistration> registerTracker(const BalloonParams &nominal, const RobotGeometry &geometry,
                                            const Eigen::Isometry3d &trackerToBaseGuess,
                                            const std::vector<BenchObservation> &poses,
                                            const std::vector<bool> &excluded = {});

/// Pressures for `count` tracker poses, chosen for registerTracker: from a grid of 8 levels per
/// chamber over [biasKPa, maxKPa] whose nominal tips lie at or below maxTipZMm in {B}, one at
/// a time, each the one that most lowers the joint fit's predicted mounting variance (the
/// trace of the mounting's block of (JᵀJ)⁻¹ in benchfit's scaled units, A-optimal), so that
/// the poses separate the mounting's tilt from the chambers' differences as well as the
/// workspace allows. Random poses do this unevenly: 24 random sets of 20 (z ≤ 38 mm, 20 frames
/// a pose) predicted 0.17° to 0.39° (1σ) for the mounting's rotation, the designed set 0.09°
/// to 0.15°. Empty if fewer than `count` grid points qualify.
std::vector<Eigen::Vector3d> trackerPosePressures(const BalloonParams &nominal, const RobotGeometry &geometry,
                                                  int count, double biasKPa, double maxKPa, double maxTipZMm);
/// The same, with the poses allowed where `allowed` says of the nominal model's tip in {B}
/// (clear of the tissue's swept volume, say).
std::vector<Eigen::Vector3d> trackerPosePressures(const BalloonParams &nominal, const RobotGeometry &geometry,
                                                  int count, double biasKPa, double maxKPa,
                                                  const std::function<bool(const Eigen::Vector3d &tipMm)> &allowed);

/// A rigid transform's difference: translation in mm, rotation angle in degrees.
struct PoseDifference { double translationMm = 0, rotationDeg = 0; };
PoseDifference poseDifference(const Eigen::Isometry3d &a, const Eigen::Isometry3d &b);
/// The same, with the translation where it matters: how far a point at `atMm` in the frame both
/// map to ({B} for trackerToBase) lands from itself through a · b⁻¹. For two trackerToBase the
/// plain translation is the tracker origin's, some 200 mm from the robot, where 0.1° of
/// rotation alone moves it 0.35 mm; at the workspace it is what a tracked tip is off by.
PoseDifference poseDifference(const Eigen::Isometry3d &a, const Eigen::Isometry3d &b, const Eigen::Vector3d &atMm);
/// Where a calibration's tips are: the mean of the holds' tracked tips mapped into {B} by
/// trackerToBase (the point to measure a change of mounting at); the origin if there are none.
Eigen::Vector3d meanTrackedTipMm(const Eigen::Isometry3d &trackerToBase, const std::vector<BenchObservation> &holds);

} // namespace coil
