// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <Qt3DCore/QGeometry>

#include <QVector3D>

#include <vector>

namespace Qt3DCore {
class QAttribute;
class QBuffer;
} // namespace Qt3DCore

namespace coil::ui {

/// Vertices (position and normal, interleaved) and triangle indices of a tube swept along a
/// polyline. Kept apart from Qt3D so that it can be tested and reused.
struct TubeMesh {
    std::vector<float> vertices; ///< x y z nx ny nz per vertex
    std::vector<quint32> indices;
};

/// A tube of `sides` facets around `centres`, each ring of radius radii[i] (or radii[0] for
/// all when only one is given). A ring's orientation follows `sideAxes` when given (one per
/// centre, perpendicular to the tube), otherwise parallel transport along the polyline. A
/// closed tube joins its last ring to its first.
TubeMesh buildTubeMesh(const std::vector<QVector3D> &centres, const std::vector<float> &radii,
                       const std::vector<QVector3D> &sideAxes, int sides, bool closed);

/// A QGeometry whose contents are a TubeMesh, replaced in place on every update.
class TubeGeometry : public Qt3DCore::QGeometry {
    Q_OBJECT
public:
    explicit TubeGeometry(Qt3DCore::QNode *parent = nullptr);

    void setMesh(const TubeMesh &mesh);

private:
    Qt3DCore::QBuffer *m_vertexBuffer;
    Qt3DCore::QBuffer *m_indexBuffer;
    Qt3DCore::QAttribute *m_position;
    Qt3DCore::QAttribute *m_normal;
    Qt3DCore::QAttribute *m_index;
};

} // namespace coil::ui
