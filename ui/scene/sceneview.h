// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "ui/scene/camerarig.h"
#include "ui/scene/glprobe.h"

#include <QImage>
#include <QPointF>
#include <QRect>
#include <QVector3D>
#include <QWidget>

namespace Qt3DCore {
class QEntity;
} // namespace Qt3DCore
namespace Qt3DExtras {
class Qt3DWindow;
} // namespace Qt3DExtras
namespace Qt3DRender {
class QCamera;
class QRenderCapture;
class QViewport;
} // namespace Qt3DRender

class QLabel;

namespace coil::ui {

class SceneController;

/// The 3D view: a Qt3D window embedded with createWindowContainer, its camera, orbit
/// controls and a render-capture node in the frame graph. Without OpenGL (see GlProbe) it
/// shows a panel that says why instead, and scene() is null. GUI thread only.
class SceneView : public QWidget {
    Q_OBJECT
public:
    SceneView(const GlProbe &probe, QWidget *parent = nullptr);
    ~SceneView() override;

    bool isAvailable() const { return m_window != nullptr; }
    SceneController *scene() const { return m_scene; }

    /// Puts the camera where everything drawn is in view, from the front and a little above.
    void frameScene();
    /// The preset views; AlongTool looks down the tool from behind the tip.
    void showPreset(CameraRig::Preset preset);
    /// The tool tip's position and axis, for the along-the-tool view.
    void setToolPose(const QVector3D &tipMm, const QVector3D &axis);

    /// Where the camera is; held even without a 3D view, as jogging's frame of reference.
    const CameraRig &rig() const { return m_rig; }
    /// Frames rendered in the last second (0 without a 3D view).
    int framesPerSecond() const { return m_fps; }

    /// Where a point of {B} lands in the view, in the window's logical pixels.
    QPointF projectToView(const QVector3D &pointMm) const;
    /// Where the orientation marker (the base frame's axes, turned as the camera turns) is
    /// drawn, in the window's logical pixels: a square in the bottom-left corner.
    QRect orientationMarkerRect() const;

    /// Asks the renderer for the next frame; frameCaptured carries it.
    void requestFrame();

signals:
    void frameCaptured(const QImage &image);
    void cameraChanged();

protected:
    bool eventFilter(QObject *watched, QEvent *event) override;
    void changeEvent(QEvent *event) override;

private:
    void applyRig();
    void placeMarker();
    void retranslate();

    GlProbe m_probe;
    QLabel *m_unavailable = nullptr; ///< what is shown instead of the 3D view, and why
    Qt3DExtras::Qt3DWindow *m_window = nullptr;
    Qt3DCore::QEntity *m_root = nullptr;
    Qt3DRender::QRenderCapture *m_capture = nullptr;
    Qt3DRender::QViewport *m_markerViewport = nullptr;
    Qt3DRender::QCamera *m_markerCamera = nullptr; ///< looks at the marker as the main camera looks at {B}
    SceneController *m_scene = nullptr;
    CameraRig m_rig;
    QVector3D m_tipMm{0, 0, 16};
    QVector3D m_toolAxis{0, 0, 1};
    QPoint m_lastMouse;
    Qt::MouseButtons m_dragButtons;
    int m_frames = 0;
    int m_fps = 0;
};

} // namespace coil::ui
