// SPDX-License-Identifier: BSD-3-Clause
#include "landmarkfile.h"

#include "core/landmarkcsv.h"

#include <QFile>
#include <QFileInfo>

namespace coil::app {

namespace {

// Landmark files hold tens of points; anything this large is not one.
constexpr qint64 kMaxLandmarkFileBytes = 64ll * 1024 * 1024;

} // namespace

Result<std::vector<Eigen::Vector3d>> readLandmarkFile(const QString &path)
{
    QFile file(path);
    const std::string name = path.toStdString();
    if (!QFileInfo(path).isFile())
        return Error{name + ": no such file"};
    if (file.size() > kMaxLandmarkFileBytes)
        return Error{name + ": " + std::to_string(file.size())
                     + " bytes is too large for a landmark file (64 MiB at most)"};
    if (!file.open(QIODevice::ReadOnly))
        return Error{name + ": cannot open: " + file.errorString().toStdString()};
    const QByteArray text = file.readAll();
    if (text.contains('\0'))
        return Error{name + ": is a binary file, not x,y,z text"};
    auto points = parseLandmarkCsv(std::string_view(text.constData(), std::size_t(text.size())));
    if (!points)
        return Error{name + ": " + points.error()};
    return points;
}

Result<FittedPath> fitLandmarkFile(const QString &path, int points, KnotSpacing spacing)
{
    auto landmarks = readLandmarkFile(path);
    if (!landmarks)
        return Error{landmarks.error()};
    const auto spline = ClosedSpline::fit(landmarks.value(), spacing);
    if (!spline)
        return Error{path.toStdString() + ": " + spline.error()};
    auto resampled = spline.value().resample(points);
    if (!resampled)
        return Error{resampled.error()};
    return FittedPath{std::move(landmarks).value(), std::move(resampled).value()};
}

} // namespace coil::app
