// SPDX-License-Identifier: BSD-3-Clause
// Renders the real console's 3D view under Xvfb (Mesa llvmpipe), grabs frames through the
// frame graph's render capture, and checks that what the core computed shows where its 3D
// position projects. Without an X display or OpenGL this fails: it never passes silently.
#include "app/console.h"
#include "core/anatomy/meshreader.h"
#include "core/model/balloon.h"
#include "core/model/kinematics.h"
#include "core/loopstate.h"
#include "devices/benchprofile.h"
#include "ui/scene/glprobe.h"
#include "ui/panels/mainwindow.h"
#include "ui/panels/messagelog.h"
#include "ui/scene/scenecontroller.h"
#include "ui/scene/sceneview.h"

#include <Qt3DCore/QEntity>

#include <QAction>
#include <QDir>
#include <QLabel>
#include <QTableView>
#include <QFile>
#include <QTemporaryDir>
#include <QSignalSpy>
#include <QtTest>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <utility>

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
bool isGreenAxis(QRgb c)
{
    const int r = qRed(c), g = qGreen(c), b = qBlue(c);
    return g > 60 && g > 1.5 * r && g > 1.5 * b;
}
/// The trail's lavender: blue above red above green, far from the chambers' saturated blue
/// (red well below green) and the tool guide's grey.
bool isTrail(QRgb c)
{
    const int r = qRed(c), g = qGreen(c), b = qBlue(c);
    return b > 150 && b > r + 12 && b > g + 20 && r + 5 >= g;
}
/// WCAG's relative luminance and contrast ratio.
double luminance(QRgb c)
{
    auto linear = [](int v) {
        const double s = v / 255.0;
        return s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4);
    };
    return 0.2126 * linear(qRed(c)) + 0.7152 * linear(qGreen(c)) + 0.0722 * linear(qBlue(c));
}
double contrastToBackground(QRgb c)
{
    const double l = luminance(c), bg = luminance(coil::ui::sceneColors::background.rgb());
    return (std::max(l, bg) + 0.05) / (std::min(l, bg) + 0.05);
}
/// A target's number: white (sceneColors::label), drawn over everything.
bool isLabel(QRgb c)
{
    return std::min({qRed(c), qGreen(c), qBlue(c)}) > 225;
}
bool isTarget(QRgb c)
{
    const int r = qRed(c), g = qGreen(c), b = qBlue(c);
    return r > 90 && r > 2.2 * g && r > 2.2 * b;
}
/// A plate target seen through the translucent plate: Qt3D does not order blended surfaces,
/// and in some frames it draws the plate after its targets, greying them a little.
bool isTargetUnderPlate(QRgb c)
{
    const int r = qRed(c), g = qGreen(c), b = qBlue(c);
    return r > 90 && r > 1.6 * g && r > 1.4 * b;
}
bool isProjected(QRgb c)
{
    const int r = qRed(c), g = qGreen(c), b = qBlue(c);
    return r > 120 && b > 60 && r > 1.5 * g && b > 1.2 * g;
}
bool isAnchor(QRgb c)
{
    const int r = qRed(c), g = qGreen(c), b = qBlue(c);
    return std::min({r, g, b}) > 90 && std::max({r, g, b}) - std::min({r, g, b}) < 50;
}
bool isAnatomy(QRgb c)
{
    // The reddish tissue tone over the dark background: red well above blue.
    const int r = qRed(c), b = qBlue(c);
    return r > 45 && r > b + 12;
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

/// How many pixels within `radius` of `at` pass.
int countNear(const QImage &image, QPointF at, int radius, const PixelTest &test)
{
    int count = 0;
    const int cx = qRound(at.x()), cy = qRound(at.y());
    for (int y = cy - radius; y <= cy + radius; ++y)
        for (int x = cx - radius; x <= cx + radius; ++x)
            count += image.rect().contains(x, y) && test(image.pixel(x, y)) ? 1 : 0;
    return count;
}

/// The mean position of the pixels in `rect` that pass, and how many there are.
std::pair<QPointF, int> centroid(const QImage &image, const QRect &rect, const PixelTest &test)
{
    QPointF sum;
    int count = 0;
    for (int y = rect.top(); y <= rect.bottom(); ++y)
        for (int x = rect.left(); x <= rect.right(); ++x)
            if (image.rect().contains(x, y) && test(image.pixel(x, y))) {
                sum += QPointF(x, y);
                ++count;
            }
    return {count > 0 ? sum / count : QPointF(), count};
}

QVector3D toQt(const Eigen::Vector3d &v)
{
    return {float(v.x()), float(v.y()), float(v.z())};
}

/// A closed sphere as 3D Slicer exports a segmentation: a binary STL in RAS (its header says
/// so), its triangles wound outward; 2·slices·(stacks − 1) triangles.
bool writeSphereStl(const QString &path, const Eigen::Vector3d &centreRas, double radiusMm, int slices, int stacks)
{
    std::vector<Eigen::Vector3d> v;
    for (int i = 0; i <= stacks; ++i) {
        const double polar = M_PI * i / stacks;
        for (int j = 0; j < slices; ++j) {
            const double azimuth = 2 * M_PI * j / slices;
            v.push_back(centreRas + radiusMm * Eigen::Vector3d(std::sin(polar) * std::cos(azimuth),
                                                               std::sin(polar) * std::sin(azimuth), std::cos(polar)));
        }
    }
    std::vector<std::array<Eigen::Vector3d, 3>> faces;
    for (int i = 0; i < stacks; ++i)
        for (int j = 0; j < slices; ++j) {
            const int a = i * slices + j, b = i * slices + (j + 1) % slices, c = a + slices, d = b + slices;
            if (i > 0)
                faces.push_back({v[a], v[c], v[b]});
            if (i < stacks - 1)
                faces.push_back({v[b], v[c], v[d]});
        }
    QFile f(path);
    if (!f.open(QIODevice::WriteOnly))
        return false;
    QByteArray header("CoilPilot render test sphere SPACE=RAS");
    header.resize(80, ' ');
    f.write(header);
    const quint32 count = quint32(faces.size());
    f.write(reinterpret_cast<const char *>(&count), 4);
    for (const auto &t : faces) {
        const Eigen::Vector3f n = ((t[1] - t[0]).cross(t[2] - t[0])).normalized().cast<float>();
        f.write(reinterpret_cast<const char *>(n.data()), 12);
        for (const auto &p : t) {
            const Eigen::Vector3f q = p.cast<float>();
            f.write(reinterpret_cast<const char *>(q.data()), 12);
        }
        const quint16 attributes = 0;
        f.write(reinterpret_cast<const char *>(&attributes), 2);
    }
    return f.error() == QFile::NoError;
}

} // namespace

