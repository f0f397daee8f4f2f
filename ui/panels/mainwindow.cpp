// SPDX-License-Identifier: BSD-3-Clause
#include "ui/panels/mainwindow.h"
#include "ui/panels/guideviewer.h"

#include "ui/figures/figurestyle.h"
#include "ui/language.h"
#include "ui/theme.h"
#include "ui/panels/emergencystopkeys.h"
#include "ui/panels/messagelog.h"
#include "ui/scene/scenecontroller.h"
#include "ui/scene/sceneview.h"
#include "ui/panels/stripchart.h"

#include "core/path/closedspline.h"

#include <QAction>
#include <QCloseEvent>
#include <QActionGroup>
#include <QApplication>
#include <QDockWidget>
#include <QEvent>
#include <QDoubleSpinBox>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QIcon>
#include <QKeyEvent>
#include <QKeySequence>
#include <QLayout>
#include <QLabel>
#include <QFileDialog>
#include <QMenuBar>
#include <QSignalBlocker>
#include <QTimer>
#include <QMessageBox>
#include <QProgressBar>
#include <QPushButton>
#include <QShortcut>
#include <QStyle>
#include <QStatusBar>
#include <QTableView>
#include <QTableWidget>
#include <QToolBar>
#include <QToolButton>
#include <QSettings>
#include <QScreen>
#include <QScrollArea>
#include <QScrollBar>
#include <QVBoxLayout>

#include <array>
#include <cmath>
#include <limits>

