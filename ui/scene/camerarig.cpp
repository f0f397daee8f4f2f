// SPDX-License-Identifier: BSD-3-Clause
#include "ui/scene/camerarig.h"

#include <QQuaternion>

#include <algorithm>
#include <cmath>

namespace coil::ui {

namespace {

constexpr float kHalfFovDeg = 17.5f; // the view's 35° vertical field

float distanceFor(float radiusMm)
{
    return std::max(radiusMm, 10.0f) / std::sin(kHalfFovDeg * 3.14159265f / 180.0f) * 0.95f;
}

} // namespace

void CameraRig::setPreset(Preset preset, const QVector3D &centre, float radiusMm, const QVector3D &toolAxis)
{
    const float distance = distanceFor(radiusMm);
    m_viewCenter = centre;
    switch (preset) {
    case Preset::Front:
        m_position = centre + distance * QVector3D(0.35f, -1.0f, 0.5f).normalized();
        m_up = {0, 0, 1};
        break;
    case Preset::Top:
        m_position = centre + distance * QVector3D(0, 0, 1);
        m_up = {0, 1, 0};
        break;
    case Preset::AlongTool: {
        const QVector3D axis = toolAxis.lengthSquared() > 0 ? toolAxis.normalized() : QVector3D(0, 0, 1);
        m_position = centre - distance * axis;
        // Keep {B}'s y pointing up the screen unless the tool looks along it.
        const QVector3D y(0, 1, 0);
        m_up = (y - QVector3D::dotProduct(y, axis) * axis).lengthSquared() > 1e-4f
                   ? (y - QVector3D::dotProduct(y, axis) * axis).normalized()
                   : QVector3D(1, 0, 0);
        break;
    }
    }
}

QVector3D CameraRig::viewRight() const
{
    const QVector3D forward = (m_viewCenter - m_position).normalized();
    return QVector3D::crossProduct(forward, m_up).normalized();
}

QVector3D CameraRig::viewUp() const
{
    const QVector3D forward = (m_viewCenter - m_position).normalized();
    return QVector3D::crossProduct(viewRight(), forward).normalized();
}

void CameraRig::orbit(float yawDeg, float pitchDeg)
{
    QVector3D offset = m_position - m_viewCenter;
    const QQuaternion yaw = QQuaternion::fromAxisAndAngle(QVector3D(0, 0, 1), yawDeg);
    offset = yaw.rotatedVector(offset);
    m_up = yaw.rotatedVector(m_up);
    const QVector3D right = QVector3D::crossProduct(-offset.normalized(), m_up).normalized();
    const QQuaternion pitch = QQuaternion::fromAxisAndAngle(right, pitchDeg);
    const QVector3D pitched = pitch.rotatedVector(offset);
    // Stop short of looking straight down the up axis, where the view would flip.
    if (std::abs(QVector3D::dotProduct(pitched.normalized(), QVector3D(0, 0, 1))) < 0.995f || m_up.z() < 0.5f) {
        offset = pitched;
        m_up = pitch.rotatedVector(m_up);
    }
    m_position = m_viewCenter + offset;
}

void CameraRig::pan(float rightFraction, float upFraction)
{
    const float distance = (m_position - m_viewCenter).length();
    const float height = 2.0f * distance * std::tan(kHalfFovDeg * 3.14159265f / 180.0f);
    const QVector3D shift = height * (rightFraction * viewRight() + upFraction * viewUp());
    m_position += shift;
    m_viewCenter += shift;
}

void CameraRig::zoom(float factor)
{
    const QVector3D offset = (m_position - m_viewCenter) * std::clamp(factor, 0.2f, 5.0f);
    if (offset.length() > 5.0f && offset.length() < 5000.0f)
        m_position = m_viewCenter + offset;
}

} // namespace coil::ui
