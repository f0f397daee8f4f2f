// SPDX-License-Identifier: BSD-3-Clause
// The real main window under QT_QPA_PLATFORM=offscreen, where there is no OpenGL: the
// console must say so in the view and keep working, not crash.
#include "app/console.h"
#include "ui/glprobe.h"
#include "ui/mainwindow.h"
#include "ui/sceneview.h"

#include <QLabel>
#include <QtTest>

class TestMainWindow : public QObject {
    Q_OBJECT
private slots:
    void initTestCase()
    {
        QCOMPARE(QGuiApplication::platformName(), QStringLiteral("offscreen"));
    }

    void probeReportsNoOpenGlOnOffscreen()
    {
        const coil::ui::GlProbe probe = coil::ui::probeOpenGl();
        QVERIFY(!probe.available);
        QVERIFY2(probe.reason.contains(QStringLiteral("offscreen")), qPrintable(probe.reason));
    }

    void windowShowsWhyThe3dViewIsMissing()
    {
        coil::ui::MainWindow window(coil::ui::probeOpenGl());
        auto model = coil::app::loadDefaultConsoleModel();
        QVERIFY2(model.ok(), model.ok() ? "" : model.error().c_str());
        coil::app::presentConsoleModel(model.value(), window);
        window.resize(1280, 800);
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));

        QVERIFY(!window.sceneView()->isAvailable());
        QVERIFY(window.sceneView()->scene() == nullptr);
        auto *panel = window.findChild<QLabel *>(QStringLiteral("sceneUnavailable"));
        QVERIFY(panel);
        QVERIFY(panel->isVisible());
        QVERIFY(panel->text().contains(QStringLiteral("3D view unavailable")));
        QVERIFY(panel->text().contains(QStringLiteral("offscreen")));

        auto *bench = window.findChild<QLabel *>(QStringLiteral("benchLabel"));
        QVERIFY(bench);
        QVERIFY2(bench->text().contains(QStringLiteral("15 landmarks, 500 path points")),
                 qPrintable(bench->text()));
    }

    void defaultModelIsTheRestPoseAndTheSampleAnnulus()
    {
        auto model = coil::app::loadDefaultConsoleModel();
        QVERIFY(model.ok());
        QCOMPARE(model.value().landmarksMm.size(), std::size_t(15));
        QCOMPARE(model.value().pathMm.size(), std::size_t(500));
        QCOMPARE(model.value().pressuresKPa, Eigen::Vector3d::Zero());
        // The sample landmarks are 5 mm apart.
        const auto &l = model.value().landmarksMm;
        for (std::size_t i = 0; i < l.size(); ++i)
            QVERIFY(std::abs((l[(i + 1) % l.size()] - l[i]).norm() - 5.0) < 0.1);
    }
};

QTEST_MAIN(TestMainWindow)
#include "tst_mainwindow.moc"
