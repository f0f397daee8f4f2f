// SPDX-License-Identifier: BSD-3-Clause
// File → Import on the real console (offscreen, no OpenGL): the landmark dialog with its
// registration, bad files, unreachable paths, and an anatomy mesh read in the background.
#include "app/console.h"
#include "app/runtime/landmarkfile.h"
#include "core/anatomy/coordinatesystem.h"
#include "devices/igtl/igtlframe.h"
#include "devices/igtl/igtlserver.h"
#include "devices/benchprofile.h"
#include "ui/scene/glprobe.h"
#include "ui/panels/landmarkimportdialog.h"
#include "ui/panels/measuredialog.h"
#include "core/vision/syntheticplatephoto.h"
#include "ui/panels/mainwindow.h"
#include "ui/panels/messagelog.h"

#include <QAbstractButton>
#include <QCheckBox>
#include <QDialogButtonBox>
#include <QLabel>
#include <QMessageBox>
#include <QPushButton>
#include <QSignalSpy>
#include <QTableWidget>
#include <QTcpSocket>
#include <QTemporaryDir>
#include <QtTest>

using namespace coil;

namespace {

QString data(const char *name)
{
    return QStringLiteral(COILPILOT_TEST_DATA_DIR "/") + QLatin1String(name);
}

const QString kSample = QStringLiteral(COILPILOT_SOURCE_DIR "/resources/landmarks/sample-annulus.csv");

/// The ctToBase that tests/data/anatomy/make_fixtures.py put the CT annulus under.
Eigen::Affine3d fixtureCtToBase()
{
    auto profile = devices::loadBenchProfile(data("profiles/registered.json"));
    return profile.value().ctToBase;
}

struct Console {
    ui::MainWindow window{ui::probeOpenGl()};
    std::unique_ptr<app::ConsoleController> controller;

    Console()
    {
        auto profile = devices::loadBenchProfile(QString::fromLatin1(devices::kDefaultProfilePath));
        controller = app::ConsoleController::create(profile.value(), 1, window).value();
        controller->setPath(app::loadSampleAnnulus().value());
        window.resize(1280, 800);
        window.show();
    }
    QString pathSummary() { return window.findChild<QLabel *>(QStringLiteral("pathSummary"))->text(); }
    bool logged(const QString &fragment)
    {
        for (int i = 0; i < window.messages()->rowCount(); ++i)
            if (QString::fromStdString(window.messages()->message(i).text).contains(fragment))
                return true;
        return false;
    }
};

} // namespace

class TestImportDialog : public QObject {
    Q_OBJECT
private slots:
    void initTestCase() { app::registerLoopMetaTypes(); }

    void showsThePointsAndTheConventionFound()
    {
        auto set = app::readLandmarkFile(data("anatomy/annulus-v4.fcsv"));
        QVERIFY(set.ok());
        ui::LandmarkImportDialog dialog(QStringLiteral("annulus-v4.fcsv"), set.value(), Eigen::Affine3d::Identity(),
                                        app::readLandmarkFile);
        auto *table = dialog.findChild<QTableWidget *>(QStringLiteral("landmarkTable"));
        QCOMPARE(table->rowCount(), 15);
        QCOMPARE(table->item(0, 0)->text(), QStringLiteral("F-1"));
        QCOMPARE(table->item(0, 1)->text(), QStringLiteral("14.55")); // L, converted from RAS
        const QString summary = dialog.findChild<QLabel *>(QStringLiteral("importSummary"))->text();
        QVERIFY2(summary.contains(QStringLiteral("RAS, as stated in the file; converted to LPS")), qPrintable(summary));
        QVERIFY(dialog.ctToBase().matrix().isIdentity(0.0));
    }

