// SPDX-License-Identifier: BSD-3-Clause
#include "report.h"

#include <QJsonDocument>
#include <QSaveFile>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace coil::app {

ErrorStats errorStats(std::vector<double> e)
{
    ErrorStats s;
    if (e.empty())
        return s;
    std::sort(e.begin(), e.end());
    // Linear interpolation between order statistics (numpy's default percentile).
    auto percentile = [&](double q) {
        const double at = q * double(e.size() - 1);
        const auto lo = std::size_t(std::floor(at));
        const auto hi = std::min(lo + 1, e.size() - 1);
        return e[lo] + (at - double(lo)) * (e[hi] - e[lo]);
    };
    s.medianMm = percentile(0.5);
    s.p95Mm = percentile(0.95);
    s.minMm = e.front();
    s.maxMm = e.back();
    s.meanMm = std::accumulate(e.begin(), e.end(), 0.0) / double(e.size());
    return s;
}

Status writeJsonReport(const QString &path, const QJsonObject &report)
{
    QSaveFile file(path);
    const QByteArray json = QJsonDocument(report).toJson(QJsonDocument::Indented);
    if (!file.open(QIODevice::WriteOnly) || file.write(json) != json.size() || !file.commit())
        return Error{path.toStdString() + ": cannot write: " + file.errorString().toStdString()};
    return {};
}

} // namespace coil::app
