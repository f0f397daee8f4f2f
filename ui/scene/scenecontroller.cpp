// SPDX-License-Identifier: BSD-3-Clause
#include "ui/scene/scenecontroller.h"

#include "ui/scene/tubegeometry.h"
#include "ui/scene/vertexlitmaterial.h"

#include <Qt3DCore/QEntity>
#include <Qt3DCore/QTransform>
#include <Qt3DExtras/QCylinderMesh>
#include <Qt3DExtras/QPhongAlphaMaterial>
#include <Qt3DRender/QLayer>
#include <Qt3DExtras/QSphereMesh>
#include <Qt3DRender/QDepthTest>
#include <Qt3DRender/QEffect>
#include <Qt3DRender/QFilterKey>
#include <Qt3DRender/QGeometryRenderer>
#include <Qt3DRender/QGraphicsApiFilter>
#include <Qt3DRender/QMaterial>
#include <Qt3DRender/QPaintedTextureImage>
#include <Qt3DRender/QParameter>
#include <Qt3DRender/QRenderPass>
#include <Qt3DRender/QShaderProgram>
#include <Qt3DRender/QTechnique>
#include <Qt3DRender/QTexture>

#include <QFont>
#include <QPainter>
#include <QPainterPath>
#include <QQuaternion>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace coil::ui {

namespace {

QVector3D toQt(const Eigen::Vector3d &v)
{
    return {float(v.x()), float(v.y()), float(v.z())};
}

QVector3D column(const Eigen::Matrix3d &m, int c)
{
    return toQt(m.col(c));
}

constexpr float kChannelRadiusMm = 1.6f; // the 3.2 mm working channel
constexpr float kBalloonRadiusMm = 3.2f;
constexpr float kPathRadiusMm = 0.35f;
constexpr float kLandmarkRadiusMm = 1.0f;
constexpr float kPlateRadiusMm = 22.0f;
constexpr double kSlabToleranceMm = 0.05;
constexpr std::array<float, 4> kTrailRadiiMm{0.35f, 0.28f, 0.22f, 0.17f}; // newest first
/// A target's number: a square this wide, up and right of the target in the view, clear of
/// the highlighted projected target's sphere (1.76 mm).
constexpr float kTargetLabelMm = 3.6f;
const QVector2D kTargetLabelOffsetMm{2.6f, 2.6f};

constexpr const char *kLabelVertexShader = R"(#version 150 core
in vec3 vertexPosition; // a corner of the square: x and y ±0.5
out vec2 texCoord;
uniform mat4 modelView;
uniform mat4 projectionMatrix;
uniform vec2 offset;
uniform float size;
void main()
{
    // The picture's top row is the texture's first (v = 0).
    texCoord = vec2(vertexPosition.x + 0.5, 0.5 - vertexPosition.y);
    // Laid out along the view's own axes around where the label's origin is in view: it faces
    // the camera from wherever it looks, and nothing has to turn it when the camera moves.
    vec4 origin = modelView * vec4(0.0, 0.0, 0.0, 1.0);
    gl_Position = projectionMatrix * (origin + vec4(offset + size * vertexPosition.xy, 0.0, 0.0));
}
)";

constexpr const char *kLabelFragmentShader = R"(#version 150 core
in vec2 texCoord;
out vec4 fragColor;
uniform sampler2D picture;
void main()
{
    vec4 c = texture(picture, texCoord);
    // Opaque or nothing: without blending there is no drawing order to get wrong.
    if (c.a < 0.5)
        discard;
    fragColor = vec4(c.rgb, 1.0);
}
)";

/// A label's picture: `text` in `color`, outlined in the background colour, centred on a
/// transparent square.
class LabelImage : public Qt3DRender::QPaintedTextureImage {
public:
    LabelImage(const QString &text, const QColor &color, Qt3DCore::QNode *parent)
        : Qt3DRender::QPaintedTextureImage(parent), m_text(text), m_color(color)
    {
        setSize(QSize(64, 64)); // paints it
    }

protected:
    void paint(QPainter *painter) override
    {
        painter->setCompositionMode(QPainter::CompositionMode_Source);
        painter->fillRect(QRect(QPoint(0, 0), size()), Qt::transparent);
        painter->setCompositionMode(QPainter::CompositionMode_SourceOver);
        painter->setRenderHint(QPainter::Antialiasing);
        QFont font;
        font.setBold(true);
        font.setPixelSize(m_text.size() > 1 ? 38 : 54); // as large as the square takes, outline and all
        QPainterPath path;
        path.addText(0, 0, font, m_text);
        path.translate(QRectF(QPoint(0, 0), size()).center() - path.boundingRect().center());
        painter->strokePath(path, QPen(sceneColors::background, 9, Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin));
        painter->fillPath(path, m_color);
    }

private:
    QString m_text;
    QColor m_color;
};

