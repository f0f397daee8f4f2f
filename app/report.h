// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "core/result.h"

#include <QJsonObject>
#include <QString>

#include <vector>

namespace coil::app {

/// Figures of a set of errors; all zero for an empty set.
struct ErrorStats {
    double medianMm = 0.0;
    double p95Mm = 0.0;
    double maxMm = 0.0;
    double minMm = 0.0;
    double meanMm = 0.0;
};
ErrorStats errorStats(std::vector<double> errorsMm);

/// Writes a report whole or not at all (QSaveFile); the error names the file.
Status writeJsonReport(const QString &path, const QJsonObject &report);

} // namespace coil::app
