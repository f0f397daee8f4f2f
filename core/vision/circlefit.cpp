// SPDX-License-Identifier: BSD-3-Clause
#include "circlefit.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <random>

namespace coil::vision {

namespace {

std::optional<CircleFit> circleThrough(cv::Point2d a, cv::Point2d b, cv::Point2d c)
{
    const double d = 2.0 * (a.x * (b.y - c.y) + b.x * (c.y - a.y) + c.x * (a.y - b.y));
    if (std::abs(d) < 1e-12)
        return std::nullopt;
    const double a2 = a.dot(a), b2 = b.dot(b), c2 = c.dot(c);
    CircleFit fit;
    fit.centre = {(a2 * (b.y - c.y) + b2 * (c.y - a.y) + c2 * (a.y - b.y)) / d,
                  (a2 * (c.x - b.x) + b2 * (a.x - c.x) + c2 * (b.x - a.x)) / d};
    fit.radius = cv::norm(a - fit.centre);
    return fit;
}

std::vector<int> inliersOf(const std::vector<cv::Point2d> &points, const CircleFit &circle,
                           double tolerance)
{
    std::vector<int> in;
    for (int i = 0; i < static_cast<int>(points.size()); ++i) {
        if (std::abs(cv::norm(points[i] - circle.centre) - circle.radius) <= tolerance)
            in.push_back(i);
    }
    return in;
}

// Gauss-Newton on the geometric residuals |p - centre| - radius (the radius held when
// fixedRadius).
CircleFit leastSquares(const std::vector<cv::Point2d> &points, const std::vector<int> &use,
                       CircleFit circle, bool fixedRadius)
{
    for (int iteration = 0; iteration < 10; ++iteration) {
        Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
        Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
        for (const int i : use) {
            const cv::Point2d d = points[i] - circle.centre;
            const double r = std::max(cv::norm(d), 1e-12);
            const Eigen::Vector3d j(-d.x / r, -d.y / r, -1.0);
            normal += j * j.transpose();
            rhs -= j * (r - circle.radius);
        }
        if (fixedRadius) {
            normal.row(2).setZero();
            normal.col(2).setZero();
            normal(2, 2) = 1;
            rhs(2) = 0;
        }
        const Eigen::Vector3d step = normal.ldlt().solve(rhs);
        if (!step.allFinite())
            break;
        circle.centre += cv::Point2d(step.x(), step.y());
        circle.radius += step.z();
        if (step.norm() < 1e-10)
            break;
    }
    return circle;
}

// Circles through point triples (free radius) or centres of the known radius through point
// pairs.
std::vector<CircleFit> candidatesFrom(const std::vector<cv::Point2d> &points, int i, int j, int k,
                                      std::optional<double> radius)
{
    if (!radius) {
        const auto c = circleThrough(points[i], points[j], points[k]);
        return c ? std::vector<CircleFit>{*c} : std::vector<CircleFit>{};
    }
    const cv::Point2d a = points[i], b = points[j];
    const double chord = cv::norm(b - a);
    if (chord < 1e-9 || chord > 2 * *radius)
        return {};
    const cv::Point2d mid = (a + b) / 2, normal = cv::Point2d(a.y - b.y, b.x - a.x) / chord;
    const double h = std::sqrt(*radius * *radius - chord * chord / 4);
    CircleFit one, two;
    one.centre = mid + h * normal;
    two.centre = mid - h * normal;
    one.radius = two.radius = *radius;
    return {one, two};
}

std::optional<CircleFit> fit(const std::vector<cv::Point2d> &points, double minRadius, double maxRadius,
                             double tolerance, std::optional<double> knownRadius)
{
    const int n = static_cast<int>(points.size());
    if (n < 6)
        return std::nullopt;
    // A fixed seed: the same photo gives the same numbers.
    std::mt19937 rng(20240611u);
    std::uniform_int_distribution<int> pick(0, n - 1);
    // MSAC: each point costs its squared residual, capped at the tolerance. A true rim's
    // points sit tightly on their circle, while a circle through a straight occluder edge and
    // part of the rim fits its points only loosely: counting inliers alone cannot tell the
    // two apart when they have about as many points.
    auto costOf = [&](const CircleFit &c) {
        double cost = 0;
        for (const auto &p : points) {
            const double r = std::abs(cv::norm(p - c.centre) - c.radius);
            cost += std::min(r * r, tolerance * tolerance);
        }
        return cost;
    };
    std::optional<CircleFit> best;
    double bestCost = std::numeric_limits<double>::infinity();
    for (int trial = 0; trial < 300; ++trial) {
        const int i = pick(rng), j = pick(rng), k = pick(rng);
        if (i == j || j == k || i == k)
            continue;
        for (const CircleFit &candidate : candidatesFrom(points, i, j, k, knownRadius)) {
            if (candidate.radius < minRadius || candidate.radius > maxRadius)
                continue;
            const double cost = costOf(candidate);
            if (cost < bestCost) {
                bestCost = cost;
                best = candidate;
            }
        }
    }
    if (!best)
        return std::nullopt;

    CircleFit circle = *best;
    double limit = tolerance;
    for (int round = 0; round < 3; ++round) {
        const std::vector<int> in = inliersOf(points, circle, limit);
        if (in.size() < 6)
            return std::nullopt;
        circle = leastSquares(points, in, circle, knownRadius.has_value());
        // Tighten to the spread of the rim's own points (3 robust sigmas), so that the ends
        // of an occluder's edge, where it meets the rim, do not pull the circle.
        std::vector<double> residuals;
        for (const int i : in)
            residuals.push_back(std::abs(cv::norm(points[i] - circle.centre) - circle.radius));
        std::nth_element(residuals.begin(), residuals.begin() + residuals.size() / 2, residuals.end());
        limit = std::clamp(3.0 * 1.4826 * residuals[residuals.size() / 2], 0.25 * tolerance, tolerance);
    }
    circle.inliers = static_cast<int>(inliersOf(points, circle, tolerance).size());
    if (circle.radius < minRadius || circle.radius > maxRadius)
        return std::nullopt;
    return circle;
}

} // namespace

std::optional<CircleFit> fitCircleRobust(const std::vector<cv::Point2d> &points, double minRadius,
                                         double maxRadius, double tolerance)
{
    return fit(points, minRadius, maxRadius, tolerance, std::nullopt);
}

std::optional<CircleFit> fitCircleOfRadius(const std::vector<cv::Point2d> &points, double radius,
                                           double tolerance)
{
    return fit(points, radius, radius, tolerance, radius);
}

} // namespace coil::vision
