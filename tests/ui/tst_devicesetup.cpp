// SPDX-License-Identifier: BSD-3-Clause
// File → Set up devices on the real console offscreen: a device tested alone (a simulated
// one streams, a serial port that is not there says so), bad settings named, and the
// profile saved whole, loading again with the devices as edited.
#include "app/console.h"
#include "devices/benchprofile.h"
#include "ui/panels/devicesetupdialog.h"
#include "ui/scene/glprobe.h"
#include "ui/panels/mainwindow.h"

#include <QAction>
#include <QComboBox>
#include <QDir>
#include <QFile>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QTemporaryDir>
#include <QtTest>

using namespace coil;

class TestDeviceSetup : public QObject {
    Q_OBJECT
private slots:
    void initTestCase() { app::registerLoopMetaTypes(); }

    void testsEachDeviceAloneAndSavesTheProfile()
    {
        ui::MainWindow window{ui::probeOpenGl()};
        auto profile = devices::loadBenchProfile(QString::fromLatin1(devices::kDefaultProfilePath));
        auto controller = app::ConsoleController::create(profile.value(), 1, window).value();
        window.show();
        window.findChild<QAction *>(QStringLiteral("deviceSetup"))->trigger();
        auto *dialog = window.findChild<ui::DeviceSetupDialog *>(QStringLiteral("deviceSetupDialog"));
        QVERIFY(dialog);
        const auto child = [&](const char *prefix, const char *role) {
            return dialog->findChild<QWidget *>(QLatin1String(prefix) + QLatin1String(role));
        };
        auto *trackerResult = qobject_cast<QLabel *>(child("result_", "tracker"));

        // The simulated tracker, alone: it streams at its rate.
        qobject_cast<QPushButton *>(child("test_", "tracker"))->click();
        QTRY_VERIFY_WITH_TIMEOUT(trackerResult->text().contains(QStringLiteral("streaming")), 5000);
        QVERIFY2(trackerResult->text().contains(QStringLiteral("frames/s")), qPrintable(trackerResult->text()));

        // The real pump controller on a port that is not there: the test says so, by name.
        auto *driver = qobject_cast<QComboBox *>(child("driver_", "pressure"));
        auto *settings = qobject_cast<QLineEdit *>(child("settings_", "pressure"));
        QVERIFY(driver->findText(QStringLiteral("serial")) >= 0);
        QCOMPARE(driver->findText(QStringLiteral("replay")), -1);
        driver->setCurrentText(QStringLiteral("serial"));
        settings->setText(QStringLiteral(R"({"port": "/dev/coilpilot-no-pump"})"));
        auto *pressureResult = qobject_cast<QLabel *>(child("result_", "pressure"));
        qobject_cast<QPushButton *>(child("test_", "pressure"))->click();
        QTRY_VERIFY_WITH_TIMEOUT(pressureResult->text().contains(QStringLiteral("cannot open /dev/coilpilot-no-pump")), 5000);
        dialog->resize(900, 420);
        QDir().mkpath(QStringLiteral(COILPILOT_ARTIFACT_DIR));
        QVERIFY(dialog->grab().save(QStringLiteral(COILPILOT_ARTIFACT_DIR "/device-setup.png")));

        // Bad settings are named, and nothing is written.
        QTemporaryDir dir;
        const QString path = dir.filePath(QStringLiteral("bench.json"));
        settings->setText(QStringLiteral(R"({"port": "/dev/ttyACM0", )"));
        QVERIFY(!dialog->saveTo(path));
        QVERIFY(!QFile::exists(path));
        auto *status = dialog->findChild<QLabel *>(QStringLiteral("setupStatus"));
        QVERIFY2(status->text().contains(QStringLiteral("devices.pressure settings are not a JSON object")),
                 qPrintable(status->text()));
        settings->setText(QStringLiteral(R"({"port": "/dev/ttyACM0", "baud": "fast"})"));
        QVERIFY(!dialog->saveTo(path));
        QVERIFY2(status->text().contains(QStringLiteral("devices.pressure.baud")), qPrintable(status->text()));
        QVERIFY(!QFile::exists(path));

        // Good settings: the profile is written whole and loads with the new device.
        settings->setText(QStringLiteral(R"({"port": "/dev/ttyACM0", "telemetryRateHz": 200})"));
        qobject_cast<QComboBox *>(child("driver_", "torque"))->setCurrentText(QStringLiteral("none"));
        QVERIFY(dialog->saveTo(path));
        auto saved = devices::loadBenchProfile(path);
        QVERIFY2(saved, saved ? "" : saved.error().c_str());
        QCOMPARE(saved.value().devices.at("pressure").driver, std::string("serial"));
        QCOMPARE(saved.value().devices.at("pressure").settings.value(QStringLiteral("telemetryRateHz")).toInt(), 200);
        QVERIFY(!saved.value().devices.count("torque"));
        QCOMPARE(saved.value().name, profile.value().name); // everything else as it was
        QCOMPARE(saved.value().limits.maxPressureKPa, profile.value().limits.maxPressureKPa);
        // The console's own bench is untouched.
        QCOMPARE(controller->loop() != nullptr, true);
    }
};

QTEST_MAIN(TestDeviceSetup)
#include "tst_devicesetup.moc"
