// SPDX-License-Identifier: BSD-3-Clause
// File → Calibrate on the real console with a simulated bench, offscreen and in real time:
// the actuator wizard swept to 20 kPa, fitted and saved as a profile that loads with
// per-chamber constants (never over the profile the console was started with); the tracker
// wizard on 7 poses, a pose excluded (FRE and TRE change) and too many excluded (refused,
// Save off); Esc inside a wizard trips the E-stop and the run ends stopped, nothing saved.
#include "app/calibration/calibrationrun.h"
#include "app/console.h"
#include "devices/benchprofile.h"
#include "ui/wizards/actuatorplotview.h"
#include "ui/wizards/actuatorwizard.h"
#include "ui/scene/glprobe.h"
#include "ui/panels/mainwindow.h"
#include "ui/wizards/sweepplot.h"
#include "ui/wizards/trackerwizard.h"

#include <QAction>
#include <QDoubleSpinBox>
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLabel>
#include <QMenu>
#include <QPushButton>
#include <QSignalSpy>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QtTest>

using namespace coil;

namespace {

struct Console {
    ui::MainWindow window{ui::probeOpenGl()};
    std::unique_ptr<app::ConsoleController> controller;
    LoopSample last;
    QObject context;

    /// farPlate: the simulated plate raised out of reach, so that no pose comes near it.
    explicit Console(bool farPlate = false)
    {
        auto profile = devices::loadBenchProfile(QString::fromLatin1(devices::kDefaultProfilePath)).value();
        if (farPlate) {
            QJsonObject root = QJsonDocument::fromJson(profile.sourceJson).object();
            QJsonObject sim = root.value(QStringLiteral("sim")).toObject();
            QJsonObject plate = sim.value(QStringLiteral("plate")).toObject();
            plate.insert(QStringLiteral("centreMm"), QJsonArray{0.0, 0.0, 80.0});
            sim.insert(QStringLiteral("plate"), plate);
            root.insert(QStringLiteral("sim"), sim);
            profile = devices::parseBenchProfile(QJsonDocument(root).toJson(), "the far-plate profile").value();
        }
        controller = app::ConsoleController::create(profile, 1, window).value();
        QObject::connect(controller->loop(), &app::ControlLoop::snapshotReady, &context,
                         [this] { last = controller->loop()->latestSnapshot(); }, Qt::QueuedConnection);
        controller->start();
        window.resize(1280, 800);
        window.show();
    }
    template <typename Wizard>
    Wizard *open(const char *action)
    {
        auto *a = window.findChild<QAction *>(QLatin1String(action));
        if (!a || !a->isEnabled())
            return nullptr;
        a->trigger();
        return window.findChild<Wizard *>();
    }
};

/// The first number in `text` after `label`.
double numberAfter(const QString &text, const QString &label)
{
    const int at = text.indexOf(label);
    if (at < 0)
        return std::numeric_limits<double>::quiet_NaN();
    static const QRegularExpression number(QStringLiteral("[0-9]+(\\.[0-9]+)?"));
    const auto m = number.match(text, at + label.size());
    return m.hasMatch() ? m.captured(0).toDouble() : std::numeric_limits<double>::quiet_NaN();
}

} // namespace

