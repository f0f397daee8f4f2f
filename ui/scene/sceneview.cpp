// SPDX-License-Identifier: BSD-3-Clause
#include "ui/scene/sceneview.h"

#include "ui/scene/scenecontroller.h"
#include "ui/scene/vertexlitmaterial.h"

#include <Qt3DCore/QEntity>
#include <Qt3DCore/QTransform>
#include <Qt3DExtras/Qt3DWindow>
#include <Qt3DRender/QCamera>
#include <Qt3DRender/QCameraSelector>
#include <Qt3DRender/QClearBuffers>
#include <Qt3DRender/QFilterKey>
#include <Qt3DRender/QFrustumCulling>
#include <Qt3DRender/QLayer>
#include <Qt3DRender/QLayerFilter>
#include <Qt3DRender/QNoDraw>
#include <Qt3DRender/QRenderSurfaceSelector>
#include <Qt3DRender/QTechniqueFilter>
#include <Qt3DRender/QViewport>
#include <Qt3DRender/QDirectionalLight>
#include <Qt3DRender/QRenderCapture>
#include <Qt3DLogic/QFrameAction>

#include <QMouseEvent>
#include <QTimer>
#include <QWheelEvent>

#include <QCoreApplication>
#include <QLabel>
#include <QSurfaceFormat>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>