namespace coil::ui {

namespace {

constexpr std::size_t kTrailSamples = 240; // 4 s of snapshots at 60 Hz

QIcon icon(const char *name)
{
    return QIcon(QStringLiteral(":/icons/%1.svg").arg(QLatin1String(name)));
}

/// A panel at least as tall as its lines need at its width. A dock asks its content for a
/// minimum size but never for a height at a width, so a word-wrapped line (the procedure's
/// "Next" in E-stop, wrapping into two) was squeezed into one line's height, its two lines
/// drawn over each other. Whenever the layout or the width changes, the minimum height
/// follows the layout's height for that width.
class FittingPanel : public QWidget {
public:
    using QWidget::QWidget;

protected:
    bool event(QEvent *event) override
    {
        const bool handled = QWidget::event(event);
        if (event->type() == QEvent::LayoutRequest || event->type() == QEvent::Resize)
            fitHeight();
        return handled;
    }

private:
    void fitHeight()
    {
        if (!layout() || !layout()->hasHeightForWidth())
            return;
        const int needed = layout()->totalHeightForWidth(width());
        if (needed > 0 && needed != minimumHeight())
            setMinimumHeight(needed);
    }
};

/// A banner of the E-stop column: word-wrapped in the column's fixed width, and never given
/// less height than its lines need there (a box layout in a main window squeezed it). A text
/// "HEAD — the rest" shows its head large and the rest small under it: whole, the Spanish
/// manual-contact banner was 300 px tall and grew a 768 px window past the screen.
class Banner : public QLabel {
public:
    explicit Banner(QWidget *parent) : QLabel(parent) { setWordWrap(true); }
    QSize minimumSizeHint() const override { return {0, heightForWidth(width() > 0 ? width() : 160)}; }
    void setBannerText(const QString &text)
    {
        const qsizetype dash = text.indexOf(QStringLiteral(" — "));
        if (dash < 0) {
            setText(text);
            return;
        }
        setText(QStringLiteral("%1<div style=\"font-size:9pt; font-weight:600\">%2</div>")
                    .arg(text.left(dash).toHtmlEscaped(), text.mid(dash + 3).toHtmlEscaped()));
    }
};

void setBannerText(QLabel *banner, const QString &text)
{
    static_cast<Banner *>(banner)->setBannerText(text);
}

QLabel *valueLabel(QWidget *parent)
{
    auto *label = new QLabel(parent);
    label->setProperty("role", QStringLiteral("value"));
    label->setWordWrap(true);
    return label;
}

QString modeColor(LoopMode mode)
{
    switch (mode) {
    case LoopMode::Idle: return QStringLiteral("background:#3d4651; color:#e8edf2;");
    case LoopMode::Auto: return QStringLiteral("background:#1f8f4a; color:#ffffff;");
    case LoopMode::Manual: return QStringLiteral("background:#ffb020; color:#1b2027;");
    case LoopMode::Hold: return QStringLiteral("background:#2d5f9a; color:#ffffff;");
    case LoopMode::SafeHold: return QStringLiteral("background:#e0701b; color:#ffffff;");
    case LoopMode::EStop: return QStringLiteral("background:#c8171f; color:#ffffff;");
    }
    return {};
}

/// v as it is shown with `decimals` places: rounded first, so that −0.04 reads 0.0, not −0.0.
double shown(double v, int decimals)
{
    const double scale = std::pow(10.0, decimals);
    return std::round(v * scale) / scale + 0.0;
}

Eigen::Vector3d toEigen(const QVector3D &v)
{
    return {v.x(), v.y(), v.z()};
}

} // namespace

MainWindow::MainWindow(const GlProbe &probe, QWidget *parent)
    : QMainWindow(parent)
    , m_sceneView(new SceneView(probe, this))
    , m_manualBanner(new Banner(this))
    , m_estopBanner(new Banner(this))
    , m_estopButton(new QPushButton(this))
    , m_resetButton(new QPushButton(icon("reset"), QString(), this))
    , m_bench(new QLabel(this))
    , m_modeIndicator(new QLabel(this))
    , m_loopRate(new QLabel(this))
    , m_trackerRate(new QLabel(this))
    , m_fps(new QLabel(this))
    , m_sessionTime(new QLabel(this))
    , m_jogStepLabel(new QLabel(this))
    , m_modelLabel(new QLabel(this))
{
    setWindowIcon(icon("coilpilot"));
    setObjectName(QStringLiteral("mainWindow"));
    setFocusPolicy(Qt::StrongFocus);

    // The centre: the 3D view, and beside it the E-stop column that nothing can hide. The
    // banners (manual contact, E-stop latched, an anchor in, quitting, replay) sit in that
    // column under the E-STOP: over the view they pushed it down each time one came or went.
    auto *central = new QWidget(this);
    auto *row = new QHBoxLayout(central);
    row->setContentsMargins(0, 0, 0, 0);
    row->addWidget(m_sceneView, 1);
    m_stopColumn = new QWidget(central);
    m_stopColumn->setObjectName(QStringLiteral("stopColumn"));
    m_stopColumn->setFixedWidth(kStopColumnWidth); // the E-STOP's place never follows a text
    auto *stopColumn = new QVBoxLayout(m_stopColumn);
    stopColumn->setContentsMargins(4, 4, 4, 4);
    stopColumn->setSpacing(4);
    auto banner = [this](QLabel *label, const char *name) {
        label->setParent(m_stopColumn);
        label->setObjectName(QLatin1String(name));
        label->setAlignment(Qt::AlignCenter);
        label->setWordWrap(true);
        label->hide();
        return label;
    };
    m_implantedBanner = new Banner(this);
    m_quittingBanner = new Banner(this);
    m_estopButton->setObjectName(QStringLiteral("emergencyStop"));
    m_estopButton->setFocusPolicy(Qt::NoFocus);
    m_estopButton->setFixedSize(kStopColumnWidth - 8, kStopColumnWidth - 8);
    m_resetButton->setObjectName(QStringLiteral("resetEmergencyStop"));
    m_resetButton->setFocusPolicy(Qt::NoFocus);
    stopColumn->addWidget(m_estopButton);
    stopColumn->addWidget(m_resetButton);
    stopColumn->addWidget(banner(m_estopBanner, "estopBanner"));
    stopColumn->addWidget(banner(m_quittingBanner, "quittingBanner"));
    stopColumn->addWidget(banner(m_manualBanner, "manualBanner"));
    stopColumn->addWidget(banner(m_implantedBanner, "implantedBanner"));
    stopColumn->addStretch(1);
    row->addWidget(m_stopColumn);
    setCentralWidget(central);
    // On press, not on release: an E-stop must not wait for the finger to lift.
    connect(m_estopButton, &QPushButton::pressed, this, &MainWindow::emergencyStopRequested);
    connect(m_resetButton, &QPushButton::clicked, this, &MainWindow::resetRequested);
    // Esc is the E-stop in every window of the application, not only in this one.
    m_stopKeys = new EmergencyStopKeys(this, [this] { return emergencyStopRect(); }, this);
    m_stopKeys->watchStopPlace(m_stopColumn);
    connect(m_stopKeys, &EmergencyStopKeys::emergencyStop, this, &MainWindow::emergencyStopRequested);

    buildMenus();
    buildDocks();
    for (QDockWidget *d : {m_procedureDock, m_devicesDock, m_messageDock, m_pressureDock, m_errorDock, m_torqueDock})
        m_panelsMenu->addAction(d->toggleViewAction());

    m_modeIndicator->setObjectName(QStringLiteral("modeIndicator"));
    m_bench->setObjectName(QStringLiteral("benchLabel"));
    m_loopRate->setObjectName(QStringLiteral("loopRate"));
    m_trackerRate->setObjectName(QStringLiteral("trackerRate"));
    m_sessionTime->setObjectName(QStringLiteral("sessionTime"));
    m_fps->setObjectName(QStringLiteral("framesPerSecond"));
    m_modelLabel->setObjectName(QStringLiteral("adaptedModel"));
    m_modelLabel->hide(); // until the model's adaptation has learnt something
    statusBar()->addWidget(m_modeIndicator);
    statusBar()->addWidget(m_bench, 1);
    statusBar()->addPermanentWidget(m_jogStepLabel);
    statusBar()->addPermanentWidget(m_modelLabel);
    statusBar()->addPermanentWidget(m_loopRate);
    statusBar()->addPermanentWidget(m_trackerRate);
    statusBar()->addPermanentWidget(m_fps);
    statusBar()->addPermanentWidget(m_sessionTime);
    if (!m_sceneView->isAvailable())
        m_fps->hide(); // no frames to count (the view's place says why)
    m_sessionTime->setText(QStringLiteral("00:00"));
    retranslate();
    updateActions();
}

MainWindow::~MainWindow() = default;

void MainWindow::buildMenus()
{
    // Actions, in the toolbar and the menus; their texts come from retranslate().
    m_start = new QAction(icon("start"), QString(), this);
    m_start->setShortcut(QKeySequence(Qt::Key_F5));
    m_pause = new QAction(icon("pause"), QString(), this);
    m_pause->setShortcut(QKeySequence(Qt::Key_Space));
    m_resume = new QAction(icon("resume"), QString(), this);
    m_resume->setShortcut(QKeySequence(Qt::Key_F6));
    m_manual = new QAction(icon("manual"), QString(), this);
    m_manual->setCheckable(true);
    m_manual->setShortcut(QKeySequence(Qt::Key_M));
    m_expert = new QAction(this);
    m_expert->setCheckable(true);
    m_expert->setShortcut(QKeySequence(Qt::Key_X));
    m_start->setObjectName(QStringLiteral("startTrace"));
    m_pause->setObjectName(QStringLiteral("pause"));
    m_resume->setObjectName(QStringLiteral("resume"));
    m_manual->setObjectName(QStringLiteral("manual"));
    m_expert->setObjectName(QStringLiteral("expert"));
    connect(m_start, &QAction::triggered, this, [this] {
        m_ask = Ask::Trace; // a clearance refusal of this asks the operator
        emit startTraceRequested();
    });
    connect(m_pause, &QAction::triggered, this, &MainWindow::pauseRequested);
    connect(m_resume, &QAction::triggered, this, &MainWindow::resumeRequested);
    connect(m_manual, &QAction::triggered, this, [this](bool on) { emit manualRequested(on); });
    connect(m_expert, &QAction::triggered, this, [this](bool on) { emit expertRequested(on); });

    QToolBar *tools = addToolBar(QString());
    m_controlToolBar = tools;
    tools->setObjectName(QStringLiteral("controlToolBar"));
    tools->setMovable(false);
    tools->setIconSize(QSize(28, 28));
    tools->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
    tools->addAction(m_start);
    tools->addAction(m_pause);
    tools->addAction(m_resume);
    tools->addSeparator();
    tools->addAction(m_manual); // expert mode (X) is in the Control menu: the toolbar has no room at 1024 px
    tools->addSeparator();
    auto view = [this, tools](const char *iconName, CameraRig::Preset preset) {
        QAction *a = tools->addAction(icon(iconName), QString());
        a->setEnabled(m_sceneView->isAvailable());
        connect(a, &QAction::triggered, this, [this, preset] { m_sceneView->showPreset(preset); });
        return a;
    };
    m_frontView = view("view-front", CameraRig::Preset::Front);
    m_topView = view("view-top", CameraRig::Preset::Top);
    m_alongView = view("view-tool", CameraRig::Preset::AlongTool);
    // The views by their icons (named in the tooltip and the View menu; fitToolBar()): with
    // their texts the German toolbar ran past 1024 px and "Along tool" went into the overflow.

    m_fileMenu = menuBar()->addMenu(QString());
    m_fileMenu->setObjectName(QStringLiteral("fileMenu"));
    m_importLandmarks = m_fileMenu->addAction(QString(), this, [this] {
        const QString path = QFileDialog::getOpenFileName(
            this, tr("Import landmarks"), QString(),
            tr("Landmarks (*.mrk.json *.json *.fcsv *.vtp *.vtk *.csv *.txt *.xyz);;All files (*)"));
        if (!path.isEmpty())
            emit importLandmarksRequested(path);
    });
    m_importLandmarks->setObjectName(QStringLiteral("importLandmarks"));
    m_importLandmarks->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_L));
    m_importAnatomy = m_fileMenu->addAction(QString(), this, [this] {
        const QString path = QFileDialog::getOpenFileName(
            this, tr("Import anatomy"), QString(),
            tr("Meshes and CT volumes (*.stl *.ply *.obj *.vtp *.vtk *.nrrd *.nhdr *.mha *.mhd *.nii *.nii.gz);;"
               "All files (*)"));
        if (!path.isEmpty())
            emit importAnatomyRequested(path);
    });
    m_importAnatomy->setObjectName(QStringLiteral("importAnatomy"));
    m_fileMenu->addSeparator();
    m_measure = m_fileMenu->addAction(QString(), this, &MainWindow::measureDialogRequested);
    m_measure->setObjectName(QStringLiteral("measureImplants"));
    m_deviceSetup = m_fileMenu->addAction(QString(), this, &MainWindow::deviceSetupRequested);
    m_deviceSetup->setObjectName(QStringLiteral("deviceSetup"));
    // One wizard per kind of bench calibration (the torque handle's joins them here).
    m_calibrateMenu = m_fileMenu->addMenu(QString());
    m_calibrateMenu->setObjectName(QStringLiteral("calibrateMenu"));
    m_calibrateActuator = m_calibrateMenu->addAction(QString(), this, &MainWindow::actuatorCalibrationRequested);
    m_calibrateActuator->setObjectName(QStringLiteral("calibrateActuator"));
    m_calibrateTracker = m_calibrateMenu->addAction(QString(), this, &MainWindow::trackerCalibrationRequested);
    m_calibrateTracker->setObjectName(QStringLiteral("calibrateTracker"));
    m_calibrateTorque = m_calibrateMenu->addAction(QString(), this, &MainWindow::torqueCalibrationRequested);
    m_calibrateTorque->setObjectName(QStringLiteral("calibrateTorque"));
    m_replaySession = m_fileMenu->addAction(QString(), this, [this] {
        const QString path = QFileDialog::getOpenFileName(this, tr("Replay session"), QString(),
                                                          tr("CoilPilot sessions (*.coilsession);;All files (*)"));
        if (!path.isEmpty())
            emit replaySessionRequested(path);
    });
    m_replaySession->setObjectName(QStringLiteral("replaySession"));
    m_replaySession->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_O));
    m_exportReport = m_fileMenu->addAction(QString(), this, [this] {
        const QString folder = QFileDialog::getExistingDirectory(this, tr("Export report into"));
        if (!folder.isEmpty())
            emit exportReportRequested(folder);
    });
    m_exportReport->setObjectName(QStringLiteral("exportReport"));
    m_exportReport->setEnabled(false);
    m_sessions = m_fileMenu->addAction(QString(), this, &MainWindow::sessionsRequested);
    m_sessions->setObjectName(QStringLiteral("sessions"));
    m_sessions->setEnabled(false);
    m_fileMenu->addSeparator();
    m_quit = m_fileMenu->addAction(QString(), this, &QWidget::close);
    m_quit->setShortcut(QKeySequence::Quit);
    m_controlMenu = menuBar()->addMenu(QString());
    m_controlMenu->setObjectName(QStringLiteral("controlMenu"));
    m_controlMenu->addActions({m_start, m_pause, m_resume, m_manual, m_expert});
    m_controlMenu->addSeparator();
    m_vent = m_controlMenu->addAction(QString(), this, &MainWindow::ventRequested);
    m_vent->setObjectName(QStringLiteral("vent"));
    m_viewMenu = menuBar()->addMenu(QString());
    m_viewMenu->setObjectName(QStringLiteral("viewMenu"));
    m_viewMenu->addActions({m_frontView, m_topView, m_alongView});
    m_resetView = m_viewMenu->addAction(QString(), m_sceneView, &SceneView::frameScene);
    m_resetView->setShortcut(QKeySequence(Qt::Key_Home));
    m_resetView->setEnabled(m_sceneView->isAvailable());
    // A CT mesh is reduced for display on import; this draws every triangle instead, where
    // the machine can afford it (the status bar's frames per second say what it costs).
    m_anatomyFullDetail = m_viewMenu->addAction(QString(), this, &MainWindow::anatomyDetailRequested);
    m_anatomyFullDetail->setObjectName(QStringLiteral("anatomyFullDetail"));
    m_anatomyFullDetail->setCheckable(true);
    m_anatomyFullDetail->setEnabled(false);
    m_viewMenu->addSeparator();
    m_panelsMenu = m_viewMenu->addMenu(QString());
    m_panelsMenu->setObjectName(QStringLiteral("panelsMenu"));
    m_resetLayout = m_viewMenu->addAction(QString(), this, &MainWindow::resetLayout);
    m_resetLayout->setObjectName(QStringLiteral("resetLayout"));
    m_viewMenu->addSeparator();
    // Each language by its own name, so that one can find one's way back from any of them.
    m_languageMenu = m_viewMenu->addMenu(QString());
    m_languageMenu->setObjectName(QStringLiteral("languageMenu"));
    auto *languageGroup = new QActionGroup(this);
    for (const Language &language : languages()) {
        QAction *a = m_languageMenu->addAction(language.name);
        a->setObjectName(QStringLiteral("language_") + language.code);
        a->setCheckable(true);
        a->setChecked(language.code == currentLanguage());
        languageGroup->addAction(a);
        connect(a, &QAction::triggered, this, [this, code = language.code] {
            if (applyLanguage(code))
                emit languageChanged(code);
        });
        m_languageActions.push_back(a);
    }
    m_helpMenu = menuBar()->addMenu(QString());
    m_helpMenu->setObjectName(QStringLiteral("helpMenu"));
    // Not modal, like every box the live console opens: the E-stop, the view and the
    // messages stay live behind it (and it opens clear of the E-STOP).
    auto showBox = [this](const char *name, QMessageBox::Icon icon, const QString &title, const QString &text) {
        auto *box = new QMessageBox(icon, title, text, QMessageBox::Ok, this);
        box->setObjectName(QLatin1String(name));
        box->setAttribute(Qt::WA_DeleteOnClose);
        box->setWindowModality(Qt::NonModal);
        box->show();
    };
    m_userGuide = m_helpMenu->addAction(QString(), this, [this] { showUserGuide(); });
    m_userGuide->setObjectName(QStringLiteral("userGuideAction"));
    m_userGuide->setShortcut(QKeySequence::HelpContents); // F1
    m_userGuide->setShortcutContext(Qt::ApplicationShortcut);
    m_keyboardHelp = m_helpMenu->addAction(QString(), this, [this, showBox] {
        showBox("keyboardHelp", QMessageBox::Information, tr("Keyboard"),
                                 tr("<table>"
                                    "<tr><td><b>Esc</b></td><td>E-stop, from any state</td></tr>"
                                    "<tr><td><b>F5 / Space / F6</b></td><td>start, pause, resume tracing</td></tr>"
                                    "<tr><td><b>M</b></td><td>manual contact on or off</td></tr>"
                                    "<tr><td><b>← → ↑ ↓</b></td><td>jog the tip across the tool, in the view's frame</td></tr>"
                                    "<tr><td><b>Page Up / Down</b></td><td>jog along the tool, toward / away from the tissue</td></tr>"
                                    "<tr><td><b>+ / −</b></td><td>jog step larger / smaller</td></tr>"
                                    "<tr><td><b>X</b>, then <b>Q/A W/S E/D</b></td><td>expert: chamber 1, 2, 3 up / down</td></tr>"
                                    "</table><p>Motion stops when the key is released or the window loses focus.</p>"));
    });
    m_keyboardHelp->setObjectName(QStringLiteral("keyboardHelpAction"));
    m_about = m_helpMenu->addAction(QString(), this, [this, showBox] {
        showBox("aboutBox", QMessageBox::NoIcon, tr("About CoilPilot"),
                tr("<b>CoilPilot %1</b><p>Bench console for a soft robotic catheter "
                   "that implants coiled anchors into the beating heart.</p>")
                    .arg(QApplication::applicationVersion()));
    });
}

GuideViewer *MainWindow::showUserGuide()
{
    if (!m_guide) {
        m_guide = new GuideViewer(this);
        m_guide->setAttribute(Qt::WA_DeleteOnClose);
    }
    m_guide->show();
    m_guide->raise();
    m_guide->activateWindow();
    return m_guide;
}

