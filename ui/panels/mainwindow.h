// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "ui/scene/glprobe.h"

#include "core/model/kinematics.h"
#include "core/loopstate.h"

#include <Eigen/Core>

#include <QMainWindow>
#include <QPointer>

#include <deque>
#include <limits>
#include <vector>

class QAction;
class QDoubleSpinBox;
class QMenu;
class QMessageBox;
class QShortcut;
class QToolBar;
class QDockWidget;
class QLabel;
class QProgressBar;
class QSettings;
class QPushButton;
class QTableView;
class QTableWidget;

namespace coil::ui {

class GuideViewer;
class MessageLogModel;
class SceneView;
class StripChart;

/// What the console draws of the robot with a snapshot: computed by the app from the core.
struct RobotView {
    RobotShape shape;
    double maxPressureKPa = 100.0;
    int balloonsPerStack = 20;
};

/// The console's main window: the 3D view, the E-stop, docked panels (devices, pressure
/// and tip-error charts, procedure, messages) and the status bar. It renders value
/// snapshots and emits intents; it knows no device and no thread. GUI thread only.
class MainWindow : public QMainWindow {
    Q_OBJECT
public:
    explicit MainWindow(const GlProbe &probe, QWidget *parent = nullptr);
    ~MainWindow() override;
    /// The first show lays the panels out for the size asked for (QWidget's, otherwise).
    void setVisible(bool visible) override;

    SceneView *sceneView() const { return m_sceneView; }
    /// Help → User guide (F1): the guide's window, opened or brought to the front.
    GuideViewer *showUserGuide();
    StripChart *pressureChart() const { return m_pressureChart; }
    StripChart *errorChart() const { return m_errorChart; }
    StripChart *torqueChart() const { return m_torqueChart; }
    MessageLogModel *messages() const { return m_messages; }

    /// The bench the console is attached to (the profile's name), for the status bar.
    void setBenchDescription(const QString &text);
    /// The path being traced and its landmarks, in {B}, and the length of the curve it was
    /// resampled from (shown; the polygon through the points is shorter). Without it (NaN: a
    /// recorded path), the length of the closed spline through the path's own points.
    void setPath(const std::vector<Eigen::Vector3d> &pathMm, const std::vector<Eigen::Vector3d> &landmarksMm,
                 double curveLengthMm = std::numeric_limits<double>::quiet_NaN());
    /// A snapshot of the loop and the robot as the core computes it from that snapshot.
    void showSample(const LoopSample &sample, const RobotView &robot);
    void appendMessage(const LoopMessage &message);
    void setDevices(const std::vector<DeviceStatus> &devices);
    /// The control loop's timing over the last second (rateHz < 0: not measured yet), and
    /// its whole description for the tooltip.
    struct LoopTimingView {
        double rateHz = -1.0;
        double lateP99Ms = 0.0;
        std::uint64_t missedPerMinute = 0;
        QString details;
    };
    void setLoopTiming(const LoopTimingView &timing);
    /// An anatomy surface in {B} (CT-derived, registered), drawn translucent; empty clears.
    void setAnatomyMesh(const std::vector<Eigen::Vector3d> &verticesMm, const std::vector<std::uint32_t> &triangles);

    /// Makes this window a replay of a recorded session: `bar` (the transport) below the view,
    /// every control that would command a robot hidden or disabled, the E-stop and its Esc shortcut
    /// left to the live console (two application-wide Esc shortcuts would cancel out).
    void setReplayMode(QWidget *bar, const QString &session);
    bool isReplay() const { return m_replay; }
    /// The mode as the status bar names it, in the language of the moment.
    static QString modeName(LoopMode mode) { return modeText(mode); }
    /// The E-STOP button's place on the screen (empty when hidden): nothing may cover it.
    QRect emergencyStopRect() const;
    /// Closing was asked for while the bench is live: the console stops and vents first,
    /// then calls allowClose() and closes the window again.
    void allowClose() { m_closeAllowed = true; }
    /// The window stays up, E-STOP live, while the bench vents before quitting.
    void showQuitting(const QString &text);
    /// The window's place and its panels' layout as last left on a screen of this size
    /// (else 1280 × 800, or the screen where smaller, and the default layout). Before show().
    void restoreLayout(const QSettings &settings);
    /// Kept for the next session on a screen of this size.
    void saveLayout(QSettings &settings) const;
    /// View → Reset layout: every panel back in its first place and size for this window.
    void resetLayout();
    /// File → Export report is offered (a session to report, no report being made).
    void setExportReportEnabled(bool enabled);
    /// File → Sessions…: on where the console records (off in a replay).
    void setSessionsEnabled(bool enabled);
    /// The session time jumped (a replay was scrubbed): the message log and the tip's trail
    /// start afresh, and the next snapshot is drawn whatever its time.
    void timeJumped();

