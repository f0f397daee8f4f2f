// SPDX-License-Identifier: BSD-3-Clause
#include "ui/scene/tubegeometry.h"

#include <Qt3DCore/QAttribute>
#include <Qt3DCore/QBuffer>

#include <QByteArray>

#include <cmath>
#include <numbers>

namespace coil::ui {

namespace {

QVector3D anyPerpendicular(const QVector3D &t)
{
    const QVector3D axis = std::abs(t.x()) < 0.9f ? QVector3D(1, 0, 0) : QVector3D(0, 1, 0);
    return QVector3D::crossProduct(t, axis).normalized();
}

} // namespace

TubeMesh buildTubeMesh(const std::vector<QVector3D> &centres, const std::vector<float> &radii,
                       const std::vector<QVector3D> &sideAxes, int sides, bool closed)
{
    TubeMesh mesh;
    const std::size_t n = centres.size();
    if (n < 2 || sides < 3 || radii.empty())
        return mesh;

    // Tangents by central differences (wrapping when closed).
    std::vector<QVector3D> tangents(n);
    for (std::size_t i = 0; i < n; ++i) {
        const std::size_t prev = i > 0 ? i - 1 : (closed ? n - 1 : 0);
        const std::size_t next = i + 1 < n ? i + 1 : (closed ? 0 : n - 1);
        QVector3D t = centres[next] - centres[prev];
        tangents[i] = t.lengthSquared() > 0.0f ? t.normalized() : QVector3D(0, 0, 1);
    }

    std::vector<QVector3D> sideways(n);
    for (std::size_t i = 0; i < n; ++i) {
        if (sideAxes.size() == n) {
            sideways[i] = sideAxes[i];
        } else if (i == 0) {
            sideways[i] = anyPerpendicular(tangents[0]);
        } else {
            // Parallel transport: remove the new tangent's part from the previous axis.
            QVector3D s = sideways[i - 1] - QVector3D::dotProduct(sideways[i - 1], tangents[i]) * tangents[i];
            sideways[i] = s.lengthSquared() > 1e-12f ? s.normalized() : anyPerpendicular(tangents[i]);
        }
    }

    mesh.vertices.reserve(n * sides * 6);
    for (std::size_t i = 0; i < n; ++i) {
        const float r = radii.size() == n ? radii[i] : radii[0];
        const QVector3D u = sideways[i];
        const QVector3D v = QVector3D::crossProduct(tangents[i], u).normalized();
        for (int k = 0; k < sides; ++k) {
            const float a = float(2.0 * std::numbers::pi * k / sides);
            const QVector3D normal = std::cos(a) * u + std::sin(a) * v;
            const QVector3D p = centres[i] + r * normal;
            mesh.vertices.insert(mesh.vertices.end(),
                                 {p.x(), p.y(), p.z(), normal.x(), normal.y(), normal.z()});
        }
    }
    const std::size_t rings = closed ? n : n - 1;
    mesh.indices.reserve(rings * sides * 6);
    for (std::size_t i = 0; i < rings; ++i) {
        const quint32 a0 = quint32(i * sides);
        const quint32 b0 = quint32(((i + 1) % n) * sides);
        for (int k = 0; k < sides; ++k) {
            const quint32 k1 = quint32((k + 1) % sides);
            mesh.indices.insert(mesh.indices.end(), {a0 + quint32(k), b0 + quint32(k), b0 + k1,
                                                     a0 + quint32(k), b0 + k1, a0 + k1});
        }
    }
    return mesh;
}

TubeGeometry::TubeGeometry(Qt3DCore::QNode *parent)
    : Qt3DCore::QGeometry(parent)
    , m_vertexBuffer(new Qt3DCore::QBuffer(this))
    , m_indexBuffer(new Qt3DCore::QBuffer(this))
    , m_position(new Qt3DCore::QAttribute(this))
    , m_normal(new Qt3DCore::QAttribute(this))
    , m_index(new Qt3DCore::QAttribute(this))
{
    constexpr uint stride = 6 * sizeof(float);
    m_position->setName(Qt3DCore::QAttribute::defaultPositionAttributeName());
    m_position->setVertexBaseType(Qt3DCore::QAttribute::Float);
    m_position->setVertexSize(3);
    m_position->setAttributeType(Qt3DCore::QAttribute::VertexAttribute);
    m_position->setBuffer(m_vertexBuffer);
    m_position->setByteStride(stride);

    m_normal->setName(Qt3DCore::QAttribute::defaultNormalAttributeName());
    m_normal->setVertexBaseType(Qt3DCore::QAttribute::Float);
    m_normal->setVertexSize(3);
    m_normal->setAttributeType(Qt3DCore::QAttribute::VertexAttribute);
    m_normal->setBuffer(m_vertexBuffer);
    m_normal->setByteStride(stride);
    m_normal->setByteOffset(3 * sizeof(float));

    m_index->setVertexBaseType(Qt3DCore::QAttribute::UnsignedInt);
    m_index->setAttributeType(Qt3DCore::QAttribute::IndexAttribute);
    m_index->setBuffer(m_indexBuffer);

    addAttribute(m_position);
    addAttribute(m_normal);
    addAttribute(m_index);
}

void TubeGeometry::setMesh(const TubeMesh &mesh)
{
    const auto vertexCount = uint(mesh.vertices.size() / 6);
    m_vertexBuffer->setData(QByteArray(reinterpret_cast<const char *>(mesh.vertices.data()),
                                       qsizetype(mesh.vertices.size() * sizeof(float))));
    m_indexBuffer->setData(QByteArray(reinterpret_cast<const char *>(mesh.indices.data()),
                                      qsizetype(mesh.indices.size() * sizeof(quint32))));
    m_position->setCount(vertexCount);
    m_normal->setCount(vertexCount);
    m_index->setCount(uint(mesh.indices.size()));
}

} // namespace coil::ui
