// SPDX-License-Identifier: BSD-3-Clause
#include "assignment.h"

#include <cassert>
#include <cmath>
#include <limits>

namespace coil::vision {

namespace {

// Rows <= columns. Rows are added one at a time; for each, a Dijkstra search over the
// reduced costs cost(r, c) - rowPotential(r) - colPotential(c) (kept >= 0) finds the cheapest
// path of alternating edges from the new row to a free column; flipping it along the path
// grows the matching by one while keeping it optimal for the rows added so far.
std::vector<int> assignWide(const Eigen::MatrixXd &cost)
{
    const int rows = static_cast<int>(cost.rows());
    const int cols = static_cast<int>(cost.cols());
    constexpr double kInf = std::numeric_limits<double>::infinity();
    constexpr int kNone = -1;

    std::vector<double> rowPotential(rows, 0.0);
    // Column index cols is a virtual column holding the row being added.
    std::vector<double> colPotential(cols + 1, 0.0);
    std::vector<int> rowOfCol(cols + 1, kNone);

    std::vector<double> distance(cols + 1);
    std::vector<int> previousCol(cols + 1);
    std::vector<char> visited(cols + 1);

    for (int newRow = 0; newRow < rows; ++newRow) {
        const int start = cols;
        rowOfCol[start] = newRow;
        std::fill(distance.begin(), distance.end(), kInf);
        std::fill(visited.begin(), visited.end(), 0);
        std::fill(previousCol.begin(), previousCol.end(), kNone);

        int col = start;
        while (rowOfCol[col] != kNone) {
            visited[col] = 1;
            const int row = rowOfCol[col];
            double step = kInf;
            int nextCol = kNone;
            for (int c = 0; c < cols; ++c) {
                if (visited[c])
                    continue;
                const double reduced = cost(row, c) - rowPotential[row] - colPotential[c];
                if (reduced < distance[c]) {
                    distance[c] = reduced;
                    previousCol[c] = col;
                }
                if (distance[c] < step) {
                    step = distance[c];
                    nextCol = c;
                }
            }
            assert(nextCol != kNone);
            // Shift the potentials so that the tree's edges stay tight and the distances of the
            // columns outside the tree shrink by the step taken.
            for (int c = 0; c <= cols; ++c) {
                if (visited[c]) {
                    rowPotential[rowOfCol[c]] += step;
                    colPotential[c] -= step;
                } else {
                    distance[c] -= step;
                }
            }
            col = nextCol;
        }
        // col is free: walk back to the virtual column, flipping the matched edges.
        while (col != start) {
            const int prev = previousCol[col];
            rowOfCol[col] = rowOfCol[prev];
            col = prev;
        }
    }

    std::vector<int> colOfRow(rows, kNone);
    for (int c = 0; c < cols; ++c) {
        if (rowOfCol[c] != kNone)
            colOfRow[rowOfCol[c]] = c;
    }
    return colOfRow;
}

} // namespace

std::vector<int> solveAssignment(const Eigen::MatrixXd &cost)
{
    assert(cost.allFinite());
    if (cost.rows() == 0)
        return {};
    if (cost.cols() == 0)
        return std::vector<int>(cost.rows(), -1);
    if (cost.rows() <= cost.cols())
        return assignWide(cost);

    const std::vector<int> rowOfCol = assignWide(cost.transpose());
    std::vector<int> colOfRow(cost.rows(), -1);
    for (int c = 0; c < static_cast<int>(rowOfCol.size()); ++c)
        colOfRow[rowOfCol[c]] = c;
    return colOfRow;
}

} // namespace coil::vision
