// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "core/json.h"
#include "core/result.h"

#include <string>

namespace coil::vision {

/// Reads and parses a JSON file (core/json.h, strict); every error starts with the path.
Result<json::Value> readJsonFile(const std::string &path);

} // namespace coil::vision
