// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <Qt3DRender/QMaterial>

#include <QColor>
#include <QVector3D>

namespace Qt3DRender {
class QEffect;
class QParameter;
class QRenderPass;
} // namespace Qt3DRender

namespace coil::ui {

/// A diffuse material lit per vertex by one directional light plus ambient (GLSL 150, for
/// Qt3D's OpenGL renderer). Mesa's software renderer spends most of a frame shading
/// pixels; with the light computed per vertex the pixel shader only passes a colour on,
/// which on these finely tessellated tubes and spheres looks the same as per-pixel Phong
/// and draws the console at 1280×800 well above 30 frames per second (bench_console).
///
/// With an `alpha` below 1 it is glass, for a closed surface seen around the robot (an
/// anatomy mesh): blended, writing no depth (it never hides what is inside it), and only
/// its faces toward the camera drawn (a closed surface is then one layer, not two; its
/// triangles wind outward, as VTK, Slicer and STL write them). That costs llvmpipe a
/// fraction of QPhongAlphaMaterial's per-pixel Phong over both faces (bench_console).
/// A technique of `effect` for Qt3D's forward renderer on OpenGL 3.2 core (the scene's
/// materials all are), with one pass running these shaders; the caller adds its render states.
Qt3DRender::QRenderPass *addForwardPass(Qt3DRender::QEffect *effect, const char *vertexShader,
                                        const char *fragmentShader);

class VertexLitMaterial : public Qt3DRender::QMaterial {
    Q_OBJECT
public:
    explicit VertexLitMaterial(Qt3DCore::QNode *parent = nullptr, float alpha = 1.0f);

    void setDiffuse(const QColor &color);
    void setAmbient(const QColor &color);
    QColor diffuse() const { return m_diffuseColor; }

    /// The light's direction in {B}, shared by every material of the scene.
    static QVector3D lightDirection() { return QVector3D(-0.35f, 0.7f, -0.6f).normalized(); }

private:
    Qt3DRender::QParameter *m_diffuse;
    Qt3DRender::QParameter *m_ambient;
    QColor m_diffuseColor;
};

} // namespace coil::ui
