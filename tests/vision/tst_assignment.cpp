// SPDX-License-Identifier: BSD-3-Clause
#include "core/vision/anchormatching.h"
#include "core/vision/assignment.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

using namespace coil::vision;

namespace {

double totalCost(const Eigen::MatrixXd &cost, const std::vector<int> &colOfRow)
{
    double sum = 0;
    for (int r = 0; r < static_cast<int>(colOfRow.size()); ++r) {
        if (colOfRow[r] >= 0)
            sum += cost(r, colOfRow[r]);
    }
    return sum;
}

// The least cost over every way of giving min(rows, cols) rows distinct columns.
double bruteForce(const Eigen::MatrixXd &cost)
{
    const bool wide = cost.rows() <= cost.cols();
    const Eigen::MatrixXd c = wide ? cost : Eigen::MatrixXd(cost.transpose());
    std::vector<int> cols(c.cols());
    std::iota(cols.begin(), cols.end(), 0);
    double best = std::numeric_limits<double>::infinity();
    // Every permutation of the columns; the first `rows` of each are an assignment.
    do {
        double sum = 0;
        for (int r = 0; r < c.rows(); ++r)
            sum += c(r, cols[r]);
        best = std::min(best, sum);
    } while (std::next_permutation(cols.begin(), cols.end()));
    return best;
}

// Distinct columns for the rows, and as many assigned rows as possible.
void expectValid(const Eigen::MatrixXd &cost, const std::vector<int> &colOfRow)
{
    ASSERT_EQ(static_cast<int>(colOfRow.size()), cost.rows());
    std::vector<int> used;
    for (const int c : colOfRow) {
        if (c < 0)
            continue;
        ASSERT_LT(c, cost.cols());
        used.push_back(c);
    }
    std::sort(used.begin(), used.end());
    EXPECT_EQ(std::adjacent_find(used.begin(), used.end()), used.end());
    EXPECT_EQ(static_cast<long>(used.size()), std::min(cost.rows(), cost.cols()));
}

} // namespace

TEST(Assignment, MatchesBruteForceOnRandomSquareMatrices)
{
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<double> value(0, 10);
    std::uniform_int_distribution<int> small(0, 3);
    for (int n = 1; n <= 7; ++n) {
        for (int trial = 0; trial < 40; ++trial) {
            Eigen::MatrixXd cost(n, n);
            for (int r = 0; r < n; ++r) {
                for (int c = 0; c < n; ++c)
                    // Half the trials on small integers: many ties.
                    cost(r, c) = trial % 2 ? value(rng) : small(rng);
            }
            const auto colOfRow = solveAssignment(cost);
            expectValid(cost, colOfRow);
            EXPECT_NEAR(totalCost(cost, colOfRow), bruteForce(cost), 1e-9) << "n " << n << " trial " << trial;
        }
    }
}

TEST(Assignment, MatchesBruteForceOnRectangularMatrices)
{
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> value(-5, 5);
    for (int rows = 1; rows <= 7; ++rows) {
        for (int cols = 1; cols <= 7; ++cols) {
            if (rows == cols)
                continue;
            for (int trial = 0; trial < 10; ++trial) {
                Eigen::MatrixXd cost(rows, cols);
                for (int r = 0; r < rows; ++r) {
                    for (int c = 0; c < cols; ++c)
                        cost(r, c) = value(rng);
                }
                const auto colOfRow = solveAssignment(cost);
                expectValid(cost, colOfRow);
                EXPECT_NEAR(totalCost(cost, colOfRow), bruteForce(cost), 1e-9) << rows << "x" << cols;
            }
        }
    }
}

TEST(Assignment, EmptyAndDegenerate)
{
    EXPECT_TRUE(solveAssignment(Eigen::MatrixXd(0, 3)).empty());
    EXPECT_EQ(solveAssignment(Eigen::MatrixXd(2, 0)), (std::vector<int>{-1, -1}));
    EXPECT_EQ(solveAssignment(Eigen::MatrixXd::Constant(1, 1, 3.0)), std::vector<int>{0});
    // The greedy choice (row 0 takes its cheapest column) is wrong here.
    Eigen::MatrixXd cost(2, 2);
    cost << 1, 2, 1, 100;
    EXPECT_EQ(solveAssignment(cost), (std::vector<int>{1, 0}));
}