    void registersFromFiducialsAndLeavesAnOutlierOut()
    {
        // GIVEN the CT annulus as fiducials and the same points in the base frame
        auto set = app::readLandmarkFile(data("anatomy/annulus-ct-ras.mrk.json"));
        QVERIFY(set.ok());
        ui::LandmarkImportDialog dialog(QStringLiteral("annulus-ct-ras.mrk.json"), set.value(),
                                        Eigen::Affine3d::Identity(), app::readLandmarkFile);
        auto *ok = qobject_cast<QPushButton *>(dialog.findChild<QDialogButtonBox *>()->button(QDialogButtonBox::Ok));
        dialog.setCtFiducials(data("anatomy/annulus-ct-ras.mrk.json"));
        QVERIFY(!ok->isEnabled()); // fiducials chosen but not yet paired: no silent fallback
        dialog.setBaseFiducials(kSample);
        // THEN the registration is the one the fixture was made with, to the rounding
        QVERIFY(dialog.registration().has_value());
        QVERIFY(ok->isEnabled());
        QVERIFY((dialog.ctToBase().matrix() - fixtureCtToBase().matrix()).norm() < 1e-4);
        QVERIFY(dialog.registration()->freMm < 1e-4);
        auto *residuals = dialog.findChild<QTableWidget *>(QStringLiteral("residualTable"));
        QCOMPARE(residuals->rowCount(), 15);
        QCOMPARE(residuals->item(0, 1)->text(), QStringLiteral("TA-1"));
        QCOMPARE(residuals->item(0, 2)->text(), QStringLiteral("0.00"));
        dialog.resize(600, 760);
        QDir().mkpath(QStringLiteral(COILPILOT_ARTIFACT_DIR));
        QVERIFY(dialog.grab().save(QStringLiteral(COILPILOT_ARTIFACT_DIR "/import-dialog.png")));

        // WHEN one fiducial is unchecked in the table
        residuals->item(3, 0)->setCheckState(Qt::Unchecked);
        // THEN the fit uses 14 and says so
        QCOMPARE(dialog.registration()->usedPoints, 14);
        const QString fre = dialog.findChild<QLabel *>(QStringLiteral("freLabel"))->text();
        QVERIFY2(fre.contains(QStringLiteral("fiducials used: 14, left out: 1")), qPrintable(fre));

        // A base file that cannot be paired (3 points, no labels) leaves OK disabled.
        QTemporaryDir dir;
        const QString three = dir.filePath(QStringLiteral("three.csv"));
        QFile f(three);
        QVERIFY(f.open(QIODevice::WriteOnly));
        f.write("0,0,0\n10,0,0\n0,10,0\n");
        f.close();
        dialog.setBaseFiducials(three);
        QVERIFY(!dialog.registration().has_value());
        QVERIFY(!ok->isEnabled());
        QVERIFY(dialog.findChild<QLabel *>(QStringLiteral("freLabel"))->text().contains(QStringLiteral("do not pair")));
    }

    void consoleImportsRegisteredLandmarksAsThePath()
    {
        Console c;
        const QString before = c.pathSummary();
        c.controller->importLandmarks(data("anatomy/annulus-ct-ras.mrk.json"));
        ui::LandmarkImportDialog *dialog = c.controller->importDialog();
        QVERIFY(dialog);
        dialog->setCtFiducials(data("anatomy/annulus-ct-ras.mrk.json"));
        dialog->setBaseFiducials(kSample);
        dialog->accept();
        QVERIFY(c.logged(QStringLiteral("15 landmarks, 500 path points")));
        QVERIFY((c.controller->ctToBase().matrix() - fixtureCtToBase().matrix()).norm() < 1e-4);
        QCOMPARE(c.pathSummary(), before); // the same annulus, now from the CT
    }

