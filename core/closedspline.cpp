// SPDX-License-Identifier: BSD-3-Clause
#include "closedspline.h"

#include "format.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>

namespace coil {

namespace {

// 5-point Gauss–Legendre on [−1, 1]. On 1/16 of a cubic segment the speed is so smooth
// that this is exact to ~1e-13 of the segment length.
constexpr double kGaussX[5] = {-0.9061798459386640, -0.5384693101056831, 0.0,
                               0.5384693101056831, 0.9061798459386640};
constexpr double kGaussW[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889,
                               0.4786286704993665, 0.2369268850561891};
constexpr int kSubSteps = 16;

/// Solves the cyclic tridiagonal system sub(i) x(i−1) + diag(i) x(i) + sup(i) x(i+1) = rhs(i),
/// indices modulo n, for three right-hand sides at once (Sherman–Morrison on Thomas).
Eigen::MatrixX3d solveCyclic(const Eigen::VectorXd &sub, const Eigen::VectorXd &diag,
                             const Eigen::VectorXd &sup, const Eigen::MatrixX3d &rhs)
{
    const Eigen::Index n = diag.size();
    const double gamma = -diag(0);
    Eigen::VectorXd b = diag;
    b(0) -= gamma;
    b(n - 1) -= sup(n - 1) * sub(0) / gamma;

    Eigen::MatrixX4d x(n, 4); // three right-hand sides and the correction vector u
    x.leftCols<3>() = rhs;
    x.col(3).setZero();
    x(0, 3) = gamma;
    x(n - 1, 3) = sup(n - 1);

    Eigen::VectorXd c(n);
    c(0) = sup(0) / b(0);
    x.row(0) /= b(0);
    for (Eigen::Index i = 1; i < n; ++i) {
        const double m = b(i) - sub(i) * c(i - 1);
        c(i) = sup(i) / m;
        x.row(i) = (x.row(i) - sub(i) * x.row(i - 1)) / m;
    }
    for (Eigen::Index i = n - 2; i >= 0; --i)
        x.row(i) -= c(i) * x.row(i + 1);

    const Eigen::RowVector3d factor = (x.block<1, 3>(0, 0) + sub(0) * x.block<1, 3>(n - 1, 0) / gamma)
                                      / (1.0 + x(0, 3) + sub(0) * x(n - 1, 3) / gamma);
    return x.leftCols<3>() - x.col(3) * factor;
}

} // namespace

Status checkLandmarkGeometry(std::span<const Eigen::Vector3d> p)
{
    const std::size_t n = p.size();
    double meanSpacingMm = 0.0;
    for (std::size_t i = 0; i < n; ++i)
        meanSpacingMm += (p[(i + 1) % n] - p[i]).norm() / double(n);
    // Two landmarks closer than 1 % of the mean spacing are one point placed twice, not a
    // curve: the spline would turn on the spot between them.
    const double coincidentMm = std::max(1e-6, 0.01 * meanSpacingMm);
    for (std::size_t i = 0; i < n; ++i) {
        const std::size_t j = (i + 1) % n;
        const double d = (p[j] - p[i]).norm();
        if (d >= coincidentMm)
            continue;
        if (j == 0)
            return Error{format("the last landmark ({}) repeats the first ({} mm apart): a closed curve "
                                "lists each point once", n, d)};
        return Error{format("landmarks {} and {} are at the same place ({} mm apart, where landmarks are {} mm "
                            "apart on average): a point placed twice?", i + 1, j + 1, d, meanSpacingMm)};
    }
    // Landmarks on (or almost on) a line have no inside: the closed spline through them
    // doubles back on itself at both ends and overshoots. Measure how far they stray from
    // their principal axis against how long they are along it.
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (const auto &q : p)
        centroid += q / double(n);
    Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
    for (const auto &q : p)
        scatter += (q - centroid) * (q - centroid).transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(scatter);
    const Eigen::Vector3d axis = eigen.eigenvectors().col(2);
    double lo = std::numeric_limits<double>::infinity(), hi = -lo, offAxisMm = 0.0;
    for (const auto &q : p) {
        const double along = (q - centroid).dot(axis);
        lo = std::min(lo, along);
        hi = std::max(hi, along);
        offAxisMm = std::max(offAxisMm, ((q - centroid) - along * axis).norm());
    }
    constexpr double kMinWidthOfLength = 0.05;
    if (offAxisMm < kMinWidthOfLength * (hi - lo))
        return Error{format("the {} landmarks lie on a line (at most {} mm from it along {} mm): a closed path "
                            "needs landmarks around the annulus, at least {}% as wide as long",
                            n, offAxisMm, hi - lo, 100 * kMinWidthOfLength)};
    return {};
}

Result<KnotSpacing> parseKnotSpacing(std::string_view name)
{
    if (name == "uniform")
        return KnotSpacing::Uniform;
    if (name == "chord")
        return KnotSpacing::ChordLength;
    if (name == "centripetal")
        return KnotSpacing::Centripetal;
    return Error{format("knot spacing {} is not one of uniform, chord, centripetal", quote(name, '\''))};
}

Result<ClosedSpline> ClosedSpline::fit(std::span<const Eigen::Vector3d> p, KnotSpacing spacing)
{
    const std::size_t n = p.size();
    if (n < 3)
        return Error{format("a closed curve needs at least 3 landmarks, got {}", n)};
    for (std::size_t i = 0; i < n; ++i) {
        if (!p[i].allFinite())
            return Error{format("landmark {} is not a finite point", i + 1)};
        if (p[i].cwiseAbs().maxCoeff() > kMaxLandmarkCoordinateMm)
            return Error{format("landmark {} ({}, {}, {}) mm is beyond ±{} mm: not a coordinate in mm", i + 1,
                                p[i].x(), p[i].y(), p[i].z(), kMaxLandmarkCoordinateMm)};
    }
    if (auto ok = checkLandmarkGeometry(p); !ok)
        return Error{ok.error()};

    ClosedSpline spline;
    spline.m_knots.resize(n + 1);
    spline.m_knots[0] = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        const double chord = (p[(i + 1) % n] - p[i]).norm();
        const double step = spacing == KnotSpacing::Uniform       ? 1.0
                            : spacing == KnotSpacing::ChordLength ? chord
                                                                  : std::sqrt(chord);
        spline.m_knots[i + 1] = spline.m_knots[i] + step;
    }

