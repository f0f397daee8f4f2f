// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "core/result.h"

#include <Eigen/Core>

#include <QString>

#include <vector>

namespace coil::app {

/// Reads landmarks (x,y,z rows in mm) from a file or a Qt resource path. Errors name the
/// file: "annulus.csv: line 7: y is 'abc', not a number".
Result<std::vector<Eigen::Vector3d>> readLandmarkFile(const QString &path);

} // namespace coil::app