/// The labels' effect (GLSL 150, for Qt3D's OpenGL renderer, as VertexLitMaterial): each
/// material that uses it gives its picture, offset and size.
Qt3DRender::QEffect *makeLabelEffect(Qt3DCore::QNode *parent)
{
    auto *effect = new Qt3DRender::QEffect(parent);
    Qt3DRender::QRenderPass *pass = addForwardPass(effect, kLabelVertexShader, kLabelFragmentShader);
    // Over everything drawn before it: the view draws the labels after the scene (SceneView),
    // so that a number stays readable behind the plate's glass or a landmark.
    auto *depth = new Qt3DRender::QDepthTest(pass);
    depth->setDepthFunction(Qt3DRender::QDepthTest::Always);
    pass->addRenderState(depth);
    return effect;
}

/// Lit mostly by its own colour (VertexLitMaterial: ambient + diffuse × 0.2 … 1.25, here 0.89
/// … 1.1 of `color`): a thin line or the marker keeps its hue and brightness from every side.
void lightEvenly(VertexLitMaterial *material, const QColor &color)
{
    material->setDiffuse(color.darker(500));
    material->setAmbient(color.darker(118));
}

int classIndex(ClearanceClass c)
{
    return c == ClearanceClass::Clear ? 0 : c == ClearanceClass::WithinMargin ? 1 : 2;
}

void appendMesh(TubeMesh &into, const TubeMesh &mesh)
{
    const auto offset = quint32(into.vertices.size() / 6);
    into.vertices.insert(into.vertices.end(), mesh.vertices.begin(), mesh.vertices.end());
    for (quint32 i : mesh.indices)
        into.indices.push_back(offset + i);
}

} // namespace

QColor pressureColor(double pressureKPa, double maxPressureKPa)
{
    const double t = std::clamp(maxPressureKPa > 0.0 ? pressureKPa / maxPressureKPa : 0.0, 0.0, 1.0);
    // Hue from 220° (blue) down to 0° (red), full saturation, bright enough on a dark ground.
    return QColor::fromHsvF(float((1.0 - t) * 220.0 / 360.0), 0.85f, 0.95f);
}

QColor trailColor(int piece)
{
    // Paler with age, never darker: a trail that darkened sank into the dark ground.
    float h = 0, s = 0, v = 0;
    sceneColors::trail.getHsvF(&h, &s, &v);
    return QColor::fromHsvF(h, s * std::max(0.0f, 1.0f - 0.2f * float(piece)), v);
}

QColor clearanceColor(ClearanceClass c)
{
    switch (c) {
    case ClearanceClass::Clear: return sceneColors::path;
    case ClearanceClass::WithinMargin: return sceneColors::pathNear;
    case ClearanceClass::Inside: return sceneColors::pathInside;
    }
    return sceneColors::path;
}

std::vector<ClearanceClass> pathClearanceClasses(const SweptSurface &tissue, const std::vector<Eigen::Vector3d> &pathMm,
                                                 const Eigen::Vector3d &shiftMm, double marginMm)
{
    std::vector<ClearanceClass> classes(pathMm.size(), ClearanceClass::Clear);
    if (!tissue.valid)
        return classes;
    for (std::size_t i = 0; i < pathMm.size(); ++i)
        classes[i] = classifyClearance(clearanceMm(tissue, pathMm[i] + shiftMm), marginMm);
    return classes;
}

bool sweptSurfaceMoved(const SweptSurface &a, const SweptSurface &b, double toleranceMm)
{
    if (a.valid != b.valid)
        return true;
    if (!a.valid)
        return false;
    // A tilt of the normal moves the disc's rim by about the radius times the angle.
    return std::abs(a.nearMm - b.nearMm) > toleranceMm || std::abs(a.farMm - b.farMm) > toleranceMm
           || (a.normal - b.normal).norm() * kPlateRadiusMm > toleranceMm
           || (a.centreMm - b.centreMm).norm() > 10.0 * toleranceMm;
}

