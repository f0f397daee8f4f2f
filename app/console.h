// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "app/calibration/benchcalibration.h"
#include "app/runtime/controlloop.h"
#include "app/runtime/landmarkfile.h"

#include "core/model/balloon.h"
#include "core/model/kinematics.h"
#include "core/result.h"
#include "devices/benchprofile.h"
#include "ui/wizards/actuatorwizard.h"
#include "ui/panels/devicesetupdialog.h"
#include "ui/panels/landmarkimportdialog.h"
#include "ui/panels/measuredialog.h"
#include "ui/panels/sessionsdialog.h"
#include "ui/wizards/trackerwizard.h"
#include "app/runtime/measurement.h"
#include "app/calibration/torquecalibrate.h"
#include "ui/wizards/torquewizard.h"

#include <QElapsedTimer>
#include <QObject>
#include <QPointer>

#include <memory>
#include <optional>

namespace coil::ui {
class MainWindow;
struct RobotView;
} // namespace coil::ui

namespace coil::devices {
class IgtlServer;
struct IgtlLandmarks;
} // namespace coil::devices

namespace coil::app {

class SessionRecorder;

/// The robot as the core draws it from a snapshot: the nominal model at the set points.
ui::RobotView robotView(const LoopSample &sample, const BalloonModel &balloon, const Kinematics &kinematics);

/// The sample annulus shipped in resources/ (15 landmarks 5 mm apart), fitted to 500 points.
Result<FittedPath> loadSampleAnnulus();

/// The console's glue: owns the control thread, passes the window's intents to the loop
/// (queued, thread-bridging; the E-stop directly, as it is thread-safe) and the loop's
/// snapshots, messages and device states back to the window. GUI thread.
class ConsoleController : public QObject {
    Q_OBJECT
public:
    /// Checks the profile's model (the error names the field) before anything starts.
    /// `recorder` (not owned, may be null) records the session; it must outlive the console.
    static Result<std::unique_ptr<ConsoleController>> create(const devices::BenchProfile &profile,
                                                             std::uint64_t seed, ui::MainWindow &window,
                                                             SessionRecorder *recorder = nullptr);
    ~ConsoleController() override;

    /// Starts the control thread and, on it, the bench.
    void start();
    /// Quit without asking (SIGTERM, SIGINT, SIGHUP): stop and vent with the window up and
    /// the E-STOP live, record why, and close the window when the loop has stopped.
    void quitNow(const QString &why);
    /// The path to trace, in {B}: to the window and the loop.
    void setPath(const FittedPath &path);