    LoopMode mode() const { return m_mode; }
    /// The session time of the newest snapshot shown: the time a message posted now is stamped with.
    Timestamp sessionTime() const { return m_haveSample ? m_lastSample.time : Timestamp{}; }
    /// The confirmation asked after a clearance refusal of the operator's own request, while
    /// it is open (null otherwise). Not modal: the E-stop stays live behind it.
    QMessageBox *clearanceConfirmation() const;
    /// The path's clearance classes as drawn and summarised now (one per path point).
    const std::vector<ClearanceClass> &clearanceClasses() const { return m_clearance; }
    /// Where the path is drawn now relative to how it was given: the stand-off.
    Eigen::Vector3d shownPathShiftMm() const { return m_clearanceShiftMm; }

    /// The jog step, mm per key press (changed with + and −).
    double jogStepMm() const { return kJogStepsMm[m_jogStep]; }
    /// The chamber step in expert mode, kPa per key press.
    static constexpr double kChamberStepKPa = 0.5;
    /// The jog a key gives now, in {B}: arrows sideways in the view's frame (across the
    /// tool), Page Up/Down along the tool. Zero for other keys.
    Eigen::Vector3d jogForKey(int key) const;

signals:
    void startTraceRequested();
    void pauseRequested();
    void resumeRequested();
    void emergencyStopRequested();
    void resetRequested();
    void manualRequested(bool on);
    void expertRequested(bool on);
    /// A jog key went down (its auto-repeat does not count): one step, then on while held.
    void jogStarted(const Eigen::Vector3d &stepMm);
    void jogStopped();
    /// Quit or the window's close while the bench may be live: the console decides.
    void quitRequested();
    void chamberStepRequested(int chamber, double deltaKPa);
    void goToTargetRequested(int target);
    /// The operator read a clearance refusal of their Start (or Go to target) and confirmed
    /// it in the dialog: the same, allowing contact with the tissue.
    void startTraceAllowingContactRequested();
    void goToTargetAllowingContactRequested(int target);
    /// The stand-off control: trace this far clear of the plate's swept volume (0: as drawn).
    void standOffRequested(double mm);
    /// The anchor procedure: the next step, Abort, and the simulated handle's turning.
    void procedureRequested(coil::ProcedureState to);
    void procedureAbortRequested();
    void ventRequested();
    void handleTurnRequested(bool turning);
    /// File → Import: the operator chose a file (the app reads it, off this window).
    void importLandmarksRequested(const QString &path);
    void importAnatomyRequested(const QString &path);
    /// File → Measure implants.
    void measureDialogRequested();
    /// File → Set up devices.
    void deviceSetupRequested();
    /// File → Calibrate → Actuator… and Tracker…: the wizards.
    void actuatorCalibrationRequested();
    void trackerCalibrationRequested();
    void torqueCalibrationRequested();
    /// File → Replay session: the operator chose a session file.
    void replaySessionRequested(const QString &path);
    /// File → Export report: the operator chose the folder the report's own folder goes in.
    void exportReportRequested(const QString &folder);
    /// File → Sessions…
    void sessionsRequested();
    /// View → Anatomy in full detail: every triangle of the file (true) or reduced for display.
    void anatomyDetailRequested(bool full);
    /// View → Language: the application now speaks `code` (the app keeps the choice).
    void languageChanged(const QString &code);

protected:
    void keyPressEvent(QKeyEvent *event) override;
    void keyReleaseEvent(QKeyEvent *event) override;
    void changeEvent(QEvent *event) override;
    void showEvent(QShowEvent *event) override;
    void resizeEvent(QResizeEvent *event) override;
    void closeEvent(QCloseEvent *event) override;
    bool eventFilter(QObject *watched, QEvent *event) override;

private:
    void buildMenus();
    void buildDocks();
    /// Every text that does not come from a snapshot, in the language of the moment: from
    /// the constructor, and again on each LanguageChange.
    void retranslate();
    /// The texts that come from the last snapshot, the path and the rates.
    void updateModelLabel(const LoopSample &sample);
    void updateSampleTexts();
    void updatePathText();
    /// The path's clearance classes, again when the swept volume, the margin or the shift
    /// has changed; the clearance line with them.
    void updateClearance(const LoopSample &s);
    void updateClearanceText();
    /// A clearance refusal after the operator's own Start or Go to target: ask whether to go on.
    void askToAllowContact(const LoopMessage &refusal);
    void updateJogStepText();
    void applyDefaultDockSizes();
    void settleLayout(QSize want);
    QString layoutKey() const;
    void fitToolBar();
    void fitEmergencyStopText(const QString &text);
    void fitProcedureButtons();
    void updateMessageDetail();
    void fitMessageColumns();
    void updateGoalProgress(const LoopSample &s);
    void updateActions();
    void updateModeIndicator();
    void updateProcedure(const LoopSample &s);
    void stopJogging();
    void lockForReplay();
    static QString modeText(LoopMode mode);
    static QString procedureText(ProcedureState state);
    static QString deviceStateText(const std::string &state);

