// SPDX-License-Identifier: BSD-3-Clause
// File → Calibrate → Torque… on the real console with a simulated bench, offscreen and in
// real time: pairs captured through the simulator's fixture and reference sensor over
// 0–7 N·mm, fitted live (RMS under 0.05 N·mm) and saved as a profile that loads with those
// pairs (never over the profile the console was started with); too few pairs and a range
// short of the tissue preload refused with the CLI's message, Save off; a typed reference,
// a reference file and a bad one; Esc inside the wizard trips the E-stop.
#include "app/console.h"
#include "devices/benchprofile.h"
#include "ui/scene/glprobe.h"
#include "ui/panels/mainwindow.h"
#include "ui/wizards/torqueplot.h"
#include "ui/wizards/torquewizard.h"

#include <QAction>
#include <QDoubleSpinBox>
#include <QFile>
#include <QMenu>
#include <QPushButton>
#include <QSignalSpy>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QtTest>

using namespace coil;
using Reference = ui::TorqueCaptureIntent::Reference;

namespace {

struct Console {
    ui::MainWindow window{ui::probeOpenGl()};
    std::unique_ptr<app::ConsoleController> controller;
    LoopSample last;
    QObject context;

    Console()
    {
        auto profile = devices::loadBenchProfile(QString::fromLatin1(devices::kDefaultProfilePath)).value();
        controller = app::ConsoleController::create(profile, 1, window).value();
        QObject::connect(controller->loop(), &app::ControlLoop::snapshotReady, &context,
                         [this] { last = controller->loop()->latestSnapshot(); }, Qt::QueuedConnection);
        controller->start();
        window.resize(1280, 800);
        window.show();
    }
    ui::TorqueWizard *open()
    {
        auto *a = window.findChild<QAction *>(QStringLiteral("calibrateTorque"));
        if (!a || !a->isEnabled())
            return nullptr;
        a->trigger();
        return window.findChild<ui::TorqueWizard *>();
    }
};

/// One capture through the wizard; false when it did not end within the time.
bool captureOnce(ui::TorqueWizard *wizard)
{
    wizard->capture();
    if (!wizard->captureActive())
        return false;
    return QTest::qWaitFor([wizard] { return !wizard->captureActive(); }, 5000);
}

bool captureAt(ui::TorqueWizard *wizard, double nmm)
{
    wizard->setReference(Reference::Simulated);
    wizard->setFixtureNmm(nmm);
    return captureOnce(wizard);
}

QByteArray readAll(const QString &path)
{
    QFile f(path);
    return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}

} // namespace

