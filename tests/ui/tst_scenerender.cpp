// SPDX-License-Identifier: BSD-3-Clause
// Renders the real console's 3D view under Xvfb (Mesa llvmpipe), grabs frames through the
// frame graph's render capture, and checks that what the core computed shows where its 3D
// position projects. Without an X display or OpenGL this fails: it never passes silently.
#include "app/console.h"
#include "core/kinematics.h"
#include "ui/glprobe.h"
#include "ui/mainwindow.h"
#include "ui/scenecontroller.h"
#include "ui/sceneview.h"

#include <QDir>
#include <QSignalSpy>
#include <QtTest>

#include <functional>

namespace {

using PixelTest = std::function<bool(QRgb)>;

bool isLandmark(QRgb c)
{
    const int r = qRed(c), g = qGreen(c), b = qBlue(c);
    return r > 110 && r >= g && g > 0.4 * r && b < 0.45 * g;
}
bool isPath(QRgb c)
{
    const int r = qRed(c), g = qGreen(c), b = qBlue(c);
    return g > 80 && b > 80 && r < 0.6 * g && std::abs(g - b) < 50;
}
bool isDeflatedChamber(QRgb c)
{
    const int r = qRed(c), g = qGreen(c), b = qBlue(c);
    return b > 90 && b > r + 50 && b > g + 30;
}
bool isToolGuide(QRgb c)
{
    const int r = qRed(c), g = qGreen(c), b = qBlue(c);
    return std::min({r, g, b}) > 100 && std::max({r, g, b}) - std::min({r, g, b}) < 45;
}
bool isRedAxis(QRgb c)
{
    const int r = qRed(c), g = qGreen(c), b = qBlue(c);
    return r > 60 && r > 1.8 * g && r > 1.8 * b;
}
bool isBlueAxis(QRgb c)
{
    const int r = qRed(c), g = qGreen(c), b = qBlue(c);
    return b > 60 && b > 1.8 * r && b > 1.3 * g;
}
bool isBackground(QRgb c)
{
    const QColor bg = coil::ui::sceneColors::background;
    return std::abs(qRed(c) - bg.red()) < 6 && std::abs(qGreen(c) - bg.green()) < 6
           && std::abs(qBlue(c) - bg.blue()) < 6;
}

/// Whether any pixel within `radius` of `at` passes.
bool near(const QImage &image, QPointF at, int radius, const PixelTest &test)
{
    const int cx = qRound(at.x()), cy = qRound(at.y());
    for (int y = cy - radius; y <= cy + radius; ++y) {
        for (int x = cx - radius; x <= cx + radius; ++x) {
            if (image.rect().contains(x, y) && test(image.pixel(x, y)))
                return true;
        }
    }
    return false;
}

QVector3D toQt(const Eigen::Vector3d &v)
{
    return {float(v.x()), float(v.y()), float(v.z())};
}

} // namespace

class TestSceneRender : public QObject {
    Q_OBJECT

private:
    QString artifact(const QString &name) const
    {
        QDir().mkpath(QStringLiteral(COILPILOT_ARTIFACT_DIR));
        return QStringLiteral(COILPILOT_ARTIFACT_DIR "/") + name;
    }

    /// Frames until one shows the scene loaded (the first few may still be empty).
    QImage renderedFrame(coil::ui::SceneView *view)
    {
        QImage image;
        for (int attempt = 0; attempt < 40; ++attempt) {
            QSignalSpy spy(view, &coil::ui::SceneView::frameCaptured);
            view->requestFrame();
            if (!spy.wait(5000))
                continue;
            image = spy.takeFirst().at(0).value<QImage>().convertToFormat(QImage::Format_RGB32);
            int content = 0;
            for (int y = 0; y < image.height(); y += 4)
                for (int x = 0; x < image.width(); x += 4)
                    content += isBackground(image.pixel(x, y)) ? 0 : 1;
            if (content > image.width() * image.height() / 16 / 100) // 1 % of the samples
                return image;
        }
        return image;
    }

private slots:
    void initTestCase()
    {
        QVERIFY2(QGuiApplication::platformName() == QStringLiteral("xcb"),
                 "render tests need an X display: run them under xvfb-run (README)");
        const coil::ui::GlProbe probe = coil::ui::probeOpenGl();
        QVERIFY2(probe.available, qPrintable(QStringLiteral("no OpenGL: ") + probe.reason));
    }