    /// Where the bench profile came from (a file or a resource): a registration is saved
    /// into a copy of it.
    void setProfileSource(const QString &path) { m_profileSource = path; }
    /// File → Import landmarks: reads the file, shows the import dialog (points, coordinate
    /// system, registration) and, when the operator accepts, makes it the path. Bad files
    /// and unreachable paths are refused with a message naming them; nothing changes.
    void importLandmarks(const QString &path);
    /// Landmarks sent over OpenIGTLink (by 3D Slicer), offered as importLandmarks() offers a file's.
    void importSlicerLandmarks(const devices::IgtlLandmarks &landmarks);
    /// Makes landmarks (in the CT frame) the path, placed with `ctToBase`: fitted, checked
    /// against the workspace, then to the window and the loop. On error nothing changes;
    /// the message names the file.
    Status loadLandmarks(const std::string &source, anatomy::LandmarkSet landmarks, const Eigen::Affine3d &ctToBase);
    /// File → Import anatomy: reads the mesh or volume in the background (a job id drops
    /// stale results), registers it with the current CT → base and shows it.
    void importAnatomy(const QString &path);
    /// File → Measure implants: the dialog (one at a time). Photos are measured off the GUI
    /// thread; the newest request wins (a job id drops stale results). The last result is
    /// kept with the session's anchors and announced on the message channel.
    ui::MeasureDialog *openMeasureDialog();
    /// File → Set up devices: the profile's devices to edit, test one by one (each alone, on
    /// a worker thread, for a second) and save as a new profile. The running bench is left
    /// as it is.
    ui::DeviceSetupDialog *openDeviceSetup();
    /// File → Calibrate → Actuator… / Tracker…: the wizard (one of each at a time; not
    /// modal). Start and Cancel go to the loop (queued), its progress comes back from the
    /// mailbox; when a run is done the fit (calibrateActuator) or the registration
    /// (registerTracker, again on each exclusion) runs here, in milliseconds. Save as…
    /// writes a new profile (withActuatorCalibration / withTrackerToBase) atomically, never
    /// over the profile the console was started with.
    ui::ActuatorWizard *openActuatorCalibration();
    ui::TrackerWizard *openTrackerCalibration();
    /// File → Calibrate → Torque…: the wizard (one at a time; not modal). Capture asks the
    /// loop for a hold (ControlLoop::captureTorqueHold, queued; on the simulator with the
    /// fixture set first), the reference typed or read from a file here (readReferenceHold);
    /// the pairs are fitted here on every change (TorqueCalibration::fit, calibrateTorque:
    /// the CLI's checks). Save as… writes through calibrateTorqueAndSave, as the CLI, never
    /// over the profile the console was started with. Closing it takes the simulated handle
    /// out of the fixture.
    ui::TorqueWizard *openTorqueCalibration();
    /// File → Replay session: the session in a window of its own, beside the live console
    /// (whose E-stop and Esc stay live). A bad file is refused with a message naming it.
    ui::MainWindow *openReplay(const QString &path);
    const std::optional<MeasureResult> &lastMeasurement() const { return m_lastMeasurement; }
    /// Streams the robot and the plan to `server`'s clients (3D Slicer), and offers the
    /// landmarks they send under `landmarkDevice` (POINT or POLYDATA, Slicer's RAS) as an
    /// import, checked, registered and confirmed as a file's. `server` is not owned; null
    /// stops streaming.
    void setBroadcast(devices::IgtlServer *server, const std::string &landmarkDevice = "Annulus");
    /// A warning for the operator, in the message log.
    void warn(const std::string &cause, const std::string &text) { report(Severity::Warning, cause, text); }
    /// The CT → base registration in use (the profile's until the operator chooses another).
    const Eigen::Affine3d &ctToBase() const { return m_ctToBase; }
    /// The open import dialog, if any (for tests and for the window to keep on top).
    ui::LandmarkImportDialog *importDialog() const { return m_importDialog; }

    ControlLoop *loop() const { return m_control.loop(); }
    /// The robot as the core draws it from a snapshot: the nominal model at the set points.
    ui::RobotView robotFor(const LoopSample &sample) const;

private:
    ConsoleController(const devices::BenchProfile &profile, std::uint64_t seed, ui::MainWindow &window,
                      BalloonModel balloon, Kinematics kinematics, SessionRecorder *recorder);
    /// Into the session, at the newest snapshot's time.
    void record(const std::string &kind, const std::string &cause, const std::string &text, std::string data = {});
    void onSnapshot(const LoopSample &sample);
    /// The window asked to close: with the bench live, ask, then stop and vent with the
    /// window up and the E-STOP live, and close when the loop has stopped.
    void onQuitRequested();
    bool m_quitting = false;
    QPointer<QWidget> m_quitBox;
    bool m_loopStopped = false;
    /// Why a calibration cannot start now (empty: it can), from the last snapshot.
    QString calibrationBlockedReason(const LoopSample &sample) const;
    void acceptLandmarks(const QString &path, anatomy::LandmarkSet landmarks, const Eigen::Affine3d &ctToBase);
    /// Shows `landmarks` (read from `source`) in the import dialog; the path changes only if the operator accepts.
    void offerLandmarks(const QString &source, anatomy::LandmarkSet landmarks);
    void saveRegistration(const Eigen::Affine3d &ctToBase);
    void report(Severity severity, const std::string &cause, const std::string &text);
    /// Into the message log, stamped with the newest snapshot's session time.
    void post(Severity severity, const std::string &cause, const std::string &text);
    void startCalibration(const CalibrationRequest &request);
    void onCalibration(const CalibrationProgress &progress);
    /// The save, cancel and E-stop intents every calibration wizard has.
    void connectCalibrationWizard(ui::CalibrationWizard *wizard, CalibrationRequest::Kind kind);
    ui::CalibrationWizard *wizardFor(CalibrationRequest::Kind kind) const;
    void fitActuator(const CalibrationProgress &progress);
    /// The tracker's poses registered with the excluded ones left out, to the wizard.
    void registerTrackerPoses();
    void saveCalibration(CalibrationRequest::Kind kind, const QString &path);
    void onTorqueCapture(const TorqueCapture &capture);
    /// The captured pairs fitted at the wizard's degree, to the wizard.
    void fitTorquePairs();
    void saveTorqueCalibration(const QString &path);

