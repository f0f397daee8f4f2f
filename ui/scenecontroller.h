// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "core/kinematics.h"

#include <QColor>
#include <QObject>
#include <QVector3D>

#include <Eigen/Core>

#include <array>
#include <vector>

namespace Qt3DCore {
class QEntity;
class QTransform;
} // namespace Qt3DCore
namespace Qt3DExtras {
class QPhongMaterial;
} // namespace Qt3DExtras

namespace coil::ui {

class TubeGeometry;

/// Colours of the scene, shared with the tests that look for them in rendered frames.
namespace sceneColors {
inline const QColor background{0x14, 0x18, 0x1d};
inline const QColor path{0x2e, 0xc4, 0xd6};
inline const QColor landmark{0xff, 0xb0, 0x20};
inline const QColor toolGuide{0xd8, 0xdc, 0xe2};
inline const QColor base{0x56, 0x5e, 0x68};
} // namespace sceneColors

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

    /// Centre and radius of a sphere around everything drawn, for framing the camera.
    QVector3D boundsCentre() const;
    float boundsRadius() const;

    int landmarkCount() const { return int(m_landmarks.size()); }

private:
    struct Tube {
        Qt3DCore::QEntity *entity = nullptr;
        TubeGeometry *geometry = nullptr;
        Qt3DExtras::QPhongMaterial *material = nullptr;
    };
    Tube makeTube(const QColor &color);
    void extendBounds(const QVector3D &p);
    Qt3DCore::QEntity *makeSphere(float radiusMm, const QColor &color, Qt3DCore::QTransform **transform);

    Qt3DCore::QEntity *m_root;
    std::array<Tube, 3> m_chambers;
    Tube m_channel;
    Tube m_toolGuide;
    std::array<Tube, 3> m_tipAxes;
    Tube m_path;
    Qt3DCore::QTransform *m_tipPlate = nullptr;
    std::vector<Qt3DCore::QEntity *> m_landmarks;
    std::vector<Qt3DCore::QTransform *> m_landmarkTransforms;
    QVector3D m_boundsMin{-12.0f, -12.0f, -2.0f};
    QVector3D m_boundsMax{12.0f, 12.0f, 20.0f};
};

} // namespace coil::ui
