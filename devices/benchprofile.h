// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "core/model/balloon.h"
#include "core/procedure/torquecalibration.h"
#include "core/model/kinematics.h"
#include "core/model/planner.h"
#include "core/result.h"

#include <Eigen/Geometry>

#include <QByteArray>
#include <QJsonObject>
#include <QString>

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace coil::devices {

/// Safety limits the control loop enforces (devices/README.md, "limits").
struct SafetyLimits {
    double maxPressureKPa = 100.0;          ///< set points are clamped to this ceiling
    double maxPressureRateKPaPerS = 80.0;   ///< per chamber, set points slew no faster
    double overPressureMarginKPa = 5.0;     ///< measured above ceiling + margin: SafeHold
    double trackerTimeoutMs = 100.0;        ///< older tip data stops automatic motion
    double heartbeatPeriodMs = 50.0;        ///< to the pump controller
    double goalTimeoutS = 4.0;              ///< a goal not reached in this time is skipped
    /// A tracker outage shorter than this resumes tracing by itself once the tip data has
    /// been fresh for 50 ms (three frames at 40 Hz, two at 20 Hz); a longer one waits for
    /// the operator. 0: always the operator.
    double trackerAutoResumeMs = 1000.0;
    /// Contact is sensed through the SBA's compliance: force ≈ stiffness × how far the
    /// plate holds the tip back from where the model puts it. Above the limit the manual
    /// goal backs off and jogs toward the plate are refused (tissue damage: 5.5 N).
    double maxContactForceN = 2.5;
    double contactStiffnessNPerMm = 0.25;
    /// Automatic motion (a trace, going to a target) keeps at least this far from the
    /// plate's surface over its observed motion; a path that comes closer is refused.
    double minTissueClearanceMm = 2.0;
};

/// The motile plate's anchor targets, in the plate's frame (z along its normal, toward the
/// robot), and how far before them the planner stops for the operator to take over.
struct PlateTargets {
    std::vector<Eigen::Vector3d> targetsMm{{12.0, 0.0, 0.0},
                                           {-6.0, 10.392304845413264, 0.0},
                                           {-6.0, -10.392304845413264, 0.0}}; ///< a 24 mm circle
    double standOffMm = 8.0; ///< from the mean plate: clear of its 8 mm stroke by 4 mm
};

/// The most pairs `torqueCalibration.pairsCountsNmm` holds.
inline constexpr std::size_t kMaxProfileTorquePairs = 1000;

/// The torque handle's calibration: Hall counts against a reference torque (an F/T sensor),
/// fitted by least squares. Without pairs the handle's own estimate is used.
struct TorqueCalibrationSpec {
    int degree = 2;
    std::vector<CalibrationPair> pairs;
};

/// The simulated plant: deliberately not the controller's nominal model.
struct SimPlantParams {
    std::array<double, 3> openEndCorrectionScale{1.04, 1.04, 1.04}; ///< plant c_i = nominal c_i × this
    std::array<double, 3> deflatedLengthScale{0.97, 0.97, 0.97};    ///< plant ℓ0,i = nominal ℓ0,i × this
    double chamberOffsetScale = 1.03;     ///< plant d = nominal d × this
    double stictionBelowKPa = 5.0;        ///< below this the films stick
    double stictionExponent = 2.5;        ///< how flat the curve is in that band
    double hysteresisMm = 2.0;            ///< play of the stack length at 0–5 kPa
    double hysteresisAboveMm = 0.15;      ///< and above
    double lengthTimeConstantS = 0.03;    ///< the stack follows its pressure this fast
};

struct SimPumpParams {
    double pidRateHz = 1000.0;
    double maxFlowUlPerS = 1200.0;
    double kp = 250.0;                ///< µL/s per kPa
    double ki = 600.0;                ///< µL/s per kPa·s
    double sensorNoiseKPa = 0.15;
    double chamberUlPerMm = 30.0;     ///< saline per mm of stack length
    double complianceUlPerKPa = 0.5;  ///< tubing and syringe
    double syringeUl = 5000.0;
    double watchdogMs = 500.0;
    double telemetryRateHz = 100.0;
    double ventRateKPaPerS = 20.0;
};

struct SimTrackerParams {
    double rateHz = 40.0;
    double noiseMm = 0.3;             ///< per axis, one sigma
    double orientationNoiseDeg = 0.2;
    /// A frame is reported this long after it was captured (the Aurora's is about a
    /// frame, 25 ms at 40 Hz).
    double latencyMs = 25.0;
    double missingProbability = 0.01;
};

struct SimPlateParams {
    Eigen::Vector3d centreMm{0.0, 0.0, 46.0}; ///< in {B}
    Eigen::Vector3d normal{0.0, 0.0, -1.0};   ///< toward the robot
    double strokeMm = 8.0;                    ///< peak to peak along the normal
    double beatsPerMinute = 60.0;
};

/// Contact between the tool tip and the plate: the silicone plate and the SBA's passive
/// compliance act as springs in series along the plate's normal, so that the contact force
/// is a result of where the robot pushes, not a setting. The SBA is stiffer along its axis
/// than across it (the balloons push; bending them sideways is soft).
struct SimContactParams {
    double plateStiffnessNPerMm = 0.6;
    double sbaAxialStiffnessNPerMm = 0.25;
    double sbaLateralStiffnessNPerMm = 0.12;
};

struct SimParams {
    SimPlantParams plant;
    SimPumpParams pump;
    SimTrackerParams tracker;
    SimPlateParams plate;
    SimContactParams contact;
    /// The tracker's true mounting, {T} in {B}; absent: the profile's trackerToBase is right.
    std::optional<Eigen::Isometry3d> trackerToBase;
};

/// Which driver plays a role ("pressure", "tracker", "torque", "stage"), with the
/// driver's own settings kept as given for it to read.
struct DeviceSpec {
    std::string driver;
    QJsonObject settings;
};

/// A bench: devices, calibration, limits, the nominal model and the simulated plant.
/// Documented field by field in devices/README.md.
struct BenchProfile {
    std::string name;
    RobotGeometry geometry;
    BalloonParams balloon;
    PlannerConfig planner;
    SafetyLimits limits;
    Eigen::Isometry3d trackerToBase = Eigen::Isometry3d::Identity();
    /// CT (LPS) to base: the landmark registration, rigid or with a uniform scale.
    /// Identity: the landmarks are in the base frame already.
    Eigen::Affine3d ctToBase = Eigen::Affine3d::Identity();
    std::string tipTool = "Tip";
    std::string referenceTool = "Plate";
    PlateTargets plate;
    TorqueCalibrationSpec torqueCalibration;
    std::map<std::string, DeviceSpec> devices;
    SimParams sim;
    /// Where the profile was read from (a file name, "the edited profile"), for messages.
    std::string source;
    /// The JSON the profile was read from, for the session file.
    QByteArray sourceJson;
};

/// The controller's nominal model of the robot, as the profile gives it.
struct NominalModel {
    BalloonModel balloon;
    Kinematics kinematics;
};
/// The error names the profile section ("balloon: …", "geometry: …").
Result<NominalModel> nominalModel(const BenchProfile &profile);

/// A rigid transform as the profile writes one: {"translationMm", "rotationQuaternionWxyz"}.
QJsonObject rigidTransformJson(const Eigen::Isometry3d &transform);

/// `profileJson` with the given top-level sections replaced (or added) and every other field
/// kept as it was; checked by parsing the result, so a profile that would not load is never
/// returned. For nested edits, change the original section and pass it whole. For saving a
/// calibration into a new profile.
Result<QByteArray> withSections(const QByteArray &profileJson, const QJsonObject &sections,
                                const std::string &source);

/// `profileJson` with its "ctToBase" section replaced by `ctToBase` (rotation, translation
/// and uniform scale); every other field is kept as it was. For saving a registration.
Result<QByteArray> withCtToBase(const QByteArray &profileJson, const Eigen::Affine3d &ctToBase,
                                const std::string &source);

/// Parses a profile. Every error names the source and the field:
/// "bench.json: limits.maxPressureKPa must be a number from 1 to 100, got 250".
Result<BenchProfile> parseBenchProfile(const QByteArray &json, const std::string &source);
/// Reads and parses a profile file or Qt resource (":/profiles/sim.json").
Result<BenchProfile> loadBenchProfile(const QString &path);

/// The default profile shipped in resources/profiles/sim.json.
inline const char *const kDefaultProfilePath = ":/profiles/sim.json";

} // namespace coil::devices