    static constexpr double kJogStepsMm[] = {0.05, 0.1, 0.2, 0.5, 1.0};
    /// The E-stop column's width: the E-STOP square and the banners under it.
    static constexpr int kStopColumnWidth = 176;
    static_assert(kStopColumnWidth - 8 >= 150, "the E-STOP is at least 150 px square");
    /// saveState()'s version: a layout saved by a console with other panels is not restored.
    static constexpr int kLayoutVersion = 2;
    /// A window at least this tall shows the devices and the messages one above the other.
    static constexpr int kTallWindow = 900;

    SceneView *m_sceneView;
    QLabel *m_manualBanner;
    QLabel *m_estopBanner;
    QPushButton *m_estopButton;
    QPushButton *m_resetButton;
    QLabel *m_bench;
    QLabel *m_modeIndicator;
    QLabel *m_loopRate;
    QLabel *m_trackerRate;
    QLabel *m_fps;
    QLabel *m_sessionTime;
    QLabel *m_jogStepLabel;
    QLabel *m_modelLabel; ///< the adapted model beside the profile's, while it learns
    StripChart *m_pressureChart;
    StripChart *m_errorChart;
    StripChart *m_torqueChart;
    QDockWidget *m_torqueDock = nullptr;
    QDockWidget *m_procedureDock = nullptr;
    QDockWidget *m_devicesDock = nullptr;
    QDockWidget *m_pressureDock = nullptr;
    QDockWidget *m_errorDock = nullptr;
    QDockWidget *m_messageDock = nullptr;
    /// The procedure panel's captions, each with its source text (QT_TR_NOOP).
    std::vector<std::pair<QLabel *, const char *>> m_captions;
    bool m_docksSized = false;
    QByteArray m_defaultState;
    QByteArray m_restoredState;
    QMenu *m_panelsMenu = nullptr;
    QString m_layoutKey; ///< the settings group the layout was restored from
    int m_toolBarBesideWidth = -1; ///< the toolbar's width with its texts beside the icons (-1: to measure)
    QAction *m_resetLayout = nullptr;
    QLabel *m_messageDetail = nullptr;
    /// Where the goals bar's trace is: none yet, under way, paused (F6 resumes it), stopped
    /// short, done.
    enum class TraceProgress { None, Running, Paused, Stopped, Done };
    TraceProgress m_traceProgress = TraceProgress::None;
    QLabel *m_anchorLabel;
    QLabel *m_contactLabel;
    QLabel *m_implantedBanner;
    QPushButton *m_procedureNext;
    QPushButton *m_procedureAbort;
    QPushButton *m_turnHandle;
    ProcedureState m_procedureState = ProcedureState::Idle;
    coil::ProcedureState m_nextProcedureStep = ProcedureState::Ready;
    std::size_t m_anchorsShown = 0;
    MessageLogModel *m_messages;
    QTableView *m_messageView;
    QTableWidget *m_devices;
    QLabel *m_pathLabel;
    QProgressBar *m_progress;
    QLabel *m_stepLabel;
    QLabel *m_nextLabel;
    QLabel *m_tipLabel;
    QDoubleSpinBox *m_standOff = nullptr;
    QLabel *m_clearanceLabel = nullptr;
    std::vector<QPushButton *> m_targetButtons;
    QAction *m_start;
    QAction *m_pause;
    QAction *m_resume;
    QAction *m_manual;
    QAction *m_expert;
    QAction *m_vent;
    QAction *m_importLandmarks;
    QAction *m_importAnatomy;
    QAction *m_measure;
    QAction *m_deviceSetup;
    QMenu *m_calibrateMenu;
    QAction *m_calibrateActuator;
    QAction *m_calibrateTracker;
    QAction *m_calibrateTorque;
    QAction *m_replaySession;
    QAction *m_exportReport;
    QAction *m_sessions;
    QAction *m_anatomyFullDetail;
    QAction *m_quit;
    QAction *m_frontView;
    QAction *m_topView;
    QAction *m_alongView;
    QAction *m_resetView;
    QAction *m_userGuide;
    QPointer<GuideViewer> m_guide;
    QAction *m_keyboardHelp;
    QAction *m_about;
    QMenu *m_fileMenu;
    QMenu *m_viewMenu;
    QMenu *m_languageMenu;
    QMenu *m_helpMenu;
    std::vector<QAction *> m_languageActions;

