// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "core/json.h"
#include "core/result.h"

#include <cstddef>
#include <string>

namespace coil::vision {

/// The largest plan (--targets) or camera calibration (--calibration) file read.
inline constexpr std::size_t kMaxJsonFileBytes = 1 << 20;

/// Reads and parses a JSON file (core/json.h, strict) of at most kMaxJsonFileBytes; every
/// error starts with the path.
Result<json::Value> readJsonFile(const std::string &path);

} // namespace coil::vision