TEST(AnchorMatching, NearestTargetLetsAnchorsShareATarget)
{
    const std::vector<cv::Point2d> targets{{0, 0}, {20, 0}};
    const std::vector<cv::Point2d> anchors{{1, 0}, {-1, 0.5}, {0, 2}, {19, 1}, {40, 0}};
    const auto nearest = matchAnchorsToTargets(anchors, targets, MatchRule::NearestTarget, 1, 5.0);
    EXPECT_EQ(nearest, (std::vector<int>{0, 0, 0, 1, -1}));
    // Unlimited capacity makes the optimal assignment the nearest rule.
    EXPECT_EQ(matchAnchorsToTargets(anchors, targets, MatchRule::OptimalAssignment, 5, 5.0), nearest);
}

TEST(AnchorMatching, OneToOneChargesEachTargetOnce)
{
    // Anchor 0 is nearest to target 0, but anchor 1 has no other target within reach: the
    // optimum gives target 0 to anchor 1 and target 1 to anchor 0.
    const std::vector<cv::Point2d> targets{{0, 0}, {4, 0}};
    const std::vector<cv::Point2d> anchors{{1.5, 0}, {-1, 0}};
    EXPECT_EQ(matchAnchorsToTargets(anchors, targets, MatchRule::NearestTarget, 1, 3.0), (std::vector<int>{0, 0}));
    EXPECT_EQ(matchAnchorsToTargets(anchors, targets, MatchRule::OptimalAssignment, 1, 3.0), (std::vector<int>{1, 0}));

    // More anchors than targets: the far one is left out, and so is any beyond the distance.
    const std::vector<cv::Point2d> three{{0.5, 0}, {0, 2.5}, {3.5, 0}};
    EXPECT_EQ(matchAnchorsToTargets(three, targets, MatchRule::OptimalAssignment, 1, 3.0), (std::vector<int>{0, -1, 1}));
    EXPECT_EQ(matchAnchorsToTargets(three, targets, MatchRule::OptimalAssignment, 1, 0.2), (std::vector<int>{-1, -1, -1}));
    EXPECT_EQ(matchAnchorsToTargets({}, targets, MatchRule::OptimalAssignment, 1, 3.0), std::vector<int>{});
    EXPECT_EQ(matchAnchorsToTargets(three, {}, MatchRule::NearestTarget, 1, 3.0), (std::vector<int>{-1, -1, -1}));
}

TEST(AnchorMatching, CapacityMatchesBruteForce)
{
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> coordinate(0, 10);
    for (int trial = 0; trial < 200; ++trial) {
        const int anchors = 1 + trial % 6, targets = 1 + (trial / 6) % 3, capacity = 1 + trial % 2;
        std::vector<cv::Point2d> a(anchors), t(targets);
        for (auto &p : a)
            p = {coordinate(rng), coordinate(rng)};
        for (auto &p : t)
            p = {coordinate(rng), coordinate(rng)};
        const double maxDistance = 6.0;
        const auto got = matchAnchorsToTargets(a, t, MatchRule::OptimalAssignment, capacity, maxDistance);

        // Every choice of target-or-none per anchor within capacity and distance, each
        // unmatched anchor costing maxDistance.
        auto cost = [&](const std::vector<int> &choice) {
            std::vector<int> load(targets, 0);
            double sum = 0;
            for (int i = 0; i < anchors; ++i) {
                if (choice[i] < 0) {
                    sum += maxDistance;
                    continue;
                }
                const double d = cv::norm(a[i] - t[choice[i]]);
                if (d > maxDistance || ++load[choice[i]] > capacity)
                    return std::numeric_limits<double>::infinity();
                sum += d;
            }
            return sum;
        };
        double best = std::numeric_limits<double>::infinity();
        std::vector<int> choice(anchors, -1);
        while (true) {
            best = std::min(best, cost(choice));
            int i = 0;
            while (i < anchors && ++choice[i] == targets)
                choice[i++] = -1;
            if (i == anchors)
                break;
        }
        EXPECT_NEAR(cost(got), best, 1e-9) << "trial " << trial;
    }
}
