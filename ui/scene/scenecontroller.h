// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "core/model/kinematics.h"
#include "core/path/tissue.h"

#include <QColor>
#include <QObject>
#include <QVector2D>
#include <QVector3D>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <vector>

namespace Qt3DCore {
class QEntity;
class QTransform;
} // namespace Qt3DCore
namespace Qt3DExtras {
class QCylinderMesh;
} // namespace Qt3DExtras
namespace Qt3DRender {
class QEffect;
class QGeometryRenderer;
class QLayer;
} // namespace Qt3DRender


namespace coil::ui {

class TubeGeometry;
class VertexLitMaterial;

/// Colours of the scene, shared with the tests that look for them in rendered frames.
namespace sceneColors {
inline const QColor background{0x14, 0x18, 0x1d};
inline const QColor path{0x2e, 0xc4, 0xd6};
inline const QColor landmark{0xff, 0xb0, 0x20};
inline const QColor toolGuide{0xd8, 0xdc, 0xe2};
inline const QColor base{0x56, 0x5e, 0x68};
inline const QColor goal{0x3c, 0xcf, 0x6e};
/// The tip's trail: a light lavender, apart from the path's cyan, the chambers' blue and the tool
/// guide's grey; its older pieces paler (trailColor).
inline const QColor trail{0xb4, 0xa0, 0xff};
inline const QColor plate{0x7a, 0x9c, 0xc6};
inline const QColor target{0xe5, 0x2b, 0x2b};
inline const QColor projected{0xff, 0x5c, 0xa8};
inline const QColor anchor{0xb8, 0xbe, 0xc8};
inline const QColor anatomy{0xd9, 0x8c, 0x7a};
/// The path by its clearance from the plate's swept volume: clear (the path colour), within
/// the margin, inside.
inline const QColor pathNear{0xea, 0xf2, 0x5a}; // yellow, apart from the landmarks' amber
inline const QColor pathInside{0xff, 0x30, 0x30};
/// The plate's swept volume, drawn translucent.
inline const QColor sweptVolume{0xff, 0x9e, 0x7a};
/// The targets' numbers, outlined in the background colour so that they read over anything.
inline const QColor label{0xff, 0xff, 0xff};
/// Axes x, y and z: the tool tip's frame and the orientation marker's base frame.
inline const QColor axisX{0xe5, 0x48, 0x48};
inline const QColor axisY{0x4c, 0xd1, 0x5c};
inline const QColor axisZ{0x4a, 0x7d, 0xf0};
} // namespace sceneColors

/// The colour of the trail's piece `piece` (0 the newest): paler with age, each one bright on
/// the background (at least 3:1 against it).
QColor trailColor(int piece);

/// The colour the view draws a path point of this clearance class in.
QColor clearanceColor(ClearanceClass c);

/// Each point of `pathMm`, moved by `shiftMm`, classified against the swept volume grown by
/// `marginMm`; all Clear while the swept volume is not known.
std::vector<ClearanceClass> pathClearanceClasses(const SweptSurface &tissue, const std::vector<Eigen::Vector3d> &pathMm,
                                                 const Eigen::Vector3d &shiftMm, double marginMm);

/// Whether the swept volume as drawn would move by more than `toleranceMm` anywhere on
/// the plate's disc (or appear, or go).
bool sweptSurfaceMoved(const SweptSurface &a, const SweptSurface &b, double toleranceMm);

/// Colour of a chamber at a pressure, from blue (deflated) through green and yellow to red
/// (the ceiling).
QColor pressureColor(double pressureKPa, double maxPressureKPa);

/// Owns the Qt3D entity tree of the console's 3D view, in the robot base frame {B} (mm,
/// z up). It draws what it is given — value snapshots from the core — and knows nothing of
/// devices or threads. GUI thread only.
class SceneController : public QObject {
    Q_OBJECT
public:
    /// Builds the entities under `root`, which stays owned by the caller.
    explicit SceneController(Qt3DCore::QEntity *root, QObject *parent = nullptr);

