// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// The JSON in session events' `data`: written while recording, read back by replay.

#include "app/runtime/anchorprocedure.h"

#include <Eigen/Core>

#include <QJsonArray>

#include <string>
#include <vector>

namespace coil::app {

/// [x, y, z], as every report and event gives a vector.
QJsonArray vectorJson(const Eigen::Vector3d &v);

std::string pointsJson(const std::vector<Eigen::Vector3d> &pointsMm);
/// Empty on malformed data.
std::vector<Eigen::Vector3d> pointsFromJson(const std::string &json);

std::string anchorJson(const AnchorRecord &anchor);
/// False on malformed data.
bool anchorFromJson(const std::string &json, AnchorRecord &anchor);

} // namespace coil::app