class TestCalibrationWizard : public QObject {
    Q_OBJECT
private slots:
    void actuatorWizardSweepsFitsAndSavesANewProfile()
    {
        // GIVEN the console on the simulator, and the profile it was started with as a file
        QTemporaryDir dir;
        const QString started = dir.filePath(QStringLiteral("started.json"));
        QVERIFY(QFile::copy(QString::fromLatin1(devices::kDefaultProfilePath), started));
        QFile::setPermissions(started, QFile::ReadOwner | QFile::WriteOwner);
        Console c;
        c.controller->setProfileSource(started);
        QTRY_VERIFY_WITH_TIMEOUT(c.last.tipValid, 10000);
        auto *menu = c.window.findChild<QMenu *>(QStringLiteral("calibrateMenu"));
        QVERIFY(menu);
        QCOMPARE(menu->title(), QStringLiteral("&Calibrate"));

        // WHEN the operator opens File → Calibrate → Actuator… and sweeps to 60 kPa (the
        // default: what determines ℓ0 to its 0.1 mm)
        auto *wizard = c.open<ui::ActuatorWizard>("calibrateActuator");
        QVERIFY(wizard);
        QVERIFY(wizard->isVisible());
        QVERIFY(!wizard->isModal()); // the console's E-stop stays live
        QCOMPARE(wizard->maxKPa(), 60.0);
        QVERIFY(wizard->settingsText().contains(QStringLiteral("60")));
        auto *max = wizard->findChild<QDoubleSpinBox *>(QStringLiteral("maxKPa"));
        QCOMPARE(max->maximum(), 100.0); // the ceiling of the simulated bench
        QVERIFY(wizard->settingsText().contains(QStringLiteral("%1 holds").arg(app::actuatorSweepPlan(60.0, app::kCalibrationBiasKPa).size())));
        QSignalSpy started_(wizard, &ui::ActuatorWizard::startRequested);
        wizard->findChild<QPushButton *>(QStringLiteral("startCalibration"))->click();
        QCOMPARE(started_.count(), 1);
        QCOMPARE(wizard->page(), ui::CalibrationWizard::Page::Run);

        // THEN the run page plots the holds as they come
        QTRY_VERIFY_WITH_TIMEOUT(wizard->runStatusText().startsWith(QStringLiteral("Hold ")), 10000);
        QTRY_VERIFY_WITH_TIMEOUT(wizard->sweepPlot()->points()[0].size() >= 3, 15000);
        // AND, meanwhile, other motion is refused
        QCOMPARE(c.controller->loop()->latestCalibration().state, app::CalibrationProgress::State::Running);

        // AND the result page shows Fig. 3c and the figures before and after
        QTRY_COMPARE_WITH_TIMEOUT(wizard->page(), ui::CalibrationWizard::Page::Result, 240000);
        std::size_t points = 0;
        for (const auto &group : wizard->sweepPlot()->points())
            points += group.size();
        QCOMPARE(points, c.controller->loop()->latestCalibration().observations.size());
        QVERIFY2(wizard->plotView()->hasPlot(), qPrintable(wizard->summaryText()));
        QVERIFY(wizard->plotView()->isVisible());
        QTableWidget *table = wizard->figuresTable();
        QCOMPARE(table->rowCount(), 6);
        QCOMPARE(table->columnCount(), 10);
        for (int row = 0; row < 6; ++row) {
            bool ok = false;
            table->item(row, 2)->text().toDouble(&ok); // max above 5 kPa, mm
            QVERIFY2(ok, qPrintable(table->item(row, 2)->text()));
        }
        // After the fit the model is closer to the bench than before, in every chamber.
        for (int i = 0; i < 3; ++i)
            QVERIFY2(table->item(2 * i + 1, 4)->text().toDouble() < table->item(2 * i, 4)->text().toDouble(),
                     qPrintable(table->item(2 * i, 4)->text() + QStringLiteral(" -> ") + table->item(2 * i + 1, 4)->text()));
        QVERIFY(wizard->summaryText().contains(QStringLiteral("Open-end correction")));
        qInfo().noquote() << "the actuator wizard's fit:" << wizard->summaryText();
        // The simulated bench's tracker is mounted where the profile says: no warning.
        QVERIFY2(!wizard->summaryText().contains(QStringLiteral("mounting looks")), qPrintable(wizard->summaryText()));
        QVERIFY(wizard->saveEnabled());

        // WHEN Save as… chooses the profile the console was started with: refused, named
        const QByteArray before = [&] { QFile f(started); f.open(QIODevice::ReadOnly); return f.readAll(); }();
        wizard->saveTo(started);
        QVERIFY(wizard->resultStatusText().contains(QStringLiteral("started.json")));
        QVERIFY(wizard->resultStatusText().contains(QStringLiteral("started with")));
        QFile again(started);
        QVERIFY(again.open(QIODevice::ReadOnly));
        QCOMPARE(again.readAll(), before);

        // WHEN it chooses a new file: written, and it loads with per-chamber constants
        const QString out = dir.filePath(QStringLiteral("calibrated.json"));
        wizard->saveTo(out);
        QVERIFY2(wizard->resultStatusText().startsWith(QStringLiteral("Saved to")), qPrintable(wizard->resultStatusText()));
        auto loaded = devices::loadBenchProfile(out);
        QVERIFY2(loaded, loaded ? "" : loaded.error().c_str());
        QFile saved(out);
        QVERIFY(saved.open(QIODevice::ReadOnly));
        const QJsonObject root = QJsonDocument::fromJson(saved.readAll()).object();
        const QJsonObject balloon = root.value(QStringLiteral("balloon")).toObject();
        QCOMPARE(balloon.value(QStringLiteral("openEndCorrection")).toArray().size(), 3);
        QCOMPARE(balloon.value(QStringLiteral("deflatedLengthMm")).toArray().size(), 3);
        // AND the constants are the simulated plant's within the calibration's targets, as
        // the CLI's are, however busy the machine (1 % on c, 0.1 mm on ℓ0)
        const auto nominal = devices::loadBenchProfile(QString::fromLatin1(devices::kDefaultProfilePath)).value();
        for (int i = 0; i < 3; ++i) {
            const double c = nominal.balloon.openEndCorrection[i] * nominal.sim.plant.openEndCorrectionScale[i];
            const double l0 = nominal.balloon.deflatedLengthMm[i] * nominal.sim.plant.deflatedLengthScale[i];
            QVERIFY2(std::abs(loaded.value().balloon.openEndCorrection[i] / c - 1.0) < 0.01,
                     qPrintable(wizard->summaryText()));
            QVERIFY2(std::abs(loaded.value().balloon.deflatedLengthMm[i] - l0) < 0.1, qPrintable(wizard->summaryText()));
        }
        // AND the chambers vented after the run
        QTRY_VERIFY_WITH_TIMEOUT(c.last.setpointKPa.maxCoeff() < 0.5, 10000);
    }