    /// The robot: backbone, chambers and tool tip, chambers coloured by their pressure.
    void setRobot(const RobotShape &shape, const Eigen::Vector3d &pressuresKPa,
                  double maxPressureKPa, int balloonsPerStack);
    /// The fitted closed path and the landmarks it passes through.
    void setPath(const std::vector<Eigen::Vector3d> &pathMm,
                 const std::vector<Eigen::Vector3d> &landmarksMm);

    /// The goal the loop closes on now (path point, jogged goal or projected target).
    void setGoal(bool show, const Eigen::Vector3d &goalMm);
    /// The tracker's newest reading of the tip.
    void setMeasuredTip(bool valid, const Eigen::Vector3d &tipMm);
    /// The tip's recent path, oldest first; drawn in four pieces, thinner and paler toward
    /// the oldest.
    void setTrail(const std::vector<Eigen::Vector3d> &pointsMm);
    /// The motile plate now, its anchor targets now, and the projected targets (goals
    /// backed off the mean plate); `active` is highlighted, −1 for none. Target i is labelled
    /// i + 1, beside its projected target (or its plate target when it has none).
    void setPlate(bool valid, const Eigen::Isometry3d &plateToBase,
                  const std::vector<Eigen::Vector3d> &targetsMm,
                  const std::vector<Eigen::Vector3d> &projectedMm, int active);
    /// Anchors implanted so far (their heads).
    void setAnchors(const std::vector<Eigen::Vector3d> &anchorsMm);
    /// An anatomy surface (CT-derived), drawn translucent; empty clears it.
    void setAnatomyMesh(const std::vector<Eigen::Vector3d> &verticesMm,
                        const std::vector<std::uint32_t> &triangles);

    /// The path coloured by clearance: one class per path point (as given to setPath; any
    /// other count draws it all clear), drawn moved by `shiftMm` (a stand-off). A moved path
    /// leaves the path as drawn faintly in place. Unchanged input costs nothing.
    void setPathClearance(const std::vector<ClearanceClass> &classes, const Eigen::Vector3d &shiftMm);
    /// The plate's swept volume as a translucent slab the size of the plate, between the
    /// planes n·x = farMm and n·x = nearMm; hidden while not valid. Redrawn only when it moves
    /// by more than 0.05 mm.
    void setSweptVolume(const SweptSurface &tissue);

    /// For the tests: what is drawn of the path and the swept volume.
    const std::vector<ClearanceClass> &pathClasses() const { return m_pathClasses; }
    /// Triangles of the path drawn in this class's colour.
    int pathTriangles(ClearanceClass c) const;
    bool drawnPathShown() const;
    Qt3DCore::QEntity *sweptVolumeEntity() const { return m_slab; }
    /// The slab's thickness (along the normal) and its centre, as drawn.
    double sweptVolumeThicknessMm() const;
    QVector3D sweptVolumeCentre() const;

    /// Centre and radius of a sphere around everything drawn, for framing the camera.
    QVector3D boundsCentre() const;
    float boundsRadius() const;

    int anchorCount() const { return int(m_anchors.size()); }
    bool hasAnatomy() const { return m_anatomyTriangles > 0; }
    /// The anatomy's layer: the view draws it before everything else (SceneView).
    Qt3DRender::QLayer *anatomyLayer() const { return m_anatomyLayer; }
    /// The targets' numbers' layer: the view draws them after everything else, over it.
    Qt3DRender::QLayer *labelLayer() const { return m_labelLayer; }
    /// The orientation marker's layer: the base frame's axes, drawn by the view's marker
    /// camera in a corner of its own and by nothing else. The marker stands at {B}'s origin,
    /// its axes 1 mm long.
    Qt3DRender::QLayer *markerLayer() const { return m_markerLayer; }
    int targetLabelCount() const { return int(m_targetLabels.size()); }
    /// Target i's number (objectName "targetLabel<i + 1>").
    Qt3DCore::QEntity *targetLabel(int i) const { return m_targetLabels[std::size_t(i)].entity; }
    int anatomyTriangles() const { return m_anatomyTriangles; }

private:
    struct Tube {
        Qt3DCore::QEntity *entity = nullptr;
        TubeGeometry *geometry = nullptr;
        VertexLitMaterial *material = nullptr;
    };
    /// A tube under `parent` (the root when null).
    Tube makeTube(const QColor &color, Qt3DCore::QEntity *parent = nullptr);
    void extendBounds(const QVector3D &p);
    Qt3DCore::QEntity *makeSphere(float radiusMm, const QColor &color, Qt3DCore::QTransform **transform);
    struct Marker {
        Qt3DCore::QEntity *entity = nullptr;
        Qt3DCore::QTransform *transform = nullptr;
        VertexLitMaterial *material = nullptr;
    };
    Marker makeMarker(float radiusMm, const QColor &color);
    /// Keeps `markers` at `count` spheres of this size and colour.
    void resizeMarkers(std::vector<Marker> &markers, std::size_t count, float radiusMm, const QColor &color);

