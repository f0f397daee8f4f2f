// SPDX-License-Identifier: BSD-3-Clause
#include "sceneview.h"

#include "scenecontroller.h"

#include <Qt3DCore/QEntity>
#include <Qt3DCore/QTransform>
#include <Qt3DExtras/QForwardRenderer>
#include <Qt3DExtras/QOrbitCameraController>
#include <Qt3DExtras/Qt3DWindow>
#include <Qt3DRender/QCamera>
#include <Qt3DRender/QDirectionalLight>
#include <Qt3DRender/QPointLight>
#include <Qt3DRender/QRenderCapture>

#include <QLabel>
#include <QVBoxLayout>

namespace coil::ui {

SceneView::SceneView(const GlProbe &probe, QWidget *parent)
    : QWidget(parent)
{
    auto *layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    if (!probe.available) {
        auto *panel = new QLabel(tr("<h2>3D view unavailable</h2><p>%1.</p><p>The console works "
                                    "without it; run it on a display with OpenGL (for example "
                                    "under Xvfb with Mesa) to see the robot.</p>")
                                     .arg(probe.reason.toHtmlEscaped()),
                                 this);
        panel->setObjectName(QStringLiteral("sceneUnavailable"));
        panel->setAlignment(Qt::AlignCenter);
        panel->setWordWrap(true);
        layout->addWidget(panel);
        return;
    }

    m_window = new Qt3DExtras::Qt3DWindow();
    m_window->defaultFrameGraph()->setClearColor(sceneColors::background);

    // The capture node sits above the default forward renderer in the frame graph.
    m_capture = new Qt3DRender::QRenderCapture();
    m_window->activeFrameGraph()->setParent(m_capture);
    m_window->setActiveFrameGraph(m_capture);

    m_root = new Qt3DCore::QEntity();
    m_scene = new SceneController(m_root, this);

    Qt3DRender::QCamera *cam = m_window->camera();
    cam->lens()->setPerspectiveProjection(35.0f, 16.0f / 10.0f, 1.0f, 2000.0f);
    cam->setUpVector({0, 0, 1});

    // A key light from above and in front, and a fill light that rides with the camera.
    auto *sun = new Qt3DCore::QEntity(m_root);
    auto *sunLight = new Qt3DRender::QDirectionalLight(sun);
    sunLight->setWorldDirection({-0.4f, 0.6f, -1.0f});
    sunLight->setIntensity(0.75f);
    sun->addComponent(sunLight);
    auto *fill = new Qt3DCore::QEntity(m_root);
    auto *fillLight = new Qt3DRender::QPointLight(fill);
    fillLight->setIntensity(0.5f);
    auto *fillTransform = new Qt3DCore::QTransform(fill);
    fill->addComponent(fillLight);
    fill->addComponent(fillTransform);
    connect(cam, &Qt3DRender::QCamera::positionChanged, fillTransform,
            &Qt3DCore::QTransform::setTranslation);

    auto *controller = new Qt3DExtras::QOrbitCameraController(m_root);
    controller->setCamera(cam);
    controller->setLinearSpeed(120.0f);
    controller->setLookSpeed(180.0f);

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

Qt3DRender::QCamera *SceneView::camera() const
{
    return m_window ? m_window->camera() : nullptr;
}

void SceneView::frameScene()
{
    if (!m_window)
        return;
    const QVector3D centre = m_scene->boundsCentre();
    const float radius = std::max(m_scene->boundsRadius(), 10.0f);
    // From the front (−y), raised 25°, close enough for the bounds to fill the height.
    const QVector3D direction = QVector3D(0.35f, -1.0f, 0.5f).normalized();
    const float distance = radius / std::sin(qDegreesToRadians(35.0f / 2.0f)) * 0.95f;
    Qt3DRender::QCamera *cam = m_window->camera();
    cam->setViewCenter(centre);
    cam->setPosition(centre + distance * direction);
    cam->setUpVector({0, 0, 1});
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
        const bool rhi = qEnvironmentVariable("QT3D_RENDERER", QStringLiteral("rhi"))
                         != QStringLiteral("opengl");
        emit frameCaptured(rhi ? reply->image().mirrored(false, true) : reply->image());
        reply->deleteLater();
    });
}

} // namespace coil::ui
