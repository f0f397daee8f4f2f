// SPDX-License-Identifier: BSD-3-Clause
// The console's side of tissue-aware tracing, offscreen: the path coloured by its clearance
// from the plate's swept volume and the volume as a slab (the scene's entities, built without
// a renderer), the clearance line and the stand-off control, and the confirmation asked after
// a clearance refusal — on a window fed by hand and on the real console with a simulated bench.
#include "app/console.h"
#include "app/runtime/landmarkfile.h"
#include "devices/benchprofile.h"
#include "ui/scene/glprobe.h"
#include "ui/panels/mainwindow.h"
#include "ui/panels/messagelog.h"
#include "ui/scene/scenecontroller.h"

#include <Qt3DCore/QEntity>

#include <QAction>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QMessageBox>
#include <QPushButton>
#include <QSignalSpy>
#include <QtTest>

#include <cmath>
#include <numbers>

using namespace coil;

namespace {

/// A closed path around the z axis whose height goes from 34 to 44 mm and back.
std::vector<Eigen::Vector3d> wavyPath(std::size_t n = 60)
{
    std::vector<Eigen::Vector3d> path;
    for (std::size_t i = 0; i < n; ++i) {
        const double a = 2.0 * std::numbers::pi * double(i) / double(n);
        path.emplace_back(10.0 * std::cos(a), 10.0 * std::sin(a), 39.0 + 5.0 * std::cos(a));
    }
    return path;
}

/// The default bench's plate: its surface seen from z 42 to z 50, its normal down (toward
/// the robot), so that a point's clearance is 42 − z.
SweptSurface plateSweep()
{
    SweptSurface t;
    t.valid = true;
    t.normal = {0.0, 0.0, -1.0};
    t.nearMm = -42.0;
    t.farMm = -50.0;
    t.centreMm = {1.0, -2.0, 46.0};
    t.observedS = 2.0;
    return t;
}

/// What the classes must be for a point at height z, worked out by hand: 2 mm margin.
ClearanceClass expectedClass(double z)
{
    return z > 42.0 ? ClearanceClass::Inside : z > 40.0 ? ClearanceClass::WithinMargin : ClearanceClass::Clear;
}

LoopSample sampleWith(const SweptSurface &tissue, LoopMode mode = LoopMode::Idle)
{
    LoopSample s;
    s.time = std::chrono::seconds(3);
    s.mode = mode;
    s.tipValid = true;
    s.plateValid = tissue.valid;
    s.tissue = tissue;
    s.tissueMarginMm = 2.0;
    s.projectedTargetsMm = {{0, 0, 34}, {5, 0, 34}, {0, 5, 34}};
    return s;
}

LoopMessage clearanceRefusal()
{
    return {std::chrono::seconds(3), Severity::Warning, "clearance",
            "12 of 60 path points come closer than 2 mm to the plate's swept volume: the first is point 8 "
            "(nearest landmark 2), 1.2 mm clear; the worst is point 1 (nearest landmark 1), 2.0 mm inside it: "
            "refused (allow contact to go on anyway)"};
}

/// The sample annulus raised into the plate's sweep, as the console builds it.
struct Console {
    ui::MainWindow window{ui::probeOpenGl()};
    std::unique_ptr<app::ConsoleController> controller;
    LoopSample last;
    QObject context;

    explicit Console(const QString &landmarks)
    {
        auto profile = devices::loadBenchProfile(QString::fromLatin1(devices::kDefaultProfilePath)).value();
        controller = app::ConsoleController::create(profile, 1, window).value();
        controller->setPath(app::fitLandmarkFile(landmarks, 500).value());
        QObject::connect(controller->loop(), &app::ControlLoop::snapshotReady, &context,
                         [this] { last = controller->loop()->latestSnapshot(); }, Qt::QueuedConnection);
        controller->start();
        window.resize(1280, 800);
        window.show();
    }
    QString modeText() { return window.findChild<QLabel *>(QStringLiteral("modeIndicator"))->text(); }
    /// The log's rows of this cause.
    std::vector<int> rows(const char *cause)
    {
        std::vector<int> found;
        ui::MessageLogModel *log = window.messages();
        for (int r = 0; r < log->rowCount(); ++r)
            if (log->message(r).cause == cause)
                found.push_back(r);
        return found;
    }
};

const QString kThroughTissue = QStringLiteral(COILPILOT_TEST_DATA_DIR "/landmarks/through-tissue.csv");

} // namespace