    void landmarksSentFromSlicerAreOfferedAndTakenOnlyWhenConfirmed()
    {
        // 3D Slicer pushes the annulus markups over OpenIGTLink: a POINT under the configured
        // name, in Slicer's world coordinates (RAS), the CT's points.
        Console c;
        auto server = devices::IgtlServer::listen(0);
        QVERIFY(server.ok());
        c.controller->setBroadcast(server.value().get(), "Annulus");
        const QString before = c.pathSummary();
        auto ct = app::readLandmarkFile(data("anatomy/annulus-ct-ras.mrk.json"));
        QVERIFY(ct);
        const auto pointMessage = [](const char *device, const std::vector<Eigen::Vector3d> &lps) {
            std::string content;
            for (std::size_t i = 0; i < lps.size(); ++i) {
                std::string e(136, '\0');
                const std::string name = "A-" + std::to_string(i + 1);
                std::memcpy(e.data(), name.data(), name.size());
                const Eigen::Vector3d ras = anatomy::toLps(lps[i], anatomy::CoordinateSystem::RAS);
                for (int k = 0; k < 3; ++k) {
                    const float f = float(ras[k]);
                    std::uint32_t bits;
                    std::memcpy(&bits, &f, 4);
                    for (int b = 0; b < 4; ++b)
                        e[std::size_t(100 + 4 * k + b)] = char(bits >> (24 - 8 * b));
                }
                content += e;
            }
            std::string header(58, '\0');
            header[1] = 1;
            std::memcpy(header.data() + 2, "POINT", 5);
            std::memcpy(header.data() + 14, device, std::strlen(device));
            for (int b = 0; b < 8; ++b)
                header[std::size_t(42 + b)] = char(std::uint64_t(content.size()) >> (56 - 8 * b));
            // The version-2 writer puts the CRC-64 right; the test speaks the upstream library's way.
            return devices::igtlVersion2(header + content, {{"Units", "mm"}}, 1);
        };
        QTcpSocket slicer;
        slicer.connectToHost(QHostAddress(QHostAddress::LocalHost), server.value()->port());
        QVERIFY(slicer.waitForConnected(2000));
        const std::string annulus = pointMessage("Annulus", ct.value().pointsLpsMm);
        slicer.write(annulus.data(), qint64(annulus.size()));
        QTRY_VERIFY(c.controller->importDialog());
        QVERIFY(c.logged(QStringLiteral("3D Slicer (POINT Annulus from 127.0.0.1:")));
        QVERIFY(c.logged(QStringLiteral("15 landmarks received; confirm them to make them the path")));
        QCOMPARE(c.pathSummary(), before); // nothing taken before the operator says so
        ui::LandmarkImportDialog *dialog = c.controller->importDialog();
        dialog->setCtFiducials(data("anatomy/annulus-ct-ras.mrk.json"));
        dialog->setBaseFiducials(kSample);
        dialog->accept();
        QVERIFY(c.logged(QStringLiteral("15 landmarks, 500 path points")));
        QVERIFY((c.controller->ctToBase().matrix() - fixtureCtToBase().matrix()).norm() < 1e-4);
        QCOMPARE(c.pathSummary(), before); // the same annulus, from Slicer

        // A point that is not one: refused, naming it; no dialog, the path kept.
        auto broken = ct.value().pointsLpsMm;
        broken[2].y() = std::numeric_limits<double>::quiet_NaN();
        const std::string bad = pointMessage("Annulus", broken);
        slicer.write(bad.data(), qint64(bad.size()));
        QTRY_VERIFY(c.logged(QStringLiteral("3D Slicer (POINT Annulus from 127.0.0.1")) && c.logged(QStringLiteral(": point 3 \"A-3\": y is nan mm")));
        QVERIFY(!c.controller->importDialog());
        QCOMPARE(c.pathSummary(), before);
    }

    void badFilesAndUnreachablePathsChangeNothing()
    {
        Console c;
        const QString before = c.pathSummary();
        // A bad file: an error naming it, a message box, no dialog.
        c.controller->importLandmarks(data("anatomy/bad-nan.mrk.json"));
        QVERIFY(c.logged(QStringLiteral("bad-nan.mrk.json: not valid JSON: line 6")));
        QTRY_VERIFY(c.window.findChild<QMessageBox *>(QStringLiteral("importError")));
        QVERIFY(!c.controller->importDialog());
        // CT landmarks with the profile's (identity) registration: refused as unreachable.
        c.controller->importLandmarks(data("anatomy/annulus-ct-ras.mrk.json"));
        QVERIFY(c.controller->importDialog());
        c.controller->importDialog()->accept();
        QVERIFY(c.logged(QStringLiteral("outside the robot's workspace (is the registration right?); the path is unchanged")));
        QCOMPARE(c.pathSummary(), before);
        QVERIFY(c.controller->ctToBase().matrix().isIdentity(0.0));
    }