class TestTorqueWizard : public QObject {
    Q_OBJECT
private slots:
    void capturesThroughTheFixtureFitsAndSavesANewProfile()
    {
        // GIVEN the console on the simulator, and the profile it was started with as a file
        QTemporaryDir dir;
        const QString started = dir.filePath(QStringLiteral("started.json"));
        QVERIFY(QFile::copy(QString::fromLatin1(devices::kDefaultProfilePath), started));
        QFile::setPermissions(started, QFile::ReadOwner | QFile::WriteOwner);
        const QByteArray startedBytes = readAll(started);
        Console c;
        c.controller->setProfileSource(started);
        QTRY_VERIFY_WITH_TIMEOUT(c.last.tipValid, 10000);

        // WHEN the operator opens File → Calibrate → Torque…
        auto *wizard = c.open();
        QVERIFY(wizard);
        QVERIFY(wizard->isVisible());
        QVERIFY(!wizard->isModal()); // the console's E-stop stays live
        QCOMPARE(wizard->reference(), Reference::Simulated); // the simulator offers its sensor
        QVERIFY(!wizard->saveEnabled());
        QVERIFY(wizard->fitText().startsWith(QStringLiteral("No pairs yet")));
        QCOMPARE(wizard->findChild<QDoubleSpinBox *>(QStringLiteral("fixtureNmm"))->maximum(), app::kMaxFixtureTorqueNmm);

        // AND captures seven holds through the fixture from 0 to 7 N·mm
        QElapsedTimer clock;
        clock.start();
        const double torques[] = {0.0, 1.2, 2.4, 3.6, 4.8, 6.0, 7.0};
        for (double t : torques)
            QVERIFY2(captureAt(wizard, t), qPrintable(wizard->captureStatusText()));
        const qint64 captureMs = clock.elapsed();

        // THEN each pair is the handle's counts against the reference sensor's torque
        const ui::TorqueResultView r = wizard->result();
        QCOMPARE(r.pairs.size(), std::size_t(7));
        QCOMPARE(wizard->pairsTable()->rowCount(), 7);
        for (std::size_t k = 0; k < r.pairs.size(); ++k) {
            QVERIFY2(std::abs(r.pairs[k].torqueNmm - torques[k]) < 0.03,
                     qPrintable(QStringLiteral("pair %1: %2 N·mm").arg(k).arg(r.pairs[k].torqueNmm)));
            QVERIFY(r.pairs[k].torqueSpreadNmm < 0.05);
            QVERIFY(r.pairs[k].countsSpread < 2.0);
            QCOMPARE(r.pairs[k].reference, Reference::Simulated);
            if (k > 0)
                QVERIFY(r.pairs[k].counts > r.pairs[k - 1].counts + 5.0);
        }
        QVERIFY2(captureMs < 7 * 1500, qPrintable(QString::number(captureMs)));
        // AND the live fit matches them, is monotonic and covers the preload: Save is on
        QVERIFY2(r.fitted, qPrintable(r.fitError));
        QVERIFY2(r.refusal.isEmpty(), qPrintable(r.refusal));
        QVERIFY2(r.rmsNmm < 0.05, qPrintable(wizard->fitText()));
        QVERIFY(r.maxNmm < 0.1);
        QVERIFY(wizard->fitText().contains(QStringLiteral("monotonic")));
        QVERIFY(wizard->fitText().contains(QStringLiteral("covers the tissue preload")));
        QVERIFY(wizard->saveEnabled());
        QCOMPARE(wizard->plot()->result().pairs.size(), std::size_t(7));
        QVERIFY(wizard->plot()->result().curve.size() > 10);
        qInfo("7 pairs over 0-7 N·mm captured in %lld ms; degree 2: RMS %.4f N·mm, max %.4f N·mm",
              captureMs, r.rmsNmm, r.maxNmm);
        wizard->setDegree(1);
        QVERIFY(wizard->result().rmsNmm > r.rmsNmm); // the handle's response is not linear
        wizard->setDegree(2);

        // AND Save as… over the profile the console was started with is refused
        wizard->saveTo(started);
        QVERIFY2(wizard->resultStatusText().startsWith(QStringLiteral("Not saved")), qPrintable(wizard->resultStatusText()));
        QVERIFY(wizard->resultStatusText().contains(QStringLiteral("started with")));
        QCOMPARE(readAll(started), startedBytes);

        // AND to a new file it writes a profile that loads with those pairs
        const QString out = dir.filePath(QStringLiteral("torque.json"));
        wizard->saveTo(out);
        QVERIFY2(wizard->resultStatusText().startsWith(QStringLiteral("Saved to")), qPrintable(wizard->resultStatusText()));
        auto loaded = devices::loadBenchProfile(out);
        QVERIFY2(loaded, loaded ? "" : loaded.error().c_str());
        const devices::TorqueCalibrationSpec &spec = loaded.value().torqueCalibration;
        QCOMPARE(spec.degree, 2);
        QCOMPARE(spec.pairs.size(), std::size_t(7));
        for (std::size_t k = 0; k < spec.pairs.size(); ++k) {
            QVERIFY(std::abs(spec.pairs[k].hallCounts - r.pairs[k].counts) < 1e-6);
            QVERIFY(std::abs(spec.pairs[k].torqueNmm - r.pairs[k].torqueNmm) < 1e-6);
        }
        auto fit = TorqueCalibration::fit(spec.pairs, spec.degree);
        QVERIFY(fit);
        QVERIFY(fit.value().rmsErrorNmm() < 0.05);

        // AND Delete pair takes the selected one out and fits again
        wizard->pairsTable()->selectRow(6);
        wizard->findChild<QPushButton *>(QStringLiteral("deletePair"))->click();
        QCOMPARE(wizard->result().pairs.size(), std::size_t(6));
        QVERIFY(wizard->fitText().contains(QStringLiteral("6 pairs")));
    }

