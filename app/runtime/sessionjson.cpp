// SPDX-License-Identifier: BSD-3-Clause
#include "app/runtime/sessionjson.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>

#include <cmath>
#include <optional>

namespace coil::app {

namespace {

std::string compact(const QJsonDocument &doc)
{
    return doc.toJson(QJsonDocument::Compact).toStdString();
}

// NaN has no JSON: it goes as null and comes back as NaN.
QJsonValue number(double v)
{
    return std::isfinite(v) ? QJsonValue(v) : QJsonValue();
}

double numberFrom(const QJsonValue &v)
{
    return v.isDouble() ? v.toDouble() : std::nan("");
}

/// Three numbers, or nothing: a damaged coordinate is never read as 0.
std::optional<Eigen::Vector3d> pointFrom(const QJsonArray &a)
{
    if (a.size() != 3 || !a[0].isDouble() || !a[1].isDouble() || !a[2].isDouble())
        return std::nullopt;
    return Eigen::Vector3d(numberFrom(a[0]), numberFrom(a[1]), numberFrom(a[2]));
}

} // namespace

QJsonArray vectorJson(const Eigen::Vector3d &v)
{
    return {v.x(), v.y(), v.z()};
}

std::string pointsJson(const std::vector<Eigen::Vector3d> &pointsMm)
{
    QJsonArray points;
    for (const auto &p : pointsMm)
        points.append(QJsonArray{p.x(), p.y(), p.z()});
    return compact(QJsonDocument(points));
}

std::vector<Eigen::Vector3d> pointsFromJson(const std::string &json)
{
    std::vector<Eigen::Vector3d> out;
    const QJsonDocument doc = QJsonDocument::fromJson(QByteArray::fromStdString(json));
    for (const QJsonValue &v : doc.array()) {
        const auto p = pointFrom(v.toArray());
        if (!p)
            return {};
        out.push_back(*p);
    }
    return out;
}

std::string anchorJson(const AnchorRecord &a)
{
    return compact(QJsonDocument(QJsonObject{
        {QStringLiteral("anchor"), a.anchor},
        {QStringLiteral("target"), a.target},
        {QStringLiteral("preloadNmm"), number(a.preloadNmm)},
        {QStringLiteral("peakNmm"), number(a.peakNmm)},
        {QStringLiteral("releaseAfterS"), number(a.releaseAfterS)},
        {QStringLiteral("implantedAtNs"), QString::number(a.implantedAt.count())},
        {QStringLiteral("anchorPlateMm"), QJsonArray{a.anchorPlateMm.x(), a.anchorPlateMm.y(), a.anchorPlateMm.z()}},
        {QStringLiteral("trackedErrorMm"), number(a.trackedErrorMm)},
        {QStringLiteral("trueErrorMm"), number(a.trueErrorMm)},
        {QStringLiteral("contactForceMeanN"), number(a.contactForceMeanN)},
        {QStringLiteral("contactForceMaxN"), number(a.contactForceMaxN)},
    }));
}

bool anchorFromJson(const std::string &json, AnchorRecord &a)
{
    const QJsonDocument doc = QJsonDocument::fromJson(QByteArray::fromStdString(json));
    if (!doc.isObject())
        return false;
    const QJsonObject o = doc.object();
    const auto at = pointFrom(o.value(QLatin1String("anchorPlateMm")).toArray());
    if (!o.value(QLatin1String("anchor")).isDouble() || !at)
        return false;
    a.anchor = o.value(QLatin1String("anchor")).toInt();
    a.target = o.value(QLatin1String("target")).toInt();
    a.preloadNmm = numberFrom(o.value(QLatin1String("preloadNmm")));
    a.peakNmm = numberFrom(o.value(QLatin1String("peakNmm")));
    a.releaseAfterS = numberFrom(o.value(QLatin1String("releaseAfterS")));
    a.implantedAt = Timestamp(o.value(QLatin1String("implantedAtNs")).toString().toLongLong());
    a.anchorPlateMm = *at;
    a.trackedErrorMm = numberFrom(o.value(QLatin1String("trackedErrorMm")));
    a.trueErrorMm = numberFrom(o.value(QLatin1String("trueErrorMm")));
    a.contactForceMeanN = numberFrom(o.value(QLatin1String("contactForceMeanN")));
    a.contactForceMaxN = numberFrom(o.value(QLatin1String("contactForceMaxN")));
    return true;
}

QJsonObject adaptedModelJson(const ModelEstimate &e, const BalloonParams &profile)
{
    QJsonArray c, cProfile, l0, l0Profile, gain;
    for (int i = 0; i < 3; ++i) {
        c.append(profile.openEndCorrection[std::size_t(i)] * e.gain(i));
        cProfile.append(profile.openEndCorrection[std::size_t(i)]);
        l0.append(profile.deflatedLengthMm[std::size_t(i)] + e.shiftMm(i));
        l0Profile.append(profile.deflatedLengthMm[std::size_t(i)]);
        gain.append(e.gain(i));
    }
    return {{QStringLiteral("openEndCorrection"), c},
            {QStringLiteral("profileOpenEndCorrection"), cProfile},
            {QStringLiteral("strokeGain"), gain},
            {QStringLiteral("deflatedLengthMm"), l0},
            {QStringLiteral("profileDeflatedLengthMm"), l0Profile},
            {QStringLiteral("offsetMm"), vectorJson(e.offsetMm())},
            {QStringLiteral("readings"), double(e.updates)},
            {QStringLiteral("outliers"), double(e.outliers)}};
}

bool adaptedModelFromJson(const std::string &json, Eigen::Vector3d &gain, Eigen::Vector3d &shiftMm,
                          Eigen::Vector3d &offsetMm)
{
    const QJsonDocument doc = QJsonDocument::fromJson(QByteArray::fromStdString(json));
    if (!doc.isObject())
        return false;
    const QJsonObject o = doc.object();
    const auto g = pointFrom(o.value(QLatin1String("strokeGain")).toArray());
    const auto l0 = pointFrom(o.value(QLatin1String("deflatedLengthMm")).toArray());
    const auto l0Profile = pointFrom(o.value(QLatin1String("profileDeflatedLengthMm")).toArray());
    const auto b = pointFrom(o.value(QLatin1String("offsetMm")).toArray());
    if (!g || !l0 || !l0Profile || !b)
        return false;
    gain = *g;
    shiftMm = *l0 - *l0Profile;
    offsetMm = *b;
    return true;
}

} // namespace coil::app