void MainWindow::retranslate()
{
    setWindowTitle(m_replay ? tr("CoilPilot — replay of %1").arg(m_replaySessionName) : tr("CoilPilot"));
    fitEmergencyStopText(tr("E-STOP", "the emergency stop button: large, at most two short lines"));
    m_estopButton->setToolTip(tr("Stop every pump now (Esc), from any state"));
    setBannerText(m_estopBanner, tr("E-STOP — pumps stopped and latched · make the bench safe, then Reset E-stop"));

    m_start->setText(tr("&Start tracing"));
    m_pause->setText(tr("&Pause"));
    m_resume->setText(tr("&Resume"));
    m_manual->setText(tr("&Manual contact"));
    m_expert->setText(tr("E&xpert: chambers"));
    m_controlToolBar->setWindowTitle(tr("Control"));
    m_frontView->setText(tr("Front"));
    m_topView->setText(tr("Top"));
    m_alongView->setText(tr("Along tool"));
    m_fileMenu->setTitle(tr("&File"));
    m_importLandmarks->setText(tr("Import &landmarks…"));
    m_importAnatomy->setText(tr("Import &anatomy…"));
    m_measure->setText(tr("&Measure implants…"));
    m_deviceSetup->setText(tr("Set up &devices…"));
    m_calibrateMenu->setTitle(tr("&Calibrate"));
    m_calibrateActuator->setText(tr("&Actuator…"));
    m_calibrateActuator->setToolTip(tr("Sweep the chambers with the tip tracked and fit the balloon constants "
                                       "(the paper's Fig. 3c)"));
    m_calibrateTracker->setText(tr("&Tracker…"));
    m_calibrateTracker->setToolTip(tr("Move through poses and register the tracker to the robot (trackerToBase)"));
    m_calibrateTorque->setText(tr("T&orque…"));
    m_calibrateTorque->setToolTip(tr("Capture the handle's counts against a reference torque and fit the "
                                     "counts-to-torque calibration"));
    m_replaySession->setText(tr("&Replay session…"));
    m_exportReport->setText(tr("&Export report…"));
    m_sessions->setText(tr("Sess&ions…"));
    m_exportReport->setToolTip(tr("A page of the session's figures (HTML, PNG, SVG and JSON) in a folder of its own"));
    m_quit->setText(m_replay ? tr("&Close replay") : tr("&Quit"));
    m_controlMenu->setTitle(tr("&Control"));
    m_vent->setText(tr("&Vent chambers"));
    m_vent->setToolTip(tr("Every chamber to zero at the controller's safe rate (the robot at rest)"));
    m_viewMenu->setTitle(tr("&View"));
    m_resetView->setText(tr("&Reset view"));
    m_panelsMenu->setTitle(tr("&Panels"));
    m_resetLayout->setText(tr("Re&set layout"));
    m_resetLayout->setToolTip(tr("Every panel back, in its first place and size for this screen"));
    m_anatomyFullDetail->setText(tr("Anatomy in &full detail"));
    m_anatomyFullDetail->setToolTip(tr("Draw every triangle of the anatomy mesh (the frames per second in the status "
                                       "bar show what it costs); off: reduced for display on import"));
    m_languageMenu->setTitle(tr("&Language"));
    for (QAction *a : m_languageActions)
        a->setChecked(a->objectName() == QStringLiteral("language_") + currentLanguage());
    m_helpMenu->setTitle(tr("&Help"));
    m_userGuide->setText(tr("&User guide"));
    m_keyboardHelp->setText(tr("&Keyboard"));
    m_about->setText(tr("&About CoilPilot"));

    for (const auto &[label, source] : m_captions)
        label->setText(tr(source));
    for (std::size_t i = 0; i < m_targetButtons.size(); ++i) {
        // Its number, as the view labels the target and the messages name it.
        m_targetButtons[i]->setText(QLocale().toString(int(i + 1)));
        m_targetButtons[i]->setToolTip(tr("Close the loop on projected target %1, then contact by keyboard").arg(i + 1));
    }
    m_standOff->setPrefix(tr("stand-off "));
    m_standOff->setSuffix(tr(" mm"));
    m_standOff->setSpecialValueText(tr("stand-off: as drawn"));
    m_standOff->setToolTip(tr("Trace this far clear of the plate's swept volume: the path moves along the plate's "
                              "normal at Start (0: as drawn)"));
    fitProcedureButtons();
    m_procedureAbort->setText(tr("Abort"));
    m_procedureAbort->setToolTip(tr("Stop the procedure: SAFE HOLD, no motion until checked again"));
    m_turnHandle->setText(tr("Turn handle (sim)"));
    m_turnHandle->setToolTip(tr("On the simulated bench: the operator's hands turning the delivery handle"));
    m_devices->setHorizontalHeaderLabels({tr("Device"), tr("State"), tr("Detail")});
    m_procedureDock->setWindowTitle(tr("Procedure"));
    m_devicesDock->setWindowTitle(tr("Devices"));
    m_pressureDock->setWindowTitle(tr("Chamber pressures"));
    m_errorDock->setWindowTitle(tr("Tip error"));
    m_torqueDock->setWindowTitle(tr("Handle torque"));
    m_messageDock->setWindowTitle(tr("Messages"));
    m_pressureChart->setTexts(tr("kPa"), {tr("set 1"), tr("set 2"), tr("set 3"), tr("chamber 1"), tr("chamber 2"),
                                          tr("chamber 3")},
                              tr("dashed: set point"));
    m_errorChart->setTexts(tr("mm"), {tr("tip error")});
    m_torqueChart->setTexts(tr("N·mm"), {tr("torque"), tr("preload"), tr("expected peak")});
    m_messages->retranslate();
    updateMessageDetail();
    fitMessageColumns();
    if (m_replayBanner) {
        setBannerText(m_replayBanner,
                      tr("REPLAY — %1 · a recorded session: nothing here moves the robot").arg(m_replaySessionName));
        m_replayToolBar->setWindowTitle(tr("Replay"));
    }

    if (m_haveSample)
        updateGoalProgress(m_lastSample); // its "paused", "stopped", "done" in the new language
    updatePathText();
    updateClearanceText();
    updateJogStepText();
    updateModeIndicator();
    setBenchDescription(m_benchName);
    setLoopTiming(m_loopTiming);
    setDevices(m_deviceStates);
    updateSampleTexts();
}

