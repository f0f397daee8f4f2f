// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "core/result.h"

#include <Eigen/Core>

#include <string>
#include <string_view>
#include <vector>

namespace coil {

/// Parses landmark text as x,y,z rows in mm: one point a line, comma separated (blanks
/// around fields allowed), an optional header line of names before the first point, blank
/// lines and lines starting with '#' ignored. A message names the line and the field:
/// "line 7: y is 'abc', not a number". The caller adds the file name. At most `maxRows`
/// points: the row after them is an error, so that memory stays bounded.
Result<std::vector<Eigen::Vector3d>> parseLandmarkCsv(std::string_view text, std::size_t maxRows = 1u << 20);

/// Writes points as x,y,z rows in mm with a header line, 7 decimals (0.1 nm).
std::string writePointsCsv(const std::vector<Eigen::Vector3d> &pointsMm);

} // namespace coil