    void aFitThatDoesNotDetermineItsConstantsIsShownAndNotOfferedForSaving()
    {
        ui::ActuatorWizard wizard(100.0, 16.0, 8.0, [](double) { return 50; });
        wizard.show();
        ui::ActuatorResultView view;
        view.holds = 50;
        view.benchTimeS = 54.3;
        view.mountingLooksOff = true; // not said over a refusal: the fit cannot tell
        view.refusal = QStringLiteral("the holds determine ℓ0 to ±0.41 mm (1σ; it must be within 0.1 mm): sweep higher");
        wizard.showResult(view);
        QCOMPARE(wizard.page(), ui::CalibrationWizard::Page::Result);
        QVERIFY(!wizard.saveEnabled());
        QVERIFY2(wizard.summaryText().contains(QStringLiteral("Not offered for saving: the holds determine ℓ0")),
                 qPrintable(wizard.summaryText()));
        QVERIFY(!wizard.summaryText().contains(QStringLiteral("mounting looks")));
        const QString never = QDir::temp().filePath(QStringLiteral("never-written-actuator.json"));
        wizard.saveTo(never);
        QVERIFY(!QFile::exists(never));
    }

    void trackerWizardRegistersAndAPoseCanBeExcluded()
    {
        Console c(true);
        QTRY_VERIFY_WITH_TIMEOUT(c.last.tipValid, 10000);
        auto *wizard = c.open<ui::TrackerWizard>("calibrateTracker");
        QVERIFY(wizard);
        QVERIFY(!wizard->isModal());
        QCOMPARE(wizard->poses(), 20);
        wizard->setPoses(7);
        wizard->findChild<QPushButton *>(QStringLiteral("startCalibration"))->click();
        QTRY_COMPARE_WITH_TIMEOUT(wizard->page(), ui::CalibrationWizard::Page::Result, 60000);
        QTableWidget *table = wizard->posesTable();
        QCOMPARE(table->rowCount(), 7);
        QVERIFY2(wizard->saveEnabled(), qPrintable(wizard->summaryText()));
        const QString all = wizard->summaryText();
        QVERIFY2(all.startsWith(QStringLiteral("7 of 7 poses registered")), qPrintable(all));
        const double fre = numberAfter(all, QStringLiteral("FRE")), tre = numberAfter(all, QStringLiteral("TRE"));
        QVERIFY(std::isfinite(fre) && std::isfinite(tre));

        // WHEN pose 3 is excluded: registered again at once, the figures change
        wizard->setPoseExcluded(2, true);
        const QString six = wizard->summaryText();
        QVERIFY2(six.startsWith(QStringLiteral("6 of 7 poses registered")), qPrintable(six));
        QVERIFY(numberAfter(six, QStringLiteral("FRE")) != fre || numberAfter(six, QStringLiteral("TRE")) != tre);
        QCOMPARE(table->item(2, 4)->text(), QStringLiteral("–")); // no leave-one-out TRE for it
        QVERIFY(wizard->saveEnabled());

        // WHEN a second is excluded: fewer than 6 poses, refused with the reason, Save off
        wizard->setPoseExcluded(4, true);
        QVERIFY2(wizard->summaryText().startsWith(QStringLiteral("Not registered")), qPrintable(wizard->summaryText()));
        QVERIFY(!wizard->saveEnabled());
        wizard->saveTo(QDir::temp().filePath(QStringLiteral("never-written.json")));
        QVERIFY(!QFile::exists(QDir::temp().filePath(QStringLiteral("never-written.json"))));

        // AND included again: registered, and saved as a profile with the new trackerToBase
        wizard->setPoseExcluded(4, false);
        QCOMPARE(wizard->summaryText(), six);
        QTemporaryDir dir;
        const QString out = dir.filePath(QStringLiteral("tracker.json"));
        wizard->saveTo(out);
        auto loaded = devices::loadBenchProfile(out);
        QVERIFY2(loaded, loaded ? "" : loaded.error().c_str());
        const auto original = devices::loadBenchProfile(QString::fromLatin1(devices::kDefaultProfilePath)).value();
        QVERIFY(!loaded.value().trackerToBase.isApprox(original.trackerToBase, 1e-9));
    }