void MainWindow::buildDocks()
{
    auto dock = [this](const char *name, QWidget *content, Qt::DockWidgetArea area) {
        auto *d = new QDockWidget(this);
        d->setObjectName(QLatin1String(name));
        // Closable too: View → Panels brings each back, View → Reset layout all of them.
        d->setFeatures(QDockWidget::DockWidgetMovable | QDockWidget::DockWidgetFloatable
                       | QDockWidget::DockWidgetClosable);
        d->setWidget(content);
        addDockWidget(area, d);
        return d;
    };

    // Procedure: the path, the current step, the next action, the targets.
    auto *procedure = new FittingPanel(this);
    auto *grid = new QGridLayout(procedure);
    grid->setVerticalSpacing(4); // eleven rows: at 768 px every pixel is the messages'
    auto caption = [this, procedure](const char *source) {
        auto *label = new QLabel(procedure);
        label->setProperty("role", QStringLiteral("caption"));
        m_captions.emplace_back(label, source);
        return label;
    };
    m_pathLabel = valueLabel(procedure);
    m_pathLabel->setObjectName(QStringLiteral("pathSummary"));
    m_progress = new QProgressBar(procedure);
    m_progress->setObjectName(QStringLiteral("goalProgress"));
    m_progress->setFormat(QStringLiteral("%v / %m"));
    m_stepLabel = valueLabel(procedure);
    m_stepLabel->setObjectName(QStringLiteral("stepLabel"));
    m_nextLabel = valueLabel(procedure);
    m_nextLabel->setObjectName(QStringLiteral("nextLabel"));
    m_tipLabel = valueLabel(procedure);
    m_tipLabel->setObjectName(QStringLiteral("tipLabel"));
    m_tipLabel->setWordWrap(false);
    grid->addWidget(caption(QT_TR_NOOP("Path")), 0, 0);
    grid->addWidget(m_pathLabel, 0, 1);
    // The path's clearance from the plate's swept volume, in the view's colours, and the
    // stand-off a trace keeps from it.
    m_clearanceLabel = valueLabel(procedure);
    m_clearanceLabel->setObjectName(QStringLiteral("pathClearance"));
    m_clearanceLabel->setTextFormat(Qt::RichText);
    m_standOff = new QDoubleSpinBox(procedure);
    m_standOff->setObjectName(QStringLiteral("standOff"));
    m_standOff->setRange(0.0, 50.0);
    m_standOff->setSingleStep(0.5);
    m_standOff->setDecimals(1);
    m_standOff->setKeyboardTracking(false); // one request per value, not per digit typed
    // Typed into, then the keys go back to the window (jogging, E-stop).
    m_standOff->setFocusPolicy(Qt::ClickFocus);
    connect(m_standOff, &QDoubleSpinBox::valueChanged, this, [this](double mm) {
        m_clearanceStale = true;
        if (m_haveSample)
            updateClearance(m_lastSample);
        emit standOffRequested(mm);
    });
    connect(m_standOff, &QDoubleSpinBox::editingFinished, this, [this] { setFocus(); });
    // The clearance on a line of its own, the stand-off under it: beside each other, every new
    // clearance text changed the panel's least width, and the E-STOP moved with it.
    grid->addWidget(caption(QT_TR_NOOP("Clearance")), 1, 0);
    auto *clearanceColumn = new QVBoxLayout;
    clearanceColumn->addWidget(m_clearanceLabel);
    clearanceColumn->addWidget(m_standOff, 0, Qt::AlignLeft);
    grid->addLayout(clearanceColumn, 1, 1);
    grid->addWidget(caption(QT_TR_NOOP("Goals")), 2, 0);
    grid->addWidget(m_progress, 2, 1);
    grid->addWidget(caption(QT_TR_NOOP("Step")), 3, 0);
    grid->addWidget(m_stepLabel, 3, 1);
    grid->addWidget(caption(QT_TR_NOOP("Next")), 4, 0);
    grid->addWidget(m_nextLabel, 4, 1);
    grid->addWidget(caption(QT_TR_NOOP("Tip")), 5, 0);
    grid->addWidget(m_tipLabel, 5, 1);
    auto *targets = new QHBoxLayout;
    for (int i = 0; i < 3; ++i) {
        auto *b = new QPushButton(icon("target"), QString(), procedure);
        b->setObjectName(QStringLiteral("goToTarget%1").arg(i + 1));
        b->setFocusPolicy(Qt::NoFocus);
        connect(b, &QPushButton::clicked, this, [this, i] {
            m_ask = Ask::Target;
            m_askTarget = i;
            emit goToTargetRequested(i);
        });
        targets->addWidget(b);
        m_targetButtons.push_back(b);
    }
    grid->addWidget(caption(QT_TR_NOOP("Go to target")), 6, 0);
    grid->addLayout(targets, 6, 1);

    // The anchor procedure: where it is, the one next step it allows, Abort.
    m_anchorLabel = valueLabel(procedure);
    m_anchorLabel->setObjectName(QStringLiteral("anchorStep"));
    m_contactLabel = valueLabel(procedure);
    m_contactLabel->setObjectName(QStringLiteral("contactState"));
    m_procedureNext = new QPushButton(procedure);
    m_procedureNext->setObjectName(QStringLiteral("procedureNext"));
    m_procedureNext->setFocusPolicy(Qt::NoFocus);
    connect(m_procedureNext, &QPushButton::clicked, this, [this] {
        m_ask = Ask::None; // the procedure's own refusals are not asked about
        emit procedureRequested(m_nextProcedureStep);
    });
    m_procedureAbort = new QPushButton(procedure);
    m_procedureAbort->setObjectName(QStringLiteral("procedureAbort"));
    m_procedureAbort->setFocusPolicy(Qt::NoFocus);
    connect(m_procedureAbort, &QPushButton::clicked, this, &MainWindow::procedureAbortRequested);
    m_turnHandle = new QPushButton(procedure);
    m_turnHandle->setObjectName(QStringLiteral("turnHandle"));
    m_turnHandle->setFocusPolicy(Qt::NoFocus);
    // Turns while held, as the real handle does under the operator's hands.
    connect(m_turnHandle, &QPushButton::pressed, this, [this] { emit handleTurnRequested(true); });
    connect(m_turnHandle, &QPushButton::released, this, [this] { emit handleTurnRequested(false); });
    // The one next step on a row of its own, as wide as its widest text in the language
    // (retranslate): the panel's width, and the E-STOP beside it, stay put from step to step.
    auto *actions = new QHBoxLayout;
    actions->addWidget(m_turnHandle, 2);
    actions->addWidget(m_procedureAbort, 1);
    grid->addWidget(caption(QT_TR_NOOP("Anchor")), 7, 0);
    grid->addWidget(m_anchorLabel, 7, 1);
    grid->addWidget(caption(QT_TR_NOOP("Contact")), 8, 0);
    grid->addWidget(m_contactLabel, 8, 1);
    grid->addWidget(m_procedureNext, 9, 1);
    grid->addLayout(actions, 10, 1);
    grid->setRowStretch(11, 1);
    m_procedureDock = dock("procedureDock", procedure, Qt::RightDockWidgetArea);

    m_devices = new QTableWidget(0, 3, this);
    m_devices->setObjectName(QStringLiteral("devicesTable"));
    m_devices->horizontalHeader()->setStretchLastSection(true);
    m_devices->verticalHeader()->hide();
    m_devices->setEditTriggers(QAbstractItemView::NoEditTriggers);
    m_devices->setFocusPolicy(Qt::NoFocus);
    m_devices->setWordWrap(false);
    m_devices->horizontalHeader()->setSectionResizeMode(0, QHeaderView::ResizeToContents);
    m_devices->horizontalHeader()->setSectionResizeMode(1, QHeaderView::ResizeToContents);
    // The detail column takes the rest; a longer detail than it holds is whole in its tooltip.
    m_devices->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    m_devicesDock = dock("devicesDock", m_devices, Qt::RightDockWidgetArea);

    // The series' names and units come from retranslate().
    // The report's figures' colours (ui/figures/figurestyle.h): each chamber keeps its colour.
    // The set points dashed in each chamber's colour, unnamed in the legend (the chart's title
    // says what dashed is): six names did not fit the dock at 1280 px ("cham…").
    m_pressureChart = new StripChart({{style::chamberColour(0), true, false},
                                      {style::chamberColour(1), true, false},
                                      {style::chamberColour(2), true, false},
                                      {style::chamberColour(0), false},
                                      {style::chamberColour(1), false},
                                      {style::chamberColour(2), false}},
                                     0.0, 100.0, 15.0, this);
    m_pressureChart->setObjectName(QStringLiteral("pressureChart"));
    m_errorChart = new StripChart({{style::kError, false}}, 0.0, 2.0, 15.0, this);
    m_errorChart->setObjectName(QStringLiteral("errorChart"));
    m_torqueChart = new StripChart({{style::kTorque, false},
                                    {style::kGrey, true},
                                    {style::kContact, true}},
                                   0.0, 5.0, 15.0, this);
    m_torqueChart->setObjectName(QStringLiteral("torqueChart"));
    m_pressureDock = dock("pressureDock", m_pressureChart, Qt::BottomDockWidgetArea);
    m_errorDock = dock("errorDock", m_errorChart, Qt::BottomDockWidgetArea);
    m_torqueDock = dock("torqueDock", m_torqueChart, Qt::BottomDockWidgetArea);
    splitDockWidget(m_pressureDock, m_errorDock, Qt::Horizontal);
    // Tip error and torque share a place: the torque comes forward while the handle works.
    tabifyDockWidget(m_errorDock, m_torqueDock);
    m_errorDock->raise();

    // Messages: the log, and under it the chosen message (else the newest) whole, wrapped:
    // a line of the log is cut at the panel's edge.
    auto *messages = new QWidget(this);
    auto *messageColumn = new QVBoxLayout(messages);
    messageColumn->setContentsMargins(0, 0, 0, 0);
    messageColumn->setSpacing(2);
    m_messages = new MessageLogModel(this);
    m_messageView = new QTableView(messages);
    m_messageView->setObjectName(QStringLiteral("messageLog"));
    m_messageView->setModel(m_messages);
    m_messageView->horizontalHeader()->setStretchLastSection(true);
    // The time and the level as wide as they can be (retranslate()); the message the rest.
    m_messageView->verticalHeader()->hide();
    m_messageView->setFocusPolicy(Qt::NoFocus);
    m_messageView->setSelectionBehavior(QAbstractItemView::SelectRows);
    m_messageView->setSelectionMode(QAbstractItemView::SingleSelection);
    m_messageView->setWordWrap(false);
    // Two lines of it in view, the rest scrolled to: the log's rows keep their room.
    auto *detailArea = new QScrollArea(messages);
    detailArea->setObjectName(QStringLiteral("messageDetailArea"));
    detailArea->setWidgetResizable(true);
    detailArea->setFrameShape(QFrame::NoFrame);
    detailArea->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    detailArea->setFocusPolicy(Qt::NoFocus); // the keys stay the window's: jogging, the E-stop
    m_messageDetail = new QLabel(detailArea);
    m_messageDetail->setObjectName(QStringLiteral("messageDetail"));
    m_messageDetail->setWordWrap(true);
    m_messageDetail->setTextInteractionFlags(Qt::TextSelectableByMouse);
    m_messageDetail->setFocusPolicy(Qt::NoFocus);
    m_messageDetail->setTextFormat(Qt::PlainText); // a message's "<" is text
    m_messageDetail->setAlignment(Qt::AlignLeft | Qt::AlignTop);
    detailArea->setWidget(m_messageDetail);
    m_messageDetail->ensurePolished(); // in the style sheet's font
    detailArea->setFixedHeight(2 * m_messageDetail->fontMetrics().lineSpacing() + 6);
    messageColumn->addWidget(m_messageView, 1);
    messageColumn->addWidget(detailArea);
    connect(m_messageView->selectionModel(), &QItemSelectionModel::currentRowChanged, this,
            [this] { updateMessageDetail(); });
    m_messageDock = dock("messageDock", messages, Qt::RightDockWidgetArea);

    // The side column runs the window's height (the procedure, the devices, the messages);
    // the charts sit under the view alone.
    setCorner(Qt::TopRightCorner, Qt::RightDockWidgetArea);
    setCorner(Qt::BottomRightCorner, Qt::RightDockWidgetArea);
}

void MainWindow::setBenchDescription(const QString &text)
{
    m_benchName = text;
    m_bench->setText(m_replay && !text.isEmpty() ? tr("%1 (recorded)").arg(text) : text);
}

void MainWindow::setAnatomyMesh(const std::vector<Eigen::Vector3d> &verticesMm,
                                const std::vector<std::uint32_t> &triangles)
{
    if (SceneController *scene = m_sceneView->scene()) {
        scene->setAnatomyMesh(verticesMm, triangles);
        m_sceneView->frameScene();
        m_anatomyFullDetail->setEnabled(scene->hasAnatomy() && !m_replay);
    }
}

void MainWindow::setPath(const std::vector<Eigen::Vector3d> &pathMm, const std::vector<Eigen::Vector3d> &landmarksMm,
                         double curveLengthMm)
{
    m_pathPoints = pathMm.size();
    m_pathMm = pathMm;
    m_clearance.assign(pathMm.size(), ClearanceClass::Clear);
    m_clearanceShiftMm.setZero();
    m_clearanceStale = true;
    m_landmarkCount = landmarksMm.size();
    if (std::isfinite(curveLengthMm)) {
        m_pathLengthMm = curveLengthMm;
    } else {
        // Through points equally spaced on a smooth curve, the spline is that curve to far
        // below the 0.1 mm shown; the polygon cuts every bend short.
        const auto spline = ClosedSpline::fit(pathMm);
        m_pathLengthMm = spline ? spline.value().lengthMm() : closedPathSpacing(pathMm).perimeterMm;
    }
    updatePathText();
    m_progress->setRange(0, int(pathMm.size()));
    m_progress->setValue(0);
    m_progress->setFormat(QStringLiteral("%v / %m"));
    m_traceProgress = TraceProgress::None;
    updateActions();
    if (SceneController *scene = m_sceneView->scene()) {
        scene->setPath(pathMm, landmarksMm);
        m_sceneView->frameScene();
    }
    if (m_haveSample)
        updateClearance(m_lastSample);
    else
        updateClearanceText();
}

void MainWindow::updateClearance(const LoopSample &s)
{
    // Where the path is traced: while a trace is under way, where the loop moved it; before
    // one, where Start would move it at the stand-off set here.
    Eigen::Vector3d shift = Eigen::Vector3d::Zero();
    const bool tracing = (s.mode == LoopMode::Auto && s.target < 0) || s.mode == LoopMode::Hold;
    if (tracing || m_replay)
        shift = s.pathShiftMm;
    else if (s.tissue.valid && m_standOff->value() > 0.0 && !m_pathMm.empty())
        shift = s.tissue.normal * standOffShiftMm(s.tissue, m_pathMm, m_standOff->value());
    const bool plateChanged = s.plateValid != m_plateTracked;
    m_plateTracked = s.plateValid;
    if (!m_clearanceStale && s.tissueMarginMm == m_clearanceMarginMm && (shift - m_clearanceShiftMm).norm() < 0.01
        && !sweptSurfaceMoved(s.tissue, m_clearanceTissue, 0.05)) {
        if (plateChanged)
            updateClearanceText();
        return;
    }
    m_clearanceStale = false;
    m_clearanceTissue = s.tissue;
    m_clearanceMarginMm = s.tissueMarginMm;
    m_clearanceShiftMm = shift;
    m_clearance = ui::pathClearanceClasses(s.tissue, m_pathMm, shift, s.tissueMarginMm);
    m_minClearanceMm = std::numeric_limits<double>::infinity();
    if (s.tissue.valid)
        for (const auto &p : m_pathMm)
            m_minClearanceMm = std::min(m_minClearanceMm, clearanceMm(s.tissue, p + shift));
    updateClearanceText();
}