    QWidget *m_stopColumn = nullptr;
    QToolBar *m_controlToolBar = nullptr;
    QMenu *m_controlMenu = nullptr;
    QLabel *m_replayBanner = nullptr;
    QToolBar *m_replayToolBar = nullptr;
    QString m_replaySessionName;
    bool m_replay = false;
    QString m_benchName;

    LoopSample m_lastSample;
    bool m_haveSample = false;
    LoopTimingView m_loopTiming;
    std::size_t m_landmarkCount = 0;
    std::vector<DeviceStatus> m_deviceStates;

    LoopMode m_mode = LoopMode::Idle;
    bool m_expertOn = false;
    int m_target = -1;
    int m_jogStep = 2;
    bool m_jogging = false;
    bool m_closeAllowed = false;
    ResumeKind m_resumable = ResumeKind::None;
    QLabel *m_quittingBanner = nullptr;
    /// Esc in any of the application's windows is the E-stop; dialogs open clear of the E-STOP.
    class EmergencyStopKeys *m_stopKeys = nullptr;
    bool m_framedPlate = false;
    Eigen::Vector3d m_toolAxis = Eigen::Vector3d::UnitZ();
    std::deque<Eigen::Vector3d> m_trail;
    Timestamp m_lastSceneUpdate{-std::chrono::seconds(1)};
    double m_pathLengthMm = 0.0; ///< the curve's, not the polygon's
    std::size_t m_pathPoints = 0;
    std::vector<Eigen::Vector3d> m_pathMm;
    /// The path's clearance, computed for the swept volume, margin and shift beside it.
    std::vector<ClearanceClass> m_clearance;
    SweptSurface m_clearanceTissue;
    double m_clearanceMarginMm = -1.0;
    Eigen::Vector3d m_clearanceShiftMm = Eigen::Vector3d::Zero();
    bool m_clearanceStale = true;
    double m_minClearanceMm = 0.0;
    bool m_plateTracked = false;
    /// The operator's last Start (−1) or Go to target (n), until the loop has answered it;
    /// a clearance refusal of it asks whether to allow contact.
    enum class Ask { None, Trace, Target };
    Ask m_ask = Ask::None;
    int m_askTarget = -1;
    QPointer<QMessageBox> m_clearanceBox;
};

} // namespace coil::ui