class TestTissueView : public QObject {
    Q_OBJECT
private slots:
    void initTestCase()
    {
        QCOMPARE(QGuiApplication::platformName(), QStringLiteral("offscreen"));
        app::registerLoopMetaTypes();
    }

    void theSceneColoursThePathByClearanceAndDrawsTheSweptVolume()
    {
        Qt3DCore::QEntity root;
        ui::SceneController scene(&root);
        const auto path = wavyPath();
        scene.setPath(path, {});
        QVERIFY(scene.pathTriangles(ClearanceClass::Clear) > 0);
        QCOMPARE(scene.pathTriangles(ClearanceClass::Inside), 0);
        QVERIFY(!scene.sweptVolumeEntity()->isEnabled());

        const SweptSurface tissue = plateSweep();
        const auto classes = ui::pathClearanceClasses(tissue, path, Eigen::Vector3d::Zero(), 2.0);
        int near = 0, inside = 0;
        for (std::size_t i = 0; i < path.size(); ++i) {
            QCOMPARE(int(classes[i]), int(expectedClass(path[i].z())));
            near += classes[i] == ClearanceClass::WithinMargin;
            inside += classes[i] == ClearanceClass::Inside;
        }
        QVERIFY(near > 0 && inside > 0);
        scene.setPathClearance(classes, Eigen::Vector3d::Zero());
        scene.setSweptVolume(tissue);
        QVERIFY(scene.pathClasses() == classes);
        for (ClearanceClass c : {ClearanceClass::Clear, ClearanceClass::WithinMargin, ClearanceClass::Inside})
            QVERIFY2(scene.pathTriangles(c) > 0, coil::toString(c));
        // Three distinct colours, the clear one the path's own.
        QCOMPARE(ui::clearanceColor(ClearanceClass::Clear), ui::sceneColors::path);
        QVERIFY(ui::clearanceColor(ClearanceClass::WithinMargin) != ui::clearanceColor(ClearanceClass::Inside));
        QVERIFY(ui::clearanceColor(ClearanceClass::WithinMargin) != ui::sceneColors::path);
        // Each run is drawn once: as many rings as points, one tube per class in all.
        const int total = scene.pathTriangles(ClearanceClass::Clear) + scene.pathTriangles(ClearanceClass::WithinMargin)
                          + scene.pathTriangles(ClearanceClass::Inside);
        QCOMPARE(total, int(path.size()) * 8 * 2);

        // The slab: enabled, 8 mm thick between the planes, centred on the plate in its middle.
        QVERIFY(scene.sweptVolumeEntity()->isEnabled());
        QCOMPARE(scene.sweptVolumeThicknessMm(), 8.0);
        QCOMPARE(scene.sweptVolumeCentre(), QVector3D(1.0f, -2.0f, 46.0f));
        // A wobble below 0.05 mm is not redrawn; a real change is.
        SweptSurface wobble = tissue;
        wobble.nearMm += 0.03;
        scene.setSweptVolume(wobble);
        QCOMPARE(scene.sweptVolumeThicknessMm(), 8.0);
        SweptSurface grown = tissue;
        grown.nearMm += 0.5; // half a millimetre nearer the robot
        scene.setSweptVolume(grown);
        QCOMPARE(scene.sweptVolumeThicknessMm(), 8.5);
        QCOMPARE(scene.sweptVolumeCentre(), QVector3D(1.0f, -2.0f, 45.75f));

        // Moved 10 mm toward the robot, the path is clear and the drawn one stays faintly.
        QVERIFY(!scene.drawnPathShown());
        const Eigen::Vector3d shift(0.0, 0.0, -10.0);
        scene.setPathClearance(ui::pathClearanceClasses(tissue, path, shift, 2.0), shift);
        QVERIFY(scene.drawnPathShown());
        QCOMPARE(scene.pathTriangles(ClearanceClass::Inside), 0);
        QCOMPARE(scene.pathTriangles(ClearanceClass::WithinMargin), 0);

        // Without a swept volume: no slab, the path all clear.
        scene.setSweptVolume(SweptSurface{});
        QVERIFY(!scene.sweptVolumeEntity()->isEnabled());
        const auto unknown = ui::pathClearanceClasses(SweptSurface{}, path, Eigen::Vector3d::Zero(), 2.0);
        QVERIFY(std::all_of(unknown.begin(), unknown.end(), [](ClearanceClass c) { return c == ClearanceClass::Clear; }));
    }