    ui::MainWindow &m_window;
    SessionRecorder *m_recorder;
    BalloonModel m_balloon;
    Kinematics m_kinematics;
    ControlThread m_control;
    QString m_profileSource;
    Eigen::Affine3d m_ctToBase;
    QPointer<ui::LandmarkImportDialog> m_importDialog;
    std::uint64_t m_anatomyJob = 0;
    QString m_anatomyPath;      ///< the anatomy shown, read again for View → Anatomy in full detail
    bool m_anatomyFull = false; ///< every triangle, not reduced for display
    QPointer<ui::MeasureDialog> m_measureDialog;
    std::uint64_t m_measureJob = 0;
    std::optional<MeasureResult> m_lastMeasurement;
    MeasureRequest m_lastMeasureRequest;
    LoopSample m_lastSample; ///< the newest snapshot, for the session's anchors
    /// The folder of the sessions (the recording's, or the default one) and File → Sessions….
    QString sessionsFolder() const;
    void openSessions();
    /// Every kDiskCheckS: warns when the recording will fill its disk soon.
    void checkDiskSpace();
    static constexpr double kDiskCheckS = 30.0;
    static constexpr double kDiskRewarnS = 300.0;
    QElapsedTimer m_recordingClock;  ///< since the first disk check
    qint64 m_recordingBytesAtStart = -1;
    double m_lastDiskCheckS = -1e9, m_lastDiskWarningS = -1e9;
    QPointer<ui::SessionsDialog> m_sessionsDialog;
    devices::IgtlServer *m_broadcast = nullptr;
    QPointer<ui::DeviceSetupDialog> m_deviceSetup;
    devices::BenchProfile m_profile; ///< as the console was started: what a calibration starts from
    QPointer<ui::ActuatorWizard> m_actuatorWizard;
    QPointer<ui::TrackerWizard> m_trackerWizard;
    CalibrationProgress m_calibration;        ///< the newest progress read
    std::optional<CalibrationRequest::Kind> m_startedKind; ///< a start sent, its run not seen yet
    std::uint64_t m_ownedRun = 0;             ///< the run a wizard started (0: none)
    std::uint64_t m_fittedRun = 0;            ///< the run whose result was computed
    std::vector<BenchObservation> m_calibrationHolds; ///< that run's holds
    std::optional<ActuatorCalibration> m_actuatorResult;
    std::optional<TrackerRegistration> m_trackerResult;
    std::vector<bool> m_excludedPoses;
    QPointer<ui::TorqueWizard> m_torqueWizard;
    std::vector<ui::TorqueResultView::Pair> m_torquePairs; ///< captured, in order
    int m_torqueDegree = TorqueCalibration::defaultDegree;
    /// A capture asked for and not yet seen, with its reference when typed or from a file.
    std::optional<ui::TorqueCaptureIntent> m_pendingCapture;
    double m_pendingReferenceNmm = 0.0, m_pendingReferenceSpreadNmm = 0.0;
    std::uint64_t m_torqueCaptureSeen = 0; ///< the newest capture id read
    bool m_torqueCaptureAsked = false;     ///< a request sent, its capture not seen yet
};

} // namespace coil::app