    struct Label {
        Qt3DCore::QEntity *entity = nullptr;
        Qt3DCore::QTransform *transform = nullptr;
    };
    /// `text` in `color` on a square `sizeMm` across that faces the camera, `offsetMm` along
    /// the view's right and up from the label's origin; under `parent`, whose layer it takes.
    Label makeLabel(Qt3DCore::QEntity *parent, const QString &text, const QColor &color, QVector2D offsetMm,
                    float sizeMm);
    void buildMarker();

    void rebuildPath();

    Qt3DCore::QEntity *m_root;
    std::array<Tube, 3> m_chambers;
    Tube m_channel;
    Tube m_toolGuide;
    std::array<Tube, 3> m_tipAxes;
    Tube m_path;      ///< clear (all of it, without a swept volume)
    Tube m_pathNear;  ///< within the margin
    Tube m_pathInside;
    Tube m_drawnPath; ///< the path as drawn, faint, when a stand-off moves it
    std::vector<Eigen::Vector3d> m_pathMm;
    std::vector<ClearanceClass> m_pathClasses;
    Eigen::Vector3d m_pathShiftMm = Eigen::Vector3d::Zero();
    std::array<int, 3> m_pathTriangles{};
    Qt3DCore::QEntity *m_slab = nullptr;
    Qt3DExtras::QCylinderMesh *m_slabMesh = nullptr;
    Qt3DCore::QTransform *m_slabTransform = nullptr;
    SweptSurface m_slabShown;
    Qt3DCore::QTransform *m_tipPlate = nullptr;
    std::array<Tube, 4> m_trail;
    std::size_t m_trailCount = 0;
    Eigen::Vector3d m_trailNewestMm = Eigen::Vector3d::Zero();
    bool m_hasRobot = false;
    Eigen::Vector3d m_lastToolTipMm = Eigen::Vector3d::Zero();
    Eigen::Vector3d m_lastPressuresKPa = Eigen::Vector3d::Zero();
    Marker m_goal;
    Marker m_measuredTip;
    Qt3DCore::QEntity *m_plate = nullptr;
    Qt3DCore::QTransform *m_plateTransform = nullptr;
    std::vector<Marker> m_targets;
    std::vector<Marker> m_projected;
    std::vector<Marker> m_anchors;
    Qt3DRender::QEffect *m_labelEffect = nullptr;          ///< shared by every label
    Qt3DRender::QGeometryRenderer *m_labelQuad = nullptr; ///< likewise
    Qt3DCore::QEntity *m_labels = nullptr;                 ///< the targets' numbers' parent
    Qt3DRender::QLayer *m_labelLayer = nullptr;
    std::vector<Label> m_targetLabels;
    Qt3DRender::QLayer *m_markerLayer = nullptr;
    Qt3DCore::QEntity *m_anatomy = nullptr;
    Qt3DRender::QLayer *m_anatomyLayer = nullptr;
    TubeGeometry *m_anatomyGeometry = nullptr;
    int m_anatomyTriangles = 0;
    std::vector<Qt3DCore::QEntity *> m_landmarks;
    std::vector<Qt3DCore::QTransform *> m_landmarkTransforms;
    QVector3D m_boundsMin{-12.0f, -12.0f, -2.0f};
    QVector3D m_boundsMax{12.0f, 12.0f, 20.0f};
};

} // namespace coil::ui