void MainWindow::updateClearanceText()
{
    if (!m_clearanceLabel)
        return;
    QString text;
    QString tooltip;
    bool warn = false;
    if (m_pathPoints == 0) {
        text = tr("no path");
    } else if (!m_clearanceTissue.valid) {
        text = m_plateTracked ? tr("watching the plate…") : tr("unchecked: no plate");
        warn = !m_plateTracked;
    } else {
        std::array<int, 3> counts{};
        for (ClearanceClass c : m_clearance)
            ++counts[c == ClearanceClass::Clear ? 0 : c == ClearanceClass::WithinMargin ? 1 : 2];
        // A swatch of the view's colour before each count: the line is the view's legend.
        auto swatch = [](ClearanceClass c, const QString &what) {
            return QStringLiteral("<span style=\"color:%1\">■</span>&nbsp;%2").arg(clearanceColor(c).name(),
                                                                                  what.toHtmlEscaped());
        };
        const QString clear = counts[1] == 0 && counts[2] == 0
                                  ? tr("clear by %L1 mm").arg(shown(m_minClearanceMm, 1), 0, 'f', 1)
                                  : tr("%L1 clear").arg(counts[0]);
        const QString near = tr("%L1 within %L2 mm").arg(counts[1]).arg(m_clearanceMarginMm, 0, 'f', 1);
        const QString inside = tr("%L1 inside").arg(counts[2]);
        // One short line beside the stand-off (the worst there is), every class in the tooltip.
        text = counts[2] > 0   ? swatch(ClearanceClass::Inside, inside)
               : counts[1] > 0 ? swatch(ClearanceClass::WithinMargin, near)
                               : swatch(ClearanceClass::Clear, clear);
        tooltip = swatch(ClearanceClass::Clear, clear) + QStringLiteral("<br>")
                  + swatch(ClearanceClass::WithinMargin, near) + QStringLiteral("<br>")
                  + swatch(ClearanceClass::Inside, inside);
        warn = counts[1] > 0 || counts[2] > 0;
    }
    m_clearanceLabel->setText(text);
    m_clearanceLabel->setToolTip(tooltip);
    const QString severity = warn ? QStringLiteral("warning") : QString();
    if (m_clearanceLabel->property("severity").toString() != severity) {
        m_clearanceLabel->setProperty("severity", severity);
        m_clearanceLabel->style()->unpolish(m_clearanceLabel);
        m_clearanceLabel->style()->polish(m_clearanceLabel);
    }
}

QMessageBox *MainWindow::clearanceConfirmation() const
{
    return m_clearanceBox.data();
}

void MainWindow::askToAllowContact(const LoopMessage &refusal)
{
    if (m_replay || m_ask == Ask::None)
        return; // not the answer to a request made here
    const Ask ask = m_ask;
    const int target = m_askTarget;
    m_ask = Ask::None;
    if (m_clearanceBox)
        m_clearanceBox->close();
    const bool trace = ask == Ask::Trace;
    auto *box = new QMessageBox(QMessageBox::Warning, tr("Too close to the tissue"),
                                trace ? tr("Tracing was refused: the path comes too close to the plate's swept volume. "
                                           "Trace anyway, allowing contact?")
                                      : tr("Going to target %1 was refused: it is too close to the plate's swept "
                                           "volume. Go anyway, allowing contact?")
                                            .arg(target + 1),
                                QMessageBox::Yes | QMessageBox::Cancel, this);
    box->setObjectName(QStringLiteral("clearanceConfirmation"));
    box->setInformativeText(QString::fromStdString(refusal.text));
    box->button(QMessageBox::Yes)->setText(trace ? tr("Trace anyway") : tr("Go anyway"));
    box->setDefaultButton(QMessageBox::Cancel);
    box->setEscapeButton(QMessageBox::Cancel);
    box->setAttribute(Qt::WA_DeleteOnClose);
    // Not modal: the E-stop, the view and the messages stay live behind it.
    box->setWindowModality(Qt::NonModal);
    connect(box, &QMessageBox::buttonClicked, this, [this, box, trace, target](QAbstractButton *button) {
        if (box->standardButton(button) != QMessageBox::Yes)
            return;
        if (trace)
            emit startTraceAllowingContactRequested();
        else
            emit goToTargetAllowingContactRequested(target);
    });
    // A message box takes Esc for its escape button before the application's shortcut sees
    // it: in front of the console, Esc must still be the E-stop.
    box->installEventFilter(this);
    m_clearanceBox = box;
    box->show();
}

bool MainWindow::eventFilter(QObject *watched, QEvent *event)
{
    if (watched == m_clearanceBox.data()
        && (event->type() == QEvent::ShortcutOverride || event->type() == QEvent::KeyPress)
        && static_cast<QKeyEvent *>(event)->key() == Qt::Key_Escape) {
        if (event->type() == QEvent::KeyPress && !m_replay)
            emit emergencyStopRequested();
        event->accept();
        return true;
    }
    return QMainWindow::eventFilter(watched, event);
}

void MainWindow::updatePathText()
{
    if (m_pathPoints == 0) {
        m_pathLabel->setText(tr("no path"));
        return;
    }
    m_pathLabel->setText(tr("%L1 landmarks, %L2 points, %L3 mm")
                             .arg(m_landmarkCount)
                             .arg(m_pathPoints)
                             .arg(m_pathLengthMm, 0, 'f', 1));
}

void MainWindow::updateJogStepText()
{
    m_jogStepLabel->setText(tr("step %L1 mm").arg(jogStepMm(), 0, 'f', 2));
}

QString MainWindow::modeText(LoopMode mode)
{
    switch (mode) {
    case LoopMode::Idle: return tr("IDLE");
    case LoopMode::Auto: return tr("AUTO");
    case LoopMode::Manual: return tr("MANUAL");
    case LoopMode::Hold: return tr("HOLD");
    case LoopMode::SafeHold: return tr("SAFE HOLD");
    case LoopMode::EStop: return tr("E-STOP");
    }
    return {};
}

QString MainWindow::procedureText(ProcedureState state)
{
    using S = ProcedureState;
    switch (state) {
    case S::Idle: return tr("Idle", "anchor procedure state");
    case S::Ready: return tr("Ready", "anchor procedure state");
    case S::Planned: return tr("Planned", "anchor procedure state");
    case S::Load: return tr("Load", "anchor procedure state");
    case S::Navigate: return tr("Navigate", "anchor procedure state");
    case S::Contact: return tr("Contact", "anchor procedure state");
    case S::Implant: return tr("Implant", "anchor procedure state");
    case S::Verify: return tr("Verify", "anchor procedure state");
    case S::Done: return tr("Done", "anchor procedure state");
    case S::SafeHold: return tr("Safe hold", "anchor procedure state");
    }
    return {};
}

QString MainWindow::deviceStateText(const std::string &state)
{
    if (state == "disconnected")
        return tr("disconnected");
    if (state == "connected")
        return tr("connected");
    if (state == "streaming")
        return tr("streaming");
    if (state == "fault")
        return tr("fault");
    return QString::fromStdString(state);
}

void MainWindow::updateProcedure(const LoopSample &s)
{
    using S = ProcedureState;
    const bool entered = s.procedureState != m_procedureState;
    m_procedureState = s.procedureState;
    if (entered)
        updateActions();
    const int anchor = s.anchor + 1;
    const bool allIn = int(s.anchorsMm.size()) >= s.anchorsPlanned;
    QString next;
    bool enabled = true;
    switch (s.procedureState) {
    case S::Idle: m_nextProcedureStep = S::Ready; next = tr("Check bench"); break;
    case S::Ready: m_nextProcedureStep = S::Planned; next = tr("Plan anchors"); break;
    case S::Planned: m_nextProcedureStep = S::Load; next = tr("Load anchor 1"); break;
    case S::Load:
        m_nextProcedureStep = S::Navigate;
        next = tr("Navigate");
        enabled = s.preloadReached;
        break;
    case S::Navigate: m_nextProcedureStep = S::Contact; next = tr("Navigating…"); enabled = false; break;
    case S::Contact:
        m_nextProcedureStep = S::Implant;
        next = tr("Implant");
        enabled = s.contactHeld;
        break;
    case S::Implant: m_nextProcedureStep = S::Verify; next = tr("Turn the handle…"); enabled = false; break;
    case S::Verify:
        m_nextProcedureStep = allIn ? S::Done : S::Load;
        next = allIn ? tr("Finish") : tr("Load anchor %1").arg(anchor + 1);
        break;
    case S::Done: m_nextProcedureStep = S::Planned; next = tr("New run"); break;
    case S::SafeHold: m_nextProcedureStep = S::Ready; next = tr("Check bench"); break;
    }
    m_procedureNext->setText(next);
    m_procedureNext->setEnabled(enabled);
    m_procedureAbort->setEnabled(s.procedureState != S::Idle && s.procedureState != S::SafeHold
                                 && s.procedureState != S::Done);
    const bool handleStep = s.procedureState == S::Load || s.procedureState == S::Implant;
    if (!handleStep && m_turnHandle->isDown()) {
        // The step ended under the finger: the hands stop (the button's own release will not
        // come for a button no longer down).
        m_turnHandle->setDown(false);
        emit handleTurnRequested(false);
    }
    m_turnHandle->setEnabled(handleStep);

    QString where = procedureText(s.procedureState);
    if (s.anchor >= 0 && s.procedureState != S::Done)
        where = tr("%1 of %2 → target %3 · %4").arg(anchor).arg(s.anchorsPlanned).arg(s.anchorTarget + 1).arg(where);
    else if (s.procedureState == S::Done)
        where = tr("Done · anchors implanted: %1").arg(s.anchorsMm.size());
    if (s.procedureState == S::Load)
        where += s.preloadReached ? tr(" · preload reached") : tr(" · %L1 N·mm").arg(s.torqueNmm, 0, 'f', 2);
    m_anchorLabel->setText(where);
    // The same decision Implant takes: contact over the last beat, its largest force.
    m_contactLabel->setText(!s.plateValid ? tr("plate not tracked")
                            : s.contactHeld ? tr("in contact · about %L1 N").arg(s.beatPeakForceN, 0, 'f', 2)
                                            : tr("%L1 mm clear").arg(s.plateGapMm, 0, 'f', 1));
    m_contactLabel->setProperty("severity", s.contactHeld ? QStringLiteral("ok") : QString());

    // The torque plot while the handle matters, and a clear event when an anchor is in.
    if (entered && handleStep && m_torqueDock)
        m_torqueDock->raise();
    if (s.anchorsMm.size() > m_anchorsShown) {
        m_implantedBanner->setText(tr("ANCHOR %1 IMPLANTED").arg(s.anchorsMm.size()));
        m_implantedBanner->show();
        QTimer::singleShot(4000, m_implantedBanner, &QWidget::hide);
    }
    m_anchorsShown = s.anchorsMm.size();
}