    void measureDialogShowsTheOverlayAndTheErrors()
    {
        // GIVEN a photo of the plate: three anchors 1.4, 2.0 and 2.6 mm from their targets (beside the
        // dots, which a head closer than about 1.2 mm would cover)
        Console c;
        QTemporaryDir dir;
        vision::SyntheticPlateScene scene;
        scene.targetsMm = {{30.0, 0.0}, {24.0, 10.0}, {24.0, -10.0}};
        scene.anchorsMm = {{31.4, 0.0}, {24.0, 12.0}, {21.4, -10.0}};
        scene.viewCentreMm = {18.0, 0.0};
        scene.pxPerMm = 20.0;
        auto photo = vision::renderSyntheticPlatePhoto(scene);
        QVERIFY(photo.ok());
        const QString path = dir.filePath(QStringLiteral("plate.png"));
        QVERIFY(app::writeOverlay(path, photo.value().image).ok());
        // WHEN the operator measures it in the dialog
        ui::MeasureDialog *dialog = c.controller->openMeasureDialog();
        QVERIFY(dialog);
        dialog->measure({path, 20.0, QString(), QString()});
        // THEN the table lists each anchor's error, the overlay is shown, the result is kept
        auto *table = dialog->findChild<QTableWidget *>(QStringLiteral("measureTable"));
        auto *summary = dialog->findChild<QLabel *>(QStringLiteral("measureSummary"));
        QTRY_VERIFY_WITH_TIMEOUT(!dialog->busy(), 20000);
        QVERIFY2(table->rowCount() == 3, qPrintable(summary->text()));
        std::vector<double> errors;
        for (int i = 0; i < 3; ++i)
            errors.push_back(table->item(i, 2)->text().toDouble());
        std::sort(errors.begin(), errors.end());
        QVERIFY(std::abs(errors[0] - 1.4) < 0.1 && std::abs(errors[1] - 2.0) < 0.1 && std::abs(errors[2] - 2.6) < 0.1);
        QVERIFY(!dialog->findChild<QLabel *>(QStringLiteral("measureOverlay"))->pixmap().isNull());
        QVERIFY(c.controller->lastMeasurement().has_value());
        QVERIFY(c.logged(QStringLiteral("plate.png: 3 anchors measured, error mean ")));
        QDir().mkpath(QStringLiteral(COILPILOT_ARTIFACT_DIR));
        dialog->grab().save(QStringLiteral(COILPILOT_ARTIFACT_DIR "/measure-dialog.png"));

        // A file that is not a photo: the reason, no numbers.
        const QString text = dir.filePath(QStringLiteral("notes.png"));
        QFile f(text);
        QVERIFY(f.open(QIODevice::WriteOnly));
        f.write("not an image");
        f.close();
        dialog->measure({text, 20.0, QString(), QString()});
        QTRY_COMPARE_WITH_TIMEOUT(table->rowCount(), 0, 20000);
        QTRY_VERIFY_WITH_TIMEOUT(summary->text().contains(QStringLiteral("notes.png")), 5000);
    }