    void theClearanceLineAndTheStandOffFollowTheSamples()
    {
        ui::MainWindow window(ui::probeOpenGl());
        const auto path = wavyPath();
        window.setPath(path, {});
        auto *line = window.findChild<QLabel *>(QStringLiteral("pathClearance"));
        auto *standOff = window.findChild<QDoubleSpinBox *>(QStringLiteral("standOff"));
        QVERIFY(line && standOff);
        QCOMPARE(standOff->minimum(), 0.0);
        QCOMPARE(standOff->maximum(), 50.0);
        QCOMPARE(standOff->singleStep(), 0.5);
        QCOMPARE(standOff->text(), QStringLiteral("stand-off: as drawn"));

        window.showSample(sampleWith(SweptSurface{}), {});
        QVERIFY2(line->text().contains(QStringLiteral("no plate")), qPrintable(line->text()));

        window.showSample(sampleWith(plateSweep()), {});
        const auto &classes = window.clearanceClasses();
        QCOMPARE(classes.size(), path.size());
        for (std::size_t i = 0; i < path.size(); ++i)
            QCOMPARE(int(classes[i]), int(expectedClass(path[i].z())));
        // The worst class on the line, every class in its tooltip, in the view's colours: a legend.
        QVERIFY2(line->text().contains(QStringLiteral("%1 inside").arg(std::count(classes.begin(), classes.end(),
                                                                                  ClearanceClass::Inside))),
                 qPrintable(line->text()));
        QVERIFY(line->text().contains(ui::sceneColors::pathInside.name()));
        QVERIFY2(line->toolTip().contains(QStringLiteral("within 2.0 mm")), qPrintable(line->toolTip()));
        for (ClearanceClass c : {ClearanceClass::Clear, ClearanceClass::WithinMargin, ClearanceClass::Inside})
            QVERIFY(line->toolTip().contains(ui::clearanceColor(c).name()));
        QCOMPARE(line->property("severity").toString(), QStringLiteral("warning"));

        // The stand-off asks the loop, and the path is shown where Start would trace it: 8 mm
        // clear of the sweep means 10 mm down from the highest point at z 44.
        QSignalSpy asked(&window, &ui::MainWindow::standOffRequested);
        standOff->setValue(8.0);
        QCOMPARE(asked.count(), 1);
        QCOMPARE(asked.first().first().toDouble(), 8.0);
        QVERIFY((window.shownPathShiftMm() - Eigen::Vector3d(0, 0, -10)).norm() < 1e-9);
        QVERIFY(std::all_of(window.clearanceClasses().begin(), window.clearanceClasses().end(),
                            [](ClearanceClass c) { return c == ClearanceClass::Clear; }));
        QVERIFY2(line->text().contains(QStringLiteral("clear by 8.0 mm")), qPrintable(line->text()));

        // While tracing, the path is where the loop moved it, and the stand-off is locked.
        LoopSample tracing = sampleWith(plateSweep(), LoopMode::Auto);
        tracing.pathShiftMm = {0.0, 0.0, -4.0};
        window.showSample(tracing, {});
        QVERIFY(!standOff->isEnabled());
        QVERIFY((window.shownPathShiftMm() - Eigen::Vector3d(0, 0, -4)).norm() < 1e-9);
        window.showSample(sampleWith(plateSweep()), {});
        QVERIFY(standOff->isEnabled());
    }

