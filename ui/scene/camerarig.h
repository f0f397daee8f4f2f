// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <QVector3D>

namespace coil::ui {

/// Where the 3D view looks from, in the base frame {B} (mm, z up): a value type the view
/// mirrors into its Qt3D camera, and that keyboard jogging reads its frame from. It exists
/// without OpenGL too, so the jog directions are the same with or without a 3D view.
class CameraRig {
public:
    enum class Preset { Front, Top, AlongTool };

    QVector3D position() const { return m_position; }
    QVector3D viewCenter() const { return m_viewCenter; }
    QVector3D up() const { return m_up; }

    /// Looks at `centre` from a preset direction, far enough for a sphere of `radiusMm`.
    /// AlongTool looks down `toolAxis` (the tip's z) from behind the tip at `centre`.
    void setPreset(Preset preset, const QVector3D &centre, float radiusMm,
                   const QVector3D &toolAxis = {0, 0, 1});
    /// Turns about the view centre: yaw about {B}'s z, pitch about the view's right axis.
    void orbit(float yawDeg, float pitchDeg);
    /// Slides the camera and its centre in the view plane by a fraction of the view's size.
    void pan(float rightFraction, float upFraction);
    /// Moves toward the centre (factor < 1) or away (> 1).
    void zoom(float factor);

    /// The view's right and up directions, as the operator sees them.
    QVector3D viewRight() const;
    QVector3D viewUp() const;

private:
    QVector3D m_position{80, -110, 60};
    QVector3D m_viewCenter{0, 0, 25};
    QVector3D m_up{0, 0, 1};
};

} // namespace coil::ui
