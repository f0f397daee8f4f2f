// SPDX-License-Identifier: BSD-3-Clause
#include "mainwindow.h"

#include "messagelog.h"
#include "scenecontroller.h"
#include "sceneview.h"
#include "stripchart.h"

#include "core/closedspline.h"

#include <QAction>
#include <QApplication>
#include <QDockWidget>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QIcon>
#include <QKeyEvent>
#include <QKeySequence>
#include <QLabel>
#include <QFileDialog>
#include <QMenuBar>
#include <QSignalBlocker>
#include <QTimer>
#include <QMessageBox>
#include <QProgressBar>
#include <QPushButton>
#include <QShortcut>
#include <QStatusBar>
#include <QTableView>
#include <QTableWidget>
#include <QToolBar>
#include <QVBoxLayout>

#include <cmath>

namespace coil::ui {

namespace {

constexpr std::size_t kTrailSamples = 240; // 4 s of snapshots at 60 Hz

QIcon icon(const char *name)
{
    return QIcon(QStringLiteral(":/icons/%1.svg").arg(QLatin1String(name)));
}

QLabel *valueLabel(QWidget *parent)
{
    auto *label = new QLabel(parent);
    label->setProperty("role", QStringLiteral("value"));
    label->setWordWrap(true);
    return label;
}

QLabel *caption(const QString &text, QWidget *parent)
{
    auto *label = new QLabel(text, parent);
    label->setProperty("role", QStringLiteral("caption"));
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

Eigen::Vector3d toEigen(const QVector3D &v)
{
    return {v.x(), v.y(), v.z()};
}

} // namespace

MainWindow::MainWindow(const GlProbe &probe, QWidget *parent)
    : QMainWindow(parent)
    , m_sceneView(new SceneView(probe, this))
    , m_manualBanner(new QLabel(this))
    , m_estopBanner(new QLabel(this))
    , m_estopButton(new QPushButton(tr("E-STOP"), this))
    , m_resetButton(new QPushButton(icon("reset"), tr("Reset E-stop"), this))
    , m_bench(new QLabel(this))
    , m_modeIndicator(new QLabel(this))
    , m_loopRate(new QLabel(this))
    , m_trackerRate(new QLabel(this))
    , m_fps(new QLabel(this))
    , m_sessionTime(new QLabel(this))
    , m_jogStepLabel(new QLabel(this))
{
    setWindowTitle(tr("CoilPilot"));
    setWindowIcon(icon("coilpilot"));
    setObjectName(QStringLiteral("mainWindow"));
    setFocusPolicy(Qt::StrongFocus);

    // The centre: banners over the 3D view, and the E-stop column that nothing can hide.
    auto *central = new QWidget(this);
    auto *row = new QHBoxLayout(central);
    row->setContentsMargins(0, 0, 0, 0);
    auto *viewColumn = new QVBoxLayout;
    m_manualBanner->setObjectName(QStringLiteral("manualBanner"));
    m_manualBanner->setAlignment(Qt::AlignCenter);
    m_manualBanner->setWordWrap(true); // never wider than the view: the docks keep their room
    m_manualBanner->hide();
    m_implantedBanner = new QLabel(this);
    m_implantedBanner->setObjectName(QStringLiteral("implantedBanner"));
    m_implantedBanner->setAlignment(Qt::AlignCenter);
    m_implantedBanner->hide();
    m_estopBanner->setObjectName(QStringLiteral("estopBanner"));
    m_estopBanner->setAlignment(Qt::AlignCenter);
    m_estopBanner->setWordWrap(true);
    m_estopBanner->setText(tr("E-STOP — pumps stopped and latched · make the bench safe, then Reset E-stop"));
    m_estopBanner->hide();
    viewColumn->addWidget(m_manualBanner);
    viewColumn->addWidget(m_estopBanner);
    viewColumn->addWidget(m_implantedBanner);
    viewColumn->addWidget(m_sceneView, 1);
    row->addLayout(viewColumn, 1);
    auto *stopColumn = new QVBoxLayout;
    m_estopButton->setObjectName(QStringLiteral("emergencyStop"));
    m_estopButton->setToolTip(tr("Stop every pump now (Esc), from any state"));
    m_estopButton->setFocusPolicy(Qt::NoFocus);
    // Large whatever the style: the style sheet colours it, it does not make it big.
    m_estopButton->setMinimumSize(150, 150);
    QFont estopFont = m_estopButton->font();
    estopFont.setPointSize(22);
    estopFont.setBold(true);
    m_estopButton->setFont(estopFont);
    m_resetButton->setObjectName(QStringLiteral("resetEmergencyStop"));
    m_resetButton->setFocusPolicy(Qt::NoFocus);
    stopColumn->addWidget(m_estopButton);
    stopColumn->addWidget(m_resetButton);
    stopColumn->addStretch(1);
    row->addLayout(stopColumn);
    setCentralWidget(central);
    // On press, not on release: an E-stop must not wait for the finger to lift.
    connect(m_estopButton, &QPushButton::pressed, this, &MainWindow::emergencyStopRequested);
    connect(m_resetButton, &QPushButton::clicked, this, &MainWindow::resetRequested);
    m_escape = new QShortcut(QKeySequence(Qt::Key_Escape), this);
    m_escape->setContext(Qt::ApplicationShortcut);
    connect(m_escape, &QShortcut::activated, this, &MainWindow::emergencyStopRequested);

    // Actions, in the toolbar and the menus.
    m_start = new QAction(icon("start"), tr("&Start tracing"), this);
    m_start->setShortcut(QKeySequence(Qt::Key_F5));
    m_pause = new QAction(icon("pause"), tr("&Pause"), this);
    m_pause->setShortcut(QKeySequence(Qt::Key_Space));
    m_resume = new QAction(icon("resume"), tr("&Resume"), this);
    m_resume->setShortcut(QKeySequence(Qt::Key_F6));
    m_manual = new QAction(icon("manual"), tr("&Manual contact"), this);
    m_manual->setCheckable(true);
    m_manual->setShortcut(QKeySequence(Qt::Key_M));
    m_expert = new QAction(tr("E&xpert: chambers"), this);
    m_expert->setCheckable(true);
    m_expert->setShortcut(QKeySequence(Qt::Key_X));
    m_start->setObjectName(QStringLiteral("startTrace"));
    m_pause->setObjectName(QStringLiteral("pause"));
    m_resume->setObjectName(QStringLiteral("resume"));
    m_manual->setObjectName(QStringLiteral("manual"));
    m_expert->setObjectName(QStringLiteral("expert"));
    connect(m_start, &QAction::triggered, this, &MainWindow::startTraceRequested);
    connect(m_pause, &QAction::triggered, this, &MainWindow::pauseRequested);
    connect(m_resume, &QAction::triggered, this, &MainWindow::resumeRequested);
    connect(m_manual, &QAction::triggered, this, [this](bool on) { emit manualRequested(on); });
    connect(m_expert, &QAction::triggered, this, [this](bool on) { emit expertRequested(on); });

    QToolBar *tools = addToolBar(tr("Control"));
    m_controlToolBar = tools;
    tools->setObjectName(QStringLiteral("controlToolBar"));
    tools->setMovable(false);
    tools->setIconSize(QSize(28, 28));
    tools->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
    tools->addAction(m_start);
    tools->addAction(m_pause);
    tools->addAction(m_resume);
    tools->addSeparator();
    tools->addAction(m_manual);
    tools->addAction(m_expert);
    tools->addSeparator();
    auto view = [this, tools](const char *iconName, const QString &text, CameraRig::Preset preset) {
        QAction *a = tools->addAction(icon(iconName), text);
        a->setEnabled(m_sceneView->isAvailable());
        connect(a, &QAction::triggered, this, [this, preset] { m_sceneView->showPreset(preset); });
        return a;
    };
    QAction *front = view("view-front", tr("Front"), CameraRig::Preset::Front);
    QAction *top = view("view-top", tr("Top"), CameraRig::Preset::Top);
    QAction *along = view("view-tool", tr("Along tool"), CameraRig::Preset::AlongTool);

    QMenu *file = menuBar()->addMenu(tr("&File"));
    m_importLandmarks = file->addAction(tr("Import &landmarks…"), this, [this] {
        const QString path = QFileDialog::getOpenFileName(
            this, tr("Import landmarks"), QString(),
            tr("Landmarks (*.mrk.json *.json *.fcsv *.vtp *.vtk *.csv *.txt *.xyz);;All files (*)"));
        if (!path.isEmpty())
            emit importLandmarksRequested(path);
    });
    m_importLandmarks->setObjectName(QStringLiteral("importLandmarks"));
    m_importLandmarks->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_L));
    m_importAnatomy = file->addAction(tr("Import &anatomy…"), this, [this] {
        const QString path = QFileDialog::getOpenFileName(
            this, tr("Import anatomy"), QString(),
            tr("Meshes and CT volumes (*.stl *.ply *.obj *.vtp *.vtk *.nrrd *.nhdr *.mha *.mhd *.nii *.nii.gz);;"
               "All files (*)"));
        if (!path.isEmpty())
            emit importAnatomyRequested(path);
    });
    m_importAnatomy->setObjectName(QStringLiteral("importAnatomy"));
    file->addSeparator();
    QAction *measure = file->addAction(tr("&Measure implants…"), this, &MainWindow::measureDialogRequested);
    measure->setObjectName(QStringLiteral("measureImplants"));
    QAction *replay = file->addAction(tr("&Replay session…"), this, [this] {
        const QString path = QFileDialog::getOpenFileName(this, tr("Replay session"), QString(),
                                                          tr("CoilPilot sessions (*.coilsession);;All files (*)"));
        if (!path.isEmpty())
            emit replaySessionRequested(path);
    });
    replay->setObjectName(QStringLiteral("replaySession"));
    replay->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_O));
    file->addSeparator();
    QAction *quit = file->addAction(tr("&Quit"), this, &QWidget::close);
    quit->setShortcut(QKeySequence::Quit);
    QMenu *control = menuBar()->addMenu(tr("&Control"));
    m_controlMenu = control;
    control->addActions({m_start, m_pause, m_resume, m_manual, m_expert});
    control->addSeparator();
    m_vent = control->addAction(tr("&Vent chambers"), this, &MainWindow::ventRequested);
    m_vent->setObjectName(QStringLiteral("vent"));
    m_vent->setToolTip(tr("Every chamber to zero at the controller's safe rate (the robot at rest)"));
    QMenu *viewMenu = menuBar()->addMenu(tr("&View"));
    viewMenu->addActions({front, top, along});
    QAction *reset = viewMenu->addAction(tr("&Reset view"), m_sceneView, &SceneView::frameScene);
    reset->setShortcut(QKeySequence(Qt::Key_Home));
    reset->setEnabled(m_sceneView->isAvailable());
    QMenu *help = menuBar()->addMenu(tr("&Help"));
    help->addAction(tr("&Keyboard"), this, [this] {
        QMessageBox::information(this, tr("Keyboard"),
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
    help->addAction(tr("&About CoilPilot"), this, [this] {
        QMessageBox::about(this, tr("About CoilPilot"),
                           tr("<b>CoilPilot %1</b><p>Bench console for a soft robotic catheter "
                              "that implants coiled anchors into the beating heart.</p>")
                               .arg(QApplication::applicationVersion()));
    });

    buildDocks();

    m_modeIndicator->setObjectName(QStringLiteral("modeIndicator"));
    m_bench->setObjectName(QStringLiteral("benchLabel"));
    m_loopRate->setObjectName(QStringLiteral("loopRate"));
    m_trackerRate->setObjectName(QStringLiteral("trackerRate"));
    m_sessionTime->setObjectName(QStringLiteral("sessionTime"));
    m_fps->setObjectName(QStringLiteral("framesPerSecond"));
    statusBar()->addWidget(m_modeIndicator);
    statusBar()->addWidget(m_bench, 1);
    statusBar()->addPermanentWidget(m_jogStepLabel);
    statusBar()->addPermanentWidget(m_loopRate);
    statusBar()->addPermanentWidget(m_trackerRate);
    statusBar()->addPermanentWidget(m_fps);
    statusBar()->addPermanentWidget(m_sessionTime);
    if (!m_sceneView->isAvailable())
        statusBar()->addPermanentWidget(new QLabel(tr("3D view unavailable"), this));
    m_loopRate->setText(tr("loop — Hz"));
    m_trackerRate->setText(tr("tracker — Hz"));
    m_sessionTime->setText(QStringLiteral("00:00"));
    m_jogStepLabel->setText(tr("step %1 mm").arg(jogStepMm(), 0, 'f', 2));
    updateModeIndicator();
    updateActions();
}

MainWindow::~MainWindow() = default;

void MainWindow::buildDocks()
{
    auto dock = [this](const QString &title, const char *name, QWidget *content, Qt::DockWidgetArea area) {
        auto *d = new QDockWidget(title, this);
        d->setObjectName(QLatin1String(name));
        d->setFeatures(QDockWidget::DockWidgetMovable | QDockWidget::DockWidgetFloatable);
        d->setWidget(content);
        addDockWidget(area, d);
        return d;
    };

    // Procedure: the path, the current step, the next action, the targets.
    auto *procedure = new QWidget(this);
    auto *grid = new QGridLayout(procedure);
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
    grid->addWidget(caption(tr("Path"), procedure), 0, 0);
    grid->addWidget(m_pathLabel, 0, 1);
    grid->addWidget(caption(tr("Goals"), procedure), 1, 0);
    grid->addWidget(m_progress, 1, 1);
    grid->addWidget(caption(tr("Step"), procedure), 2, 0);
    grid->addWidget(m_stepLabel, 2, 1);
    grid->addWidget(caption(tr("Next"), procedure), 3, 0);
    grid->addWidget(m_nextLabel, 3, 1);
    grid->addWidget(caption(tr("Tip"), procedure), 4, 0);
    grid->addWidget(m_tipLabel, 4, 1);
    auto *targets = new QHBoxLayout;
    for (int i = 0; i < 3; ++i) {
        auto *b = new QPushButton(icon("target"), tr("Target %1").arg(i + 1), procedure);
        b->setObjectName(QStringLiteral("goToTarget%1").arg(i + 1));
        b->setToolTip(tr("Close the loop on projected target %1, then contact by keyboard").arg(i + 1));
        b->setFocusPolicy(Qt::NoFocus);
        connect(b, &QPushButton::clicked, this, [this, i] { emit goToTargetRequested(i); });
        targets->addWidget(b);
        m_targetButtons.push_back(b);
    }
    grid->addWidget(caption(tr("Go to"), procedure), 5, 0);
    grid->addLayout(targets, 5, 1);

    // The anchor procedure: where it is, the one next step it allows, Abort.
    m_anchorLabel = valueLabel(procedure);
    m_anchorLabel->setObjectName(QStringLiteral("anchorStep"));
    m_contactLabel = valueLabel(procedure);
    m_contactLabel->setObjectName(QStringLiteral("contactState"));
    m_procedureNext = new QPushButton(tr("Check bench"), procedure);
    m_procedureNext->setObjectName(QStringLiteral("procedureNext"));
    m_procedureNext->setFocusPolicy(Qt::NoFocus);
    connect(m_procedureNext, &QPushButton::clicked, this, [this] { emit procedureRequested(m_nextProcedureStep); });
    m_procedureAbort = new QPushButton(tr("Abort"), procedure);
    m_procedureAbort->setObjectName(QStringLiteral("procedureAbort"));
    m_procedureAbort->setFocusPolicy(Qt::NoFocus);
    m_procedureAbort->setToolTip(tr("Stop the procedure: SAFE HOLD, no motion until checked again"));
    connect(m_procedureAbort, &QPushButton::clicked, this, &MainWindow::procedureAbortRequested);
    m_turnHandle = new QPushButton(tr("Turn handle (sim)"), procedure);
    m_turnHandle->setObjectName(QStringLiteral("turnHandle"));
    m_turnHandle->setCheckable(true);
    m_turnHandle->setFocusPolicy(Qt::NoFocus);
    m_turnHandle->setToolTip(tr("On the simulated bench: the operator's hands turning the delivery handle"));
    connect(m_turnHandle, &QPushButton::toggled, this, [this](bool on) { emit handleTurnRequested(on); });
    auto *actions = new QHBoxLayout;
    actions->addWidget(m_procedureNext, 2);
    actions->addWidget(m_turnHandle, 2);
    actions->addWidget(m_procedureAbort, 1);
    grid->addWidget(caption(tr("Anchor"), procedure), 6, 0);
    grid->addWidget(m_anchorLabel, 6, 1);
    grid->addWidget(caption(tr("Contact"), procedure), 7, 0);
    grid->addWidget(m_contactLabel, 7, 1);
    grid->addLayout(actions, 8, 1);
    grid->setRowStretch(9, 1);
    procedure->setMinimumWidth(330);
    QDockWidget *procedureDock = dock(tr("Procedure"), "procedureDock", procedure, Qt::RightDockWidgetArea);

    m_devices = new QTableWidget(0, 3, this);
    m_devices->setObjectName(QStringLiteral("devicesTable"));
    m_devices->setHorizontalHeaderLabels({tr("Device"), tr("State"), tr("Detail")});
    m_devices->horizontalHeader()->setStretchLastSection(true);
    m_devices->verticalHeader()->hide();
    m_devices->setEditTriggers(QAbstractItemView::NoEditTriggers);
    m_devices->setFocusPolicy(Qt::NoFocus);
    QDockWidget *devicesDock = dock(tr("Devices"), "devicesDock", m_devices, Qt::RightDockWidgetArea);
    m_procedureDock = procedureDock;
    m_devicesDock = devicesDock;

    m_pressureChart = new StripChart(tr("kPa"),
                                     {{tr("set 1"), QColor(0xe5, 0x48, 0x48), true},
                                      {tr("set 2"), QColor(0x4c, 0xd1, 0x5c), true},
                                      {tr("set 3"), QColor(0x4a, 0x9d, 0xf0), true},
                                      {tr("chamber 1"), QColor(0xe5, 0x48, 0x48), false},
                                      {tr("chamber 2"), QColor(0x4c, 0xd1, 0x5c), false},
                                      {tr("chamber 3"), QColor(0x4a, 0x9d, 0xf0), false}},
                                     0.0, 100.0, 15.0, this);
    m_pressureChart->setObjectName(QStringLiteral("pressureChart"));
    m_errorChart = new StripChart(tr("mm"), {{tr("tip error"), QColor(0x2e, 0xc4, 0xd6), false}}, 0.0, 2.0,
                                  15.0, this);
    m_errorChart->setObjectName(QStringLiteral("errorChart"));
    m_torqueChart = new StripChart(tr("N·mm"),
                                   {{tr("torque"), QColor(0xf2, 0xb1, 0x34), false},
                                    {tr("preload"), QColor(0x9a, 0xa4, 0xb1), true},
                                    {tr("expected peak"), QColor(0xd9, 0x5d, 0xc8), true}},
                                   0.0, 5.0, 15.0, this);
    m_torqueChart->setObjectName(QStringLiteral("torqueChart"));
    QDockWidget *pressures = dock(tr("Chamber pressures"), "pressureDock", m_pressureChart, Qt::BottomDockWidgetArea);
    QDockWidget *errors = dock(tr("Tip error"), "errorDock", m_errorChart, Qt::BottomDockWidgetArea);
    m_torqueDock = dock(tr("Handle torque"), "torqueDock", m_torqueChart, Qt::BottomDockWidgetArea);
    splitDockWidget(pressures, errors, Qt::Horizontal);

    m_messages = new MessageLogModel(this);
    m_messageView = new QTableView(this);
    m_messageView->setObjectName(QStringLiteral("messageLog"));
    m_messageView->setModel(m_messages);
    m_messageView->horizontalHeader()->setStretchLastSection(true);
    m_messageView->verticalHeader()->hide();
    m_messageView->setFocusPolicy(Qt::NoFocus);
    m_messageView->setSelectionBehavior(QAbstractItemView::SelectRows);
    QDockWidget *log = dock(tr("Messages"), "messageDock", m_messageView, Qt::BottomDockWidgetArea);
    splitDockWidget(errors, log, Qt::Horizontal);
    // Tip error and torque share a place: the torque comes forward while the handle works.
    tabifyDockWidget(errors, m_torqueDock);
    errors->raise();
    resizeDocks({pressures, errors, log}, {420, 300, 560}, Qt::Horizontal);
}

void MainWindow::setBenchDescription(const QString &text)
{
    m_bench->setText(text);
}

void MainWindow::setAnatomyMesh(const std::vector<Eigen::Vector3d> &verticesMm,
                                const std::vector<std::uint32_t> &triangles)
{
    if (SceneController *scene = m_sceneView->scene()) {
        scene->setAnatomyMesh(verticesMm, triangles);
        m_sceneView->frameScene();
    }
}

void MainWindow::setPath(const std::vector<Eigen::Vector3d> &pathMm, const std::vector<Eigen::Vector3d> &landmarksMm)
{
    m_pathPoints = pathMm.size();
    m_pathPerimeterMm = closedPathSpacing(pathMm).perimeterMm;
    m_pathLabel->setText(tr("%1 landmarks, %2 points, %3 mm")
                             .arg(landmarksMm.size())
                             .arg(pathMm.size())
                             .arg(m_pathPerimeterMm, 0, 'f', 1));
    m_progress->setRange(0, int(pathMm.size()));
    m_progress->setValue(0);
    updateActions();
    if (SceneController *scene = m_sceneView->scene()) {
        scene->setPath(pathMm, landmarksMm);
        m_sceneView->frameScene();
    }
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
        enabled = s.inContact;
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
    m_turnHandle->setEnabled(handleStep);
    if (m_turnHandle->isChecked() != s.handleTurning) {
        const QSignalBlocker blocker(m_turnHandle);
        m_turnHandle->setChecked(s.handleTurning);
    }

    QString where = QString::fromLatin1(toString(s.procedureState));
    if (s.anchor >= 0 && s.procedureState != S::Done)
        where = tr("%1 of %2 → target %3 · %4").arg(anchor).arg(s.anchorsPlanned).arg(s.anchorTarget + 1).arg(where);
    else if (s.procedureState == S::Done)
        where = tr("Done · %1 anchors implanted").arg(s.anchorsMm.size());
    if (s.procedureState == S::Load)
        where += s.preloadReached ? tr(" · preload reached") : tr(" · %1 N·mm").arg(s.torqueNmm, 0, 'f', 2);
    m_anchorLabel->setText(where);
    m_contactLabel->setText(!s.plateValid ? tr("plate not tracked")
                            : s.inContact ? tr("in contact · about %1 N").arg(s.contactForceEstimateN, 0, 'f', 2)
                                          : tr("%1 mm clear").arg(s.plateGapMm, 0, 'f', 1));
    m_contactLabel->setProperty("severity", s.inContact ? QStringLiteral("ok") : QString());

    // The torque plot while the handle matters, and a clear event when an anchor is in.
    if (entered && handleStep && m_torqueDock)
        m_torqueDock->raise();
    if (s.anchorsMm.size() > m_anchorsShown) {
        m_implantedBanner->setText(tr("ANCHOR %1 IMPLANTED").arg(s.anchorsMm.size()));
        m_implantedBanner->show();
        m_implantedBanner->raise();
        QTimer::singleShot(4000, m_implantedBanner, &QWidget::hide);
    }
    m_anchorsShown = s.anchorsMm.size();
}

void MainWindow::showSample(const LoopSample &s, const RobotView &robot)
{
    const bool changed = s.mode != m_mode || s.expertChambers != m_expertOn || s.target != m_target;
    m_mode = s.mode;
    m_expertOn = s.expertChambers;
    m_target = s.target;
    if (changed) {
        if (m_mode != LoopMode::Manual)
            stopJogging();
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
    updateProcedure(s);
    m_sessionTime->setText(QStringLiteral("%1:%2").arg(int(t) / 60, 2, 10, QLatin1Char('0')).arg(int(t) % 60, 2, 10, QLatin1Char('0')));
    m_trackerRate->setText(tr("tracker %1 Hz").arg(s.trackerRateHz, 0, 'f', 0));
    m_fps->setText(m_sceneView->isAvailable() ? tr("%1 fps").arg(m_sceneView->framesPerSecond()) : QString());
    m_progress->setValue(int(std::min(s.goalIndex, s.goalCount)));
    m_tipLabel->setText(s.tipValid ? tr("(%1, %2, %3) mm, error %4 mm")
                                         .arg(s.tipMm.x(), 0, 'f', 1)
                                         .arg(s.tipMm.y(), 0, 'f', 1)
                                         .arg(s.tipMm.z(), 0, 'f', 1)
                                         .arg(s.errorMm, 0, 'f', 2)
                                   : tr("no tracker data"));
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
        m_nextLabel->setText(s.expertChambers ? tr("Q/A, W/S, E/D drive chambers 1, 2, 3")
                                              : tr("Jog: arrows, Page Up/Down"));
        break;
    case LoopMode::Hold:
        m_stepLabel->setText(tr("Holding"));
        m_nextLabel->setText(tr("Resume (F6) when it is safe"));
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
}

void MainWindow::appendMessage(const LoopMessage &message)
{
    // The log only: a status-bar message would cover the mode indicator.
    m_messages->append(message);
    m_messageView->scrollToBottom();
}

void MainWindow::setDevices(const std::vector<DeviceStatus> &devices)
{
    m_devices->setRowCount(int(devices.size()));
    for (int r = 0; r < int(devices.size()); ++r) {
        const DeviceStatus &d = devices[std::size_t(r)];
        const QString texts[3] = {QString::fromStdString(d.name), QString::fromStdString(d.state),
                                  QString::fromStdString(d.detail)};
        for (int c = 0; c < 3; ++c) {
            auto *item = m_devices->item(r, c);
            if (!item) {
                item = new QTableWidgetItem;
                m_devices->setItem(r, c, item);
            }
            item->setText(texts[c]);
            if (c == 1)
                item->setForeground(d.state == "streaming" ? QColor(0x3c, 0xcf, 0x6e) : QColor(0xff, 0x6b, 0x6b));
        }
    }
    m_devices->resizeColumnsToContents();
}

void MainWindow::setLoopRateHz(double hz)
{
    m_loopRate->setText(tr("loop %1 Hz").arg(hz, 0, 'f', 0));
}

void MainWindow::updateModeIndicator()
{
    QString text = QString::fromLatin1(toString(m_mode));
    if (m_mode == LoopMode::Manual && m_expertOn)
        text += tr(" · EXPERT");
    m_modeIndicator->setText(text);
    m_modeIndicator->setStyleSheet(modeColor(m_mode));
    const bool manual = m_mode == LoopMode::Manual;
    m_manualBanner->setVisible(manual);
    m_manualBanner->setText(m_expertOn ? tr("MANUAL · EXPERT — Q/A W/S E/D: chambers 1–3 · Esc: E-STOP")
                                       : tr("MANUAL CONTACT — arrows: across the tool · PgUp/PgDn: along it · "
                                            "+/−: step · Esc: E-STOP"));
    m_estopBanner->setVisible(m_mode == LoopMode::EStop);
}

void MainWindow::setReplayMode(QWidget *bar, const QString &session)
{
    m_replay = true;
    setWindowTitle(tr("CoilPilot — replay of %1").arg(session));
    m_replayBanner = new QLabel(tr("REPLAY — %1 · a recorded session: nothing here moves the robot").arg(session), this);
    m_replayBanner->setObjectName(QStringLiteral("replayBanner"));
    m_replayBanner->setAlignment(Qt::AlignCenter);
    m_replayBanner->setWordWrap(true);
    if (auto *column = qobject_cast<QVBoxLayout *>(m_sceneView->parentWidget()->layout()->itemAt(0)->layout()))
        column->insertWidget(0, m_replayBanner);
    auto *transport = new QToolBar(tr("Replay"), this);
    transport->setObjectName(QStringLiteral("replayToolBar"));
    transport->setMovable(false);
    transport->addWidget(bar);
    addToolBar(Qt::BottomToolBarArea, transport);
    // The live console's Esc must still reach its E-stop: this window gives up its own.
    m_escape->setEnabled(false);
    m_estopButton->hide();
    m_resetButton->hide();
    m_controlMenu->setEnabled(false);
    m_importLandmarks->setEnabled(false);
    lockForReplay();
}

void MainWindow::lockForReplay()
{
    if (!m_replay)
        return;
    for (QAction *a : {m_start, m_pause, m_resume, m_manual, m_expert, m_vent, m_importLandmarks})
        a->setEnabled(false);
    for (QPushButton *b : {m_procedureNext, m_procedureAbort, m_turnHandle})
        b->setEnabled(false);
    for (QPushButton *b : m_targetButtons)
        b->setEnabled(false);
}

void MainWindow::timeJumped()
{
    m_messages->clear();
    m_trail.clear();
    m_lastSceneUpdate = Timestamp::min() / 2;
}

void MainWindow::updateActions()
{
    const bool idleLike = m_mode == LoopMode::Idle || m_mode == LoopMode::Hold || m_mode == LoopMode::Manual;
    const bool engaged = m_procedureState == ProcedureState::Implant; // an anchor is being driven
    m_start->setEnabled(idleLike && m_pathPoints > 0 && !engaged);
    m_pause->setEnabled(m_mode == LoopMode::Auto);
    m_resume->setEnabled(m_mode == LoopMode::Hold);
    m_manual->setEnabled(m_mode == LoopMode::Idle || m_mode == LoopMode::Hold || m_mode == LoopMode::Auto
                         || m_mode == LoopMode::Manual);
    m_manual->setChecked(m_mode == LoopMode::Manual);
    m_expert->setEnabled(m_mode == LoopMode::Manual && !engaged);
    m_expert->setChecked(m_mode == LoopMode::Manual && m_expertOn);
    m_resetButton->setEnabled(m_mode == LoopMode::EStop || m_mode == LoopMode::SafeHold);
    // A new path only while nothing follows the old one.
    m_importLandmarks->setEnabled(m_mode != LoopMode::Auto && m_mode != LoopMode::Manual);
    m_vent->setEnabled((m_mode == LoopMode::Idle || m_mode == LoopMode::Hold) && !engaged);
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
        m_jogStepLabel->setText(tr("step %1 mm").arg(jogStepMm(), 0, 'f', 2));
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
        m_jogging = true;
        emit jogRequested(jog);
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

void MainWindow::showEvent(QShowEvent *event)
{
    QMainWindow::showEvent(event);
    if (!m_docksSized) {
        // Once the window has its size: every device's row in view, the procedure panel
        // only as tall as it needs.
        m_docksSized = true;
        resizeDocks({m_procedureDock, m_devicesDock}, {310, 190}, Qt::Vertical);
    }
}

void MainWindow::changeEvent(QEvent *event)
{
    if (event->type() == QEvent::ActivationChange && !isActiveWindow())
        stopJogging(); // focus lost: whatever key was held, motion stops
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
