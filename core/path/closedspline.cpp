// SPDX-License-Identifier: BSD-3-Clause
#include "core/path/closedspline.h"

#include "core/format.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace coil {

namespace {

// 8-point Gauss–Legendre on [−1, 1] (exact for polynomials of degree 15).
constexpr double kGaussX[4] = {0.1834346424956498049, 0.5255324099163289858, 0.7966664774136267396,
                               0.9602898564975362317};
constexpr double kGaussW[4] = {0.3626837833783619830, 0.3137066458778872873, 0.2223810344533744705,
                               0.1012285362903762592};

// The arc-length table: each segment starts as kStartIntervals equal intervals; an interval
// whose 8-point value differs from the sum of its halves' by more than kRelativeTolerance of
// that sum (or kAbsoluteToleranceMm) is halved again, down to kMaxDepth halvings. The halves
// of an accepted interval are the table's pieces. The 8-point rule's error shrinks by 2^16 a
// halving where |S'| is smooth, so a piece is good to about 1/65536 of the difference
// accepted: the difference alone bounds the table to 1e-14 of the length, 1e-9 mm on a
// 1e5 mm curve. The relative tolerance is ~3 times the rounding noise of that difference
// (15 speeds of ~1e-16 relative error each), so halving always ends where |S'| is smooth;
// where it is not (a cusp: |S'| ≈ |S''| |u − u*|, whose relative error no halving shrinks)
// the absolute tolerance ends it after ~27 halvings, on an interval of ~1e-8 of the segment.
constexpr int kStartIntervals = 4;
constexpr double kRelativeTolerance = 1e-14;
constexpr double kAbsoluteToleranceMm = 1e-15;
constexpr int kMaxDepth = 48;
// The inverse's Newton iteration stops at a residual of kNewtonToleranceMm (or the rounding
// of the arc length itself, on very long curves).
constexpr double kNewtonToleranceMm = 1e-12;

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

/// Real roots of a + b x + c x² strictly inside (lo, hi), ascending.
int quadraticRootsIn(double a, double b, double c, double lo, double hi, double roots[2])
{
    int count = 0;
    auto keep = [&](double x) {
        if (x > lo && x < hi && (count == 0 || x > roots[0]))
            roots[count++] = x;
    };
    if (c == 0.0) {
        if (b != 0.0)
            keep(-a / b);
        return count;
    }
    const double disc = b * b - 4.0 * a * c;
    if (disc < 0.0)
        return 0;
    // The stable pair of formulas: no cancellation between b and the root of the discriminant.
    const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
    double x1 = q / c, x2 = q != 0.0 ? a / q : x1;
    if (x1 > x2)
        std::swap(x1, x2);
    keep(x1);
    keep(x2);
    return count;
}

/// Where |S'(u)|² has a local minimum inside (0, h): the roots of its derivative
/// 2 S'·S'' = 2 (p0 + p1 u + p2 u² + p3 u³) at which that cubic turns from negative to
/// positive, found on the intervals where the cubic is monotone (between the roots of its
/// derivative) by Newton kept inside a bracket. A cusp (S' = 0) is such a minimum.
int speedMinimaIn(const Eigen::Vector3d &c1, const Eigen::Vector3d &c2, const Eigen::Vector3d &c3, double h,
                  double minima[2])
{
    const double p0 = 2.0 * c1.dot(c2);
    const double p1 = 6.0 * c1.dot(c3) + 4.0 * c2.squaredNorm();
    const double p2 = 18.0 * c2.dot(c3);
    const double p3 = 18.0 * c3.squaredNorm();
    auto p = [&](double u) { return p0 + u * (p1 + u * (p2 + u * p3)); };
    auto dp = [&](double u) { return p1 + u * (2.0 * p2 + u * 3.0 * p3); };
    double breaks[4] = {0.0};
    const int turns = quadraticRootsIn(p1, 2.0 * p2, 3.0 * p3, 0.0, h, breaks + 1);
    breaks[turns + 1] = h;
    int count = 0;
    for (int k = 0; k <= turns; ++k) {
        double lo = breaks[k], hi = breaks[k + 1];
        if (!(p(lo) < 0.0 && p(hi) > 0.0))
            continue;
        double u = 0.5 * (lo + hi);
        for (int iter = 0; iter < 100; ++iter) {
            const double f = p(u);
            if (f == 0.0)
                break;
            (f < 0.0 ? lo : hi) = u;
            const double slope = dp(u);
            double next = slope > 0.0 ? u - f / slope : 0.5 * (lo + hi);
            if (!(next > lo && next < hi))
                next = 0.5 * (lo + hi);
            if (next == u || !(lo < next && next < hi))
                break;
            u = next;
        }
        if (count < 2)
            minima[count++] = u;
    }
    return count;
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
    for (Eigen::Index i = 0; i < ni; ++i) {
        Segment &s = spline.m_segments[i];
        const Eigen::Vector3d mi = m.row(i).transpose();
        const Eigen::Vector3d mj = m.row((i + 1) % ni).transpose();
        s.h = h(i);
        s.c0 = p[i];
        s.c1 = slope.row(i).transpose() - h(i) * (2.0 * mi + mj) / 6.0;
        s.c2 = mi / 2.0;
        s.c3 = (mj - mi) / (6.0 * h(i));
    }
    spline.m_pieces.reserve(n * 2 * kStartIntervals);
    long double runningMm = 0.0L;
    for (int i = 0; i < int(n); ++i)
        spline.integrateSegment(i, runningMm);
    spline.m_lengthMm = double(runningMm);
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

double ClosedSpline::speed(const Segment &s, double u)
{
    return (s.c1 + u * (2.0 * s.c2 + u * 3.0 * s.c3)).norm();
}

double ClosedSpline::gauss8(const Segment &s, double u0, double u1)
{
    const double mid = 0.5 * (u0 + u1);
    const double half = 0.5 * (u1 - u0);
    double sum = 0.0;
    for (int k = 0; k < 4; ++k)
        sum += kGaussW[k] * (speed(s, mid - half * kGaussX[k]) + speed(s, mid + half * kGaussX[k]));
    return sum * half;
}

void ClosedSpline::integrateSegment(int index, long double &runningMm)
{
    const Segment &s = m_segments[std::size_t(index)];
    struct Interval {
        double u0, u1, wholeMm;
        int depth;
    };
    // The start intervals are the segment's quarters, cut again where |S'| has a minimum:
    // a cusp or near-cusp is a minimum of |S'|, and one inside an interval but between its
    // end and the outermost Gauss points of both the interval and its halves would be seen
    // by neither, the two agreeing on a wrong value. At the end of an interval it cannot
    // hide: the halving closes in on it.
    double cuts[kStartIntervals + 3];
    int cutCount = 0;
    double minima[2];
    const int minimumCount = speedMinimaIn(s.c1, s.c2, s.c3, s.h, minima);
    int nextMinimum = 0;
    for (int k = 0; k <= kStartIntervals; ++k) {
        const double u = k == kStartIntervals ? s.h : s.h * k / kStartIntervals;
        while (nextMinimum < minimumCount && minima[nextMinimum] <= u) {
            if (minima[nextMinimum] > cuts[cutCount - 1] && minima[nextMinimum] < u)
                cuts[cutCount++] = minima[nextMinimum];
            ++nextMinimum;
        }
        cuts[cutCount++] = u;
    }
    // Depth first, the left half on top: pieces come out in order along the segment. The
    // stack never holds more than the start intervals and one interval a level.
    std::array<Interval, kStartIntervals + 2 + kMaxDepth + 1> stack;
    int top = 0;
    for (int k = cutCount - 2; k >= 0; --k)
        stack[std::size_t(top++)] = {cuts[k], cuts[k + 1], gauss8(s, cuts[k], cuts[k + 1]), 0};
    double speedAtStart = speed(s, 0.0);
    auto emit = [&](double u0, double u1, double lengthMm) {
        Piece piece;
        piece.segment = index;
        piece.u0 = u0;
        piece.u1 = u1;
        piece.startMm = double(runningMm);
        runningMm += lengthMm;
        piece.endMm = double(runningMm);
        piece.speed0 = speedAtStart;
        piece.speed1 = speed(s, u1);
        speedAtStart = piece.speed1;
        m_pieces.push_back(piece);
    };
    while (top > 0) {
        const Interval interval = stack[std::size_t(--top)];
        const double mid = 0.5 * (interval.u0 + interval.u1);
        const double left = gauss8(s, interval.u0, mid);
        const double right = gauss8(s, mid, interval.u1);
        const double difference = std::abs(left + right - interval.wholeMm);
        const bool accepted = difference <= std::max(kAbsoluteToleranceMm, kRelativeTolerance * (left + right));
        // A depth of 48 halvings is ~1e-15 of the segment: the parameter's own resolution.
        if (accepted || interval.depth >= kMaxDepth || !(mid > interval.u0 && mid < interval.u1)) {
            emit(interval.u0, mid, left);
            emit(mid, interval.u1, right);
            continue;
        }
        stack[std::size_t(top++)] = {mid, interval.u1, right, interval.depth + 1};
        stack[std::size_t(top++)] = {interval.u0, mid, left, interval.depth + 1};
    }
}

double ClosedSpline::inversePiece(const Piece &p, double target) const
{
    const Segment &s = m_segments[std::size_t(p.segment)];
    double lo = p.u0, hi = p.u1;
    const double span = p.endMm - p.startMm;
    // First guess: the cubic Hermite interpolant of the inverse u(L), whose slopes at the
    // ends are 1/speed: good to ~1e-7 mm on a smooth piece, so one Newton step finishes.
    double u = lo;
    if (span > 0.0) {
        const double x = std::clamp((target - p.startMm) / span, 0.0, 1.0);
        if (p.speed0 > 0.0 && p.speed1 > 0.0) {
            const double x2 = x * x, x3 = x2 * x;
            u = (2 * x3 - 3 * x2 + 1) * lo + (x3 - 2 * x2 + x) * span / p.speed0 + (-2 * x3 + 3 * x2) * hi
                + (x3 - x2) * span / p.speed1;
        } else {
            u = lo + (hi - lo) * x;
        }
        u = std::clamp(u, lo, hi);
    }
    const double tolerance = std::max(kNewtonToleranceMm, 8.0 * std::numeric_limits<double>::epsilon() * target);
    // Newton on L(u) = target, bracketed: L rises with u, so the residual's sign says which
    // side of the root u is on, and a step that would leave the bracket bisects instead.
    for (int iter = 0; iter < 200; ++iter) {
        const double f = (p.startMm - target) + gauss8(s, p.u0, u);
        if (std::abs(f) <= tolerance)
            return u;
        if (f > 0.0)
            hi = u;
        else
            lo = u;
        const Eigen::Vector3d d1 = s.c1 + u * (2.0 * s.c2 + u * 3.0 * s.c3);
        const double v = d1.norm();
        if (v > 0.0) {
            const double next = u - f / v;
            if (next > lo && next < hi) {
                // What this step leaves is the next Taylor term, ½ |S'|' Δu²: if that is far
                // below the tolerance, the integral that would check it is not needed.
                const Eigen::Vector3d d2 = 2.0 * s.c2 + u * 6.0 * s.c3;
                const double dv = d1.dot(d2) / v;
                const double step = f / v;
                if (0.5 * std::abs(dv) * step * step <= 0.01 * tolerance)
                    return next;
                u = next;
                continue;
            }
        }
        const double mid = 0.5 * (lo + hi);
        if (!(mid > lo && mid < hi))
            return mid; // the bracket is two adjacent doubles
        u = mid;
    }
    return u;
}

double ClosedSpline::parameterAtLengthMm(double arcLengthMm) const
{
    if (!std::isfinite(arcLengthMm))
        return std::numeric_limits<double>::quiet_NaN();
    double target = std::fmod(arcLengthMm, m_lengthMm);
    if (target < 0.0)
        target += m_lengthMm;
    const auto it = std::upper_bound(m_pieces.begin(), m_pieces.end(), target,
                                     [](double s, const Piece &p) { return s < p.startMm; });
    const Piece &p = m_pieces[std::size_t(std::max<std::ptrdiff_t>(0, it - m_pieces.begin() - 1))];
    const double t = m_knots[std::size_t(p.segment)] + inversePiece(p, target);
    return t < period() ? t : t - period();
}

Result<std::vector<Eigen::Vector3d>> ClosedSpline::resample(int count) const
{
    if (count < 3)
        return Error{format("a resampled closed path needs at least 3 points, got {}", count)};
    std::vector<Eigen::Vector3d> out;
    out.reserve(std::size_t(count));
    const double total = lengthMm();
    std::size_t piece = 0;
    for (int k = 0; k < count; ++k) {
        const double target = total * k / count;
        while (piece + 1 < m_pieces.size() && m_pieces[piece + 1].startMm <= target)
            ++piece;
        const Piece &p = m_pieces[piece];
        const Segment &s = m_segments[std::size_t(p.segment)];
        const double u = inversePiece(p, target);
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