    void aClearanceRefusalOfStartAsksAndYesTracesAllowingContact()
    {
        ui::MainWindow window(ui::probeOpenGl());
        window.setPath(wavyPath(), {});
        window.show();
        window.showSample(sampleWith(plateSweep()), {});
        QSignalSpy allowTrace(&window, &ui::MainWindow::startTraceAllowingContactRequested);
        QSignalSpy allowTarget(&window, &ui::MainWindow::goToTargetAllowingContactRequested);

        // A refusal nobody here asked for is only logged.
        window.appendMessage(clearanceRefusal());
        QVERIFY(!window.clearanceConfirmation());

        auto *start = window.findChild<QAction *>(QStringLiteral("startTrace"));
        QVERIFY(start->isEnabled());
        start->trigger();
        window.appendMessage(clearanceRefusal());
        QMessageBox *box = window.clearanceConfirmation();
        QVERIFY(box);
        QCOMPARE(box, window.findChild<QMessageBox *>(QStringLiteral("clearanceConfirmation")));
        QVERIFY(box->isVisible());
        QVERIFY(!box->isModal()); // the E-stop stays live behind it
        QCOMPARE(box->informativeText(), QString::fromStdString(clearanceRefusal().text));
        QCOMPARE(box->defaultButton(), box->button(QMessageBox::Cancel));
        QCOMPARE(box->button(QMessageBox::Yes)->text(), QStringLiteral("Trace anyway"));

        // The E-stop's Esc still stops everything while the dialog is in front.
        QSignalSpy estop(&window, &ui::MainWindow::emergencyStopRequested);
        QTest::keyClick(box, Qt::Key_Escape);
        QCOMPARE(estop.count(), 1);

        // Yes: the same Start, allowing contact.
        QVERIFY(window.clearanceConfirmation());
        box->button(QMessageBox::Yes)->click();
        QCOMPARE(allowTrace.count(), 1);
        QTRY_VERIFY(!window.clearanceConfirmation());

        // Cancel: nothing.
        start->trigger();
        window.appendMessage(clearanceRefusal());
        QVERIFY(window.clearanceConfirmation());
        window.clearanceConfirmation()->button(QMessageBox::Cancel)->click();
        QTRY_VERIFY(!window.clearanceConfirmation());
        QCOMPARE(allowTrace.count(), 1);
        QCOMPARE(allowTarget.count(), 0);

        // Go to target 2, refused: Go anyway goes to target 2 allowing contact.
        auto *target2 = window.findChild<QPushButton *>(QStringLiteral("goToTarget2"));
        QVERIFY(target2->isEnabled());
        target2->click();
        LoopMessage refusal = clearanceRefusal();
        refusal.text = "projected target 2 is 1.0 mm from the plate's swept volume, closer than 2 mm: refused (allow "
                       "contact to go on anyway)";
        window.appendMessage(refusal);
        QVERIFY(window.clearanceConfirmation());
        QCOMPARE(window.clearanceConfirmation()->button(QMessageBox::Yes)->text(), QStringLiteral("Go anyway"));
        QVERIFY(window.clearanceConfirmation()->text().contains(QStringLiteral("target 2")));
        window.clearanceConfirmation()->button(QMessageBox::Yes)->click();
        QCOMPARE(allowTarget.count(), 1);
        QCOMPARE(allowTarget.first().first().toInt(), 1);
        QCOMPARE(allowTrace.count(), 1);

        // An E-stop closes an open question.
        start->trigger();
        window.appendMessage(clearanceRefusal());
        QVERIFY(window.clearanceConfirmation());
        window.showSample(sampleWith(plateSweep(), LoopMode::EStop), {});
        QTRY_VERIFY(!window.clearanceConfirmation());
    }