    // GIVEN a plate photo that measures and the same photo measured with a wrong marker size
    //       (no head is of the size then)
    // WHEN each is measured in the Measure dialog and "Show diagnostics" is pressed
    // THEN a dialog shows the candidate map, the top view and the rejected candidates with
    //      their reasons; for the failure, its summary says what was found and every head
    //      candidate is listed as rejected.
    void measureDialogShowsDiagnostics()
    {
        Console c;
        QTemporaryDir dir;
        vision::SyntheticPlateScene scene;
        scene.targetsMm = {{30.0, 0.0}, {24.0, 10.0}, {24.0, -10.0}};
        scene.anchorsMm = {{31.4, 0.0}, {24.0, 12.0}, {21.4, -10.0}};
        scene.viewCentreMm = {18.0, 0.0};
        scene.pxPerMm = 20.0;
        auto photo = vision::renderSyntheticPlatePhoto(scene);
        QVERIFY(photo.ok());
        const QString path = dir.filePath(QStringLiteral("plate.png"));
        QVERIFY(app::writeOverlay(path, photo.value().image).ok());
        ui::MeasureDialog *dialog = c.controller->openMeasureDialog();
        QVERIFY(dialog);
        auto *show = dialog->findChild<QPushButton *>(QStringLiteral("showMeasureDiagnostics"));
        QVERIFY(show);
        QVERIFY(!show->isEnabled());
        for (const double markerMm : {20.0, 35.0}) {
            dialog->measure({path, markerMm, QString(), QString()});
            QVERIFY(!show->isEnabled());
            QTRY_VERIFY_WITH_TIMEOUT(!dialog->busy(), 20000);
            QTRY_VERIFY_WITH_TIMEOUT(show->isEnabled(), 5000);
            show->click();
            auto *diagnostics = dialog->findChild<QDialog *>(QStringLiteral("measureDiagnostics"));
            QVERIFY(diagnostics);
            QVERIFY(!diagnostics->findChild<QLabel *>(QStringLiteral("diagnosticsCandidateMap"))->pixmap().isNull());
            QVERIFY(!diagnostics->findChild<QLabel *>(QStringLiteral("diagnosticsTopView"))->pixmap().isNull());
            // The images open fitted to the window; "Actual pixels" shows them at 1:1, scrolled.
            auto *fitted = diagnostics->findChild<QWidget *>(QStringLiteral("diagnosticsCandidateMapFitted"));
            auto *actualSize = diagnostics->findChild<QCheckBox *>(QStringLiteral("diagnosticsCandidateMapActual"));
            auto *pixels = diagnostics->findChild<QLabel *>(QStringLiteral("diagnosticsCandidateMap"));
            QVERIFY(fitted && actualSize && pixels);
            QTRY_VERIFY(fitted->isVisible());
            QVERIFY(!pixels->isVisible());
            QVERIFY(diagnostics->rect().contains(QRect(fitted->mapTo(diagnostics, QPoint(0, 0)), fitted->size())));
            actualSize->click();
            QTRY_VERIFY(pixels->isVisible());
            QVERIFY(!fitted->isVisible());
            QVERIFY(pixels->width() >= pixels->pixmap().width() && pixels->height() >= pixels->pixmap().height());
            const QString summary = diagnostics->findChild<QLabel *>(QStringLiteral("diagnosticsSummary"))->text();
            QVERIFY2(summary.startsWith(QStringLiteral("marker ")), qPrintable(summary));
            auto *rejected = diagnostics->findChild<QTableWidget *>(QStringLiteral("diagnosticsRejected"));
            QVERIFY(rejected);
            for (int i = 0; i < rejected->rowCount(); ++i)
                QVERIFY(!rejected->item(i, 5)->text().isEmpty());
            if (markerMm == 20.0) {
                QVERIFY2(summary.contains(QStringLiteral("3 kept")), qPrintable(summary));
                QVERIFY(c.controller->lastMeasurement().has_value());
            } else {
                QVERIFY2(summary.contains(QStringLiteral(" 0 kept")), qPrintable(summary));
                QVERIFY(rejected->rowCount() > 0);
                QVERIFY(dialog->findChild<QLabel *>(QStringLiteral("measureSummary"))->text().contains(QStringLiteral("; found: marker")));
                QDir().mkpath(QStringLiteral(COILPILOT_ARTIFACT_DIR));
                diagnostics->grab().save(QStringLiteral(COILPILOT_ARTIFACT_DIR "/measure-diagnostics.png"));
            }
            diagnostics->close();
            QTRY_VERIFY(!dialog->findChild<QDialog *>(QStringLiteral("measureDiagnostics")));
        }
    }

    void anatomyIsReadInTheBackgroundAndReported()
    {
        Console c;
        QTemporaryDir dir;
        const QString obj = dir.filePath(QStringLiteral("tetra.obj"));
        QFile f(obj);
        QVERIFY(f.open(QIODevice::WriteOnly));
        f.write("# a tetrahedron\nv 0 0 30\nv 10 0 30\nv 0 10 30\nv 0 0 40\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
        f.close();
        c.controller->importAnatomy(obj);
        QTRY_VERIFY(c.logged(QStringLiteral("tetra.obj: 4 triangles (Wavefront OBJ surface (.obj), LPS)")));
        c.controller->importAnatomy(dir.filePath(QStringLiteral("absent.stl")));
        QTRY_VERIFY(c.logged(QStringLiteral("absent.stl: no such file")));
    }
};

QTEST_MAIN(TestImportDialog)
#include "tst_importdialog.moc"