SceneController::SceneController(Qt3DCore::QEntity *root, QObject *parent)
    : QObject(parent), m_root(root)
{
    // The base of the SBA: a disc below z = 0.
    auto *base = new Qt3DCore::QEntity(m_root);
    auto *baseMesh = new Qt3DExtras::QCylinderMesh(base);
    baseMesh->setRadius(11.0f);
    baseMesh->setLength(2.0f);
    baseMesh->setSlices(48);
    auto *baseTransform = new Qt3DCore::QTransform(base);
    baseTransform->setRotation(QQuaternion::fromAxisAndAngle(1, 0, 0, 90)); // cylinder y → z
    baseTransform->setTranslation({0, 0, -1.0f});
    auto *baseMaterial = new VertexLitMaterial(base);
    baseMaterial->setDiffuse(sceneColors::base);
    baseMaterial->setAmbient(sceneColors::base.darker(400));
    base->addComponent(baseMesh);
    base->addComponent(baseTransform);
    base->addComponent(baseMaterial);

    for (auto &chamber : m_chambers)
        chamber = makeTube(pressureColor(0.0, 1.0));
    m_channel = makeTube(QColor(0x9a, 0xa3, 0xad));
    m_toolGuide = makeTube(sceneColors::toolGuide);
    m_tipAxes = {makeTube(sceneColors::axisX), makeTube(sceneColors::axisY), makeTube(sceneColors::axisZ)};
    m_path = makeTube(sceneColors::path);
    m_pathNear = makeTube(sceneColors::pathNear);
    m_pathInside = makeTube(sceneColors::pathInside);
    m_drawnPath = makeTube(sceneColors::path.darker(260));
    m_drawnPath.entity->setEnabled(false);
    m_path.entity->setObjectName(QStringLiteral("pathClear"));
    m_pathNear.entity->setObjectName(QStringLiteral("pathWithinMargin"));
    m_pathInside.entity->setObjectName(QStringLiteral("pathInside"));
    m_drawnPath.entity->setObjectName(QStringLiteral("pathAsDrawn"));
    for (int i = 0; i < int(m_trail.size()); ++i) { // newest first
        m_trail[i] = makeTube(trailColor(i));
        lightEvenly(m_trail[i].material, trailColor(i));
    }
    m_goal = makeMarker(1.1f, sceneColors::goal);
    m_goal.entity->setEnabled(false);
    m_measuredTip = makeMarker(0.6f, QColor(0xff, 0xff, 0xff));
    m_measuredTip.entity->setEnabled(false);

    // The motile plate: a translucent disc, its axis (the cylinder's y) along the plate's z.
    m_plate = new Qt3DCore::QEntity(m_root);
    auto *plateDisc = new Qt3DExtras::QCylinderMesh(m_plate);
    plateDisc->setRadius(22.0f);
    plateDisc->setLength(1.0f);
    plateDisc->setSlices(64);
    m_plateTransform = new Qt3DCore::QTransform(m_plate);
    auto *plateGlass = new Qt3DExtras::QPhongAlphaMaterial(m_plate);
    plateGlass->setDiffuse(sceneColors::plate);
    plateGlass->setAmbient(sceneColors::plate.darker(200));
    plateGlass->setAlpha(0.35f);
    m_plate->addComponent(plateDisc);
    m_plate->addComponent(m_plateTransform);
    m_plate->addComponent(plateGlass);
    m_plate->setEnabled(false);

    // The plate's swept volume: a disc the plate's size, as thick as the observed stroke.
    m_slab = new Qt3DCore::QEntity(m_root);
    m_slab->setObjectName(QStringLiteral("sweptVolume"));
    m_slabMesh = new Qt3DExtras::QCylinderMesh(m_slab);
    m_slabMesh->setRadius(kPlateRadiusMm);
    m_slabMesh->setLength(1.0f);
    m_slabMesh->setSlices(64);
    m_slabTransform = new Qt3DCore::QTransform(m_slab);
    auto *slabGlass = new Qt3DExtras::QPhongAlphaMaterial(m_slab);
    slabGlass->setDiffuse(sceneColors::sweptVolume);
    slabGlass->setAmbient(sceneColors::sweptVolume.darker(180));
    slabGlass->setSpecular(QColor(0, 0, 0));
    slabGlass->setAlpha(0.2f);
    m_slab->addComponent(m_slabMesh);
    m_slab->addComponent(m_slabTransform);
    m_slab->addComponent(slabGlass);
    m_slab->setEnabled(false);

    m_anatomy = new Qt3DCore::QEntity(m_root);
    auto *anatomyRenderer = new Qt3DRender::QGeometryRenderer(m_anatomy);
    m_anatomyGeometry = new TubeGeometry(anatomyRenderer);
    anatomyRenderer->setGeometry(m_anatomyGeometry);
    // Lit per vertex, front faces only, writing no depth (ui/scene/vertexlitmaterial.h): a
    // CT-sized mesh around the robot fills the view, and per-pixel Phong over both of its
    // faces held the console at 22 frames per second on llvmpipe.
    auto *anatomyGlass = new VertexLitMaterial(m_anatomy, 0.3f);
    anatomyGlass->setDiffuse(sceneColors::anatomy);
    anatomyGlass->setAmbient(sceneColors::anatomy.darker(220));
    m_anatomyLayer = new Qt3DRender::QLayer(m_anatomy);
    m_anatomy->addComponent(anatomyRenderer);
    m_anatomy->addComponent(anatomyGlass);
    m_anatomy->addComponent(m_anatomyLayer);
    m_anatomy->setEnabled(false);
    // The path is thin: light it mostly by its own colour so that it reads from a metre away.
    for (Tube *t : {&m_path, &m_pathNear, &m_pathInside})
        t->material->setAmbient(t->material->diffuse().darker(200));

    // The SBA's tip plate, where the tool guide is threaded.
    auto *plate = new Qt3DCore::QEntity(m_root);
    auto *plateMesh = new Qt3DExtras::QCylinderMesh(plate);
    plateMesh->setRadius(9.0f);
    plateMesh->setLength(1.5f);
    plateMesh->setSlices(48);
    m_tipPlate = new Qt3DCore::QTransform(plate);
    auto *plateMaterial = new VertexLitMaterial(plate);
    plateMaterial->setDiffuse(QColor(0x7b, 0x84, 0x8f));
    plate->addComponent(plateMesh);
    plate->addComponent(m_tipPlate);
    plate->addComponent(plateMaterial);

    // The labels: one square and one effect for all, a picture each. The targets' numbers
    // are made as targets come, and only moved as they move (setPlate).
    m_labels = new Qt3DCore::QEntity(m_root);
    m_labelLayer = new Qt3DRender::QLayer(m_labels);
    m_labelLayer->setRecursive(true);
    m_labels->addComponent(m_labelLayer);
    m_labelEffect = makeLabelEffect(m_labels);
    m_labelQuad = new Qt3DRender::QGeometryRenderer(m_labels);
    auto *square = new TubeGeometry(m_labelQuad);
    TubeMesh squareMesh;
    for (const QPointF corner : {QPointF(-0.5, -0.5), QPointF(0.5, -0.5), QPointF(0.5, 0.5), QPointF(-0.5, 0.5)})
        squareMesh.vertices.insert(squareMesh.vertices.end(), {float(corner.x()), float(corner.y()), 0, 0, 0, 1});
    squareMesh.indices = {0, 1, 2, 0, 2, 3}; // counter-clockwise in the view: front faces
    square->setMesh(squareMesh);
    m_labelQuad->setGeometry(square);

    buildMarker();
}