void MainWindow::showSample(const LoopSample &s, const RobotView &robot)
{
    const bool changed = s.mode != m_mode || s.expertChambers != m_expertOn || s.target != m_target
                         || s.resumable != m_resumable;
    m_mode = s.mode;
    m_resumable = s.resumable;
    m_expertOn = s.expertChambers;
    m_target = s.target;
    if (changed) {
        if (m_mode != LoopMode::Manual)
            stopJogging();
        if (m_mode == LoopMode::Auto)
            m_ask = Ask::None; // the request went
        if ((m_mode == LoopMode::EStop || m_mode == LoopMode::SafeHold) && m_clearanceBox)
            m_clearanceBox->close(); // whatever it asked is moot now
        updateModeIndicator();
        updateActions();
    }
    m_toolAxis = robot.shape.toolTip.rotation.col(2);

    const double t = seconds(s.time);
    m_pressureChart->addSample(t, {s.setpointKPa(0), s.setpointKPa(1), s.setpointKPa(2), s.measuredKPa(0),
                                   s.measuredKPa(1), s.measuredKPa(2)});
    if (s.haveGoal)
        m_errorChart->addSample(t, {s.errorMm});
    m_torqueChart->addSample(t, {s.torqueNmm, m_procedureState == ProcedureState::Load ? s.preloadNmm : std::nan(""),
                                 m_procedureState == ProcedureState::Implant ? s.expectedPeakNmm : std::nan("")});
    m_lastSample = s;
    m_haveSample = true;
    updateClearance(s);
    updateSampleTexts(); // the procedure panel with it
    updateGoalProgress(s);
    for (std::size_t i = 0; i < m_targetButtons.size(); ++i)
        m_targetButtons[i]->setEnabled(i < s.projectedTargetsMm.size() && s.procedureState != ProcedureState::Implant
                                       && (m_mode == LoopMode::Idle || m_mode == LoopMode::Hold
                                           || m_mode == LoopMode::Manual));
    lockForReplay();

    if (s.tipValid) {
        m_trail.push_back(s.tipMm);
        while (m_trail.size() > kTrailSamples)
            m_trail.pop_front();
    }
    SceneController *scene = m_sceneView->scene();
    if (scene && s.time - m_lastSceneUpdate >= std::chrono::milliseconds(33)) {
        m_lastSceneUpdate = s.time; // 30 Hz is what the eye needs; the renderer gets the rest
        scene->setRobot(robot.shape, s.measuredKPa, robot.maxPressureKPa, robot.balloonsPerStack);
        scene->setGoal(s.haveGoal, s.goalMm);
        scene->setMeasuredTip(s.tipValid, s.tipMm);
        scene->setTrail({m_trail.begin(), m_trail.end()});
        scene->setPlate(s.plateValid, s.plateToBase, s.targetsMm, s.projectedTargetsMm, s.target);
        scene->setSweptVolume(s.tissue);
        scene->setPathClearance(m_clearance, m_clearanceShiftMm);
        if (scene->anchorCount() != int(s.anchorsMm.size()) || !s.anchorsMm.empty())
            scene->setAnchors(s.anchorsMm);
        if (s.plateValid && !m_framedPlate) {
            m_framedPlate = true; // the plate came into the bounds: frame everything once more
            m_sceneView->frameScene();
        }
    }
    const Eigen::Vector3d tip = robot.shape.toolTip.positionMm;
    m_sceneView->setToolPose(QVector3D(float(tip.x()), float(tip.y()), float(tip.z())),
                             QVector3D(float(m_toolAxis.x()), float(m_toolAxis.y()), float(m_toolAxis.z())));

}

void MainWindow::updateGoalProgress(const LoopSample &s)
{
    // The trace's goals while it runs; all of them once it is done ("trace done" comes with
    // the last goal's index); where it stopped, said so, after a pause, an E-stop or a hold.
    // A new trace counts from its own first goal.
    const bool tracing = s.mode == LoopMode::Auto && s.target < 0;
    const bool lastGoal = s.goalIndex + 1 >= s.goalCount;
    if (tracing && !(m_traceProgress == TraceProgress::Done && lastGoal)) // not a snapshot older than "done"
        m_traceProgress = TraceProgress::Running;
    else if (m_traceProgress == TraceProgress::Running || m_traceProgress == TraceProgress::Paused)
        m_traceProgress = s.mode == LoopMode::Hold && s.resumable == ResumeKind::Trace ? TraceProgress::Paused
                                                                                        : TraceProgress::Stopped;
    if (s.goalCount > 0 && m_progress->maximum() != int(s.goalCount))
        m_progress->setMaximum(int(s.goalCount));
    const int done = m_traceProgress == TraceProgress::Done ? m_progress->maximum()
                     : m_traceProgress == TraceProgress::None ? 0
                                                              : int(std::min(s.goalIndex, s.goalCount));
    m_progress->setValue(done);
    switch (m_traceProgress) {
    case TraceProgress::None:
    case TraceProgress::Running: m_progress->setFormat(QStringLiteral("%v / %m")); break;
    case TraceProgress::Paused: m_progress->setFormat(tr("%v / %m · paused")); break;
    case TraceProgress::Stopped: m_progress->setFormat(tr("%v / %m · stopped")); break;
    case TraceProgress::Done: m_progress->setFormat(tr("%v / %m · done")); break;
    }
}

void MainWindow::updateModelLabel(const LoopSample &s)
{
    m_modelLabel->setVisible(s.modelAdapted);
    if (!s.modelAdapted)
        return;
    // Relative to the profile's, which is what it corrects: c as a factor, ℓ0 as a shift.
    m_modelLabel->setText(tr("model c ×%L1 ×%L2 ×%L3")
                              .arg(s.modelGain.x(), 0, 'f', 2)
                              .arg(s.modelGain.y(), 0, 'f', 2)
                              .arg(s.modelGain.z(), 0, 'f', 2));
    QString tip = tr("The controller's model as learnt from the tracked tip (planner.adaptation), beside the "
                     "profile's:");
    for (int i = 0; i < 3; ++i)
        tip += QLatin1Char('\n')
               + tr("chamber %1: open-end correction c ×%L2 of the profile's, deflated length ℓ0 %3%L4 mm")
                     .arg(i + 1)
                     .arg(s.modelGain[i], 0, 'f', 3)
                     .arg(s.modelShiftMm[i] < 0 ? QStringLiteral("−") : QStringLiteral("+"))
                     .arg(std::abs(s.modelShiftMm[i]), 0, 'f', 2);
    tip += QLatin1Char('\n')
           + tr("tip offset (%L1, %L2, %L3) mm")
                 .arg(s.modelOffsetMm.x(), 0, 'f', 2)
                 .arg(s.modelOffsetMm.y(), 0, 'f', 2)
                 .arg(s.modelOffsetMm.z(), 0, 'f', 2);
    m_modelLabel->setToolTip(tip);
}

void MainWindow::updateSampleTexts()
{
    const LoopSample &s = m_lastSample;
    updateProcedure(s); // before the first snapshot: the procedure as it starts, idle
    if (!m_haveSample) {
        m_trackerRate->setText(tr("tracker — Hz"));
        m_stepLabel->setText(tr("Ready"));
        m_nextLabel->setText(tr("Start tracing, or go to a target"));
        m_tipLabel->setText(tr("no tracker data"));
        return;
    }
    const double t = seconds(s.time);
    m_sessionTime->setText(QStringLiteral("%1:%2").arg(int(t) / 60, 2, 10, QLatin1Char('0')).arg(int(t) % 60, 2, 10, QLatin1Char('0')));
    m_trackerRate->setText(tr("tracker %L1 Hz").arg(s.trackerRateHz, 0, 'f', 0));
    updateModelLabel(s);
    m_fps->setText(m_sceneView->isAvailable() ? tr("%L1 fps").arg(m_sceneView->framesPerSecond()) : QString());
    // One line whatever the numbers (it wrapped once a coordinate went negative, and the panel
    // jumped); the error is the Tip error panel's.
    m_tipLabel->setText(s.tipValid ? tr("(%L1, %L2, %L3) mm")
                                         .arg(shown(s.tipMm.x(), 1), 0, 'f', 1)
                                         .arg(shown(s.tipMm.y(), 1), 0, 'f', 1)
                                         .arg(shown(s.tipMm.z(), 1), 0, 'f', 1)
                                   : tr("no tracker data"));
    switch (m_mode) {
    case LoopMode::Idle:
        m_stepLabel->setText(tr("Ready"));
        m_nextLabel->setText(tr("Start tracing, or go to a target"));
        break;
    case LoopMode::Auto:
        if (s.target >= 0) {
            m_stepLabel->setText(tr("Closing on target %1").arg(s.target + 1));
            m_nextLabel->setText(tr("Manual contact follows on arrival"));
        } else {
            m_stepLabel->setText(tr("Tracing goal %1 of %2").arg(s.goalIndex + 1).arg(s.goalCount));
            m_nextLabel->setText(tr("Pause (Space) to stop"));
        }
        break;
    case LoopMode::Manual:
        m_stepLabel->setText(s.expertChambers ? tr("Expert: single chambers") : tr("Manual contact"));
        if (s.expertChambers) {
            m_nextLabel->setText(tr("Q/A, W/S, E/D drive chambers 1, 2, 3"));
        } else if (s.plateValid) {
            // Along the tool is not along the plate's normal: say how far it slides sideways.
            const Eigen::Vector3d n = s.plateToBase.linear().col(2);
            const Eigen::Vector3d axis = m_toolAxis.normalized();
            const double sideways = (axis - axis.dot(n) * n).norm();
            // The keys are in the banner under the E-STOP; here what a jog along the tool does.
            m_nextLabel->setText(tr("Jog by keyboard; %L1 mm sideways on the plate per mm along the tool")
                                     .arg(sideways, 0, 'f', 2));
        } else {
            m_nextLabel->setText(tr("Jog: arrows, Page Up/Down"));
        }
        break;
    case LoopMode::Hold:
        m_stepLabel->setText(tr("Holding"));
        // Exactly what F6 would do, or that it would do nothing.
        switch (s.resumable) {
        case ResumeKind::Trace:
            m_nextLabel->setText(tr("Resume (F6): tracing from goal %1 of %2").arg(s.goalIndex + 1).arg(s.goalCount));
            break;
        case ResumeKind::Target:
            m_nextLabel->setText(tr("Resume (F6): closing on target %1").arg(s.resumeTarget + 1));
            break;
        case ResumeKind::Manual: m_nextLabel->setText(tr("Resume (F6): back to manual contact")); break;
        case ResumeKind::None: m_nextLabel->setText(tr("Nothing to resume: start again, or go to a target")); break;
        }
        break;
    case LoopMode::SafeHold:
        m_stepLabel->setText(tr("Safe hold"));
        m_nextLabel->setText(tr("See the messages, fix the cause, then Reset"));
        break;
    case LoopMode::EStop:
        m_stepLabel->setText(tr("E-STOP"));
        m_nextLabel->setText(tr("Make the bench safe, then Reset E-stop"));
        break;
    }
    if (m_quittingBanner->isVisible() && s.mode != LoopMode::EStop)
        m_nextLabel->setText(tr("Venting: the window closes when every chamber is at rest"));
}

void MainWindow::appendMessage(const LoopMessage &message)
{
    // The log only: a status-bar message would cover the mode indicator.
    m_messages->append(message);
    m_messageView->scrollToBottom();
    updateMessageDetail();
    if (message.cause == "trace-done") {
        m_traceProgress = TraceProgress::Done;
        if (m_haveSample)
            updateGoalProgress(m_lastSample);
    }
    if (message.cause == "clearance")
        askToAllowContact(message);
    else if (message.cause == "refused" || message.cause == "tissue-unknown" || message.cause == "trace-start"
             || message.cause == "contact-allowed")
        m_ask = Ask::None; // answered otherwise
}

void MainWindow::setDevices(const std::vector<DeviceStatus> &devices)
{
    if (&devices != &m_deviceStates)
        m_deviceStates = devices;
    m_devices->setRowCount(int(devices.size()));
    for (int r = 0; r < int(devices.size()); ++r) {
        const DeviceStatus &d = devices[std::size_t(r)];
        const QString texts[3] = {QString::fromStdString(d.name), deviceStateText(d.state),
                                  QString::fromStdString(d.detail)};
        for (int c = 0; c < 3; ++c) {
            auto *item = m_devices->item(r, c);
            if (!item) {
                item = new QTableWidgetItem;
                m_devices->setItem(r, c, item);
            }
            item->setText(texts[c]);
            item->setToolTip(texts[c]); // a long detail whole
            if (c == 1)
                item->setForeground(d.state == "streaming" ? QColor(0x3c, 0xcf, 0x6e) : QColor(0xff, 0x6b, 0x6b));
        }
    }
    // Every device's row in view, four at least: the panel is never smaller than its table.
    const int rows = std::max(4, m_devices->rowCount());
    m_devices->setMinimumHeight(m_devices->horizontalHeader()->sizeHint().height()
                                + rows * m_devices->verticalHeader()->defaultSectionSize() + 2 * m_devices->frameWidth());
}

