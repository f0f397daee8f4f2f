// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <Eigen/Core>

#include <vector>

namespace coil::vision {

/// Minimum-cost assignment (the Hungarian method, shortest augmenting paths with dual
/// potentials: O(n² m) for n = min(rows, cols)). Each row gets a distinct column, or, with more
/// rows than columns, each column a distinct row, so that the sum of the chosen costs is least.
/// Returns the column of each row, or -1 for a row left without one. Costs must be finite.
std::vector<int> solveAssignment(const Eigen::MatrixXd &cost);

} // namespace coil::vision