    void robotPathAndLandmarksAppearWhereTheyProject()
    {
        // GIVEN the console as it opens: robot at rest and the fitted sample annulus
        coil::ui::MainWindow window(coil::ui::probeOpenGl());
        auto model = coil::app::loadDefaultConsoleModel();
        QVERIFY(model.ok());
        coil::app::presentConsoleModel(model.value(), window);
        window.resize(1280, 800);
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        coil::ui::SceneView *view = window.sceneView();
        QVERIFY(view->isAvailable());

        // WHEN a frame is rendered and grabbed
        const QImage image = renderedFrame(view);
        QVERIFY(!image.isNull());
        QVERIFY(image.save(artifact(QStringLiteral("scene-rest-pose.png"))));

        // THEN every landmark shows at its projection
        const auto &m = model.value();
        for (std::size_t i = 0; i < m.landmarksMm.size(); ++i) {
            const QPointF at = view->projectToView(toQt(m.landmarksMm[i]));
            QVERIFY2(near(image, at, 3, isLandmark),
                     qPrintable(QStringLiteral("landmark %1 not drawn at (%2, %3)")
                                    .arg(i + 1).arg(at.x()).arg(at.y())));
        }
        // AND the path between them
        int checked = 0;
        for (std::size_t i = 0; i < m.pathMm.size(); i += 7) {
            // Skip points that a landmark sphere (about 12 px across here) may hide.
            const QPointF at = view->projectToView(toQt(m.pathMm[i]));
            bool clear = true;
            for (const auto &l : m.landmarksMm)
                clear = clear && QLineF(at, view->projectToView(toQt(l))).length() > 20.0;
            if (!clear)
                continue;
            QVERIFY2(near(image, at, 2, isPath),
                     qPrintable(QStringLiteral("path point %1 not drawn at (%2, %3)")
                                    .arg(i).arg(at.x()).arg(at.y())));
            ++checked;
        }
        QVERIFY(checked >= 10);
        // AND the robot: the tool guide on the axis, chamber 1 (deflated, blue) toward +x
        const Eigen::Vector3d rest = Eigen::Vector3d::Constant(m.balloon.minLengthMm());
        const coil::Pose sba = m.kinematics.sbaTip(rest);
        const coil::Pose tip = m.kinematics.toolTip(rest);
        const QPointF guide = view->projectToView(toQt(0.5 * (sba.positionMm + tip.positionMm)));
        QVERIFY2(near(image, guide, 2, isToolGuide), "tool guide not drawn on the robot axis");
        const QPointF chamber = view->projectToView(toQt(m.kinematics.chamberPointMm(rest, 0, 0.5)));
        QVERIFY2(near(image, chamber, 3, isDeflatedChamber), "chamber 1 not drawn where it is");
        // AND empty space stays background
        QVERIFY(isBackground(image.pixel(4, 4)));
        QVERIFY(!near(image, view->projectToView({-40.0f, 0.0f, 5.0f}), 3,
                      [](QRgb c) { return !isBackground(c); }));
    }

    void bentRobotMovesWhereTheKinematicsSay()
    {
        // GIVEN a bent robot: chamber 1 long, the others shorter, so it leans toward −x
        coil::ui::MainWindow window(coil::ui::probeOpenGl());
        auto model = coil::app::loadDefaultConsoleModel();
        QVERIFY(model.ok());
        coil::app::ConsoleModel bent = model.value();
        bent.pressuresKPa = Eigen::Vector3d(60.0, 8.0, 8.0);
        coil::app::presentConsoleModel(bent, window);
        window.resize(1280, 800);
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        const QImage image = renderedFrame(window.sceneView());
        QVERIFY(image.save(artifact(QStringLiteral("scene-bent.png"))));

        Eigen::Vector3d lengths;
        for (int i = 0; i < 3; ++i)
            lengths(i) = bent.balloon.lengthMmClamped(bent.pressuresKPa(i));
        const coil::Pose tip = bent.kinematics.toolTip(lengths);
        QVERIFY(tip.positionMm.x() < -5.0);
        // The tip frame's x (red) and z (blue) axes start at the tool tip; from this view the
        // short guide itself hides behind the tip plate.
        auto along = [&](int axis) {
            return window.sceneView()->projectToView(
                toQt(tip.positionMm + 4.0 * tip.rotation.col(axis)));
        };
        QVERIFY2(near(image, along(0), 2, isRedAxis), "tip frame x axis not where the tip is");
        QVERIFY2(near(image, along(2), 2, isBlueAxis), "tip frame z axis not where the tip is");
        // Where the straight robot's tip frame was, there is none of it now.
        const Eigen::Vector3d rest = Eigen::Vector3d::Constant(bent.balloon.minLengthMm());
        const coil::Pose restTip = bent.kinematics.toolTip(rest);
        const QPointF oldAxis = window.sceneView()->projectToView(
            toQt(restTip.positionMm + 4.0 * restTip.rotation.col(0)));
        QVERIFY(!near(image, oldAxis, 2, isRedAxis));
    }
};

QTEST_MAIN(TestSceneRender)
#include "tst_scenerender.moc"