    // Second derivatives M_i from the periodic C² conditions:
    // h_{i−1} M_{i−1} + 2 (h_{i−1} + h_i) M_i + h_i M_{i+1} = 6 (δ_i − δ_{i−1}).
    const auto ni = Eigen::Index(n);
    Eigen::VectorXd h(ni), sub(ni), diag(ni), sup(ni);
    Eigen::MatrixX3d slope(ni, 3), rhs(ni, 3);
    for (Eigen::Index i = 0; i < ni; ++i) {
        h(i) = spline.m_knots[i + 1] - spline.m_knots[i];
        slope.row(i) = (p[(i + 1) % n] - p[i]).transpose() / h(i);
    }
    for (Eigen::Index i = 0; i < ni; ++i) {
        const Eigen::Index prev = (i + ni - 1) % ni;
        sub(i) = h(prev);
        diag(i) = 2.0 * (h(prev) + h(i));
        sup(i) = h(i);
        rhs.row(i) = 6.0 * (slope.row(i) - slope.row(prev));
    }
    const Eigen::MatrixX3d m = solveCyclic(sub, diag, sup, rhs);

    spline.m_segments.resize(n);
    spline.m_segmentStartMm.assign(n + 1, 0.0);
    for (Eigen::Index i = 0; i < ni; ++i) {
        Segment &s = spline.m_segments[i];
        const Eigen::Vector3d mi = m.row(i).transpose();
        const Eigen::Vector3d mj = m.row((i + 1) % ni).transpose();
        s.h = h(i);
        s.c0 = p[i];
        s.c1 = slope.row(i).transpose() - h(i) * (2.0 * mi + mj) / 6.0;
        s.c2 = mi / 2.0;
        s.c3 = (mj - mi) / (6.0 * h(i));
        s.cumulativeMm[0] = 0.0;
        for (int k = 0; k <= kSubSteps; ++k)
            s.speedMm[k] = spline.speed(s, s.h * k / kSubSteps);
        for (int k = 0; k < kSubSteps; ++k) {
            const double u0 = s.h * k / kSubSteps;
            const double u1 = s.h * (k + 1) / kSubSteps;
            s.cumulativeMm[k + 1] = s.cumulativeMm[k] + spline.lengthBetween(s, u0, u1);
        }
        spline.m_segmentStartMm[i + 1] = spline.m_segmentStartMm[i] + s.cumulativeMm[kSubSteps];
    }
    if (!std::isfinite(spline.lengthMm()) || !(spline.lengthMm() > 0.0))
        return Error{format("the curve through the landmarks has no finite length ({} mm)", spline.lengthMm())};
    return spline;
}

int ClosedSpline::segmentAt(double &t) const
{
    t = std::fmod(t, period());
    if (t < 0.0)
        t += period();
    const auto it = std::upper_bound(m_knots.begin(), m_knots.end(), t);
    const int i = std::clamp(int(it - m_knots.begin()) - 1, 0, int(m_segments.size()) - 1);
    t -= m_knots[i];
    return i;
}

Eigen::Vector3d ClosedSpline::pointMm(double t) const
{
    const Segment &s = m_segments[segmentAt(t)];
    return s.c0 + t * (s.c1 + t * (s.c2 + t * s.c3));
}

Eigen::Vector3d ClosedSpline::derivativeMm(double t) const
{
    const Segment &s = m_segments[segmentAt(t)];
    return s.c1 + t * (2.0 * s.c2 + t * 3.0 * s.c3);
}

double ClosedSpline::speed(const Segment &s, double u) const
{
    return (s.c1 + u * (2.0 * s.c2 + u * 3.0 * s.c3)).norm();
}