    void theConsoleAsksBeforeTracingThroughTheTissueAndTracesWhenAllowed()
    {
        Console c(kThroughTissue);
        QVERIFY(QTest::qWaitForWindowExposed(&c.window));
        // Two beats of the plate, then the line names the points inside.
        QTRY_VERIFY_WITH_TIMEOUT(c.last.tissue.valid, 6000);
        auto *line = c.window.findChild<QLabel *>(QStringLiteral("pathClearance"));
        QTRY_VERIFY_WITH_TIMEOUT(line->text().contains(QStringLiteral("inside")), 2000);

        c.window.findChild<QAction *>(QStringLiteral("startTrace"))->trigger();
        QTRY_VERIFY_WITH_TIMEOUT(c.window.clearanceConfirmation(), 3000);
        QMessageBox *box = c.window.clearanceConfirmation();
        // The engine's facts, with the landmarks the path was fitted through.
        QVERIFY2(box->informativeText().contains(QStringLiteral("nearest landmark")), qPrintable(box->informativeText()));
        QVERIFY(box->informativeText().contains(QStringLiteral("the worst is point")));
        QCOMPARE(c.modeText(), QStringLiteral("IDLE"));
        QVERIFY(c.rows("refused").empty()); // the clearance refusal has its own message
        QCOMPARE(c.rows("clearance").size(), std::size_t(1));

        box->button(QMessageBox::Yes)->click();
        QTRY_COMPARE_WITH_TIMEOUT(c.modeText(), QStringLiteral("AUTO"), 3000);
        QCOMPARE(c.rows("contact-allowed").size(), std::size_t(1));
        // Contact during the trace is in the log, as a warning in the warning colour.
        QTRY_VERIFY_WITH_TIMEOUT(!c.rows("contact-start").empty(), 15000);
        ui::MessageLogModel *log = c.window.messages();
        const int row = c.rows("contact-start").front();
        QCOMPARE(log->data(log->index(row, ui::MessageLogModel::SeverityColumn)).toString(), QStringLiteral("warning"));
        QCOMPARE(log->data(log->index(row, ui::MessageLogModel::TextColumn), Qt::ForegroundRole).value<QBrush>().color(),
                 QColor(0xff, 0xc8, 0x57));
        QVERIFY(log->data(log->index(row, ui::MessageLogModel::TextColumn)).toString().contains(QStringLiteral("at goal")));
        QTRY_VERIFY_WITH_TIMEOUT(!c.rows("contact-end").empty(), 15000);
    }

    void theConsoleTracesAtTheStandOffSetInIt()
    {
        Console c(kThroughTissue);
        QTRY_VERIFY_WITH_TIMEOUT(c.last.tissue.valid, 6000);
        auto *standOff = c.window.findChild<QDoubleSpinBox *>(QStringLiteral("standOff"));
        standOff->setValue(4.0);
        c.window.findChild<QAction *>(QStringLiteral("startTrace"))->trigger();
        QTRY_COMPARE_WITH_TIMEOUT(c.modeText(), QStringLiteral("AUTO"), 3000);
        QVERIFY(!c.window.clearanceConfirmation());
        QVERIFY(!c.rows("stand-off").empty());
        QTRY_VERIFY_WITH_TIMEOUT(c.last.pathShiftMm.z() < -3.0, 2000);
        QTRY_VERIFY_WITH_TIMEOUT((c.window.shownPathShiftMm() - c.last.pathShiftMm).norm() < 1e-9, 2000);
    }

    void withoutATrackedPlateTheLineAndTheLogSayNoClearanceCheckWasPossible()
    {
        // The engine posts "clearance-unchecked" (tests/app: the plate hidden); the console
        // logs every message the loop posts: here, what the operator sees of it.
        ui::MainWindow window(ui::probeOpenGl());
        window.setPath(wavyPath(), {});
        window.show();
        window.showSample(sampleWith(SweptSurface{}), {});
        auto *line = window.findChild<QLabel *>(QStringLiteral("pathClearance"));
        QVERIFY2(line->text().contains(QStringLiteral("unchecked: no plate")), qPrintable(line->text()));
        QCOMPARE(line->property("severity").toString(), QStringLiteral("warning"));
        window.findChild<QAction *>(QStringLiteral("startTrace"))->trigger();
        window.appendMessage({std::chrono::seconds(3), Severity::Warning, "clearance-unchecked",
                              "no clearance check was possible: the plate's reference sensor \"Plate\" is not tracked"});
        QVERIFY(!window.clearanceConfirmation()); // a warning, not a question
        ui::MessageLogModel *log = window.messages();
        const QModelIndex text = log->index(log->rowCount() - 1, ui::MessageLogModel::TextColumn);
        QVERIFY(log->data(text).toString().contains(QStringLiteral("no clearance check was possible")));
        QCOMPARE(log->data(text, Qt::ForegroundRole).value<QBrush>().color(), QColor(0xff, 0xc8, 0x57));

        // Watched, but not long enough yet.
        LoopSample watching = sampleWith(SweptSurface{});
        watching.plateValid = true;
        window.showSample(watching, {});
        QVERIFY2(line->text().contains(QStringLiteral("watching")), qPrintable(line->text()));
    }
};

QTEST_MAIN(TestTissueView)
#include "tst_tissueview.moc"
