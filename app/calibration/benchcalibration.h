// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// What a bench calibration makes of its holds, for `coilpilot calibrate` and the console's
// wizards alike: the fit, the figures before and after, the figure, and the new profile.

#include "app/calibration/calibrationrun.h"

#include "core/model/benchfit.h"
#include "devices/benchprofile.h"
#include "ui/figures/calibrationplot.h"

#include <QByteArray>
#include <QJsonObject>

#include <optional>
#include <string>
#include <vector>

namespace coil::app {


/// What the actuator calibration promises (issue 19): c within 1 %, ℓ0 within 0.1 mm, d
/// within 2 %. A fit is offered for saving only when its standard errors are at most
/// kMaxSigmaOfTarget of these: the target at 1.65σ, nine fits in ten within it.
inline constexpr double kTargetOpenEndCorrectionPercent = 1.0;
inline constexpr double kTargetDeflatedLengthMm = 0.1;
inline constexpr double kTargetChamberOffsetPercent = 2.0;
inline constexpr double kMaxSigmaOfTarget = 0.6;

struct ActuatorCalibration {
    BenchFit fit;                     ///< the constants and, as a nuisance, the tracker's mounting
    ActuatorConstants before;         ///< the profile's
    ActuatorFigures beforeFigures;    ///< the profile's model and mounting
    ActuatorFigures afterFigures;     ///< the fitted ones
    PoseDifference mountingOffset;    ///< the fitted mounting against the profile's, at the holds' tips
    /// The mounting is off by more than 1 mm or 1° and by more than three of its standard
    /// errors: the tracker wants calibrating too (not said of a fit that cannot tell).
    bool mountingLooksOff = false;
    /// Which constants the holds do not determine to their targets, with their standard
    /// errors and what to do; empty when they all are. Nothing is saved unless it is empty.
    std::string undetermined;
    /// The films' stiction band per chamber and the stacks' play (fitStictionBand), fitted
    /// with the constants; written into the profile with them.
    StictionBandFit band;
    BalloonParams balloon;            ///< the profile's, with the fitted constants and band
    RobotGeometry geometry;
};

/// Fits the actuator's constants to a sweep's holds. The error names why the fit failed.
Result<ActuatorCalibration> calibrateActuator(const devices::BenchProfile &profile,
                                              const std::vector<BenchObservation> &holds);

/// ActuatorCalibration::undetermined for a fit.
std::string undeterminedConstants(const BenchFit &fit);

/// The worst of the three chambers' figure, e.g. worstOf(f, &ChamberErrorFigures::maxAboveMm).
double worstOf(const ActuatorFigures &figures, double ChamberErrorFigures::*field);

/// The before/after figures and constants, as the report gives them.
QJsonObject figuresJson(const ActuatorConstants &constants, const ActuatorFigures &figures);

/// The paper's Fig. 3c for the calibration: the measured displacements (from the fitted
/// model's inverse kinematics) and the model before and after, per chamber.
ui::ActuatorPlot actuatorPlot(const devices::BenchProfile &profile, const ActuatorCalibration &calibration,
                              const std::vector<BenchObservation> &holds, double maxKPa);

/// The band fit as the calibration's report gives it: per chamber belowKPa, exponent,
/// playMm, bandPlayMm, rmsMm and rmsWithoutMm, and the holds it was fitted to.
QJsonObject stictionBandJson(const StictionBandFit &band);

/// `profileJson` with the fitted constants: c and ℓ0 per chamber, d one number, and each
/// chamber's stiction band and play (balloon.stictionBelowKPa, stictionExponent, playMm,
/// stictionPlayMm). Nothing else changes; the result is checked to load.
Result<QByteArray> withActuatorCalibration(const QByteArray &profileJson, const ActuatorCalibration &calibration,
                                           const std::string &source);

/// `profileJson` with a new trackerToBase; nothing else changes.
Result<QByteArray> withTrackerToBase(const QByteArray &profileJson, const Eigen::Isometry3d &trackerToBase,
                                     const std::string &source);

/// A calibration as its session recorded it (CalibrationRun's "holds" event), worked out
/// again against the session's profile: the same holds and profile give the same figures as
/// the run that made it.
struct SessionCalibration {
    RecordedHolds recorded;
    std::optional<ActuatorCalibration> actuator; ///< an actuator calibration whose fit converged
    std::optional<TrackerRegistration> tracker;  ///< a tracker calibration that registered
    std::string failure;                         ///< why neither, when the fit or registration refused
};
Result<SessionCalibration> sessionCalibration(const devices::BenchProfile &profile, const std::string &holdsJson);

/// Its figures, as replay --report and report.json give them.
QJsonObject sessionCalibrationJson(const SessionCalibration &calibration);

} // namespace coil::app