    void tooFewPairsOrAShortRangeAreRefusedAndSaveIsOff()
    {
        Console c;
        QTRY_VERIFY_WITH_TIMEOUT(c.last.tipValid, 10000);
        auto *wizard = c.open();
        QVERIFY(wizard);
        QVERIFY(captureAt(wizard, 0.0));
        QVERIFY(captureAt(wizard, 1.5));
        QVERIFY(captureAt(wizard, 3.0));
        // Three pairs for degree 2: too few (the fit's own refusal)
        QCOMPARE(wizard->result().pairs.size(), std::size_t(3));
        QVERIFY(!wizard->result().fitted);
        QVERIFY2(wizard->fitText().startsWith(QStringLiteral("Cannot save")), qPrintable(wizard->fitText()));
        QVERIFY(!wizard->saveEnabled());
        QVERIFY(!wizard->findChild<QPushButton *>(QStringLiteral("saveProfile"))->isEnabled());

        // A typed reference: the fixture still holds 3 N·mm
        wizard->setReference(Reference::Typed);
        wizard->setTypedNmm(3.0);
        QVERIFY(captureOnce(wizard));
        QCOMPARE(wizard->result().pairs.size(), std::size_t(4));
        QCOMPARE(wizard->result().pairs.back().torqueNmm, 3.0);
        QCOMPARE(wizard->result().pairs.back().reference, Reference::Typed);
        // A reference file: text is refused, naming the file and the line; a good one's mean is used
        QTemporaryDir dir;
        const QString bad = dir.filePath(QStringLiteral("bad.csv"));
        const QString good = dir.filePath(QStringLiteral("reference.csv"));
        {
            QFile f(bad);
            QVERIFY(f.open(QIODevice::WriteOnly));
            f.write("timeS,torqueNmm\n0.0,2.99\n0.002,abc\n");
        }
        {
            QFile f(good);
            QVERIFY(f.open(QIODevice::WriteOnly));
            f.write("timeS,torqueNmm\n0.000,2.98\n0.002,3.00\n0.004,3.02\n0.006,3.00\n");
        }
        wizard->setReference(Reference::File);
        wizard->setReferenceFile(bad);
        wizard->capture();
        QVERIFY(!wizard->captureActive());
        QVERIFY2(wizard->captureStatusText().contains(QStringLiteral("bad.csv")), qPrintable(wizard->captureStatusText()));
        QVERIFY(wizard->captureStatusText().contains(QStringLiteral("line 3")));
        QCOMPARE(wizard->result().pairs.size(), std::size_t(4));
        wizard->setReferenceFile(good);
        QVERIFY(captureOnce(wizard));
        QCOMPARE(wizard->result().pairs.size(), std::size_t(5));
        QVERIFY(std::abs(wizard->result().pairs.back().torqueNmm - 3.0) < 1e-9);
        QCOMPARE(wizard->result().pairs.back().reference, Reference::File);

        // Five pairs fit, but the range (0–3 N·mm) falls short of the tissue preload: the CLI's refusal
        const ui::TorqueResultView &r = wizard->result();
        QVERIFY2(r.fitted, qPrintable(r.fitError));
        QVERIFY2(r.refusal.contains(QStringLiteral("preload")), qPrintable(r.refusal));
        QVERIFY(wizard->fitText().contains(QStringLiteral("does not cover the tissue preload")));
        QVERIFY(wizard->fitText().contains(QStringLiteral("Cannot save")));
        QVERIFY(!wizard->saveEnabled());
        QVERIFY(!wizard->findChild<QPushButton *>(QStringLiteral("saveProfile"))->isEnabled());
        QTemporaryDir outDir;
        const QString out = outDir.filePath(QStringLiteral("never.json"));
        wizard->saveTo(out);
        QVERIFY(!QFile::exists(out));

        // A pair past the preload (4.5 N·mm) lifts the refusal
        QVERIFY(captureAt(wizard, 4.5));
        QVERIFY2(wizard->result().refusal.isEmpty(), qPrintable(wizard->result().refusal));
        QVERIFY(wizard->saveEnabled());
    }

    void escInTheWizardTripsTheEmergencyStop()
    {
        Console c;
        QTRY_VERIFY_WITH_TIMEOUT(c.last.tipValid, 10000);
        QTRY_VERIFY_WITH_TIMEOUT(c.last.mode == LoopMode::Idle, 5000);
        auto *wizard = c.open();
        QVERIFY(wizard);
        // The console's own Esc shortcut takes it, or else the wizard's: the E-stop either way.
        QSignalSpy consoleEStop(&c.window, &ui::MainWindow::emergencyStopRequested);
        QSignalSpy wizardEStop(wizard, &ui::TorqueWizard::emergencyStopRequested);
        auto estops = [&] { return consoleEStop.count() + wizardEStop.count(); };
        wizard->activateWindow();
        QTest::keyClick(wizard, Qt::Key_Escape);
        QCOMPARE(estops(), 1);
        QVERIFY(wizard->isVisible()); // Esc never closes it
        QTRY_VERIFY_WITH_TIMEOUT(c.last.mode == LoopMode::EStop, 5000);
        // Esc from the capture's spin box too
        auto *fixture = wizard->findChild<QDoubleSpinBox *>(QStringLiteral("fixtureNmm"));
        fixture->setFocus();
        QTest::keyClick(fixture, Qt::Key_Escape);
        QCOMPARE(estops(), 2);
        QVERIFY(wizard->isVisible());
        // The wizard's own handler, should the console's shortcut not see the key
        QKeyEvent esc(QEvent::KeyPress, Qt::Key_Escape, Qt::NoModifier);
        QCoreApplication::sendEvent(wizard, &esc);
        QCOMPARE(wizardEStop.count() + consoleEStop.count(), 3);
        QVERIFY(wizard->isVisible());
        // Closing the wizard takes the handle out of the fixture; it opens again empty
        QVERIFY(captureAt(wizard, 2.0));
        wizard->close();
        QTRY_VERIFY(!c.window.findChild<ui::TorqueWizard *>());
        auto *again = c.open();
        QVERIFY(again);
        QVERIFY(again->result().pairs.empty());
    }
};

QTEST_MAIN(TestTorqueWizard)
#include "tst_torquewizard.moc"