    void escInsideTheWizardIsTheEStopAndNothingIsSaved()
    {
        Console c;
        QTRY_VERIFY_WITH_TIMEOUT(c.last.tipValid, 10000);
        auto *wizard = c.open<ui::ActuatorWizard>("calibrateActuator");
        QVERIFY(wizard);
        QSignalSpy estop(&c.window, &ui::MainWindow::emergencyStopRequested);
        // On the settings page, with the focus in the spin box.
        auto *max = wizard->findChild<QDoubleSpinBox *>(QStringLiteral("maxKPa"));
        wizard->activateWindow();
        max->setFocus();
        QTest::keyClick(max, Qt::Key_Escape);
        QCOMPARE(estop.count(), 1);
        QVERIFY(wizard->isVisible()); // Esc never closes it
        QTRY_VERIFY_WITH_TIMEOUT(c.last.mode == LoopMode::EStop, 5000);

        // In E-stop the wizard says before Start why it cannot start, and Start is off.
        wizard->setMaxKPa(20.0);
        auto *start = wizard->findChild<QPushButton *>(QStringLiteral("startCalibration"));
        QTRY_VERIFY_WITH_TIMEOUT(wizard->startBlockedText().contains(QStringLiteral("reset first")), 5000);
        QVERIFY(!start->isEnabled());
        QCOMPARE(wizard->page(), ui::CalibrationWizard::Page::Settings);

        // Reset, then the run: Esc in the wizard mid-run stops it.
        c.window.findChild<QPushButton *>(QStringLiteral("resetEmergencyStop"))->click();
        QTRY_VERIFY_WITH_TIMEOUT(c.last.mode == LoopMode::Idle, 5000);
        QTRY_VERIFY_WITH_TIMEOUT(start->isEnabled(), 3000);
        QVERIFY(wizard->startBlockedText().isEmpty());
        start->click();
        QTRY_VERIFY_WITH_TIMEOUT(c.controller->loop()->latestCalibration().observations.size() >= 2, 20000);
        QTest::keyClick(wizard, Qt::Key_Escape);
        QCOMPARE(estop.count(), 2);
        QTRY_VERIFY_WITH_TIMEOUT(wizard->runStatusText().startsWith(QStringLiteral("Stopped by the E-stop")), 5000);
        QVERIFY(wizard->runStatusText().contains(QStringLiteral("Nothing was written")));
        QCOMPARE(c.controller->loop()->latestCalibration().state, app::CalibrationProgress::State::Failed);
        QVERIFY(c.controller->loop()->latestCalibration().stoppedByEStop);
        QCOMPARE(wizard->page(), ui::CalibrationWizard::Page::Run);
        QVERIFY(!wizard->saveEnabled());
        QVERIFY(!wizard->runActive());
        QVERIFY(wizard->isVisible());
        QTRY_VERIFY_WITH_TIMEOUT(c.last.mode == LoopMode::EStop, 2000);
    }

    void cancelEndsTheRunAndTheChambersHold()
    {
        Console c(true);
        QTRY_VERIFY_WITH_TIMEOUT(c.last.tipValid, 10000);
        auto *wizard = c.open<ui::TrackerWizard>("calibrateTracker");
        QVERIFY(wizard);
        wizard->setPoses(6);
        wizard->findChild<QPushButton *>(QStringLiteral("startCalibration"))->click();
        QTRY_VERIFY_WITH_TIMEOUT(c.controller->loop()->latestCalibration().observations.size() >= 1, 20000);
        // Other motion is refused while it runs.
        c.window.findChild<QAction *>(QStringLiteral("startTrace"))->trigger();
        wizard->findChild<QPushButton *>(QStringLiteral("cancelCalibration"))->click();
        QTRY_VERIFY_WITH_TIMEOUT(wizard->runStatusText().startsWith(QStringLiteral("Cancelled")), 5000);
        QVERIFY(wizard->runStatusText().contains(QStringLiteral("hold their pressures")));
        QCOMPARE(c.controller->loop()->latestCalibration().state, app::CalibrationProgress::State::Cancelled);
        QTest::qWait(300);
        QVERIFY2(c.last.setpointKPa.maxCoeff() > 5.0, "the chambers hold where the run left them");
        QVERIFY(c.last.mode == LoopMode::Idle);
    }
};

QTEST_MAIN(TestCalibrationWizard)
#include "tst_calibrationwizard.moc"
