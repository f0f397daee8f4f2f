// SPDX-License-Identifier: BSD-3-Clause
#include "anchormatching.h"

#include "assignment.h"

#include <algorithm>
#include <cmath>

namespace coil::vision {

std::vector<int> matchAnchorsToTargets(const std::vector<cv::Point2d> &anchorsMm,
                                       const std::vector<cv::Point2d> &targetsMm, MatchRule rule,
                                       int anchorsPerTarget, double maxDistanceMm)
{
    const int anchors = static_cast<int>(anchorsMm.size());
    const int targets = static_cast<int>(targetsMm.size());
    std::vector<int> targetOf(anchors, -1);
    if (anchors == 0 || targets == 0)
        return targetOf;

    if (rule == MatchRule::NearestTarget) {
        for (int a = 0; a < anchors; ++a) {
            double best = maxDistanceMm;
            for (int t = 0; t < targets; ++t) {
                const double d = cv::norm(anchorsMm[a] - targetsMm[t]);
                if (d <= best) {
                    best = d;
                    targetOf[a] = t;
                }
            }
        }
        return targetOf;
    }

    // Columns: each target once per anchor it may take, then one private "unmatched" column
    // per anchor costing maxDistanceMm. A pair farther than that, or another anchor's private
    // column, costs more than leaving every anchor unmatched, so the optimum never uses one.
    const int capacity = std::max(1, std::min(anchorsPerTarget, anchors));
    const int slots = targets * capacity;
    const double forbidden = (maxDistanceMm + 1.0) * (anchors + 1) * 2.0;
    Eigen::MatrixXd cost = Eigen::MatrixXd::Constant(anchors, slots + anchors, forbidden);
    for (int a = 0; a < anchors; ++a) {
        for (int t = 0; t < targets; ++t) {
            const double d = cv::norm(anchorsMm[a] - targetsMm[t]);
            if (d <= maxDistanceMm) {
                for (int k = 0; k < capacity; ++k)
                    cost(a, t * capacity + k) = d;
            }
        }
        cost(a, slots + a) = maxDistanceMm;
    }
    const std::vector<int> column = solveAssignment(cost);
    for (int a = 0; a < anchors; ++a) {
        if (column[a] >= 0 && column[a] < slots)
            targetOf[a] = column[a] / capacity;
    }
    return targetOf;
}

} // namespace coil::vision