/// The console's window given snapshots made here from the core, whose positions are known.
struct Scene {
    coil::BalloonModel balloon = coil::BalloonModel::create(coil::BalloonParams{}).value();
    coil::Kinematics kinematics = coil::Kinematics::create(coil::RobotGeometry{}).value();
    coil::app::FittedPath path = coil::app::loadSampleAnnulus().value();
    coil::ui::MainWindow window{coil::ui::probeOpenGl()};
    coil::LoopSample sample;

    Scene()
    {
        window.setPath(path.pathMm, path.landmarksMm);
        window.resize(1280, 800);
        window.show();
    }
    Eigen::Vector3d lengths() const
    {
        Eigen::Vector3d l;
        for (int i = 0; i < 3; ++i)
            l(i) = balloon.lengthMmClamped(i, sample.setpointKPa(i));
        return l;
    }
    void show()
    {
        window.showSample(sample, {kinematics.shape(lengths(), 161), 100.0, 20});
    }
    /// A plate 44 mm up with three targets on a 24 mm circle, and their projections.
    void addPlate()
    {
        sample.plateValid = true;
        sample.plateToBase = Eigen::Isometry3d::Identity();
        sample.plateToBase.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
        sample.plateToBase.translation() = Eigen::Vector3d(0, 0, 44);
        for (int i = 0; i < 3; ++i) {
            const Eigen::Vector3d t(12 * std::cos(2 * M_PI * i / 3), 12 * std::sin(2 * M_PI * i / 3), 0);
            sample.targetsMm.push_back(sample.plateToBase * t);
            sample.projectedTargetsMm.push_back(coil::projectedTargetMm(sample.plateToBase, t, 6.0));
        }
    }
};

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

    /// Frames until one passes `ready` (a change made to the scene may take a frame or two
    /// to reach the renderer); the last one grabbed if none does.
    QImage frameWhere(coil::ui::SceneView *view, const std::function<bool(const QImage &)> &ready)
    {
        QImage image;
        for (int attempt = 0; attempt < 10; ++attempt) {
            image = renderedFrame(view);
            if (ready(image))
                break;
        }
        return image;
    }

    /// Where a target's number is drawn: up and right of its projected target, as the camera
    /// looks (SceneController's kTargetLabelOffsetMm).
    static QPointF labelAt(const coil::ui::SceneView *view, const Eigen::Vector3d &projectedMm)
    {
        const coil::ui::CameraRig &rig = view->rig();
        return view->projectToView(toQt(projectedMm) + 2.6f * (rig.viewRight() + rig.viewUp()));
    }

