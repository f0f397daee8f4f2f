// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// What the calibration wizards (File → Calibrate) are shown: value types the app fills from
// the control loop's progress and from core/model/benchfit.h. Frames: {B} the robot's base, {T} the
// tracker's. Lengths in mm, pressures in kPa.

#include "ui/figures/calibrationplot.h"

#include "core/model/benchfit.h"

#include <Eigen/Core>

#include <QPointF>

#include <QString>
#include <QStringList>

#include <array>
#include <vector>

namespace coil::ui {

/// A run's progress, as the run page shows it.
struct CalibrationProgressView {
    enum class State {
        Watching,  ///< watching the plate before the first hold
        Running,   ///< holding
        Done,      ///< every hold taken; the result follows
        Failed,    ///< ended early: `failure` says why
        Stopped,   ///< ended by the E-stop: `failure` says where
        Cancelled, ///< the operator cancelled it; the chambers hold
    };
    State state = State::Watching;
    QString failure;
    int hold = 0;  ///< the hold under way, from 0
    int holds = 0; ///< of the plan as run (0 while watching)
    double benchTimeS = 0.0;
    std::vector<BenchObservation> observations; ///< the holds taken so far, in order
    QStringList notes;                          ///< sweeps shortened by the tissue
    bool clearanceChecked = true;               ///< false: no plate tracked, clearance not checked
    /// Tracker: per hold taken, the nominal model's tip and the tracked tip through the
    /// profile's trackerToBase, both in {B}; and the planned poses' model tips.
    std::vector<Eigen::Vector3d> modelTipsMm, trackedTipsMm, plannedTipsMm;
    bool ended() const { return state != State::Watching && state != State::Running; }
};

/// The actuator calibration's result: Fig. 3c and the paper's figures before and after.
struct ActuatorResultView {
    QString error; ///< the fit failed (why); nothing else is set then
    ActuatorPlot plot;
    ActuatorFigures before, after;
    ActuatorConstants constantsBefore, constantsAfter;
    double stictionBelowKPa = 5.0;
    /// Each chamber's stiction band in the model (balloon.stictionBelowKPa, 0: none) and its
    /// exponent, the profile's and as fitted; and the stacks' play in the band, as fitted.
    std::array<double, 3> bandBeforeKPa{}, bandAfterKPa{};
    std::array<double, 3> bandExponentAfter{1.0, 1.0, 1.0}, bandPlayAfterMm{};
    double mountingOffsetMm = 0.0, mountingOffsetDeg = 0.0; ///< the fitted mounting against the profile's
    bool mountingLooksOff = false; ///< by more than its standard errors allow: say to calibrate the tracker
    QString refusal; ///< the holds do not determine the constants to their targets: why; Save is off
    int holds = 0;
    double benchTimeS = 0.0;
};

/// The tracker registration's result, again after each change of the excluded poses.
struct TrackerResultView {
    struct Pose {
        Eigen::Vector3d pressuresKPa = Eigen::Vector3d::Zero();
        int frames = 0;
        double residualMm = 0.0; ///< NaN when not registered
        double looTreMm = 0.0;   ///< leave-one-out TRE; NaN for excluded poses or when not registered
        bool excluded = false;
    };
    std::vector<Pose> poses;
    QString refusal; ///< not registered (fewer than 6 poses, coplanar, …): why; Save is off
    double freMm = 0.0, treMm = 0.0;
    int usedPoses = 0;
    double changeMm = 0.0, changeDeg = 0.0; ///< the new trackerToBase against the profile's
    double changeAtTipsMm = 0.0;             ///< how far that moves a tip at the poses' centroid
    double benchTimeS = 0.0;
};

/// Where a torque hold's reference value comes from (File → Calibrate → Torque).
struct TorqueCaptureIntent {
    enum class Reference {
        Simulated, ///< the simulator's reference sensor, the fixture set to fixtureNmm first
        Typed,     ///< typedNmm, read off the reference sensor by the operator
        File,      ///< the mean of a reference log's rows (`timeS,torqueNmm`) at filePath
    };
    Reference reference = Reference::Typed;
    double fixtureNmm = 0.0;
    double typedNmm = 0.0;
    QString filePath;
};

/// The torque calibration's captured pairs and their live fit (again after each change).
struct TorqueResultView {
    struct Pair {
        double counts = 0.0;            ///< the handle's raw Hall counts, the hold's mean
        double countsSpread = 0.0;      ///< their standard deviation over the hold
        double torqueNmm = 0.0;         ///< the reference, N·mm
        double torqueSpreadNmm = 0.0;   ///< NaN for a typed value
        double residualNmm = 0.0;       ///< fit − reference; NaN without a fit
        TorqueCaptureIntent::Reference reference = TorqueCaptureIntent::Reference::Typed;
    };
    std::vector<Pair> pairs;
    int degree = 2;
    bool fitted = false;          ///< the polynomial fitted and is monotonic over the range
    QString fitError;             ///< not fitted: why (too few pairs, not monotonic, …)
    QString refusal;              ///< the CLI's refusal, if any: Save is off
    double rmsNmm = 0.0, maxNmm = 0.0;
    double rangeFromNmm = 0.0, rangeToNmm = 0.0; ///< the fit at the counts range's ends
    double preloadNmm = 4.2;      ///< the tissue preload the range must cover
    std::vector<QPointF> curve;   ///< the fit: (counts, N·mm) over the range
};

} // namespace coil::ui
