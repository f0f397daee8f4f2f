// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// The text a session stores a list of points in (the plate's targets, their projections,
// the anchors): "x y z;x y z;…" in mm, shortest round-trip decimals, never the locale's.
// Qt-free, so that the decoding can be fuzzed (tests/fuzz).

#include <Eigen/Core>

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace coil::devices {

std::string pointsText(const std::vector<Eigen::Vector3d> &pointsMm);

/// The points of `text`, or nullopt when any entry is not three finite numbers: a damaged
/// row is refused whole, never read as a point at 0 or with a point left out (the list is
/// indexed by target).
std::optional<std::vector<Eigen::Vector3d>> pointsFromText(std::string_view text);

} // namespace coil::devices
