// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// The JSON in session events' `data`: written while recording, read back by replay.

#include "app/runtime/anchorprocedure.h"
#include "core/model/adaptation.h"
#include "core/model/balloon.h"

#include <Eigen/Core>

#include <QJsonArray>
#include <QJsonObject>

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

/// The model as its adaptation has learnt it, beside the profile's: per chamber c_i and
/// ℓ0,i (adapted and the profile's) and the stroke gain, the tip offset, and how many
/// readings the estimate took and weighed down as outliers (`trace --report`'s
/// adaptedModel, the session's "model" events).
QJsonObject adaptedModelJson(const ModelEstimate &estimate, const BalloonParams &profile);
/// A "model" event's gains, ℓ0 shifts (mm, from the profile's) and tip offset (mm); false on
/// malformed data.
bool adaptedModelFromJson(const std::string &json, Eigen::Vector3d &gain, Eigen::Vector3d &shiftMm,
                          Eigen::Vector3d &offsetMm);

} // namespace coil::app
