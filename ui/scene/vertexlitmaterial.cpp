// SPDX-License-Identifier: BSD-3-Clause
#include "ui/scene/vertexlitmaterial.h"

#include <Qt3DRender/QBlendEquation>
#include <Qt3DRender/QBlendEquationArguments>
#include <Qt3DRender/QCullFace>
#include <Qt3DRender/QEffect>
#include <Qt3DRender/QFilterKey>
#include <Qt3DRender/QGraphicsApiFilter>
#include <Qt3DRender/QNoDepthMask>
#include <Qt3DRender/QParameter>
#include <Qt3DRender/QRenderPass>
#include <Qt3DRender/QShaderProgram>
#include <Qt3DRender/QTechnique>

#include <QVector4D>

#include <algorithm>
#include <initializer_list>

namespace coil::ui {

namespace {

constexpr const char *kVertexShader = R"(#version 150 core
in vec3 vertexPosition;
in vec3 vertexNormal;
out vec3 litColor;
uniform mat4 modelViewProjection;
uniform mat3 modelNormalMatrix;
uniform vec4 diffuseColor;
uniform vec4 ambientColor;
uniform vec3 lightDirection;
void main()
{
    vec3 n = normalize(modelNormalMatrix * vertexNormal);
    float lambert = max(dot(n, -lightDirection), 0.0);
    // A little light from behind too, so that the far side of a tube is not black.
    float back = 0.25 * max(dot(n, lightDirection), 0.0);
    litColor = ambientColor.rgb + diffuseColor.rgb * (0.2 + 0.8 * lambert + back);
    gl_Position = modelViewProjection * vec4(vertexPosition, 1.0);
}
)";

constexpr const char *kFragmentShader = R"(#version 150 core
in vec3 litColor;
out vec4 fragColor;
uniform float alpha;
void main()
{
    fragColor = vec4(min(litColor, vec3(1.0)), alpha);
}
)";

QVector4D rgba(const QColor &c)
{
    return {float(c.redF()), float(c.greenF()), float(c.blueF()), 1.0f};
}

} // namespace

Qt3DRender::QRenderPass *addForwardPass(Qt3DRender::QEffect *effect, const char *vertexShader,
                                        const char *fragmentShader)
{
    auto *technique = new Qt3DRender::QTechnique(effect);
    technique->graphicsApiFilter()->setApi(Qt3DRender::QGraphicsApiFilter::OpenGL);
    technique->graphicsApiFilter()->setProfile(Qt3DRender::QGraphicsApiFilter::CoreProfile);
    technique->graphicsApiFilter()->setMajorVersion(3);
    technique->graphicsApiFilter()->setMinorVersion(2);
    // The forward renderer draws techniques whose "renderingStyle" is "forward".
    auto *filterKey = new Qt3DRender::QFilterKey(technique);
    filterKey->setName(QStringLiteral("renderingStyle"));
    filterKey->setValue(QStringLiteral("forward"));
    technique->addFilterKey(filterKey);
    auto *program = new Qt3DRender::QShaderProgram(technique);
    program->setVertexShaderCode(QByteArray(vertexShader));
    program->setFragmentShaderCode(QByteArray(fragmentShader));
    auto *pass = new Qt3DRender::QRenderPass(technique);
    pass->setShaderProgram(program);
    technique->addRenderPass(pass);
    effect->addTechnique(technique);
    return pass;
}

VertexLitMaterial::VertexLitMaterial(Qt3DCore::QNode *parent, float alpha)
    : Qt3DRender::QMaterial(parent)
    , m_diffuse(new Qt3DRender::QParameter(QStringLiteral("diffuseColor"), QVector4D(0.7f, 0.7f, 0.7f, 1.0f)))
    , m_ambient(new Qt3DRender::QParameter(QStringLiteral("ambientColor"), QVector4D(0.1f, 0.1f, 0.1f, 1.0f)))
{
    auto *effect = new Qt3DRender::QEffect(this);
    Qt3DRender::QRenderPass *pass = addForwardPass(effect, kVertexShader, kFragmentShader);
    if (alpha < 1.0f) {
        auto *blend = new Qt3DRender::QBlendEquationArguments(pass);
        blend->setSourceRgba(Qt3DRender::QBlendEquationArguments::SourceAlpha);
        blend->setDestinationRgba(Qt3DRender::QBlendEquationArguments::OneMinusSourceAlpha);
        auto *equation = new Qt3DRender::QBlendEquation(pass);
        equation->setBlendFunction(Qt3DRender::QBlendEquation::Add);
        auto *cull = new Qt3DRender::QCullFace(pass);
        cull->setMode(Qt3DRender::QCullFace::Back);
        for (Qt3DRender::QRenderState *state :
             std::initializer_list<Qt3DRender::QRenderState *>{blend, equation, new Qt3DRender::QNoDepthMask(pass), cull})
            pass->addRenderState(state);
    }
    effect->addParameter(new Qt3DRender::QParameter(QStringLiteral("lightDirection"), lightDirection(), effect));
    effect->addParameter(new Qt3DRender::QParameter(QStringLiteral("alpha"), std::min(alpha, 1.0f), effect));
    addParameter(m_diffuse);
    addParameter(m_ambient);
    setEffect(effect);
}

void VertexLitMaterial::setDiffuse(const QColor &color)
{
    m_diffuseColor = color;
    m_diffuse->setValue(rgba(color));
}

void VertexLitMaterial::setAmbient(const QColor &color)
{
    m_ambient->setValue(rgba(color));
}

} // namespace coil::ui