void SceneController::buildMarker()
{
    auto *marker = new Qt3DCore::QEntity(m_root);
    marker->setObjectName(QStringLiteral("orientationMarker"));
    m_markerLayer = new Qt3DRender::QLayer(marker);
    m_markerLayer->setRecursive(true);
    marker->addComponent(m_markerLayer);
    const std::array<QColor, 3> colors{sceneColors::axisX, sceneColors::axisY, sceneColors::axisZ};
    for (int a = 0; a < 3; ++a) {
        QVector3D axis;
        axis[a] = 1.0f;
        // A shaft and an arrowhead, 1 mm in all: the marker's camera gives it its size on screen.
        Tube arrow = makeTube(colors[std::size_t(a)], marker);
        lightEvenly(arrow.material, colors[std::size_t(a)]);
        arrow.geometry->setMesh(buildTubeMesh({QVector3D(), 0.7f * axis, 0.701f * axis, axis},
                                              {0.06f, 0.06f, 0.15f, 0.0f}, {}, 12, false));
        const Label letter = makeLabel(marker, QStringLiteral("XYZ").mid(a, 1), colors[std::size_t(a)], {}, 0.5f);
        letter.transform->setTranslation(1.18f * axis);
    }
}

SceneController::Label SceneController::makeLabel(Qt3DCore::QEntity *parent, const QString &text,
                                                  const QColor &color, QVector2D offsetMm, float sizeMm)
{
    Label label;
    label.entity = new Qt3DCore::QEntity(parent);
    label.transform = new Qt3DCore::QTransform(label.entity);
    auto *material = new Qt3DRender::QMaterial(label.entity);
    material->setEffect(m_labelEffect);
    auto *texture = new Qt3DRender::QTexture2D(material);
    texture->setGenerateMipMaps(true); // drawn at a third of its size or less
    texture->setMinificationFilter(Qt3DRender::QAbstractTexture::LinearMipMapLinear);
    texture->setMagnificationFilter(Qt3DRender::QAbstractTexture::Linear);
    texture->addTextureImage(new LabelImage(text, color, texture));
    material->addParameter(new Qt3DRender::QParameter(QStringLiteral("picture"), texture, material));
    material->addParameter(new Qt3DRender::QParameter(QStringLiteral("offset"), offsetMm, material));
    material->addParameter(new Qt3DRender::QParameter(QStringLiteral("size"), sizeMm, material));
    label.entity->addComponent(m_labelQuad);
    label.entity->addComponent(label.transform);
    label.entity->addComponent(material);
    return label;
}