void MainWindow::setLoopTiming(const LoopTimingView &timing)
{
    m_loopTiming = timing;
    if (timing.rateHz < 0.0) {
        m_loopRate->setText(tr("loop — Hz"));
        m_loopRate->setToolTip(timing.details);
        return;
    }
    // The rate, and the missed ticks when there are any; the lateness and the rest in the
    // tooltip: the whole line clipped the status bar at 1024 px.
    const QString rate = tr("loop %L1 Hz").arg(timing.rateHz, 0, 'f', 0);
    m_loopRate->setText(timing.missedPerMinute > 0
                            ? tr("%1 · %L2 missed/min").arg(rate).arg(qulonglong(timing.missedPerMinute))
                            : rate);
    m_loopRate->setToolTip(tr("p99 lateness %L1 ms").arg(timing.lateP99Ms, 0, 'f', 2) + QStringLiteral("\n")
                           + timing.details);
    const QString severity = timing.missedPerMinute > 0 ? QStringLiteral("warning") : QString();
    if (m_loopRate->property("severity").toString() != severity) {
        m_loopRate->setProperty("severity", severity);
        m_loopRate->style()->unpolish(m_loopRate);
        m_loopRate->style()->polish(m_loopRate);
    }
}

void MainWindow::updateModeIndicator()
{
    QString text = modeText(m_mode);
    if (m_mode == LoopMode::Manual && m_expertOn)
        text += tr(" · EXPERT");
    m_modeIndicator->setText(text);
    m_modeIndicator->setStyleSheet(modeColor(m_mode));
    const bool manual = m_mode == LoopMode::Manual;
    m_manualBanner->setVisible(manual);
    // The jog step where the keys jog: the status bar has no room to spare at 1024 px.
    m_jogStepLabel->setVisible(manual && !m_expertOn);
    setBannerText(m_manualBanner, m_expertOn ? tr("MANUAL · EXPERT — Q/A W/S E/D: chambers 1–3 · Esc: E-STOP")
                                       : tr("MANUAL CONTACT — arrows: across the tool · PgUp/PgDn: along it · "
                                            "+/−: step · Esc: E-STOP"));
    m_estopBanner->setVisible(m_mode == LoopMode::EStop);
}

void MainWindow::setSessionsEnabled(bool enabled)
{
    m_sessions->setEnabled(enabled);
}

void MainWindow::setExportReportEnabled(bool enabled)
{
    m_exportReport->setEnabled(enabled);
}

void MainWindow::setReplayMode(QWidget *bar, const QString &session)
{
    m_replay = true;
    m_replaySessionName = session;
    m_replayBanner = new Banner(this);
    m_replayBanner->setObjectName(QStringLiteral("replayBanner"));
    m_replayBanner->setAlignment(Qt::AlignCenter);
    m_replayBanner->setWordWrap(true);
    m_replayBanner->setParent(m_stopColumn);
    static_cast<QVBoxLayout *>(m_stopColumn->layout())->insertWidget(0, m_replayBanner);
    auto *transport = new QToolBar(this);
    m_replayToolBar = transport;
    transport->setObjectName(QStringLiteral("replayToolBar"));
    transport->setMovable(false);
    transport->addWidget(bar);
    addToolBar(Qt::BottomToolBarArea, transport);
    // The live console's Esc must still reach its E-stop: this window gives up its own.
    delete m_stopKeys;
    m_stopKeys = nullptr;
    m_estopButton->hide();
    m_resetButton->hide();
    // Its menus offer only what a replay can do: a recording moves no robot, takes no new path
    // and calibrates nothing; its File → Close closes the replay (the console stays).
    m_controlMenu->menuAction()->setVisible(false);
    m_calibrateMenu->menuAction()->setVisible(false);
    for (QAction *a : {m_start, m_pause, m_resume, m_manual, m_expert, m_vent, m_importLandmarks, m_importAnatomy,
                       m_measure, m_deviceSetup, m_replaySession})
        a->setVisible(false);
    for (QAction *a : m_controlToolBar->actions())
        a->setVisible(a->isVisible() && !a->isSeparator()); // the views alone
    m_quit->setShortcut(QKeySequence::Close);
    m_toolBarBesideWidth = -1; // fewer buttons
    retranslate();
    lockForReplay();
}

void MainWindow::lockForReplay()
{
    if (!m_replay)
        return;
    for (QAction *a : {m_start, m_pause, m_resume, m_manual, m_expert, m_vent, m_importLandmarks,
                       m_calibrateActuator, m_calibrateTracker})
        a->setEnabled(false);
    for (QPushButton *b : {m_procedureNext, m_procedureAbort, m_turnHandle})
        b->setEnabled(false);
    for (QPushButton *b : m_targetButtons)
        b->setEnabled(false);
    m_standOff->setEnabled(false);
}

void MainWindow::timeJumped()
{
    m_messages->clear();
    updateMessageDetail();
    m_traceProgress = TraceProgress::None; // the snapshots and messages from the new time say where it is
    m_trail.clear();
    m_lastSceneUpdate = Timestamp::min() / 2;
}

void MainWindow::updateActions()
{
    const bool idleLike = m_mode == LoopMode::Idle || m_mode == LoopMode::Hold || m_mode == LoopMode::Manual;
    const bool engaged = m_procedureState == ProcedureState::Implant; // an anchor is being driven
    m_start->setEnabled(idleLike && m_pathPoints > 0 && !engaged);
    m_pause->setEnabled(m_mode == LoopMode::Auto);
    m_resume->setEnabled(m_mode == LoopMode::Hold && m_resumable != ResumeKind::None);
    m_manual->setEnabled(m_mode == LoopMode::Idle || m_mode == LoopMode::Hold || m_mode == LoopMode::Auto
                         || m_mode == LoopMode::Manual);
    m_manual->setChecked(m_mode == LoopMode::Manual);
    m_expert->setEnabled(m_mode == LoopMode::Manual && !engaged);
    m_expert->setChecked(m_mode == LoopMode::Manual && m_expertOn);
    m_resetButton->setEnabled(m_mode == LoopMode::EStop || m_mode == LoopMode::SafeHold);
    // A new path only while nothing follows the old one.
    m_importLandmarks->setEnabled(m_mode != LoopMode::Auto && m_mode != LoopMode::Manual);
    m_vent->setEnabled((m_mode == LoopMode::Idle || m_mode == LoopMode::Hold) && !engaged);
    // The stand-off applies at Start: not while a trace, a target or the keyboard moves the tip.
    m_standOff->setEnabled(m_mode == LoopMode::Idle || m_mode == LoopMode::Hold);
    if (m_quittingBanner->isVisible()) {
        // Quitting: nothing but the E-STOP is asked of the operator now.
        for (QAction *a : {m_start, m_pause, m_resume, m_manual, m_expert, m_vent, m_quit, m_importLandmarks})
            a->setEnabled(false);
        m_standOff->setEnabled(false);
    }
    lockForReplay();
}

Eigen::Vector3d MainWindow::jogForKey(int key) const
{
    // Sideways is across the tool: the view's right and up with their part along the
    // tool taken out, so that arrows never push the tip into or out of the tissue.
    const CameraRig &rig = m_sceneView->rig();
    const Eigen::Vector3d axis = m_toolAxis.normalized();
    auto across = [&](const QVector3D &v) {
        Eigen::Vector3d d = toEigen(v);
        d -= d.dot(axis) * axis;
        return d.norm() > 1e-6 ? Eigen::Vector3d(d.normalized()) : Eigen::Vector3d::Zero();
    };
    Eigen::Vector3d right = across(rig.viewRight());
    Eigen::Vector3d up = across(rig.viewUp());
    if (up.isZero())
        up = axis.cross(right).normalized(); // looking straight across the tool
    const double step = jogStepMm();
    switch (key) {
    case Qt::Key_Right: return step * right;
    case Qt::Key_Left: return -step * right;
    case Qt::Key_Up: return step * up;
    case Qt::Key_Down: return -step * up;
    case Qt::Key_PageUp: return step * axis;
    case Qt::Key_PageDown: return -step * axis;
    default: return Eigen::Vector3d::Zero();
    }
}

void MainWindow::keyPressEvent(QKeyEvent *event)
{
    const int key = event->key();
    if (key == Qt::Key_Plus || key == Qt::Key_Equal || key == Qt::Key_Minus) {
        const int n = int(std::size(kJogStepsMm));
        m_jogStep = std::clamp(m_jogStep + (key == Qt::Key_Minus ? -1 : 1), 0, n - 1);
        updateJogStepText();
        return;
    }
    if (m_mode != LoopMode::Manual || m_replay) {
        QMainWindow::keyPressEvent(event);
        return;
    }
    if (m_expertOn) {
        static const std::pair<int, std::pair<int, double>> chambers[] = {
            {Qt::Key_Q, {0, 1.0}}, {Qt::Key_A, {0, -1.0}}, {Qt::Key_W, {1, 1.0}},
            {Qt::Key_S, {1, -1.0}}, {Qt::Key_E, {2, 1.0}}, {Qt::Key_D, {2, -1.0}}};
        for (const auto &[k, step] : chambers) {
            if (key == k) {
                emit chamberStepRequested(step.first, step.second * kChamberStepKPa);
                return;
            }
        }
    }
    const Eigen::Vector3d jog = m_expertOn ? Eigen::Vector3d::Zero() : jogForKey(key);
    if (!jog.isZero()) {
        // The key's auto-repeat adds nothing: the loop moves on by itself while it is held.
        if (event->isAutoRepeat())
            return;
        m_jogging = true;
        emit jogStarted(jog);
        return;
    }
    QMainWindow::keyPressEvent(event);
}

void MainWindow::keyReleaseEvent(QKeyEvent *event)
{
    // Auto-repeat sends release and press pairs while a key is held: only the real
    // release stops the motion.
    if (!event->isAutoRepeat() && m_jogging && !jogForKey(event->key()).isZero())
        stopJogging();
    QMainWindow::keyReleaseEvent(event);
}

QRect MainWindow::emergencyStopRect() const
{
    if (!m_estopButton->isVisible())
        return {};
    return QRect(m_estopButton->mapToGlobal(QPoint(0, 0)), m_estopButton->size());
}

void MainWindow::closeEvent(QCloseEvent *event)
{
    // A replay moves no robot; the live console lets the bench stop and vent first.
    if (m_replay || m_closeAllowed) {
        QMainWindow::closeEvent(event);
        return;
    }
    event->ignore();
    emit quitRequested();
}

void MainWindow::showQuitting(const QString &text)
{
    setBannerText(m_quittingBanner, text);
    m_quittingBanner->show();
    updateActions();
}

void MainWindow::showEvent(QShowEvent *event)
{
    QMainWindow::showEvent(event);
    fitToolBar();
}

void MainWindow::setVisible(bool visible)
{
    const bool first = visible && !m_docksSized;
    const QSize want = size(); // as asked for: the show makes a window as large as its panels' least sizes
    if (first) {
        if (want.height() < kTallWindow) {
            // Short: the devices and the messages share a place, the messages in front; one
            // below the other, each had room for a row or two.
            tabifyDockWidget(m_messageDock, m_devicesDock);
            m_messageDock->raise();
        }
    }
    QMainWindow::setVisible(visible);
    if (first) {
        m_docksSized = true;
        m_defaultState = saveState(kLayoutVersion);
        // Once now and once the panels have laid out their texts at their widths (sizes asked for
        // before would fix the docks to empty panels).
        settleLayout(want);
        QTimer::singleShot(0, this, [this, want] { settleLayout(want); });
    }
}

