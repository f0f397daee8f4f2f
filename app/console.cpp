// SPDX-License-Identifier: BSD-3-Clause
#include "console.h"
#include "app/runtime/probe.h"

#include "devices/deviceregistry.h"
#include "devices/igtl/igtlserver.h"

#include "app/reports/experimentreport.h"
#include "ui/theme.h"
#include "replaycontroller.h"
#include "app/reports/report.h"
#include "app/reports/sessionlist.h"
#include "app/runtime/sessionjson.h"
#include "app/runtime/sessionrecorder.h"

#include "core/anatomy/landmarkset.h"
#include "core/anatomy/meshreader.h"
#include "core/files/outputbatch.h"
#include "core/files/pathcheck.h"
#include "core/format.h"
#include "core/model/workspace.h"
#include "ui/panels/landmarkimportdialog.h"
#include "ui/scene/glprobe.h"
#include "ui/panels/mainwindow.h"

#include <QFile>
#include <QJsonDocument>
#include <QFileDialog>
#include <QFileInfo>
#include <QFutureWatcher>
#include <QAbstractButton>
#include <QMessageBox>
#include <QMetaObject>
#include <QStandardPaths>
#include <QStorageInfo>
#include <QtConcurrent/QtConcurrentRun>

#include <limits>

namespace coil::app {

namespace {

// What the diagnostics show: the images, the summary line, the rejected candidates.
ui::MeasureDiagnosticsView diagnosticsView(const vision::MeasureDiagnostics &d)
{
    ui::MeasureDiagnosticsView view;
    const DiagnosticImages images = diagnosticImages(d);
    if (!images.topView.empty())
        view.topView = QImage(images.topView.data, images.topView.cols, images.topView.rows, int(images.topView.step),
                              QImage::Format_Grayscale8).copy();
    if (!images.candidateMap.empty())
        view.candidateMap = QImage(images.candidateMap.data, images.candidateMap.cols, images.candidateMap.rows,
                                   int(images.candidateMap.step), QImage::Format_BGR888).copy();
    view.summary = QString::fromStdString(d.summary());
    for (const auto &c : d.candidates) {
        if (c.accepted)
            continue;
        const char *search = c.search == vision::CandidateDiagnostic::Search::Dot    ? "dot"
                             : c.search == vision::CandidateDiagnostic::Search::Bore ? "bore"
                                                                                     : "head";
        view.rejected.push_back({QLatin1String(search), c.centreViewPx.x, c.centreViewPx.y, c.centreMm.x, c.centreMm.y,
                                 c.areaMm2, c.contrastLevels, QString::fromStdString(c.reason)});
    }
    return view;
}

constexpr int kPathPoints = 500;

/// A CT → base transform for the session: the rows of its linear part, then its translation.
std::string registrationJson(const Eigen::Affine3d &ctToBase)
{
    const Eigen::Matrix3d l = ctToBase.linear();
    return pointsJson({l.row(0).transpose(), l.row(1).transpose(), l.row(2).transpose(), ctToBase.translation()});
}
constexpr int kBackboneSamples = 161; // 8 per balloon of a 20-balloon stack, and the ends

} // namespace

Result<FittedPath> loadSampleAnnulus()
{
    return fitLandmarkFile(QStringLiteral(":/landmarks/sample-annulus.csv"), kPathPoints);
}

Result<std::unique_ptr<ConsoleController>> ConsoleController::create(const devices::BenchProfile &profile,
                                                                     std::uint64_t seed, ui::MainWindow &window,
                                                                     SessionRecorder *recorder)
{
    auto model = devices::nominalModel(profile);
    if (!model)
        return Error{model.error()};
    return std::unique_ptr<ConsoleController>(
        new ConsoleController(profile, seed, window, model.value().balloon, model.value().kinematics, recorder));
}

ConsoleController::ConsoleController(const devices::BenchProfile &profile, std::uint64_t seed,
                                     ui::MainWindow &window, BalloonModel balloon, Kinematics kinematics,
                                     SessionRecorder *recorder)
    : m_window(window), m_recorder(recorder), m_balloon(std::move(balloon)), m_kinematics(std::move(kinematics)), m_control(profile, seed),
      m_profileSource(QString::fromLatin1(devices::kDefaultProfilePath)), m_ctToBase(profile.ctToBase),
      m_profile(profile)
{
    ControlLoop *loop = m_control.loop();
    loop->setRecorder(recorder);
    if (recorder)
        window.appendMessage(LoopMessage{{}, Severity::Info, "recording",
                                         "recording this session to " + recorder->path().toStdString()});
    using ui::MainWindow;
    // Intents, GUI → control thread (thread-bridging: queued calls carrying values).
    auto queued = [loop](auto slot) {
        return [loop, slot] { QMetaObject::invokeMethod(loop, slot, Qt::QueuedConnection); };
    };
    connect(&window, &MainWindow::startTraceRequested, this, queued(&ControlLoop::startTrace));
    connect(&window, &MainWindow::pauseRequested, this, queued(&ControlLoop::pause));
    connect(&window, &MainWindow::resumeRequested, this, queued(&ControlLoop::resume));
    connect(&window, &MainWindow::resetRequested, this, queued(&ControlLoop::resetEmergencyStop));
    connect(&window, &MainWindow::jogStopped, this, queued(&ControlLoop::stopJog));
    connect(&window, &MainWindow::manualRequested, this, [loop](bool on) {
        QMetaObject::invokeMethod(loop, on ? &ControlLoop::enterManual : &ControlLoop::leaveManual,
                                  Qt::QueuedConnection);
    });
    connect(&window, &MainWindow::expertRequested, this, [loop](bool on) {
        QMetaObject::invokeMethod(loop, [loop, on] { loop->setExpertChambers(on); }, Qt::QueuedConnection);
    });
    connect(&window, &MainWindow::jogStarted, this, [loop](const Eigen::Vector3d &step) {
        QMetaObject::invokeMethod(loop, [loop, step] { loop->startJog(step); }, Qt::QueuedConnection);
    });
    connect(&window, &MainWindow::quitRequested, this, &ConsoleController::onQuitRequested);
    connect(&window, &MainWindow::chamberStepRequested, this, [loop](int chamber, double kPa) {
        QMetaObject::invokeMethod(loop, [loop, chamber, kPa] { loop->stepChamber(chamber, kPa); },
                                  Qt::QueuedConnection);
    });
    connect(&window, &MainWindow::goToTargetRequested, this, [loop](int n) {
        QMetaObject::invokeMethod(loop, [loop, n] { loop->goToTarget(n); }, Qt::QueuedConnection);
    });
    // The operator has read a clearance refusal and confirmed: the same, allowing contact.
    connect(&window, &MainWindow::startTraceAllowingContactRequested, this,
            queued(&ControlLoop::startTraceAllowingContact));
    connect(&window, &MainWindow::goToTargetAllowingContactRequested, this, [loop](int n) {
        QMetaObject::invokeMethod(loop, [loop, n] { loop->goToTargetAllowingContact(n); }, Qt::QueuedConnection);
    });
    connect(&window, &MainWindow::standOffRequested, this, [loop](double mm) {
        QMetaObject::invokeMethod(loop, [loop, mm] { loop->setStandOffMm(mm); }, Qt::QueuedConnection);
    });
    // The E-stop does not queue behind anything: a direct, thread-safe call.
    connect(&window, &MainWindow::emergencyStopRequested, this, [loop] { loop->emergencyStop(); });
    connect(&window, &MainWindow::procedureRequested, this, [loop](ProcedureState to) {
        QMetaObject::invokeMethod(loop, [loop, to] { loop->requestProcedure(to); }, Qt::QueuedConnection);
    });
    connect(&window, &MainWindow::procedureAbortRequested, this, queued(&ControlLoop::abortProcedure));
    connect(&window, &MainWindow::ventRequested, this, queued(&ControlLoop::ventChambers));
    connect(&window, &MainWindow::handleTurnRequested, this, [loop](bool on) {
        QMetaObject::invokeMethod(loop, [loop, on] { loop->turnSimulatedHandle(on); }, Qt::QueuedConnection);
    });
    connect(&window, &MainWindow::measureDialogRequested, this, [this] { openMeasureDialog(); });
    connect(&window, &MainWindow::importLandmarksRequested, this, &ConsoleController::importLandmarks);
    connect(&window, &MainWindow::importAnatomyRequested, this, &ConsoleController::importAnatomy);
    connect(&window, &MainWindow::anatomyDetailRequested, this, [this](bool full) {
        m_anatomyFull = full;
        if (!m_anatomyPath.isEmpty())
            importAnatomy(m_anatomyPath); // the same file, read again at the detail asked for
    });
    connect(&window, &MainWindow::replaySessionRequested, this, &ConsoleController::openReplay);
    // The report of the session so far: what is queued is written first.
    window.setExportReportEnabled(m_recorder != nullptr);
    connect(&window, &MainWindow::exportReportRequested, this, [this](const QString &folder) {
        if (!m_recorder)
            return;
        if (Status s = m_recorder->flush(); !s) {
            report(Severity::Warning, "report", "no report written: " + s.error());
            return;
        }
        exportReportFromWindow(m_window, m_recorder->path(), folder);
    });
    window.setSessionsEnabled(true);
    connect(&window, &MainWindow::sessionsRequested, this, [this] { openSessions(); });
    connect(&window, &MainWindow::deviceSetupRequested, this, [this] { openDeviceSetup(); });
    connect(&window, &MainWindow::actuatorCalibrationRequested, this, [this] { openActuatorCalibration(); });
    connect(&window, &MainWindow::trackerCalibrationRequested, this, [this] { openTrackerCalibration(); });
    connect(&window, &MainWindow::torqueCalibrationRequested, this, [this] { openTorqueCalibration(); });

    // State, control thread → GUI (thread-bridging: queued signals carrying values).
    connect(loop, &ControlLoop::snapshotReady, this, [this] { onSnapshot(m_control.loop()->latestSnapshot()); },
            Qt::QueuedConnection);
    connect(loop, &ControlLoop::messagesReady, this, [this] {
        for (const LoopMessage &m : m_control.loop()->takeMessages())
            m_window.appendMessage(m);
    }, Qt::QueuedConnection);
    connect(loop, &ControlLoop::calibrationReady, this, [this] { onCalibration(m_control.loop()->latestCalibration()); },
            Qt::QueuedConnection);
    connect(loop, &ControlLoop::torqueCaptureReady, this,
            [this] { onTorqueCapture(m_control.loop()->latestTorqueCapture()); }, Qt::QueuedConnection);
    connect(loop, &ControlLoop::devicesReady, this, [this] { m_window.setDevices(m_control.loop()->latestDevices()); },
            Qt::QueuedConnection);
    connect(loop, &ControlLoop::stopped, this, [this] {
        m_loopStopped = true;
        if (!m_quitting)
            return;
        // The messages of the vent (its failure, if any) are in the log; now the window goes.
        for (const LoopMessage &m : m_control.loop()->takeMessages())
            m_window.appendMessage(m);
        m_window.allowClose();
        m_window.close();
    }, Qt::QueuedConnection);
    connect(loop, &ControlLoop::startFailed, this, [this](const QString &reason) {
        post(Severity::Error, "start", reason.toStdString());
    }, Qt::QueuedConnection);
    window.setBenchDescription(QString::fromStdString(profile.name));
}

ConsoleController::~ConsoleController()
{
    if (m_broadcast)
        m_broadcast->takeLandmarks({}, {}); // the server outlives the console: nothing may reach it after
}

void ConsoleController::start()
{
    m_control.start();
}

void ConsoleController::setPath(const FittedPath &path)
{
    m_window.setPath(path.pathMm, path.landmarksMm, path.curveLengthMm);
    if (m_broadcast)
        m_broadcast->setPath(path.pathMm); // Slicer shows it beside the CT
    ControlLoop *loop = m_control.loop();
    QMetaObject::invokeMethod(loop, [loop, goals = path.pathMm, landmarks = path.landmarksMm] {
        loop->setPathAndLandmarks(goals, landmarks);
    }, Qt::QueuedConnection);
}

void ConsoleController::record(const std::string &kind, const std::string &cause, const std::string &text,
                               std::string data)
{
    if (m_recorder)
        m_recorder->event({m_lastSample.time, kind, Severity::Info, cause, text, std::move(data)});
}

void ConsoleController::post(Severity severity, const std::string &cause, const std::string &text)
{
    m_window.appendMessage(LoopMessage{m_lastSample.time, severity, cause, text});
}

void ConsoleController::report(Severity severity, const std::string &cause, const std::string &text)
{
    post(severity, cause, text);
    if (severity == Severity::Error) {
        // Not modal: the E-stop and the view stay live behind it.
        auto *box = new QMessageBox(QMessageBox::Warning, tr("Import"), QString::fromStdString(text),
                                    QMessageBox::Ok, &m_window);
        box->setObjectName(QStringLiteral("importError"));
        box->setAttribute(Qt::WA_DeleteOnClose);
        box->open();
    }
}

void ConsoleController::importLandmarks(const QString &path)
{
    auto landmarks = readLandmarkFile(path);
    if (!landmarks) {
        report(Severity::Error, "import", landmarks.error());
        return;
    }
    for (const auto &warning : landmarks.value().warnings)
        report(Severity::Warning, "import", warning);
    offerLandmarks(path, std::move(landmarks).value());
}

void ConsoleController::importSlicerLandmarks(const devices::IgtlLandmarks &received)
{
    // Slicer sends its world coordinates, RAS; the landmarks are kept in LPS, as a file's.
    const std::string source = format("3D Slicer ({} {} from {})", received.type, received.device, received.peer);
    anatomy::LandmarkSet set;
    set.source = {anatomy::CoordinateSystem::RAS, true};
    set.formatName = "3D Slicer over OpenIGTLink (" + received.type + ")";
    for (const auto &[label, point] : received.points) {
        set.pointsLpsMm.push_back(anatomy::toLps(point, anatomy::CoordinateSystem::RAS));
        set.labels.push_back(label);
    }
    if (set.pointsLpsMm.empty()) {
        report(Severity::Error, "import", source + ": no points");
        return;
    }
    if (auto checked = anatomy::checkLandmarkSet(set, source); !checked) {
        report(Severity::Error, "import", checked.error());
        return;
    }
    report(Severity::Info, "import", format("{}: {} landmarks received; confirm them to make them the path", source,
                                            set.pointsLpsMm.size()));
    offerLandmarks(QString::fromStdString(source), std::move(set));
}

void ConsoleController::offerLandmarks(const QString &source, anatomy::LandmarkSet landmarks)
{
    if (m_importDialog)
        m_importDialog->close();
    auto *dialog = new ui::LandmarkImportDialog(source, landmarks, m_ctToBase,
                                                [](const QString &file) { return readLandmarkFile(file); }, &m_window);
    dialog->setAttribute(Qt::WA_DeleteOnClose);
    m_importDialog = dialog;
    connect(dialog, &ui::LandmarkImportDialog::saveRegistrationRequested, this, &ConsoleController::saveRegistration);
    connect(dialog, &QDialog::accepted, this, [this, dialog, source, set = std::move(landmarks)] {
        acceptLandmarks(source, set, dialog->ctToBase());
    });
    dialog->open();
}

void ConsoleController::setBroadcast(devices::IgtlServer *server, const std::string &landmarkDevice)
{
    m_broadcast = server;
    if (server)
        server->takeLandmarks(landmarkDevice,
                              [this](const devices::IgtlLandmarks &landmarks) { importSlicerLandmarks(landmarks); });
}

Status ConsoleController::loadLandmarks(const std::string &source, anatomy::LandmarkSet landmarks,
                                        const Eigen::Affine3d &ctToBase)
{
    auto fitted = fitLandmarks(std::move(landmarks), source, kPathPoints, KnotSpacing::Uniform, ctToBase);
    if (!fitted)
        return Error{fitted.error()};
    // The same refusal as `coilpilot trace`: a path the robot cannot reach is not loaded.
    const auto unreachable = unreachablePoints(m_kinematics, m_balloon, fitted.value().pathMm);
    if (!unreachable.empty())
        return Error{source + ": " + std::to_string(unreachable.size()) + " of "
                     + std::to_string(fitted.value().pathMm.size())
                     + " path points are outside the robot's workspace (is the registration right?); "
                       "the path is unchanged"};
    m_ctToBase = ctToBase;
    record("landmarks", "import", source, pointsJson(fitted.value().landmarksMm));
    if (!ctToBase.matrix().isApprox(Eigen::Matrix4d::Identity())) {
        record("registration", "ctToBase", "CT to base in use (rows of the linear part, then the translation)",
               registrationJson(ctToBase));
    }
    setPath(fitted.value());
    post(Severity::Info, "import",
         source + ": " + std::to_string(fitted.value().landmarksMm.size()) + " landmarks, "
             + std::to_string(fitted.value().pathMm.size()) + " path points");
    return {};
}

void ConsoleController::acceptLandmarks(const QString &path, anatomy::LandmarkSet landmarks,
                                        const Eigen::Affine3d &ctToBase)
{
    if (auto loaded = loadLandmarks(path.toStdString(), std::move(landmarks), ctToBase); !loaded)
        report(Severity::Error, "import", loaded.error());
}

void ConsoleController::saveRegistration(const Eigen::Affine3d &ctToBase)
{
    QFile source(m_profileSource);
    if (!source.open(QIODevice::ReadOnly)) {
        report(Severity::Error, "registration", m_profileSource.toStdString() + ": cannot read: "
                                                    + source.errorString().toStdString());
        return;
    }
    const QByteArray original = source.readAll();
    const bool builtIn = m_profileSource.startsWith(QLatin1String(":/"));
    const QString target = QFileDialog::getSaveFileName(
        &m_window, tr("Save registration to bench profile"),
        builtIn ? QStringLiteral("bench-registered.json") : m_profileSource, tr("Bench profile (*.json)"));
    if (target.isEmpty())
        return;
    auto updated = devices::withCtToBase(original, ctToBase, m_profileSource.toStdString());
    if (!updated) {
        report(Severity::Error, "registration", updated.error());
        return;
    }
    // core/files: synced and renamed into place, never over a device node or a folder.
    const QByteArray &bytes = updated.value();
    if (Status s = files::writeFileAtomically(localPath(target), std::string_view(bytes.constData(), std::size_t(bytes.size())));
        !s) {
        report(Severity::Error, "registration", s.error());
        return;
    }
    report(Severity::Info, "registration", "ctToBase saved to " + target.toStdString());
    record("registration", "saved", "ctToBase saved to " + target.toStdString(),
           registrationJson(ctToBase));
}

void ConsoleController::importAnatomy(const QString &path)
{
    const std::uint64_t job = ++m_anatomyJob;
    m_anatomyPath = path;
    const std::string file = path.toStdString();
    anatomy::AnatomyOptions options;
    if (m_anatomyFull)
        options.maxTriangles = std::numeric_limits<std::size_t>::max();
    post(Severity::Info, "import", file + ": reading…");
    auto *watcher = new QFutureWatcher<Result<anatomy::SurfaceMesh>>(this);
    connect(watcher, &QFutureWatcherBase::finished, this, [this, watcher, job, file] {
        watcher->deleteLater();
        if (job != m_anatomyJob)
            return; // a newer import replaced this one
        Result<anatomy::SurfaceMesh> mesh = watcher->result();
        if (!mesh) {
            report(Severity::Error, "import", mesh.error());
            return;
        }
        for (const auto &warning : mesh.value().warnings)
            report(Severity::Info, "import", warning);
        std::vector<Eigen::Vector3d> inBase;
        inBase.reserve(mesh.value().verticesLpsMm.size());
        for (const auto &v : mesh.value().verticesLpsMm)
            inBase.push_back(m_ctToBase * v);
        m_window.setAnatomyMesh(inBase, mesh.value().triangles);
        report(Severity::Info, "import",
               file + ": " + std::to_string(mesh.value().triangleCount()) + " triangles (" + mesh.value().formatName
                   + ", " + anatomy::toString(mesh.value().source.system) + (m_anatomyFull ? ", full detail" : "")
                   + ")");
    });
    watcher->setFuture(QtConcurrent::run([file, options] { return anatomy::readAnatomy(file, options); }));
}

ui::RobotView robotView(const LoopSample &sample, const BalloonModel &balloon, const Kinematics &kinematics)
{
    // Drawn at the set points, not the measured pressures: near 0 kPa the model's cube
    // root turns 0.15 kPa of sensor noise into millimetres of imaginary bending.
    const Eigen::Vector3d lengths = balloon.lengthsMmClamped(sample.setpointKPa);
    return {kinematics.shape(lengths, kBackboneSamples), balloon.params().maxPressureKPa,
            balloon.params().balloonsPerStack};
}

ui::RobotView ConsoleController::robotFor(const LoopSample &sample) const
{
    return robotView(sample, m_balloon, m_kinematics);
}

ui::MainWindow *ConsoleController::openReplay(const QString &path)
{
    auto *window = new ui::MainWindow(ui::probeOpenGl());
    window->setAttribute(Qt::WA_DeleteOnClose);
    // A language chosen there is the console's choice too (kept for the next start).
    connect(window, &ui::MainWindow::languageChanged, &m_window, &ui::MainWindow::languageChanged);
    auto replay = ReplayController::open(path, *window);
    if (!replay) {
        delete window;
        report(Severity::Error, "replay", replay.error());
        return nullptr;
    }
    window->resize(ui::sizeOnScreen(window, QSize(1280, 800))); // a replay's layout is not kept
    window->show();
    return window;
}

ui::DeviceSetupDialog *ConsoleController::openDeviceSetup()
{
    if (m_deviceSetup) {
        m_deviceSetup->raise();
        return m_deviceSetup;
    }
    QFile source(m_profileSource);
    if (!source.open(QIODevice::ReadOnly)) {
        report(Severity::Error, "devices", m_profileSource.toStdString() + ": cannot read: " + source.errorString().toStdString());
        return nullptr;
    }
    std::map<QString, QStringList> drivers;
    for (const QString &role : ui::DeviceSetupDialog::roles())
        for (const std::string &d : devices::DeviceRegistry::instance().drivers(role.toStdString()))
            if (d != "replay") // a recording is replayed from File → Replay session
                drivers[role] << QString::fromStdString(d);
    // The whole profile, and every driver's settings: the devices are made (not connected).
    auto check = [](const QByteArray &json) -> Status {
        auto parsed = devices::parseBenchProfile(json, "the edited profile");
        if (!parsed)
            return Error{parsed.error()};
        if (auto bench = devices::DeviceRegistry::instance().create(parsed.value(), 1); !bench)
            return Error{bench.error()};
        return {};
    };
    auto *dialog = new ui::DeviceSetupDialog(source.readAll(), std::move(drivers), check, &m_window);
    dialog->setAttribute(Qt::WA_DeleteOnClose);
    m_deviceSetup = dialog;
    connect(dialog, &ui::DeviceSetupDialog::testRequested, this, [this](const QString &role, const QByteArray &json) {
        // That device alone, on a worker thread: the bench the console runs is not touched.
        auto *watcher = new QFutureWatcher<std::pair<QString, bool>>(this);
        connect(watcher, &QFutureWatcherBase::finished, this, [this, watcher, role] {
            watcher->deleteLater();
            const auto [text, ok] = watcher->result();
            if (m_deviceSetup)
                m_deviceSetup->showTestResult(role, text, ok);
        });
        watcher->setFuture(QtConcurrent::run([role, json]() -> std::pair<QString, bool> {
            auto profile = devices::parseBenchProfile(json, "the edited profile");
            if (!profile)
                return {QString::fromStdString(profile.error()), false};
            devices::BenchProfile one = profile.value();
            const auto spec = one.devices.find(role.toStdString());
            if (spec == one.devices.end())
                return {tr("no device set for this role"), false};
            one.devices = {*spec};
            auto bench = devices::DeviceRegistry::instance().create(one, 1);
            if (!bench)
                return {QString::fromStdString(bench.error()), false};
            const auto probes = probeBench(bench.value(), 1.0);
            if (probes.empty())
                return {tr("no device was made"), false};
            return {describe(probes.front()), probes.front().streamed()};
        }));
    });
    dialog->show();
    return dialog;
}

ui::MeasureDialog *ConsoleController::openMeasureDialog()
{
    if (m_measureDialog) {
        m_measureDialog->raise();
        return m_measureDialog;
    }
    auto *dialog = new ui::MeasureDialog(&m_window);
    dialog->setAttribute(Qt::WA_DeleteOnClose);
    m_measureDialog = dialog;
    dialog->setImplantedAnchors(int(m_lastSample.anchorsMm.size()));
    connect(dialog, &ui::MeasureDialog::measureRequested, this, [this](const ui::MeasureRequestView &view) {
        const MeasureRequest request{view.imagePath, view.markerSideMm, view.targetsPath, view.calibrationPath};
        const std::uint64_t job = ++m_measureJob;
        using Measured = std::pair<Result<MeasureResult>, vision::MeasureDiagnostics>;
        auto *watcher = new QFutureWatcher<Measured>(this);
        connect(watcher, &QFutureWatcherBase::finished, this, [this, watcher, job, request] {
            watcher->deleteLater();
            if (job != m_measureJob)
                return; // a newer photo replaced this one
            Measured measured = watcher->result();
            Result<MeasureResult> &result = measured.first;
            if (m_measureDialog && measured.second.markerFound)
                m_measureDialog->setDiagnostics(diagnosticsView(measured.second));
            if (!result) {
                if (m_measureDialog)
                    m_measureDialog->showError(QString::fromStdString(result.error()));
                post(Severity::Warning, "measure", result.error());
                return;
            }
            const vision::ImplantMeasurement &m = result.value().measurement;
            ui::MeasurementView view;
            const cv::Mat &bgr = result.value().overlay;
            view.overlay = QImage(bgr.data, bgr.cols, bgr.rows, int(bgr.step), QImage::Format_BGR888).copy();
            for (const auto &e : m.errors)
                view.rows.push_back({e.anchorIndex + 1, e.targetIndex + 1, e.errorMm, e.anchorMm.x, e.anchorMm.y,
                                     e.targetMm.x, e.targetMm.y});
            view.anchorsFound = int(m.anchors.size());
            view.targetsFound = int(m.targets.size());
            view.targetsFromPlan = m.targetsFromPlan;
            view.unmatchedAnchors = int(m.unmatchedAnchors.size());
            view.meanErrorMm = m.meanErrorMm;
            view.medianErrorMm = m.medianErrorMm;
            view.minErrorMm = m.minErrorMm;
            view.maxErrorMm = m.maxErrorMm;
            if (m_measureDialog)
                m_measureDialog->showResult(view);
            post(
                Severity::Info, "measure",
                format("{}: {} anchors measured, error mean {} mm, min {}, max {} ({} implanted this session)",
                       request.imagePath.toStdString(), m.errors.size(), fixed(m.meanErrorMm, 2),
                       fixed(m.minErrorMm, 2), fixed(m.maxErrorMm, 2), m_lastSample.anchorsMm.size()));
            record("measurement", "photo", request.imagePath.toStdString(),
                   QJsonDocument(measurementReport(request, m)).toJson(QJsonDocument::Compact).toStdString());
            m_lastMeasurement = std::move(result).value(); // `m` refers into it: last
            m_lastMeasureRequest = request;
        });
        watcher->setFuture(QtConcurrent::run([request] {
            vision::MeasureDiagnostics diagnostics;
            auto result = measurePhoto(request, &diagnostics);
            return Measured{std::move(result), std::move(diagnostics)};
        }));
    });
    connect(dialog, &ui::MeasureDialog::saveReportRequested, this, [this](const QString &path) {
        if (!m_lastMeasurement)
            return;
        if (Status s = writeJsonReport(path, measurementReport(m_lastMeasureRequest, m_lastMeasurement->measurement)); !s)
            report(Severity::Error, "measure", s.error());
    });
    connect(dialog, &ui::MeasureDialog::saveOverlayRequested, this, [this](const QString &path) {
        if (!m_lastMeasurement)
            return;
        if (Status s = writeOverlay(path, m_lastMeasurement->overlay); !s)
            report(Severity::Error, "measure", s.error());
    });
    dialog->show();
    return dialog;
}

void ConsoleController::onQuitRequested()
{
    if (m_quitting)
        return; // already stopping: the window closes when the loop has
    if (!m_control.thread()->isRunning() || m_loopStopped) {
        m_window.allowClose();
        m_window.close();
        return;
    }
    if (m_quitBox) {
        m_quitBox->raise(); // asked already
        return;
    }
    auto *box = new QMessageBox(QMessageBox::Warning, tr("Quit"),
                                tr("The bench is live (%1). Quitting stops the robot and vents every chamber "
                                   "first; the E-STOP stays live until the window closes.")
                                    .arg(ui::MainWindow::modeName(m_lastSample.mode)),
                                QMessageBox::Yes | QMessageBox::Cancel, &m_window);
    box->setObjectName(QStringLiteral("quitConfirmation"));
    m_quitBox = box;
    box->button(QMessageBox::Yes)->setText(tr("Stop, vent and quit"));
    box->setDefaultButton(QMessageBox::Cancel);
    box->setAttribute(Qt::WA_DeleteOnClose);
    box->setWindowModality(Qt::NonModal);
    connect(box, &QMessageBox::buttonClicked, this, [this, box](QAbstractButton *button) {
        if (box->standardButton(button) != QMessageBox::Yes || m_quitting)
            return;
        m_quitting = true;
        m_window.showQuitting(tr("Quitting: stopping the robot and venting every chamber before the window "
                                 "closes. Esc or the E-STOP stops the pumps at once."));
        ControlLoop *loop = m_control.loop();
        QMetaObject::invokeMethod(loop, &ControlLoop::stopForQuit, Qt::QueuedConnection);
    });
    box->show();
}

void ConsoleController::quitNow(const QString &why)
{
    if (m_quitting)
        return;
    if (!m_control.thread()->isRunning() || m_loopStopped) {
        m_window.allowClose();
        m_window.close();
        return;
    }
    m_quitting = true;
    if (m_quitBox)
        m_quitBox->close(); // the question is answered
    record("quit", "signal", why.toStdString());
    post(Severity::Warning, "quit", why.toStdString());
    m_window.showQuitting(tr("Quitting: stopping the robot and venting every chamber before the window "
                             "closes. Esc or the E-STOP stops the pumps at once."));
    ControlLoop *loop = m_control.loop();
    QMetaObject::invokeMethod(loop, &ControlLoop::stopForQuit, Qt::QueuedConnection);
}

QString ConsoleController::calibrationBlockedReason(const LoopSample &sample) const
{
    if (m_quitting || m_loopStopped)
        return tr("the bench is stopping");
    return QString::fromStdString(
        calibrationRefusal(sample.mode, sample.procedureState, sample.measuredKPa.maxCoeff()));
}

QString ConsoleController::sessionsFolder() const
{
    return m_recorder ? QFileInfo(m_recorder->path()).absolutePath()
                      : QStandardPaths::writableLocation(QStandardPaths::AppLocalDataLocation) + QStringLiteral("/sessions");
}

void ConsoleController::openSessions()
{
    if (m_sessionsDialog) {
        m_sessionsDialog->raise();
        m_sessionsDialog->activateWindow();
        return;
    }
    // Window-modal, not exec(): the loop's snapshots, and the E-stop, go on while it is open.
    const QString folder = sessionsFolder();
    auto *dialog = new ui::SessionsDialog(folder, listSessions(folder, m_recorder ? m_recorder->path() : QString()), &m_window);
    dialog->setAttribute(Qt::WA_DeleteOnClose);
    m_sessionsDialog = dialog;
    dialog->open();
}

void ConsoleController::checkDiskSpace()
{
    if (!m_recorder)
        return;
    if (!m_recordingClock.isValid())
        m_recordingClock.start();
    const double nowS = double(m_recordingClock.elapsed()) / 1000.0;
    if (nowS - m_lastDiskCheckS < kDiskCheckS)
        return;
    m_lastDiskCheckS = nowS;
    qint64 bytes = 0;
    for (const char *suffix : {"", "-wal"})
        bytes += QFileInfo(m_recorder->path() + QLatin1String(suffix)).size();
    if (m_recordingBytesAtStart < 0)
        m_recordingBytesAtStart = bytes;
    // This recording's own rate once it has run a minute; the measured console figure before.
    const double rate = nowS >= 60.0 ? double(bytes - m_recordingBytesAtStart) / nowS : kConsoleSessionBytesPerHour / 3600.0;
    const QStorageInfo disk(sessionsFolder());
    if (!disk.isValid() || nowS - m_lastDiskWarningS < kDiskRewarnS)
        return;
    if (auto warning = diskSpaceWarning(sessionsFolder(), double(disk.bytesAvailable()), rate)) {
        m_lastDiskWarningS = nowS;
        report(Severity::Warning, "disk-space", *warning);
    }
}

void ConsoleController::onSnapshot(const LoopSample &sample)
{
    m_lastSample = sample;
    checkDiskSpace();
    if (!m_calibration.active()) {
        // A wizard says before Start what would refuse it, not after, over an empty plot.
        const QString blocked = calibrationBlockedReason(sample);
        for (ui::CalibrationWizard *wizard : {static_cast<ui::CalibrationWizard *>(m_actuatorWizard.data()),
                                              static_cast<ui::CalibrationWizard *>(m_trackerWizard.data())})
            if (wizard)
                wizard->setStartBlocked(blocked);
    }
    const ui::RobotView robot = robotFor(sample);
    m_window.showSample(sample, robot);
    if (const LoopTiming t = m_control.loop()->timing(); t.measured)
        m_window.setLoopTiming({t.rateHz, t.deadlines.lateP99Us / 1000.0, t.deadlines.missedPerMinute,
                                QString::fromStdString(describeTiming(t))});
    if (m_broadcast) {
        // The measured tip, oriented as the model has the tool: the tracker's tip sensor
        // gives the position the loop closes on.
        devices::RobotBroadcast b;
        b.tipToBase.linear() = robot.shape.toolTip.rotation;
        b.tipToBase.translation() = sample.tipMm;
        b.tipValid = sample.tipValid;
        b.goalMm = sample.goalMm;
        b.haveGoal = sample.haveGoal;
        b.mode = sample.mode;
        b.targetsMm = sample.targetsMm;
        for (const Pose &p : robot.shape.backbone)
            b.backboneMm.push_back(p.positionMm);
        // Stamped by the wall clock, as Slicer expects: the snapshot is a few ms old at
        // most; the tip's reading was older by the tracker's age.
        b.sampledAt = std::chrono::system_clock::now();
        if (sample.trackerAgeMs > 0.0)
            b.tipAge = std::chrono::duration_cast<std::chrono::nanoseconds>(
                std::chrono::duration<double, std::milli>(sample.trackerAgeMs));
        m_broadcast->publish(b, std::chrono::duration_cast<Timestamp>(std::chrono::steady_clock::now().time_since_epoch()));
    }
}

namespace {

ui::CalibrationProgressView progressView(const CalibrationProgress &p, const devices::BenchProfile &profile,
                                         const BalloonModel &balloon, const Kinematics &kinematics)
{
    using State = CalibrationProgress::State;
    using ViewState = ui::CalibrationProgressView::State;
    ui::CalibrationProgressView v;
    switch (p.state) {
    case State::None:
    case State::Watching: v.state = ViewState::Watching; break;
    case State::Running: v.state = ViewState::Running; break;
    case State::Done: v.state = ViewState::Done; break;
    case State::Failed: v.state = p.stoppedByEStop ? ViewState::Stopped : ViewState::Failed; break;
    case State::Cancelled: v.state = ViewState::Cancelled; break;
    }
    v.failure = QString::fromStdString(p.failure);
    v.hold = int(p.holdIndex);
    v.holds = int(p.holdCount);
    v.benchTimeS = p.benchTimeS;
    v.observations = p.observations;
    for (const std::string &note : p.notes)
        v.notes << QString::fromStdString(note);
    v.clearanceChecked = p.clearanceChecked;
    if (p.request.kind == CalibrationRequest::Kind::Tracker) {
        auto modelTip = [&](const Eigen::Vector3d &kPa) {
            return kinematics.toolTip(balloon.lengthsMmClamped(kPa)).positionMm;
        };
        for (const PlannedHold &h : p.plan)
            v.plannedTipsMm.push_back(modelTip(h.pressuresKPa));
        for (const BenchObservation &o : p.observations) {
            v.modelTipsMm.push_back(modelTip(o.pressuresKPa));
            v.trackedTipsMm.push_back(profile.trackerToBase * o.tipTrackerMm);
        }
    }
    return v;
}

} // namespace

ui::ActuatorWizard *ConsoleController::openActuatorCalibration()
{
    if (m_actuatorWizard) {
        m_actuatorWizard->raise();
        m_actuatorWizard->activateWindow();
        return m_actuatorWizard;
    }
    const double ceiling = m_profile.limits.maxPressureKPa;
    auto *wizard = new ui::ActuatorWizard(ceiling, kMinActuatorSweepKPa, kCalibrationBiasKPa, [](double maxKPa) {
        return int(actuatorSweepPlan(maxKPa, kCalibrationBiasKPa).size());
    }, &m_window);
    wizard->setAttribute(Qt::WA_DeleteOnClose);
    m_actuatorWizard = wizard;
    connect(wizard, &ui::ActuatorWizard::startRequested, this, [this](double maxKPa) {
        CalibrationRequest r;
        r.kind = CalibrationRequest::Kind::Actuator;
        r.maxKPa = maxKPa;
        startCalibration(r);
    });
    connectCalibrationWizard(wizard, CalibrationRequest::Kind::Actuator);
    wizard->show();
    return wizard;
}

ui::TrackerWizard *ConsoleController::openTrackerCalibration()
{
    if (m_trackerWizard) {
        m_trackerWizard->raise();
        m_trackerWizard->activateWindow();
        return m_trackerWizard;
    }
    auto *wizard = new ui::TrackerWizard(kMinTrackerPoses, kCalibrationBiasKPa,
                                         std::min(kTrackerPoseMaxKPa, m_profile.limits.maxPressureKPa), &m_window);
    wizard->setAttribute(Qt::WA_DeleteOnClose);
    m_trackerWizard = wizard;
    connect(wizard, &ui::TrackerWizard::startRequested, this, [this](int poses) {
        CalibrationRequest r;
        r.kind = CalibrationRequest::Kind::Tracker;
        r.poses = poses;
        startCalibration(r);
    });
    connect(wizard, &ui::TrackerWizard::poseExclusionChanged, this, [this](int pose, bool excluded) {
        if (pose >= 0 && std::size_t(pose) < m_excludedPoses.size()) {
            m_excludedPoses[std::size_t(pose)] = excluded;
            registerTrackerPoses();
        }
    });
    connectCalibrationWizard(wizard, CalibrationRequest::Kind::Tracker);
    wizard->show();
    return wizard;
}

void ConsoleController::connectCalibrationWizard(ui::CalibrationWizard *wizard, CalibrationRequest::Kind kind)
{
    connect(wizard, &ui::CalibrationWizard::saveRequested, this,
            [this, kind](const QString &path) { saveCalibration(kind, path); });
    connect(wizard, &ui::CalibrationWizard::cancelRequested, this, [loop = m_control.loop()] {
        QMetaObject::invokeMethod(loop, &ControlLoop::cancelCalibration, Qt::QueuedConnection);
    });
    // The E-stop does not queue behind anything: a direct, thread-safe call.
    connect(wizard, &ui::CalibrationWizard::emergencyStopRequested, this,
            [loop = m_control.loop()] { loop->emergencyStop(); });
}

ui::CalibrationWizard *ConsoleController::wizardFor(CalibrationRequest::Kind kind) const
{
    if (kind == CalibrationRequest::Kind::Actuator)
        return m_actuatorWizard.data();
    return m_trackerWizard.data();
}

void ConsoleController::startCalibration(const CalibrationRequest &request)
{
    if (m_calibration.active()) {
        // The other wizard's run: the loop would refuse it too.
        if (ui::CalibrationWizard *wizard = wizardFor(request.kind)) {
            ui::CalibrationProgressView refused;
            refused.state = ui::CalibrationProgressView::State::Failed;
            refused.failure = QStringLiteral("another calibration is running: wait for it or cancel it");
            wizard->showProgress(refused);
        }
        return;
    }
    m_startedKind = request.kind;
    ControlLoop *loop = m_control.loop();
    QMetaObject::invokeMethod(loop, [loop, request] { loop->startCalibration(request); }, Qt::QueuedConnection);
}

void ConsoleController::onCalibration(const CalibrationProgress &progress)
{
    if (progress.id == 0)
        return;
    if (progress.id > m_calibration.id) {
        // A new run: a wizard's, if one asked for this kind.
        m_ownedRun = m_startedKind == progress.request.kind ? progress.id : 0;
        m_startedKind.reset();
    }
    m_calibration = progress;
    if (progress.id != m_ownedRun)
        return;
    ui::CalibrationWizard *wizard = wizardFor(progress.request.kind);
    if (wizard)
        wizard->showProgress(progressView(progress, m_profile, m_balloon, m_kinematics));
    if (progress.state != CalibrationProgress::State::Done || progress.id == m_fittedRun)
        return;
    m_fittedRun = progress.id;
    m_calibrationHolds = progress.observations;
    m_actuatorResult.reset();
    m_trackerResult.reset();
    if (progress.request.kind == CalibrationRequest::Kind::Actuator) {
        fitActuator(progress);
    } else {
        m_excludedPoses.assign(m_calibrationHolds.size(), false);
        registerTrackerPoses();
    }
}

void ConsoleController::fitActuator(const CalibrationProgress &progress)
{
    ui::ActuatorResultView view;
    view.holds = int(m_calibrationHolds.size());
    view.benchTimeS = progress.benchTimeS;
    view.stictionBelowKPa = kStictionBelowKPa;
    auto calibrated = calibrateActuator(m_profile, m_calibrationHolds);
    if (!calibrated) {
        view.error = QString::fromStdString(calibrated.error());
        report(Severity::Warning, "calibration", "the actuator fit failed: " + calibrated.error());
    } else {
        const ActuatorCalibration &c = calibrated.value();
        view.plot = actuatorPlot(m_profile, c, m_calibrationHolds, progress.request.maxKPa);
        view.before = c.beforeFigures;
        view.after = c.afterFigures;
        view.constantsBefore = c.before;
        view.constantsAfter = c.fit.constants;
        view.bandBeforeKPa = m_profile.balloon.stictionBelowKPa;
        view.bandAfterKPa = c.balloon.stictionBelowKPa;
        view.bandExponentAfter = c.balloon.stictionExponent;
        view.bandPlayAfterMm = c.balloon.stictionPlayMm;
        view.mountingOffsetMm = c.mountingOffset.translationMm;
        view.mountingOffsetDeg = c.mountingOffset.rotationDeg;
        view.mountingLooksOff = c.mountingLooksOff;
        view.refusal = QString::fromStdString(c.undetermined);
        if (!c.undetermined.empty())
            report(Severity::Warning, "calibration", "the actuator fit is not offered for saving: " + c.undetermined);
        report(Severity::Info, "calibration",
               format("actuator fit: above {} kPa max error {} -> {} mm, RMS {} -> {} mm", kStictionBelowKPa,
                      fixed(worstOf(c.beforeFigures, &ChamberErrorFigures::maxAboveMm), 2),
                      fixed(worstOf(c.afterFigures, &ChamberErrorFigures::maxAboveMm), 2),
                      fixed(worstOf(c.beforeFigures, &ChamberErrorFigures::rmsAboveMm), 2),
                      fixed(worstOf(c.afterFigures, &ChamberErrorFigures::rmsAboveMm), 2)));
        m_actuatorResult = c;
    }
    if (m_actuatorWizard)
        m_actuatorWizard->showResult(view);
}

void ConsoleController::registerTrackerPoses()
{
    ui::TrackerResultView view;
    view.benchTimeS = m_calibration.benchTimeS;
    auto registration = registerTracker(m_profile.balloon, m_profile.geometry, m_profile.trackerToBase,
                                        m_calibrationHolds, m_excludedPoses);
    m_trackerResult.reset();
    for (std::size_t k = 0; k < m_calibrationHolds.size(); ++k) {
        ui::TrackerResultView::Pose pose;
        pose.pressuresKPa = m_calibrationHolds[k].pressuresKPa;
        pose.frames = m_calibrationHolds[k].frames;
        pose.excluded = k < m_excludedPoses.size() && m_excludedPoses[k];
        pose.residualMm = pose.looTreMm = std::numeric_limits<double>::quiet_NaN();
        if (registration) {
            pose.residualMm = registration.value().residualsMm[k];
            pose.looTreMm = registration.value().looTreMm[k];
        }
        view.poses.push_back(pose);
    }
    if (!registration) {
        view.refusal = QString::fromStdString(registration.error());
    } else {
        const TrackerRegistration &r = registration.value();
        view.freMm = r.freMm;
        view.treMm = r.treMm;
        view.usedPoses = r.usedPoses;
        const PoseDifference change = poseDifference(r.trackerToBase, m_profile.trackerToBase);
        view.changeMm = change.translationMm;
        view.changeDeg = change.rotationDeg;
        view.changeAtTipsMm = poseDifference(r.trackerToBase, m_profile.trackerToBase,
                                             meanTrackedTipMm(r.trackerToBase, m_calibrationHolds))
                                  .translationMm;
        m_trackerResult = r;
    }
    if (m_trackerWizard)
        m_trackerWizard->showResult(view);
}

void ConsoleController::saveCalibration(CalibrationRequest::Kind kind, const QString &path)
{
    ui::CalibrationWizard *wizard = wizardFor(kind);
    auto fail = [&](const std::string &why) {
        report(Severity::Warning, "calibration", why);
        if (wizard)
            wizard->showSaveError(QString::fromStdString(why));
    };
    if (files::sameFile(QFile::encodeName(path).toStdString(), QFile::encodeName(m_profileSource).toStdString()))
        return fail(quote(path.toStdString())
                    + " is the profile the console was started with: save the calibration to a new file");
    const std::string target = path.toStdString();
    Result<QByteArray> bytes = Error{"nothing to save: no calibration has been done"};
    if (kind == CalibrationRequest::Kind::Actuator && m_actuatorResult)
        bytes = withActuatorCalibration(m_profile.sourceJson, *m_actuatorResult, target);
    else if (kind == CalibrationRequest::Kind::Tracker && m_trackerResult)
        bytes = withTrackerToBase(m_profile.sourceJson, m_trackerResult->trackerToBase, target);
    if (!bytes)
        return fail(bytes.error());
    const QByteArray &b = bytes.value();
    if (Status s = files::writeFileAtomically(localPath(path), std::string_view(b.constData(), std::size_t(b.size())));
        !s)
        return fail(s.error());
    const std::string what = kind == CalibrationRequest::Kind::Actuator ? "actuator" : "tracker";
    report(Severity::Info, "calibration", "the " + what + " calibration saved to " + target);
    record("calibration", "saved", "the " + what + " calibration saved to " + target);
    if (wizard)
        wizard->showSaved(path);
}

ui::TorqueWizard *ConsoleController::openTorqueCalibration()
{
    if (m_torqueWizard) {
        m_torqueWizard->raise();
        m_torqueWizard->activateWindow();
        return m_torqueWizard;
    }
    const auto torque = m_profile.devices.find("torque");
    const bool simulated = torque != m_profile.devices.end() && torque->second.driver == "sim";
    auto *wizard = new ui::TorqueWizard(simulated, kMaxFixtureTorqueNmm, mediumPreset(AnchorMedium::Tissue).preloadNmm,
                                        &m_window);
    wizard->setAttribute(Qt::WA_DeleteOnClose);
    m_torqueWizard = wizard;
    m_torquePairs.clear();
    m_pendingCapture.reset();
    m_torqueDegree = wizard->degree();
    connect(wizard, &ui::TorqueWizard::captureRequested, this, [this](const ui::TorqueCaptureIntent &intent) {
        using Reference = ui::TorqueCaptureIntent::Reference;
        m_pendingReferenceNmm = m_pendingReferenceSpreadNmm = std::numeric_limits<double>::quiet_NaN();
        if (intent.reference == Reference::Typed) {
            m_pendingReferenceNmm = intent.typedNmm;
        } else if (intent.reference == Reference::File) {
            auto hold = readReferenceHold(intent.filePath);
            if (!hold) {
                report(Severity::Warning, "calibration", "torque hold not captured: " + hold.error());
                if (m_torqueWizard)
                    m_torqueWizard->captureFailed(QString::fromStdString(hold.error()));
                return;
            }
            m_pendingReferenceNmm = hold.value().mean;
            m_pendingReferenceSpreadNmm = hold.value().stdDev;
        }
        m_pendingCapture = intent;
        m_torqueCaptureAsked = true;
        TorqueCaptureRequest request;
        request.applyFixture = intent.reference == Reference::Simulated;
        request.fixtureNmm = intent.fixtureNmm;
        ControlLoop *loop = m_control.loop();
        QMetaObject::invokeMethod(loop, [loop, request] { loop->captureTorqueHold(request); }, Qt::QueuedConnection);
    });
    connect(wizard, &ui::TorqueWizard::deletePairRequested, this, [this](int pair) {
        if (pair < 0 || pair >= int(m_torquePairs.size()))
            return;
        m_torquePairs.erase(m_torquePairs.begin() + pair);
        fitTorquePairs();
    });
    connect(wizard, &ui::TorqueWizard::degreeChanged, this, [this](int degree) {
        m_torqueDegree = degree;
        fitTorquePairs();
    });
    connect(wizard, &ui::TorqueWizard::saveRequested, this, &ConsoleController::saveTorqueCalibration);
    connect(wizard, &ui::TorqueWizard::closed, this, [this, loop = m_control.loop()] {
        m_pendingCapture.reset();
        QMetaObject::invokeMethod(loop, &ControlLoop::releaseTorqueFixture, Qt::QueuedConnection);
    });
    // The E-stop does not queue behind anything: a direct, thread-safe call.
    connect(wizard, &ui::TorqueWizard::emergencyStopRequested, this,
            [loop = m_control.loop()] { loop->emergencyStop(); });
    fitTorquePairs();
    wizard->show();
    return wizard;
}

void ConsoleController::onTorqueCapture(const TorqueCapture &capture)
{
    // A capture is announced when it starts and when it ends; only its end matters here.
    if (capture.id <= m_torqueCaptureSeen || capture.state == TorqueCapture::State::Capturing
        || capture.state == TorqueCapture::State::None)
        return;
    m_torqueCaptureSeen = capture.id;
    // Only the capture this wizard asked for: the one after its request.
    if (!m_torqueCaptureAsked || !m_pendingCapture)
        return;
    m_torqueCaptureAsked = false;
    const ui::TorqueCaptureIntent intent = *m_pendingCapture;
    m_pendingCapture.reset();
    if (!m_torqueWizard)
        return;
    if (capture.state == TorqueCapture::State::Failed)
        return m_torqueWizard->captureFailed(QString::fromStdString(capture.failure));
    ui::TorqueResultView::Pair pair;
    pair.counts = capture.countsMean;
    pair.countsSpread = capture.countsSpread;
    pair.reference = intent.reference;
    if (intent.reference == ui::TorqueCaptureIntent::Reference::Simulated) {
        if (!std::isfinite(capture.referenceNmm))
            return m_torqueWizard->captureFailed(QStringLiteral("the simulated reference sensor gave no reading"));
        pair.torqueNmm = capture.referenceNmm;
        pair.torqueSpreadNmm = capture.referenceSpreadNmm;
    } else {
        pair.torqueNmm = m_pendingReferenceNmm;
        pair.torqueSpreadNmm = m_pendingReferenceSpreadNmm;
    }
    m_torquePairs.push_back(pair);
    fitTorquePairs();
}

void ConsoleController::fitTorquePairs()
{
    if (!m_torqueWizard)
        return;
    ui::TorqueResultView view;
    view.degree = m_torqueDegree;
    view.preloadNmm = mediumPreset(AnchorMedium::Tissue).preloadNmm;
    view.pairs = m_torquePairs;
    std::vector<CalibrationPair> pairs;
    for (const auto &p : m_torquePairs)
        pairs.push_back({p.counts, p.torqueNmm});
    for (auto &p : view.pairs)
        p.residualNmm = std::numeric_limits<double>::quiet_NaN();
    if (auto fit = TorqueCalibration::fit(pairs, m_torqueDegree); !fit) {
        view.fitError = QString::fromStdString(fit.error());
        view.refusal = view.fitError;
    } else {
        const TorqueCalibration &c = fit.value();
        view.fitted = true;
        view.rmsNmm = c.rmsErrorNmm();
        view.maxNmm = c.maxErrorNmm();
        view.rangeFromNmm = std::min(c.torqueNmm(c.minCounts()), c.torqueNmm(c.maxCounts()));
        view.rangeToNmm = std::max(c.torqueNmm(c.minCounts()), c.torqueNmm(c.maxCounts()));
        for (auto &p : view.pairs)
            p.residualNmm = c.torqueNmm(p.counts) - p.torqueNmm;
        constexpr int kCurvePoints = 64;
        for (int k = 0; k <= kCurvePoints; ++k) {
            const double counts = c.minCounts() + (c.maxCounts() - c.minCounts()) * k / kCurvePoints;
            view.curve.emplace_back(counts, c.torqueNmm(counts));
        }
        // The CLI's checks, on exactly what the profile would store.
        if (auto outcome = calibrateTorque(m_profile, pairs, m_torqueDegree, "the captured pairs"); !outcome)
            view.refusal = QString::fromStdString(outcome.error());
    }
    m_torqueWizard->showResult(view);
}

void ConsoleController::saveTorqueCalibration(const QString &path)
{
    auto fail = [&](const std::string &why) {
        report(Severity::Warning, "calibration", why);
        if (m_torqueWizard)
            m_torqueWizard->showSaveError(QString::fromStdString(why));
    };
    if (files::sameFile(QFile::encodeName(path).toStdString(), QFile::encodeName(m_profileSource).toStdString()))
        return fail(quote(path.toStdString())
                    + " is the profile the console was started with: save the calibration to a new file");
    std::vector<CalibrationPair> pairs;
    for (const auto &p : m_torquePairs)
        pairs.push_back({p.counts, p.torqueNmm});
    const std::string what = format("the {} captured pairs", pairs.size());
    auto saved = calibrateTorqueAndSave(m_profile, m_profileSource, std::move(pairs), m_torqueDegree, what,
                                        path);
    if (!saved)
        return fail(saved.error());
    const TorqueFitFigures &f = saved.value().figures;
    const std::string text = format("the torque calibration (degree {}, {} pairs, RMS {} N·mm, max {} N·mm) saved to {}",
                                    m_torqueDegree, f.pairs, fixed(f.rmsErrorNmm, 2), fixed(f.maxErrorNmm, 2),
                                    path.toStdString());
    report(Severity::Info, "calibration", text);
    record("calibration", "saved", text);
    if (m_torqueWizard)
        m_torqueWizard->showSaved(path);
}

} // namespace coil::app