double ClosedSpline::lengthBetween(const Segment &s, double u0, double u1) const
{
    const double mid = 0.5 * (u0 + u1);
    const double half = 0.5 * (u1 - u0);
    double sum = 0.0;
    for (int k = 0; k < 5; ++k)
        sum += kGaussW[k] * speed(s, mid + half * kGaussX[k]);
    return sum * half;
}

Result<std::vector<Eigen::Vector3d>> ClosedSpline::resample(int count) const
{
    if (count < 3)
        return Error{format("a resampled closed path needs at least 3 points, got {}", count)};
    std::vector<Eigen::Vector3d> out;
    out.reserve(count);
    const double total = lengthMm();
    std::size_t seg = 0;
    for (int k = 0; k < count; ++k) {
        const double target = total * k / count;
        while (seg + 1 < m_segments.size() && m_segmentStartMm[seg + 1] <= target)
            ++seg;
        const Segment &s = m_segments[seg];
        const double local = target - m_segmentStartMm[seg];
        const auto sub = std::upper_bound(s.cumulativeMm.begin() + 1, s.cumulativeMm.end(), local);
        const int j = std::clamp(int(sub - s.cumulativeMm.begin()) - 1, 0, kSubSteps - 1);

        // Newton on L(u) = local within the sub-step [ua, ub]; a step that would leave the
        // bracket bisects instead. The first guess is the cubic Hermite interpolant of the
        // inverse u(L), whose slopes at the ends are 1/speed: good to ~1e-8 mm, so one
        // Newton step usually finishes.
        double ua = s.h * j / kSubSteps;
        double ub = s.h * (j + 1) / kSubSteps;
        const double la = s.cumulativeMm[j];
        const double span = s.cumulativeMm[j + 1] - la;
        double u = ua;
        if (span > 0.0 && s.speedMm[j] > 0.0 && s.speedMm[j + 1] > 0.0) {
            const double x = (local - la) / span;
            const double x2 = x * x, x3 = x2 * x;
            u = (2 * x3 - 3 * x2 + 1) * ua + (x3 - 2 * x2 + x) * span / s.speedMm[j]
                + (-2 * x3 + 3 * x2) * ub + (x3 - x2) * span / s.speedMm[j + 1];
            u = std::clamp(u, ua, ub);
        } else if (span > 0.0) {
            u = ua + (ub - ua) * (local - la) / span;
        }
        for (int iter = 0; iter < 30; ++iter) {
            const double f = la + lengthBetween(s, s.h * j / kSubSteps, u) - local;
            if (std::abs(f) < 1e-12)
                break;
            if (f > 0.0)
                ub = u;
            else
                ua = u;
            const double v = speed(s, u);
            double next = v > 0.0 ? u - f / v : 0.5 * (ua + ub);
            if (!(next > ua && next < ub))
                next = 0.5 * (ua + ub);
            u = next;
            // Newton converges quadratically here: from a residual below 1e-8 mm this last
            // step lands within ~1e-15 mm, so the check would cost an integral for nothing.
            if (std::abs(f) < 1e-8 && v > 0.0)
                break;
        }
        out.push_back(s.c0 + u * (s.c1 + u * (s.c2 + u * s.c3)));
    }
    return out;
}

Result<double> ClosedSpline::chordDeviationMm(int count) const
{
    constexpr int kBetween = 8;
    if (count < 3 || count > std::numeric_limits<int>::max() / kBetween)
        return Error{format("a resampled closed path needs from 3 to {} points, got {}",
                            std::numeric_limits<int>::max() / kBetween, count)};
    // Points equally spaced in arc length at kBetween times the density: every kBetween-th
    // is a path point, those between lie on the curve between two path points.
    const auto fine = resample(count * kBetween);
    if (!fine)
        return Error{fine.error()};
    const auto &f = fine.value();
    double worst = 0.0;
    for (std::size_t j = 0; j < std::size_t(count); ++j) {
        const Eigen::Vector3d a = f[j * kBetween];
        const Eigen::Vector3d b = f[(j + 1) * kBetween % f.size()];
        const Eigen::Vector3d ab = b - a;
        const double ab2 = ab.squaredNorm();
        for (int m = 1; m < kBetween; ++m) {
            const Eigen::Vector3d q = f[j * kBetween + std::size_t(m)];
            const double t = ab2 > 0.0 ? std::clamp((q - a).dot(ab) / ab2, 0.0, 1.0) : 0.0;
            worst = std::max(worst, (a + t * ab - q).norm());
        }
    }
    return worst;
}

PathSpacing closedPathSpacing(std::span<const Eigen::Vector3d> points)
{
    PathSpacing spacing;
    if (points.size() < 2)
        return spacing;
    spacing.minSpacingMm = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < points.size(); ++i) {
        const double d = (points[(i + 1) % points.size()] - points[i]).norm();
        spacing.perimeterMm += d;
        spacing.minSpacingMm = std::min(spacing.minSpacingMm, d);
        spacing.maxSpacingMm = std::max(spacing.maxSpacingMm, d);
    }
    return spacing;
}

} // namespace coil