SceneController::Tube SceneController::makeTube(const QColor &color, Qt3DCore::QEntity *parent)
{
    Tube tube;
    tube.entity = new Qt3DCore::QEntity(parent ? parent : m_root);
    auto *renderer = new Qt3DRender::QGeometryRenderer(tube.entity);
    tube.geometry = new TubeGeometry(renderer);
    renderer->setGeometry(tube.geometry);
    renderer->setPrimitiveType(Qt3DRender::QGeometryRenderer::Triangles);
    tube.material = new VertexLitMaterial(tube.entity);
    tube.material->setDiffuse(color);
    tube.material->setAmbient(color.darker(400));
    tube.entity->addComponent(renderer);
    tube.entity->addComponent(tube.material);
    return tube;
}

Qt3DCore::QEntity *SceneController::makeSphere(float radiusMm, const QColor &color,
                                               Qt3DCore::QTransform **transform)
{
    auto *entity = new Qt3DCore::QEntity(m_root);
    auto *mesh = new Qt3DExtras::QSphereMesh(entity);
    mesh->setRadius(radiusMm);
    mesh->setRings(16);
    mesh->setSlices(24);
    *transform = new Qt3DCore::QTransform(entity);
    auto *material = new VertexLitMaterial(entity);
    material->setDiffuse(color);
    material->setAmbient(color.darker(400));
    entity->addComponent(mesh);
    entity->addComponent(*transform);
    entity->addComponent(material);
    return entity;
}

SceneController::Marker SceneController::makeMarker(float radiusMm, const QColor &color)
{
    Marker m;
    m.entity = new Qt3DCore::QEntity(m_root);
    auto *mesh = new Qt3DExtras::QSphereMesh(m.entity);
    mesh->setRadius(radiusMm);
    mesh->setRings(14);
    mesh->setSlices(20);
    m.transform = new Qt3DCore::QTransform(m.entity);
    m.material = new VertexLitMaterial(m.entity);
    m.material->setDiffuse(color);
    m.material->setAmbient(color.darker(400));
    m.entity->addComponent(mesh);
    m.entity->addComponent(m.transform);
    m.entity->addComponent(m.material);
    return m;
}

void SceneController::resizeMarkers(std::vector<Marker> &markers, std::size_t count, float radiusMm,
                                    const QColor &color)
{
    while (markers.size() > count) {
        delete markers.back().entity;
        markers.pop_back();
    }
    while (markers.size() < count)
        markers.push_back(makeMarker(radiusMm, color));
}

void SceneController::setGoal(bool show, const Eigen::Vector3d &goalMm)
{
    m_goal.entity->setEnabled(show);
    if (show)
        m_goal.transform->setTranslation(toQt(goalMm));
}

void SceneController::setMeasuredTip(bool valid, const Eigen::Vector3d &tipMm)
{
    m_measuredTip.entity->setEnabled(valid);
    if (valid)
        m_measuredTip.transform->setTranslation(toQt(tipMm));
}

void SceneController::setTrail(const std::vector<Eigen::Vector3d> &pointsMm)
{
    if (!pointsMm.empty() && pointsMm.size() == m_trailCount && (pointsMm.back() - m_trailNewestMm).norm() < 0.05)
        return; // the tip has not moved: the trail is as it was
    m_trailCount = pointsMm.size();
    m_trailNewestMm = pointsMm.empty() ? Eigen::Vector3d::Zero() : pointsMm.back();
    // Four pieces, newest first, each thinner and paler than the one before: a trail that
    // fades and still stands out on the dark ground.
    const std::size_t n = pointsMm.size();
    const std::size_t piece = std::max<std::size_t>(2, (n + m_trail.size() - 1) / m_trail.size());
    for (std::size_t k = 0; k < m_trail.size(); ++k) {
        std::vector<QVector3D> centres;
        const std::size_t end = n > k * piece ? n - k * piece : 0;
        const std::size_t begin = end > piece ? end - piece : 0;
        for (std::size_t i = begin; i < std::min(end + 1, n); ++i)
            centres.push_back(toQt(pointsMm[i]));
        m_trail[k].geometry->setMesh(buildTubeMesh(centres, {kTrailRadiiMm[k]}, {}, 6, false));
    }
}

