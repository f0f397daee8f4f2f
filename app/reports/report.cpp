// SPDX-License-Identifier: BSD-3-Clause
#include "app/reports/report.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QFile>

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

namespace {

// Qt writes a NaN or an infinity as null: a report that would say "null" where a figure
// belongs is a failed computation, not a result.
Status checkFinite(const QJsonValue &value, const QString &where)
{
    if (value.isDouble() && !std::isfinite(value.toDouble()))
        return Error{where.toStdString() + " is not a finite number"};
    if (value.isArray()) {
        const QJsonArray array = value.toArray();
        for (qsizetype i = 0; i < array.size(); ++i)
            if (auto ok = checkFinite(array[i], where + QLatin1Char('[') + QString::number(i) + QLatin1Char(']')); !ok)
                return ok;
    }
    if (value.isObject()) {
        const QJsonObject object = value.toObject();
        for (auto it = object.begin(); it != object.end(); ++it)
            if (auto ok = checkFinite(it.value(), where.isEmpty() ? it.key() : where + QLatin1Char('.') + it.key()); !ok)
                return ok;
    }
    return {};
}

} // namespace

QByteArray reportBytes(const QJsonObject &report)
{
    return QJsonDocument(report).toJson(QJsonDocument::Indented);
}

Status writeJsonReport(const QString &path, const QJsonObject &report)
{
    if (auto ok = checkFinite(report, {}); !ok)
        return Error{path.toStdString() + ": not written: " + ok.error()};
    const QByteArray json = reportBytes(report);
    return files::writeFileAtomically(localPath(path), std::string_view(json.constData(), std::size_t(json.size())));
}

std::string localPath(const QString &path)
{
    return QFile::encodeName(path).toStdString();
}

Result<files::OutputBatch::Id> addOutput(files::OutputBatch &batch, const QString &path)
{
    return batch.addFile(localPath(path));
}

Status addInputs(files::OutputBatch &batch, std::initializer_list<QString> inputs)
{
    for (const QString &input : inputs)
        if (!input.isEmpty())
            if (Status s = batch.addInput(localPath(input)); !s)
                return s;
    return {};
}

Status appendReport(files::OutputBatch &batch, files::OutputBatch::Id output, const QJsonObject &report)
{
    if (auto ok = checkFinite(report, {}); !ok)
        return Error{"the report is not written: " + ok.error()};
    return appendOutput(batch, output, reportBytes(report));
}

Status appendOutput(files::OutputBatch &batch, files::OutputBatch::Id output, const QByteArray &bytes)
{
    return batch.append(output, std::string_view(bytes.constData(), std::size_t(bytes.size())));
}

Status checkOutput(const QString &path)
{
    files::OutputBatch scratch; // makes nothing until a byte is appended
    if (auto id = scratch.addFile(localPath(path)); !id)
        return Error{id.error()};
    return {};
}

} // namespace coil::app