private slots:
    void initTestCase()
    {
        QVERIFY2(QGuiApplication::platformName() == QStringLiteral("xcb"),
                 "render tests need an X display: run them under xvfb-run (README)");
        const coil::ui::GlProbe probe = coil::ui::probeOpenGl();
        QVERIFY2(probe.available, qPrintable(QStringLiteral("no OpenGL: ") + probe.reason()));
    }

    void robotPathLandmarksAndTargetsAppearWhereTheyProject()
    {
        // GIVEN the console at rest with the sample annulus and the motile plate
        Scene s;
        s.addPlate();
        s.show();
        s.window.sceneView()->frameScene();
        QVERIFY(QTest::qWaitForWindowExposed(&s.window));
        coil::ui::SceneView *view = s.window.sceneView();
        QVERIFY(view->isAvailable());

        // WHEN a frame is rendered and grabbed
        const QImage image = renderedFrame(view);
        QVERIFY(!image.isNull());
        QVERIFY(image.save(artifact(QStringLiteral("scene-rest-pose.png"))));

        // THEN every landmark shows at its projection
        for (std::size_t i = 0; i < s.path.landmarksMm.size(); ++i) {
            const QPointF at = view->projectToView(toQt(s.path.landmarksMm[i]));
            QVERIFY2(near(image, at, 3, isLandmark),
                     qPrintable(QStringLiteral("landmark %1 not drawn at (%2, %3)").arg(i + 1).arg(at.x()).arg(at.y())));
        }
        // AND the path between them
        int checked = 0;
        for (std::size_t i = 0; i < s.path.pathMm.size(); i += 7) {
            // The far half of the ring lies behind the translucent plate from this view:
            // look at the near half, and skip points a landmark or target sphere (1 mm,
            // about 7 px here) may hide.
            if (s.path.pathMm[i].y() > -2.0)
                continue;
            const QPointF at = view->projectToView(toQt(s.path.pathMm[i]));
            bool clear = true;
            for (const auto &l : s.path.landmarksMm)
                clear = clear && QLineF(at, view->projectToView(toQt(l))).length() > 11.0;
            for (const auto &p : s.sample.projectedTargetsMm)
                clear = clear && QLineF(at, view->projectToView(toQt(p))).length() > 14.0;
            if (!clear)
                continue;
            QVERIFY2(near(image, at, 2, isPath),
                     qPrintable(QStringLiteral("path point %1 not drawn at (%2, %3)").arg(i).arg(at.x()).arg(at.y())));
            ++checked;
        }
        QVERIFY(checked >= 8);
        // AND the anchor targets on the plate, and the projected targets before them
        for (std::size_t i = 0; i < s.sample.targetsMm.size(); ++i) {
            QVERIFY2(near(image, view->projectToView(toQt(s.sample.targetsMm[i])), 3, isTarget),
                     qPrintable(QStringLiteral("plate target %1 not drawn").arg(i + 1)));
            QVERIFY2(near(image, view->projectToView(toQt(s.sample.projectedTargetsMm[i])), 3, isProjected),
                     qPrintable(QStringLiteral("projected target %1 not drawn").arg(i + 1)));
        }
        // AND the robot: the tool guide on the axis, chamber 1 (deflated, blue) toward +x
        const Eigen::Vector3d rest = s.lengths();
        const QPointF guide = view->projectToView(
            toQt(0.5 * (s.kinematics.sbaTip(rest).positionMm + s.kinematics.toolTip(rest).positionMm)));
        QVERIFY2(near(image, guide, 2, isToolGuide), "tool guide not drawn on the robot axis");
        const QPointF chamber = view->projectToView(toQt(s.kinematics.chamberPointMm(rest, 0, 0.5)));
        QVERIFY2(near(image, chamber, 3, isDeflatedChamber), "chamber 1 not drawn where it is");
        // AND empty space stays background
        QVERIFY(isBackground(image.pixel(4, 4)));
        QVERIFY(!near(image, view->projectToView({-60.0f, 0.0f, 5.0f}), 3, [](QRgb c) { return !isBackground(c); }));
    }

    void anchorsAndAnatomyMeshAppear()
    {
        // GIVEN two implanted anchors and an anatomy surface (a square patch) beside the robot
        Scene s;
        s.show();
        coil::ui::SceneController *scene = s.window.sceneView()->scene();
        QVERIFY(scene);
        const std::vector<Eigen::Vector3d> anchors{{-9, -6, 30}, {9, -6, 30}};
        scene->setAnchors(anchors);
        scene->setAnatomyMesh({{-30, 5, 0}, {-14, 5, 0}, {-14, 5, 16}, {-30, 5, 16}}, {0, 1, 2, 0, 2, 3});
        QCOMPARE(scene->anchorCount(), 2);
        QVERIFY(scene->hasAnatomy());
        s.window.sceneView()->frameScene();
        QVERIFY(QTest::qWaitForWindowExposed(&s.window));
        const QImage image = renderedFrame(s.window.sceneView());
        QVERIFY(image.save(artifact(QStringLiteral("scene-anchors-anatomy.png"))));
        // THEN each anchor head shows, and the translucent patch tints what is behind it
        for (const auto &a : anchors)
            QVERIFY2(near(image, s.window.sceneView()->projectToView(toQt(a)), 2, isAnchor), "anchor not drawn");
        const QPointF patch = s.window.sceneView()->projectToView({-22.0f, 5.0f, 8.0f});
        QVERIFY2(near(image, patch, 2, isAnatomy), "anatomy mesh not drawn");
        scene->setAnatomyMesh({}, {});
        QVERIFY(!scene->hasAnatomy());
    }

    void theRobotPathAndTargetsShowThroughAnAnatomyMeshAroundThem()
    {
        // GIVEN a closed CT-sized surface imported around the whole workspace, as a Slicer STL
        QTemporaryDir dir;
        const QString stl = dir.filePath(QStringLiteral("atrium.stl"));
        QVERIFY(writeSphereStl(stl, {0, 0, 30}, 45.0, 160, 80));
        const auto mesh = coil::anatomy::readAnatomy(stl.toStdString());
        QVERIFY2(mesh, mesh ? "" : mesh.error().c_str());
        QCOMPARE(mesh.value().triangleCount(), std::size_t(2 * 160 * 79));
        Scene s;
        s.addPlate();
        s.show();
        s.window.setAnatomyMesh(mesh.value().verticesLpsMm, mesh.value().triangles);
        s.window.sceneView()->frameScene();
        QVERIFY(QTest::qWaitForWindowExposed(&s.window));
        coil::ui::SceneView *view = s.window.sceneView();
        QVERIFY(view->scene()->hasAnatomy());

        // WHEN a frame is rendered and grabbed: the mesh alone passes renderedFrame's test of
        // content, so frames are taken until the rest of the scene has arrived too
        const Eigen::Vector3d rest0 = s.lengths();
        const QPointF guidePx = view->projectToView(
            toQt(0.5 * (s.kinematics.sbaTip(rest0).positionMm + s.kinematics.toolTip(rest0).positionMm)));
        QImage image;
        for (int attempt = 0; attempt < 20; ++attempt) {
            image = renderedFrame(view);
            bool loaded = near(image, guidePx, 2, isToolGuide);
            for (const auto &t : s.sample.targetsMm)
                loaded = loaded && near(image, view->projectToView(toQt(t)), 3, isTargetUnderPlate);
            if (loaded)
                break;
        }
        QVERIFY(image.save(artifact(QStringLiteral("scene-through-anatomy.png"))));

        // THEN the tissue is drawn over the view
        QVERIFY2(near(image, view->projectToView({-40.0f, 0.0f, 30.0f}), 2, isAnatomy), "the mesh is not drawn");
        // AND through it every landmark, the path, the targets and the robot, where they project
        int landmarks = 0;
        for (std::size_t i = 0; i < s.path.landmarksMm.size(); ++i) {
            if (s.path.landmarksMm[i].y() > -2.0)
                continue; // behind the translucent plate as well from this view
            QVERIFY2(near(image, view->projectToView(toQt(s.path.landmarksMm[i])), 3, isLandmark),
                     qPrintable(QStringLiteral("landmark %1 not drawn through the mesh").arg(i + 1)));
            ++landmarks;
        }
        QVERIFY(landmarks >= 5);
        int checked = 0;
        for (std::size_t i = 0; i < s.path.pathMm.size(); i += 7) {
            if (s.path.pathMm[i].y() > -2.0)
                continue; // behind the translucent plate from this view
            const QPointF at = view->projectToView(toQt(s.path.pathMm[i]));
            bool clear = true;
            for (const auto &l : s.path.landmarksMm)
                clear = clear && QLineF(at, view->projectToView(toQt(l))).length() > 11.0;
            for (const auto &p : s.sample.projectedTargetsMm)
                clear = clear && QLineF(at, view->projectToView(toQt(p))).length() > 14.0;
            if (!clear)
                continue;
            QVERIFY2(near(image, at, 2, isPath),
                     qPrintable(QStringLiteral("path point %1 not drawn through the mesh").arg(i)));
            ++checked;
        }
        QVERIFY(checked >= 8);
        for (std::size_t i = 0; i < s.sample.targetsMm.size(); ++i) {
            QVERIFY2(near(image, view->projectToView(toQt(s.sample.targetsMm[i])), 3, isTargetUnderPlate),
                     qPrintable(QStringLiteral("plate target %1 not drawn through the mesh").arg(i + 1)));
            QVERIFY2(near(image, view->projectToView(toQt(s.sample.projectedTargetsMm[i])), 3, isProjected),
                     qPrintable(QStringLiteral("projected target %1 not drawn through the mesh").arg(i + 1)));
        }
        const Eigen::Vector3d rest = s.lengths();
        QVERIFY2(near(image,
                      view->projectToView(toQt(0.5 * (s.kinematics.sbaTip(rest).positionMm
                                                      + s.kinematics.toolTip(rest).positionMm))),
                      2, isToolGuide),
                 "tool guide not drawn through the mesh");
        QVERIFY2(near(image, view->projectToView(toQt(s.kinematics.chamberPointMm(rest, 0, 0.5))), 3, isDeflatedChamber),
                 "chamber 1 not drawn through the mesh");
    }

    void anAnatomyIsReducedForDisplayAndDrawnInFullDetailOnRequest()
    {
        // GIVEN the console, and a mesh above the display budget imported through File →
        // Import anatomy's own path (off the GUI thread)
        QTemporaryDir dir;
        const QString stl = dir.filePath(QStringLiteral("heart.stl"));
        QVERIFY(writeSphereStl(stl, {0, 0, 30}, 45.0, 400, 200));
        const int full = 2 * 400 * 199;
        auto profile = coil::devices::loadBenchProfile(QString::fromLatin1(coil::devices::kDefaultProfilePath));
        coil::ui::MainWindow window(coil::ui::probeOpenGl());
        auto console = coil::app::ConsoleController::create(profile.value(), 1, window).value();
        console->start();
        window.resize(1280, 800);
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        coil::ui::SceneController *scene = window.sceneView()->scene();
        auto *fullDetail = window.findChild<QAction *>(QStringLiteral("anatomyFullDetail"));
        QVERIFY(!fullDetail->isEnabled());
        console->importAnatomy(stl);
        // THEN it is drawn reduced, and the log says from how many to how many triangles
        QTRY_VERIFY_WITH_TIMEOUT(scene->hasAnatomy(), 60000);
        QVERIFY2(scene->anatomyTriangles() <= 60000, qPrintable(QString::number(scene->anatomyTriangles())));
        const auto *log = qobject_cast<const coil::ui::MessageLogModel *>(
            window.findChild<QTableView *>(QStringLiteral("messageLog"))->model());
        bool said = false;
        for (int row = 0; row < log->rowCount(); ++row)
            said = said || QString::fromStdString(log->message(row).text)
                               .contains(QStringLiteral("reduced from %1 to %2 triangles").arg(full).arg(scene->anatomyTriangles()));
        QVERIFY(said);
        // WHEN View → Anatomy in full detail is chosen, every triangle is drawn
        QVERIFY(fullDetail->isEnabled());
        fullDetail->trigger();
        QTRY_COMPARE_WITH_TIMEOUT(scene->anatomyTriangles(), full, 60000);
        // AND the status bar says what it costs in frames per second
        QTRY_VERIFY_WITH_TIMEOUT(window.findChild<QLabel *>(QStringLiteral("framesPerSecond"))->text().endsWith(QStringLiteral(" fps")), 5000);
        // AND back to the display budget
        fullDetail->trigger();
        QTRY_VERIFY_WITH_TIMEOUT(scene->anatomyTriangles() <= 60000, 60000);
    }

    void theTrailStandsOutBrightOnTheBackgroundToItsOldestPiece()
    {
        // GIVEN the console at rest, and a trail of 40 tip positions in front of the robot and
        // left of it, oldest first
        Scene s;
        s.show();
        coil::ui::SceneView *view = s.window.sceneView();
        view->frameScene();
        QVERIFY(QTest::qWaitForWindowExposed(&s.window));
        std::vector<Eigen::Vector3d> trail;
        for (int i = 0; i < 40; ++i)
            trail.emplace_back(-24.0 + 0.5 * i, -16.0, 10.0);
        view->scene()->setTrail(trail);

        // WHEN a frame is rendered and grabbed
        const QImage image = renderedFrame(view);
        QVERIFY(image.save(artifact(QStringLiteral("scene-trail.png"))));

        // THEN each of its four pieces (ten points each, the newest first) shows in the trail's
        // colour, and at least 3:1 against the background: none fades into it
        for (int k = 0; k < 4; ++k) {
            const QPointF at = view->projectToView(toQt(trail[std::size_t(40 - 10 * k - 5)]));
            const auto bright = [](QRgb c) { return isTrail(c) && contrastToBackground(c) >= 3.0; };
            QVERIFY2(near(image, at, 2, bright),
                     qPrintable(QStringLiteral("trail piece %1 not drawn bright at (%2, %3): %4")
                                    .arg(k)
                                    .arg(at.x())
                                    .arg(at.y())
                                    .arg(image.rect().contains(at.toPoint()) ? QColor(image.pixel(at.toPoint())).name()
                                                                             : QStringLiteral("outside"))));
            QVERIFY(contrastToBackground(coil::ui::trailColor(k).rgb()) >= 3.0);
        }
        // AND the newest piece is the widest: the trail thins with age
        const QPointF newest = view->projectToView(toQt(trail[35]));
        const QPointF oldest = view->projectToView(toQt(trail[5]));
        QVERIFY(countNear(image, newest, 6, isTrail) > countNear(image, oldest, 6, isTrail));
    }

    void eachTargetIsNumberedBesideItAndItsNumberFollowsIt()
    {
        // GIVEN the console with the motile plate's three targets
        Scene s;
        s.addPlate();
        s.show();
        coil::ui::SceneView *view = s.window.sceneView();
        view->frameScene();
        QVERIFY(QTest::qWaitForWindowExposed(&s.window));
        coil::ui::SceneController *scene = view->scene();
        QCOMPARE(scene->targetLabelCount(), 3);
        for (int i = 0; i < 3; ++i)
            QCOMPARE(scene->targetLabel(i)->objectName(), QStringLiteral("targetLabel%1").arg(i + 1));

        // WHEN a frame is rendered and grabbed
        const QImage image = renderedFrame(view);
        QVERIFY(image.save(artifact(QStringLiteral("scene-target-numbers.png"))));

        // THEN a number in the labels' white shows beside each projected target, facing the camera
        const std::vector<Eigen::Vector3d> before = s.sample.projectedTargetsMm;
        for (std::size_t i = 0; i < before.size(); ++i) {
            const QPointF at = labelAt(view, before[i]);
            QVERIFY2(countNear(image, at, 10, isLabel) >= 20,
                     qPrintable(QStringLiteral("target %1's number not drawn at (%2, %3)")
                                    .arg(i + 1)
                                    .arg(at.x())
                                    .arg(at.y())));
        }

        // WHEN the plate and its targets move 8 mm down with the heart, as they do every frame
        Qt3DCore::QEntity *first = scene->targetLabel(0);
        Eigen::Isometry3d plate = s.sample.plateToBase;
        plate.translation().z() -= 8.0;
        std::vector<Eigen::Vector3d> targets = s.sample.targetsMm, projected = before;
        for (auto *points : {&targets, &projected})
            for (auto &p : *points)
                p.z() -= 8.0;
        scene->setPlate(true, plate, targets, projected, -1);
        const QImage moved = frameWhere(view, [&](const QImage &frame) {
            return countNear(frame, labelAt(view, projected[0]), 10, isLabel) >= 20;
        });
        QVERIFY(moved.save(artifact(QStringLiteral("scene-target-numbers-moved.png"))));

        // THEN the numbers went with them: the same entities, moved, none left behind
        QCOMPARE(scene->targetLabelCount(), 3);
        QCOMPARE(scene->targetLabel(0), first);
        for (std::size_t i = 0; i < projected.size(); ++i) {
            QVERIFY2(countNear(moved, labelAt(view, projected[i]), 10, isLabel) >= 20,
                     qPrintable(QStringLiteral("target %1's number did not follow it").arg(i + 1)));
            QVERIFY2(countNear(moved, labelAt(view, before[i]), 10, isLabel) < 5,
                     qPrintable(QStringLiteral("target %1's number left behind").arg(i + 1)));
        }
        // AND seen from the top, each number still faces the camera, up and right of its target
        // as this view looks
        view->showPreset(coil::ui::CameraRig::Preset::Top);
        const QImage top = frameWhere(view, [&](const QImage &frame) {
            return countNear(frame, labelAt(view, projected[0]), 10, isLabel) >= 20;
        });
        QVERIFY(top.save(artifact(QStringLiteral("scene-target-numbers-top.png"))));
        for (std::size_t i = 0; i < projected.size(); ++i)
            QVERIFY2(countNear(top, labelAt(view, projected[i]), 10, isLabel) >= 20,
                     qPrintable(QStringLiteral("target %1's number not drawn from the top").arg(i + 1)));
        // AND a target fewer, a number fewer
        targets.pop_back();
        projected.pop_back();
        scene->setPlate(true, plate, targets, projected, -1);
        QCOMPARE(scene->targetLabelCount(), 2);
    }

    void anOrientationMarkerInTheCornerTurnsWithTheCamera()
    {
        // GIVEN the console at rest, seen from the front
        Scene s;
        s.show();
        coil::ui::SceneView *view = s.window.sceneView();
        view->frameScene();
        QVERIFY(QTest::qWaitForWindowExposed(&s.window));
        const QRect corner = view->orientationMarkerRect();
        QVERIFY(corner.width() >= 80 && corner.width() <= 100 && corner.height() == corner.width());
        const QImage front = renderedFrame(view);
        QVERIFY(front.save(artifact(QStringLiteral("scene-marker-front.png"))));
        QCOMPARE(front.size(), view->findChild<QWidget *>(QStringLiteral("sceneContainer"))->size());
        // The marker's square is in the view's bottom-left corner.
        QVERIFY(corner.left() < 20 && corner.bottom() > front.height() - 20);

        // THEN the base frame's three axes show in its corner: z (blue) up the screen, x (red)
        // to the right, y (green) into it (foreshortened)
        const QPointF centre = QRectF(corner).center();
        const auto [frontX, redCount] = centroid(front, corner, isRedAxis);
        const auto [frontY, greenCount] = centroid(front, corner, isGreenAxis);
        const auto [frontZ, blueCount] = centroid(front, corner, isBlueAxis);
        QVERIFY2(redCount > 20 && greenCount > 10 && blueCount > 20,
                 qPrintable(QStringLiteral("axes' pixels: %1 red, %2 green, %3 blue")
                                .arg(redCount)
                                .arg(greenCount)
                                .arg(blueCount)));
        QVERIFY(frontX.x() > centre.x() + 10);
        QVERIFY(frontZ.y() < centre.y() - 10);

        // WHEN the view is from the top
        view->showPreset(coil::ui::CameraRig::Preset::Top);
        const QImage top = frameWhere(view, [&](const QImage &frame) {
            return centroid(frame, corner, isGreenAxis).first.y() < centre.y() - 10;
        });
        QVERIFY(top.save(artifact(QStringLiteral("scene-marker-top.png"))));

        // THEN the marker turned with the camera: y up the screen, x still to the right, z
        // toward the viewer (its arrowhead at the centre)
        const auto [topX, topRed] = centroid(top, corner, isRedAxis);
        const auto [topY, topGreen] = centroid(top, corner, isGreenAxis);
        const auto [topZ, topBlue] = centroid(top, corner, isBlueAxis);
        QVERIFY(topRed > 20 && topGreen > 20 && topBlue > 5);
        QVERIFY(topX.x() > centre.x() + 10);
        QVERIFY(topY.y() < centre.y() - 10);
        QVERIFY2(QLineF(topZ, centre).length() < 10,
                 qPrintable(QStringLiteral("z at (%1, %2)").arg(topZ.x()).arg(topZ.y())));
        QVERIFY(QLineF(frontY, topY).length() > 10);
    }

    void bentRobotMovesWhereTheKinematicsSay()
    {
        // GIVEN a bent robot: chamber 1 long, the others shorter, so it leans toward −x
        Scene s;
        s.sample.setpointKPa = Eigen::Vector3d(60.0, 8.0, 8.0);
        s.sample.measuredKPa = s.sample.setpointKPa;
        s.show();
        s.window.sceneView()->frameScene();
        QVERIFY(QTest::qWaitForWindowExposed(&s.window));
        const QImage image = renderedFrame(s.window.sceneView());
        QVERIFY(image.save(artifact(QStringLiteral("scene-bent.png"))));

        const coil::Pose tip = s.kinematics.toolTip(s.lengths());
        QVERIFY(tip.positionMm.x() < -5.0);
        // The tip frame's x (red) and z (blue) axes start at the tool tip; from this view the
        // short guide itself hides behind the tip plate.
        auto along = [&](const coil::Pose &p, int axis) {
            return s.window.sceneView()->projectToView(toQt(p.positionMm + 4.0 * p.rotation.col(axis)));
        };
        QVERIFY2(near(image, along(tip, 0), 2, isRedAxis), "tip frame x axis not where the tip is");
        QVERIFY2(near(image, along(tip, 2), 2, isBlueAxis), "tip frame z axis not where the tip is");
        // Where the straight robot's tip frame was, there is none of it now.
        const coil::Pose restTip = s.kinematics.toolTip(s.balloon.minLengthsMm());
        QVERIFY(!near(image, along(restTip, 0), 2, isRedAxis));
    }
};

QTEST_MAIN(TestSceneRender)
#include "tst_scenerender.moc"