void SceneController::setPlate(bool valid, const Eigen::Isometry3d &plateToBase,
                               const std::vector<Eigen::Vector3d> &targetsMm,
                               const std::vector<Eigen::Vector3d> &projectedMm, int active)
{
    m_plate->setEnabled(valid);
    if (valid) {
        const QVector3D normal = toQt(plateToBase.linear().col(2));
        m_plateTransform->setRotation(QQuaternion::rotationTo(QVector3D(0, 1, 0), normal));
        // The disc's face is the plate's surface, so its centre sits half its thickness behind.
        m_plateTransform->setTranslation(toQt(plateToBase.translation()) - 0.5f * normal);
        for (const Eigen::Vector3d &rim : {Eigen::Vector3d(22, 0, 0), Eigen::Vector3d(-22, 0, 0),
                                           Eigen::Vector3d(0, 22, 0), Eigen::Vector3d(0, -22, 0)})
            extendBounds(toQt(plateToBase * rim));
    }
    resizeMarkers(m_targets, valid ? targetsMm.size() : 0, 0.9f, sceneColors::target);
    for (std::size_t i = 0; i < m_targets.size(); ++i)
        m_targets[i].transform->setTranslation(toQt(targetsMm[i]));
    resizeMarkers(m_projected, projectedMm.size(), 1.1f, sceneColors::projected);
    for (std::size_t i = 0; i < m_projected.size(); ++i) {
        m_projected[i].transform->setTranslation(toQt(projectedMm[i]));
        m_projected[i].transform->setScale(int(i) == active ? 1.6f : 1.0f);
        const QColor color = int(i) == active ? sceneColors::projected.lighter(130) : sceneColors::projected;
        m_projected[i].material->setDiffuse(color);
    }
    for (const auto &p : projectedMm)
        extendBounds(toQt(p));

    // One number per target, beside its projected target where it has one: the pair is 6 mm
    // apart, and the projected target is where the procedure's "Target i" sends the tool.
    // Made once per target and moved after: this runs at the heart's pace.
    const std::size_t labels = std::max(m_targets.size(), m_projected.size());
    while (m_targetLabels.size() > labels) {
        delete m_targetLabels.back().entity;
        m_targetLabels.pop_back();
    }
    while (m_targetLabels.size() < labels) {
        const int number = int(m_targetLabels.size()) + 1;
        m_targetLabels.push_back(makeLabel(m_labels, QString::number(number), sceneColors::label,
                                           kTargetLabelOffsetMm, kTargetLabelMm));
        m_targetLabels.back().entity->setObjectName(QStringLiteral("targetLabel%1").arg(number));
    }
    for (std::size_t i = 0; i < labels; ++i)
        m_targetLabels[i].transform->setTranslation(toQt(i < projectedMm.size() ? projectedMm[i] : targetsMm[i]));
}

void SceneController::setAnchors(const std::vector<Eigen::Vector3d> &anchorsMm)
{
    resizeMarkers(m_anchors, anchorsMm.size(), 1.0f, sceneColors::anchor);
    for (std::size_t i = 0; i < m_anchors.size(); ++i)
        m_anchors[i].transform->setTranslation(toQt(anchorsMm[i]));
}

void SceneController::setAnatomyMesh(const std::vector<Eigen::Vector3d> &verticesMm,
                                     const std::vector<std::uint32_t> &triangles)
{
    // Smooth normals: each vertex takes the area-weighted normals of its faces.
    std::vector<Eigen::Vector3d> normals(verticesMm.size(), Eigen::Vector3d::Zero());
    TubeMesh mesh;
    for (std::size_t t = 0; t + 2 < triangles.size(); t += 3) {
        const std::uint32_t a = triangles[t], b = triangles[t + 1], c = triangles[t + 2];
        if (a >= verticesMm.size() || b >= verticesMm.size() || c >= verticesMm.size())
            continue;
        const Eigen::Vector3d n = (verticesMm[b] - verticesMm[a]).cross(verticesMm[c] - verticesMm[a]);
        normals[a] += n;
        normals[b] += n;
        normals[c] += n;
        mesh.indices.insert(mesh.indices.end(), {a, b, c});
    }
    mesh.vertices.reserve(verticesMm.size() * 6);
    for (std::size_t i = 0; i < verticesMm.size(); ++i) {
        const Eigen::Vector3d n = normals[i].norm() > 0 ? normals[i].normalized() : Eigen::Vector3d::UnitZ();
        mesh.vertices.insert(mesh.vertices.end(), {float(verticesMm[i].x()), float(verticesMm[i].y()),
                                                   float(verticesMm[i].z()), float(n.x()), float(n.y()),
                                                   float(n.z())});
    }
    m_anatomyGeometry->setMesh(mesh);
    m_anatomyTriangles = int(mesh.indices.size() / 3);
    m_anatomy->setEnabled(m_anatomyTriangles > 0);
}