namespace coil::ui {

namespace {

constexpr int kMarkerPx = 100;     // the orientation marker's square
constexpr int kMarkerMarginPx = 6; // from the view's left and bottom edges
// Half the marker camera's view: the marker's 1 mm axes and their letters, whichever way they point.
constexpr float kMarkerHalfSpan = 1.45f;

} // namespace

SceneView::SceneView(const GlProbe &probe, QWidget *parent)
    : QWidget(parent)
{
    auto *layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    if (!probe.available) {
        m_unavailable = new QLabel(this);
        m_unavailable->setObjectName(QStringLiteral("sceneUnavailable"));
        m_unavailable->setAlignment(Qt::AlignCenter);
        m_unavailable->setWordWrap(true);
        layout->addWidget(m_unavailable);
        m_probe = probe;
        retranslate();
        frameScene(); // the camera rig still gives jogging its frame
        return;
    }

    // Qt3D 6.4's legacy OpenGL renderer draws this scene on Mesa's llvmpipe at 42 frames
    // per second where the RHI renderer manages 25 (bench_console). It must be chosen
    // before the first Qt3D window exists; a user's own QT3D_RENDERER wins.
    if (!qEnvironmentVariableIsSet("QT3D_RENDERER"))
        qputenv("QT3D_RENDERER", "opengl");
    m_window = new Qt3DExtras::Qt3DWindow();
    // Qt3DWindow asks for 4× multisampling, which Mesa's software renderer pays for four
    // times over; the tubes are smooth enough without it.
    QSurfaceFormat format = m_window->format();
    format.setSamples(0);
    m_window->setFormat(format);
    m_root = new Qt3DCore::QEntity();
    m_scene = new SceneController(m_root, this);

    // The frame graph: the forward renderer's, with the anatomy drawn first. The mesh writes
    // no depth, so everything drawn after it (the robot, the path, the plate, the targets)
    // covers it whole, untinted, whatever order Qt3D would otherwise pick for blended
    // surfaces; then the rest; then the targets' numbers over it all. Last, in a corner of
    // its own with the depth cleared, the orientation marker, which only its own camera
    // draws. The capture node is the last branch's leaf, so that the frame it grabs (for the
    // tests) is the whole of it.
    auto *forward = new Qt3DRender::QTechniqueFilter();
    auto *style = new Qt3DRender::QFilterKey(forward);
    style->setName(QStringLiteral("renderingStyle"));
    style->setValue(QStringLiteral("forward"));
    forward->addMatch(style);
    auto *surface = new Qt3DRender::QRenderSurfaceSelector(forward);
    surface->setSurface(m_window);
    auto *viewport = new Qt3DRender::QViewport(surface);
    viewport->setNormalizedRect(QRectF(0.0, 0.0, 1.0, 1.0));
    auto *cameraSelector = new Qt3DRender::QCameraSelector(viewport);
    cameraSelector->setCamera(m_window->camera());
    auto *clear = new Qt3DRender::QClearBuffers(cameraSelector);
    clear->setBuffers(Qt3DRender::QClearBuffers::ColorDepthBuffer);
    clear->setClearColor(sceneColors::background);
    new Qt3DRender::QNoDraw(clear);
    auto *anatomyFirst = new Qt3DRender::QLayerFilter(cameraSelector);
    anatomyFirst->addLayer(m_scene->anatomyLayer());
    auto *rest = new Qt3DRender::QLayerFilter(cameraSelector);
    for (Qt3DRender::QLayer *layer : {m_scene->anatomyLayer(), m_scene->labelLayer(), m_scene->markerLayer()})
        rest->addLayer(layer);
    rest->setFilterMode(Qt3DRender::QLayerFilter::DiscardAnyMatchingLayers);
    new Qt3DRender::QFrustumCulling(rest);
    auto *labelsLast = new Qt3DRender::QLayerFilter(cameraSelector);
    labelsLast->addLayer(m_scene->labelLayer());
    m_markerViewport = new Qt3DRender::QViewport(surface);
    m_markerCamera = new Qt3DRender::QCamera(m_root);
    m_markerCamera->lens()->setOrthographicProjection(-kMarkerHalfSpan, kMarkerHalfSpan, -kMarkerHalfSpan,
                                                      kMarkerHalfSpan, 1.0f, 10.0f);
    auto *markerCameraSelector = new Qt3DRender::QCameraSelector(m_markerViewport);
    markerCameraSelector->setCamera(m_markerCamera);
    auto *markerClear = new Qt3DRender::QClearBuffers(markerCameraSelector);
    markerClear->setBuffers(Qt3DRender::QClearBuffers::DepthBuffer); // over the scene, whatever is near
    new Qt3DRender::QNoDraw(markerClear);
    auto *markerOnly = new Qt3DRender::QLayerFilter(markerCameraSelector);
    markerOnly->addLayer(m_scene->markerLayer());
    m_capture = new Qt3DRender::QRenderCapture(markerOnly);
    m_window->setActiveFrameGraph(forward);
    // The marker keeps its size in pixels: its normalised viewport follows the window's size.
    connect(m_window, &QWindow::widthChanged, this, &SceneView::placeMarker);
    connect(m_window, &QWindow::heightChanged, this, &SceneView::placeMarker);
    placeMarker();

    Qt3DRender::QCamera *cam = m_window->camera();
    cam->lens()->setPerspectiveProjection(35.0f, 16.0f / 10.0f, 1.0f, 2000.0f);

    // One key light, from above and in front of the robot: each light costs a full lighting
    // pass per pixel in Mesa's software renderer, so the fill comes from the materials'
    // ambient term instead of a second light.
    auto *sun = new Qt3DCore::QEntity(m_root);
    auto *sunLight = new Qt3DRender::QDirectionalLight(sun);
    sunLight->setWorldDirection(VertexLitMaterial::lightDirection());
    sunLight->setIntensity(1.0f);
    sun->addComponent(sunLight);

    // Frames per second, counted where Qt3D runs its frame logic.
    auto *frameAction = new Qt3DLogic::QFrameAction(m_root);
    m_root->addComponent(frameAction);
    connect(frameAction, &Qt3DLogic::QFrameAction::triggered, this, [this] { ++m_frames; });
    auto *second = new QTimer(this);
    connect(second, &QTimer::timeout, this, [this] {
        m_fps = m_frames;
        m_frames = 0;
    });
    second->start(1000);
    // Mouse and keys reach the embedded window, not the widgets: watch them there.
    m_window->installEventFilter(this);

    m_window->setRootEntity(m_root);
    QWidget *container = QWidget::createWindowContainer(m_window, this);
    container->setObjectName(QStringLiteral("sceneContainer"));
    container->setFocusPolicy(Qt::StrongFocus);
    container->setMinimumSize(320, 240);
    layout->addWidget(container);
    frameScene();
}

// The container owns the window, and the window owns the root entity (setRootEntity
// reparents it), so nothing is deleted here by hand.
SceneView::~SceneView() = default;

void SceneView::frameScene()
{
    showPreset(CameraRig::Preset::Front);
}

void SceneView::showPreset(CameraRig::Preset preset)
{
    const QVector3D centre = m_scene ? m_scene->boundsCentre() : QVector3D(0, 0, 25);
    const float radius = m_scene ? m_scene->boundsRadius() : 30.0f;
    if (preset == CameraRig::Preset::AlongTool)
        m_rig.setPreset(preset, m_tipMm + 15.0f * m_toolAxis, 25.0f, m_toolAxis);
    else
        m_rig.setPreset(preset, centre, radius);
    applyRig();
}

void SceneView::setToolPose(const QVector3D &tipMm, const QVector3D &axis)
{
    m_tipMm = tipMm;
    m_toolAxis = axis;
}

void SceneView::applyRig()
{
    if (m_window) {
        Qt3DRender::QCamera *cam = m_window->camera();
        cam->setPosition(m_rig.position());
        cam->setViewCenter(m_rig.viewCenter());
        cam->setUpVector(m_rig.up());
        // The marker's camera looks at the marker (at {B}'s origin) from the main camera's
        // direction, at a fixed distance: it turns as the main camera turns, and neither pans
        // nor zooms.
        m_markerCamera->setPosition(5.0f * (m_rig.position() - m_rig.viewCenter()).normalized());
        m_markerCamera->setViewCenter(QVector3D(0, 0, 0));
        m_markerCamera->setUpVector(m_rig.up());
    }
    emit cameraChanged();
}

void SceneView::placeMarker()
{
    const QRect r = orientationMarkerRect();
    const double w = std::max(1, m_window->width()), h = std::max(1, m_window->height());
    // A viewport's normalised rectangle has its origin at the top left, like the window's.
    m_markerViewport->setNormalizedRect(QRectF(r.x() / w, r.y() / h, r.width() / w, r.height() / h));
}

QRect SceneView::orientationMarkerRect() const
{
    if (!m_window)
        return {};
    return {kMarkerMarginPx, m_window->height() - kMarkerMarginPx - kMarkerPx, kMarkerPx, kMarkerPx};
}

void SceneView::retranslate()
{
    if (m_unavailable)
        m_unavailable->setText(tr("<h2>3D view unavailable</h2><p>%1.</p><p>The console works without it; run it "
                                  "on a display with OpenGL (for example under Xvfb with Mesa) to see the robot.</p>")
                                   .arg(m_probe.reason().toHtmlEscaped()));
}

void SceneView::changeEvent(QEvent *event)
{
    if (event->type() == QEvent::LanguageChange)
        retranslate();
    QWidget::changeEvent(event);
}

bool SceneView::eventFilter(QObject *watched, QEvent *event)
{
    if (watched != m_window)
        return QWidget::eventFilter(watched, event);
    switch (event->type()) {
    case QEvent::MouseButtonPress: {
        auto *e = static_cast<QMouseEvent *>(event);
        m_lastMouse = e->position().toPoint();
        m_dragButtons = e->buttons();
        return true;
    }
    case QEvent::MouseMove: {
        auto *e = static_cast<QMouseEvent *>(event);
        const QPoint d = e->position().toPoint() - m_lastMouse;
        m_lastMouse = e->position().toPoint();
        if (e->buttons() & Qt::LeftButton)
            m_rig.orbit(-0.4f * float(d.x()), -0.4f * float(d.y()));
        else if (e->buttons() & (Qt::RightButton | Qt::MiddleButton))
            m_rig.pan(-float(d.x()) / float(std::max(1, m_window->height())),
                      float(d.y()) / float(std::max(1, m_window->height())));
        else
            return true;
        applyRig();
        return true;
    }
    case QEvent::Wheel: {
        auto *e = static_cast<QWheelEvent *>(event);
        m_rig.zoom(std::pow(0.999f, float(e->angleDelta().y())));
        applyRig();
        return true;
    }
    case QEvent::KeyPress:
    case QEvent::KeyRelease:
        // Keyboard jogging and the E-stop belong to the main window, focus or not.
        if (QWidget *top = window())
            QCoreApplication::sendEvent(top, event);
        return true;
    default:
        return QWidget::eventFilter(watched, event);
    }
}

QPointF SceneView::projectToView(const QVector3D &pointMm) const
{
    if (!m_window)
        return {};
    const Qt3DRender::QCamera *cam = m_window->camera();
    const QVector4D clip = cam->projectionMatrix() * cam->viewMatrix() * QVector4D(pointMm, 1.0f);
    const QVector3D ndc = clip.toVector3DAffine();
    return {(ndc.x() + 1.0) * 0.5 * m_window->width(), (1.0 - ndc.y()) * 0.5 * m_window->height()};
}

void SceneView::requestFrame()
{
    if (!m_capture)
        return;
    Qt3DRender::QRenderCaptureReply *reply = m_capture->requestCapture();
    connect(reply, &Qt3DRender::QRenderCaptureReply::completed, this, [this, reply] {
        // Qt 6.4's RHI renderer on OpenGL hands back the framebuffer bottom row first (GL's
        // y-up readback) without mirroring it; the legacy OpenGL renderer mirrors it itself.
        // The render tests check the orientation against the camera's projection.
        const bool rhi = qEnvironmentVariable("QT3D_RENDERER") == QStringLiteral("rhi");
        emit frameCaptured(rhi ? reply->image().mirrored(false, true) : reply->image());
        reply->deleteLater();
    });
}

} // namespace coil::ui
