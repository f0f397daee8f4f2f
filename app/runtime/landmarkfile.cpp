// SPDX-License-Identifier: BSD-3-Clause
#include "app/runtime/landmarkfile.h"

#include "core/anatomy/filebytes.h"
#include "core/anatomy/landmarkreader.h"

#include "core/format.h"

#include <QFile>

#include <charconv>

namespace coil::app {

namespace {

// Resources are the console's own samples: read through Qt, parsed by the text readers.
Result<anatomy::LandmarkSet> readResource(const QString &path)
{
    const std::string name = path.toStdString();
    QFile file(path);
    if (!file.open(QIODevice::ReadOnly))
        return Error{name + ": no such resource"};
    const QByteArray bytes = file.readAll();
    const std::string_view text(bytes.constData(), std::size_t(bytes.size()));
    if (anatomy::MarkupsJsonReader().canRead(name))
        return anatomy::MarkupsJsonReader::parse(text, name);
    if (anatomy::FcsvReader().canRead(name))
        return anatomy::FcsvReader::parse(text, name);
    return anatomy::CsvLandmarkReader::parse(text, name);
}

} // namespace

Result<anatomy::LandmarkSet> readLandmarkFile(const QString &path)
{
    if (path.startsWith(QLatin1String(":/")))
        return readResource(path);
    return anatomy::readLandmarks(path.toStdString());
}

Result<FittedPath> fitLandmarks(anatomy::LandmarkSet landmarks, const std::string &source, int points,
                                KnotSpacing spacing, const Eigen::Affine3d &ctToBase)
{
    std::vector<Eigen::Vector3d> inBase;
    inBase.reserve(landmarks.pointsLpsMm.size());
    for (const auto &p : landmarks.pointsLpsMm)
        inBase.push_back(ctToBase * p);
    // An annulus is tens of millimetres across; one of a few is a file in other units (metres,
    // centimetres given as millimetres) and would be traced within the tracker's noise.
    // How far across: the landmark farthest from the first, then the one farthest from that
    // (within a factor of two of the greatest distance, and that distance itself on a ring),
    // in two passes: a file may hold a million landmarks.
    auto farthestFrom = [&](const Eigen::Vector3d &p) {
        std::size_t best = 0;
        for (std::size_t i = 1; i < inBase.size(); ++i)
            if ((inBase[i] - p).squaredNorm() > (inBase[best] - p).squaredNorm())
                best = i;
        return best;
    };
    double acrossMm = 0.0;
    if (!inBase.empty()) {
        const Eigen::Vector3d &end = inBase[farthestFrom(inBase.front())];
        acrossMm = (inBase[farthestFrom(end)] - end).norm();
    }
    if (inBase.size() >= 3 && acrossMm < kMinAnnulusAcrossMm) {
        char shown[32];
        const auto end = std::to_chars(shown, shown + sizeof shown, acrossMm, std::chars_format::general, 3).ptr;
        return Error{source + ": the landmarks are " + std::string(shown, end) + " mm across at most, smaller than any annulus ("
                     + number(kMinAnnulusAcrossMm) + " mm or more): are their units millimetres?"};
    }
    const auto spline = ClosedSpline::fit(inBase, spacing);
    if (!spline)
        return Error{source + ": " + spline.error()};
    auto resampled = spline.value().resample(points);
    if (!resampled)
        return Error{source + ": " + resampled.error()};
    for (std::size_t i = 0; i < resampled.value().size(); ++i)
        if (!resampled.value()[i].allFinite())
            return Error{source + ": path point " + std::to_string(i + 1) + " is not finite"};
    return FittedPath{std::move(inBase), std::move(resampled).value(), spline.value().lengthMm(), std::move(landmarks)};
}

Result<FittedPath> fitLandmarkFile(const QString &path, int points, KnotSpacing spacing,
                                   const Eigen::Affine3d &ctToBase)
{
    auto landmarks = readLandmarkFile(path);
    if (!landmarks)
        return Error{landmarks.error()};
    return fitLandmarks(std::move(landmarks).value(), path.toStdString(), points, spacing, ctToBase);
}

} // namespace coil::app