void SceneController::setRobot(const RobotShape &shape, const Eigen::Vector3d &pressuresKPa,
                               double maxPressureKPa, int balloonsPerStack)
{
    if (shape.backbone.size() < 2)
        return;
    // Unchanged robot, unchanged meshes: rebuilding and uploading them is most of a
    // software renderer's frame.
    if (m_hasRobot && (shape.toolTip.positionMm - m_lastToolTipMm).norm() < 1e-3
        && (pressuresKPa - m_lastPressuresKPa).cwiseAbs().maxCoeff() < 0.5)
        return;
    m_hasRobot = true;
    m_lastToolTipMm = shape.toolTip.positionMm;
    m_lastPressuresKPa = pressuresKPa;
    const std::size_t n = shape.backbone.size();
    std::vector<QVector3D> sideways(n);
    std::vector<QVector3D> centres(n);
    for (std::size_t i = 0; i < n; ++i) {
        sideways[i] = column(shape.backbone[i].rotation, 0);
        centres[i] = toQt(shape.backbone[i].positionMm);
    }
    m_channel.geometry->setMesh(buildTubeMesh(centres, {kChannelRadiusMm}, sideways, 16, false));

    // Each stack bulges once per balloon: the radius follows |sin| along the stack.
    std::vector<float> radii(n);
    for (std::size_t i = 0; i < n; ++i) {
        const double u = double(i) / double(n - 1);
        radii[i] = kBalloonRadiusMm
                   * float(0.62 + 0.38 * std::abs(std::sin(std::numbers::pi * balloonsPerStack * u)));
    }
    for (int c = 0; c < 3; ++c) {
        std::vector<QVector3D> points(n);
        for (std::size_t i = 0; i < n; ++i)
            points[i] = toQt(shape.chambersMm[c][i]);
        m_chambers[c].geometry->setMesh(buildTubeMesh(points, radii, sideways, 16, false));
        const QColor color = pressureColor(pressuresKPa(c), maxPressureKPa);
        m_chambers[c].material->setDiffuse(color);
        m_chambers[c].material->setAmbient(color.darker(400));
    }

    const Pose &sbaTip = shape.backbone.back();
    const QVector3D tipBase = toQt(sbaTip.positionMm);
    const QVector3D tip = toQt(shape.toolTip.positionMm);
    m_toolGuide.geometry->setMesh(buildTubeMesh({tipBase, tip}, {kChannelRadiusMm},
                                                {sideways.back(), sideways.back()}, 16, false));
    for (int a = 0; a < 3; ++a) {
        const QVector3D axis = column(shape.toolTip.rotation, a);
        const QVector3D side = column(shape.toolTip.rotation, (a + 1) % 3);
        m_tipAxes[a].geometry->setMesh(buildTubeMesh({tip, tip + 6.0f * axis}, {0.35f},
                                                     {side, side}, 8, false));
    }

    // The plate's cylinder axis is its local y: turn y onto the SBA tip's z axis.
    const QVector3D tipAxis = column(sbaTip.rotation, 2);
    m_tipPlate->setRotation(QQuaternion::rotationTo(QVector3D(0, 1, 0), tipAxis));
    m_tipPlate->setTranslation(tipBase - 0.75f * tipAxis);

    extendBounds(tip);
    extendBounds(tipBase);
}

void SceneController::setPath(const std::vector<Eigen::Vector3d> &pathMm,
                              const std::vector<Eigen::Vector3d> &landmarksMm)
{
    m_pathMm = pathMm;
    m_pathClasses.assign(pathMm.size(), ClearanceClass::Clear);
    m_pathShiftMm.setZero();
    rebuildPath();
    std::vector<QVector3D> centres;
    centres.reserve(pathMm.size());
    for (const auto &p : pathMm)
        centres.push_back(toQt(p));

    for (auto *entity : m_landmarks)
        delete entity;
    m_landmarks.clear();
    m_landmarkTransforms.clear();
    for (const auto &p : landmarksMm) {
        Qt3DCore::QTransform *transform = nullptr;
        m_landmarks.push_back(makeSphere(kLandmarkRadiusMm, sceneColors::landmark, &transform));
        transform->setTranslation(toQt(p));
        m_landmarkTransforms.push_back(transform);
    }
    for (const QVector3D &p : centres)
        extendBounds(p);
}

void SceneController::setPathClearance(const std::vector<ClearanceClass> &classes, const Eigen::Vector3d &shiftMm)
{
    std::vector<ClearanceClass> shown = classes;
    if (shown.size() != m_pathMm.size())
        shown.assign(m_pathMm.size(), ClearanceClass::Clear);
    if (shown == m_pathClasses && (shiftMm - m_pathShiftMm).norm() < 0.01)
        return;
    m_pathClasses = std::move(shown);
    m_pathShiftMm = shiftMm;
    rebuildPath();
}

