// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "core/result.h"

#include <opencv2/core.hpp>

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace coil::vision {

/// Anchor targets from the plan, in the plate frame (the marker's frame, mm; see README).
struct TargetPlan {
    std::vector<cv::Point2d> targetsMm;
    /// How many anchors were aimed at each target, when the plan says (the paper: 3).
    std::optional<int> anchorsPerTarget;
};

/// Parses a targets file, schema "coilpilot.targets/1":
///   {"schema": "coilpilot.targets/1", "targetsMm": [[x, y], ...], "anchorsPerTarget": 3}
/// with "anchorsPerTarget" optional (an integer >= 1). Any other field is an error; a message
/// names the field, e.g. "targetsMm[2][1]: expected a number, found a string".
Result<TargetPlan> parseTargetsJson(std::string_view text);

/// Reads and parses a targets file; every error starts with the path.
Result<TargetPlan> readTargetsFile(const std::string &path);

} // namespace coil::vision