void MainWindow::settleLayout(QSize want)
{
    if (size() != want && !(windowState() & (Qt::WindowMaximized | Qt::WindowFullScreen)))
        resize(want);
    if (m_restoredState.isEmpty() || !restoreState(m_restoredState, kLayoutVersion))
        applyDefaultDockSizes();
}

void MainWindow::resizeEvent(QResizeEvent *event)
{
    QMainWindow::resizeEvent(event);
    fitToolBar();
}

void MainWindow::applyDefaultDockSizes()
{
    // The side column about a third of the window (never narrower than its panels need), the
    // charts under the view about a quarter of its height: the view keeps the most room.
    const int side = std::max(m_procedureDock->minimumSizeHint().width(),
                              std::clamp(width() * 34 / 100, 380, 560));
    resizeDocks({m_procedureDock}, {side}, Qt::Horizontal);
    const int charts = std::clamp(height() * 27 / 100, 170, 320);
    resizeDocks({m_pressureDock}, {charts}, Qt::Vertical);
    resizeDocks({m_pressureDock, m_errorDock}, {1, 1}, Qt::Horizontal);
    // The procedure panel as tall as it needs; the devices too (their table's least height is
    // every row); the messages the rest.
    resizeDocks({m_procedureDock, m_devicesDock}, {m_procedureDock->widget()->minimumHeight(),
                                                   m_devicesDock->minimumSizeHint().height()},
                Qt::Vertical);
}

void MainWindow::resetLayout()
{
    if (m_defaultState.isEmpty())
        return;
    restoreState(m_defaultState, kLayoutVersion);
    for (QDockWidget *d : findChildren<QDockWidget *>())
        d->setFloating(false);
    applyDefaultDockSizes();
}

QString MainWindow::layoutKey() const
{
    // One layout per screen size: a layout made on a 1920 px monitor does not fit a laptop's.
    const QScreen *s = screen() ? screen() : QGuiApplication::primaryScreen();
    const QSize size = s ? s->availableGeometry().size() : QSize();
    return QStringLiteral("layout/%1x%2").arg(size.width()).arg(size.height());
}

void MainWindow::restoreLayout(const QSettings &settings)
{
    m_layoutKey = layoutKey(); // saved under the key it was looked up by, wherever the window goes
    const QString key = m_layoutKey;
    const QByteArray geometry = settings.value(key + QStringLiteral("/geometry")).toByteArray();
    m_restoredState = settings.value(key + QStringLiteral("/state")).toByteArray();
    if (geometry.isEmpty() || !restoreGeometry(geometry)) {
        // The first time on this screen: 1280 × 800; on a smaller screen the whole of it,
        // maximized (a size less a guessed frame left a 1024 × 768 screen's window 728 px
        // tall, below its panels' least height, and the window grew off the screen's foot).
        const QScreen *s = screen() ? screen() : QGuiApplication::primaryScreen();
        const QSize room = s ? s->availableGeometry().size() : QSize(1280, 800);
        if (room.width() >= 1280 + 16 && room.height() >= 800 + 40) {
            resize(1280, 800);
        } else {
            resize(room.boundedTo(QSize(1280, 800)));
            setWindowState(windowState() | Qt::WindowMaximized);
        }
    }
}

void MainWindow::saveLayout(QSettings &settings) const
{
    const QString key = m_layoutKey.isEmpty() ? layoutKey() : m_layoutKey;
    settings.setValue(key + QStringLiteral("/geometry"), saveGeometry());
    settings.setValue(key + QStringLiteral("/state"), saveState(kLayoutVersion));
}

void MainWindow::fitToolBar()
{
    // Texts beside the icons where the window has the width for them, else under them: a
    // button in the toolbar's overflow is a button the operator does not see. The width they
    // need beside is measured once per language, not at every step of a resize.
    if (!isVisible())
        return; // measured in the style sheet's fonts, which a shown window has
    QToolBar *tools = m_controlToolBar;
    const auto apply = [this, tools](Qt::ToolButtonStyle style) {
        tools->setToolButtonStyle(style); // every button's, the views' too: theirs again after
        for (QAction *a : {m_frontView, m_topView, m_alongView}) {
            if (auto *button = qobject_cast<QToolButton *>(tools->widgetForAction(a)))
                button->setToolButtonStyle(Qt::ToolButtonIconOnly);
        }
    };
    if (m_toolBarBesideWidth < 0) {
        apply(Qt::ToolButtonTextBesideIcon);
        // Its buttons' widths added up (the layout's own hint lags a style change).
        const QStyle *style = tools->style();
        const int spacing = style->pixelMetric(QStyle::PM_ToolBarItemSpacing, nullptr, tools);
        int needed = 2 * style->pixelMetric(QStyle::PM_ToolBarFrameWidth, nullptr, tools)
                     + 2 * style->pixelMetric(QStyle::PM_ToolBarItemMargin, nullptr, tools)
                     + style->pixelMetric(QStyle::PM_ToolBarHandleExtent, nullptr, tools);
        for (QAction *a : tools->actions()) {
            if (!a->isVisible())
                continue;
            const QWidget *w = tools->widgetForAction(a);
            needed += (w ? w->sizeHint().width() : style->pixelMetric(QStyle::PM_ToolBarSeparatorExtent, nullptr, tools))
                      + spacing;
        }
        m_toolBarBesideWidth = needed;
    }
    const Qt::ToolButtonStyle wanted = m_toolBarBesideWidth > width() ? Qt::ToolButtonTextUnderIcon
                                                                       : Qt::ToolButtonTextBesideIcon;
    if (tools->toolButtonStyle() != wanted)
        apply(wanted);
}

namespace {

/// `text` broken between words into as few lines as fit `room` px at `points` (bold), and
/// whether every word fits; a button does not wrap, it clips.
std::pair<QString, bool> wrapped(const QString &text, QFont font, int points, int room, int *lineCount)
{
    font.setPointSize(points);
    const QFontMetrics metrics(font);
    QStringList lines;
    bool fits = true;
    for (const QString &word : text.split(QLatin1Char(' '), Qt::SkipEmptyParts)) {
        if (!lines.isEmpty() && metrics.horizontalAdvance(lines.back() + QLatin1Char(' ') + word) <= room)
            lines.back() += QLatin1Char(' ') + word;
        else
            lines.push_back(word);
        fits = fits && metrics.horizontalAdvance(word) <= room;
    }
    *lineCount = int(lines.size());
    return {lines.join(QLatin1Char('\n')), fits};
}

} // namespace

void MainWindow::fitEmergencyStopText(const QString &text)
{
    // As large as 22 pt, in as few lines as its words allow, each line within the button (no
    // clipped "ARADA DI / MERGENCI") in whatever language; so the button under it.
    ensurePolished(); // the style sheet's fonts, which the words are measured in
    m_estopButton->ensurePolished();
    m_resetButton->ensurePolished();
    const int room = m_estopButton->width() - 20;
    QFont font = m_estopButton->font();
    font.setWeight(QFont::Black); // the style sheet's 900
    int points = 22;
    int lines = 1;
    std::pair<QString, bool> fit;
    for (; points > 9; --points) {
        fit = wrapped(text, font, points, room, &lines);
        font.setPointSize(points);
        if (fit.second && lines <= 3 && QFontMetrics(font).lineSpacing() * lines <= m_estopButton->height() - 20)
            break;
    }
    if (points == 9)
        fit = wrapped(text, font, points, room, &lines); // the smallest, whatever it fits
    m_estopButton->setText(fit.first);
    m_estopButton->setStyleSheet(QStringLiteral("font-size: %1pt;").arg(points));
    const QString reset = tr("Reset E-stop");
    const int resetRoom = kStopColumnWidth - 8 - 24 - m_resetButton->iconSize().width() - 8;
    fit = wrapped(reset, m_resetButton->font(), m_resetButton->font().pointSize(), resetRoom, &lines);
    m_resetButton->setText(fit.first);
}

void MainWindow::fitProcedureButtons()
{
    // The next step's button as wide as the widest text it can take in this language, so that
    // the panel does not change width from step to step.
    const QString texts[] = {tr("Check bench"), tr("Plan anchors"), tr("Load anchor %1").arg(88), tr("Navigate"),
                             tr("Navigating…"), tr("Implant"), tr("Turn the handle…"), tr("Finish"), tr("New run")};
    const QString shown = m_procedureNext->text();
    int widest = 0;
    for (const QString &text : texts) {
        m_procedureNext->setText(text);
        widest = std::max(widest, m_procedureNext->sizeHint().width());
    }
    m_procedureNext->setText(shown);
    m_procedureNext->setMinimumWidth(widest);
}

void MainWindow::fitMessageColumns()
{
    // As wide as the widest time ("59:59.999") and level in the language, whatever the rows
    // in view: sized to the rows, they were sized to none and cut to "00:…".
    m_messageView->ensurePolished();
    const QFontMetrics metrics = m_messageView->fontMetrics();
    const int padding = 2 * m_messageView->style()->pixelMetric(QStyle::PM_FocusFrameHMargin, nullptr, m_messageView)
                        + 12;
    QHeaderView *header = m_messageView->horizontalHeader();
    auto fit = [&](int column, const QStringList &texts) {
        int widest = header->sectionSizeHint(column);
        for (const QString &text : texts)
            widest = std::max(widest, metrics.horizontalAdvance(text) + padding);
        header->setSectionResizeMode(column, QHeaderView::Fixed);
        header->resizeSection(column, widest);
    };
    fit(MessageLogModel::TimeColumn, {QStringLiteral("00:00.000"), QStringLiteral("888:88.888")});
    fit(MessageLogModel::SeverityColumn, MessageLogModel::severityNames());
}

void MainWindow::updateMessageDetail()
{
    // The chosen message whole, else the newest: the log's line is cut at the panel's edge.
    const int rows = m_messages->rowCount();
    const QModelIndex current = m_messageView->selectionModel()->currentIndex();
    const int row = current.isValid() ? current.row() : rows - 1;
    if (row < 0 || row >= rows) {
        m_messageDetail->clear();
        return;
    }
    const LoopMessage &m = m_messages->message(row);
    m_messageDetail->setText(m_messages->data(m_messages->index(row, MessageLogModel::TimeColumn)).toString()
                             + QStringLiteral(" · ")
                             + m_messages->data(m_messages->index(row, MessageLogModel::SeverityColumn)).toString()
                             + QStringLiteral(" · ") + QString::fromStdString(m.text));
}

void MainWindow::changeEvent(QEvent *event)
{
    if (event->type() == QEvent::ActivationChange && !isActiveWindow())
        stopJogging(); // focus lost: whatever key was held, motion stops
    if (event->type() == QEvent::LanguageChange) {
        retranslate();
        m_toolBarBesideWidth = -1; // the texts changed: measured again
        fitToolBar();
    }
    QMainWindow::changeEvent(event);
}

void MainWindow::stopJogging()
{
    if (!m_jogging)
        return;
    m_jogging = false;
    emit jogStopped();
}

} // namespace coil::ui