void SceneController::rebuildPath()
{
    // The closed path in runs of one class, each tube joined to the next run's first point;
    // a run starts at a change of class so that none wraps past the path's start.
    const std::size_t n = m_pathMm.size();
    std::array<TubeMesh, 3> meshes;
    const QVector3D shift = toQt(m_pathShiftMm);
    auto at = [&](std::size_t i) { return toQt(m_pathMm[i % n]) + shift; };
    std::size_t start = 0;
    for (std::size_t i = 1; i < n; ++i)
        if (m_pathClasses[i] != m_pathClasses[i - 1]) {
            start = i;
            break;
        }
    if (n >= 2 && start == 0 && m_pathClasses.front() == m_pathClasses.back()) {
        std::vector<QVector3D> centres;
        centres.reserve(n);
        for (std::size_t i = 0; i < n; ++i)
            centres.push_back(at(i));
        meshes[std::size_t(classIndex(m_pathClasses.front()))] = buildTubeMesh(centres, {kPathRadiusMm}, {}, 8, true);
    } else if (n >= 2) {
        std::size_t i = 0;
        while (i < n) {
            const ClearanceClass c = m_pathClasses[(start + i) % n];
            std::vector<QVector3D> centres{at(start + i)};
            std::size_t j = i + 1;
            while (j < n && m_pathClasses[(start + j) % n] == c)
                centres.push_back(at(start + j++));
            centres.push_back(at(start + j)); // to the next run's first point: no gap
            appendMesh(meshes[std::size_t(classIndex(c))], buildTubeMesh(centres, {kPathRadiusMm}, {}, 8, false));
            i = j;
        }
    }
    const std::array<Tube *, 3> tubes{&m_path, &m_pathNear, &m_pathInside};
    for (std::size_t k = 0; k < 3; ++k) {
        m_pathTriangles[k] = int(meshes[k].indices.size() / 3);
        tubes[k]->geometry->setMesh(meshes[k]);
        tubes[k]->entity->setEnabled(m_pathTriangles[k] > 0);
    }

    const bool moved = m_pathShiftMm.norm() >= 0.01;
    if (moved) {
        std::vector<QVector3D> drawn;
        drawn.reserve(n);
        for (const auto &p : m_pathMm)
            drawn.push_back(toQt(p));
        m_drawnPath.geometry->setMesh(buildTubeMesh(drawn, {0.6f * kPathRadiusMm}, {}, 6, true));
        for (std::size_t i = 0; i < n; i += std::max<std::size_t>(1, n / 8))
            extendBounds(at(i));
    }
    m_drawnPath.entity->setEnabled(moved && n >= 2);
}

int SceneController::pathTriangles(ClearanceClass c) const
{
    return m_pathTriangles[std::size_t(classIndex(c))];
}

bool SceneController::drawnPathShown() const
{
    return m_drawnPath.entity->isEnabled();
}

void SceneController::setSweptVolume(const SweptSurface &tissue)
{
    if (!sweptSurfaceMoved(tissue, m_slabShown, kSlabToleranceMm))
        return;
    m_slabShown = tissue;
    m_slab->setEnabled(tissue.valid);
    if (!tissue.valid)
        return;
    const Eigen::Vector3d n = tissue.normal.normalized();
    // At least a film: a plate that has not moved still has a surface to show.
    const double thickness = std::max(tissue.nearMm - tissue.farMm, 0.1);
    const Eigen::Vector3d centre = tissue.centreMm + (0.5 * (tissue.nearMm + tissue.farMm) - n.dot(tissue.centreMm)) * n;
    m_slabMesh->setLength(float(thickness));
    m_slabTransform->setRotation(QQuaternion::rotationTo(QVector3D(0, 1, 0), toQt(n)));
    m_slabTransform->setTranslation(toQt(centre));
}

double SceneController::sweptVolumeThicknessMm() const
{
    return m_slabMesh->length();
}

QVector3D SceneController::sweptVolumeCentre() const
{
    return m_slabTransform->translation();
}

void SceneController::extendBounds(const QVector3D &p)
{
    m_boundsMin = QVector3D(std::min(m_boundsMin.x(), p.x()), std::min(m_boundsMin.y(), p.y()),
                            std::min(m_boundsMin.z(), p.z()));
    m_boundsMax = QVector3D(std::max(m_boundsMax.x(), p.x()), std::max(m_boundsMax.y(), p.y()),
                            std::max(m_boundsMax.z(), p.z()));
}

QVector3D SceneController::boundsCentre() const
{
    return 0.5f * (m_boundsMin + m_boundsMax);
}

float SceneController::boundsRadius() const
{
    return 0.5f * (m_boundsMax - m_boundsMin).length();
}

} // namespace coil::ui
