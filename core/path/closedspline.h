// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "core/result.h"

#include <Eigen/Core>

#include <span>
#include <string_view>
#include <vector>

namespace coil {

/// How the spline's parameter advances from one landmark to the next.
enum class KnotSpacing {
    Uniform,     ///< one unit per landmark, as 3D Slicer's closed curve (the default)
    ChordLength, ///< the distance between landmarks
    Centripetal, ///< the square root of that distance
};

/// "uniform", "chord" or "centripetal".
Result<KnotSpacing> parseKnotSpacing(std::string_view name);

/// A landmark coordinate beyond ±100 m is a unit or typing mistake (and would overflow).
inline constexpr double kMaxLandmarkCoordinateMm = 1.0e5;

/// The shape checks a closed curve's landmarks must pass: no two consecutive ones (the last
/// and the first included) closer than 1 % of their mean spacing, and not all on a line (at
/// least 5 % as wide as long). The error says which landmarks and by how much.
Status checkLandmarkGeometry(std::span<const Eigen::Vector3d> landmarksMm);

/// A closed, C²-continuous cubic spline through landmarks: the periodic cubic interpolant
/// on the chosen knots (the curve of scipy's CubicSpline(t, P + [P0], bc_type='periodic')).
/// A closed curve of N landmarks has N segments, the seam from the last landmark back to
/// the first included. Coordinates in mm, in whatever frame the landmarks are.
class ClosedSpline {
public:
    /// At least three landmarks, all finite and within ±kMaxLandmarkCoordinateMm, that pass
    /// checkLandmarkGeometry.
    static Result<ClosedSpline> fit(std::span<const Eigen::Vector3d> landmarksMm,
                                    KnotSpacing spacing = KnotSpacing::Uniform);

    /// Knot values t0 = 0 < t1 < … < tN = period.
    const std::vector<double> &knots() const { return m_knots; }
    double period() const { return m_knots.back(); }

    /// The curve at parameter t, taken modulo the period.
    Eigen::Vector3d pointMm(double t) const;
    Eigen::Vector3d derivativeMm(double t) const;

    /// Arc length of the whole closed curve, within 1e-9 mm of the exact integral of |S'|
    /// (see parameterAtLengthMm).
    double lengthMm() const { return m_lengthMm; }

    /// The parameter t in [0, period) at which the arc length from t = 0 is `arcLengthMm`
    /// (taken modulo the length). The arc length is integrated adaptively: each segment cut
    /// into quarters and where |S'| has a minimum (so that a cusp is an interval's end), then
    /// 8-point Gauss–Legendre halved until the halves agree with the whole to 1e-14 of their
    /// length or 1e-15 mm; the inverse is Newton, bracketed, on that table. Length and inverse
    /// are within 1e-9 mm of the exact arc length on any curve fit accepts up to 1e5 mm long
    /// (beyond, within ~1e-14 of the length), hard bends, near-cusps and cusps included.
    double parameterAtLengthMm(double arcLengthMm) const;

    /// `count` ≥ 3 points equally spaced in arc length, the first on the first landmark,
    /// the spacing from the last back to the first the same as every other.
    Result<std::vector<Eigen::Vector3d>> resample(int count) const;

    /// How far the curve strays from the closed polyline through resample(count): the
    /// largest distance of a curve point from the chord it lies between (sampled at 8
    /// points a chord). A path of too few points cuts the annulus short by this much.
    Result<double> chordDeviationMm(int count) const;

private:
    ClosedSpline() = default;

    struct Segment {
        Eigen::Vector3d c0, c1, c2, c3; ///< S(u) = c0 + c1 u + c2 u² + c3 u³, u = t − t_i
        double h = 0.0;
    };
    /// One interval [u0, u1] of a segment on which the 8-point rule is known accurate: the
    /// cumulative arc-length table, in order along the curve.
    struct Piece {
        int segment = 0;
        double u0 = 0.0, u1 = 0.0;
        double startMm = 0.0, endMm = 0.0; ///< arc length from t = 0 at u0 and u1
        double speed0 = 0.0, speed1 = 0.0; ///< |S'| at u0 and u1
    };

    int segmentAt(double &t) const;
    static double speed(const Segment &segment, double u);
    static double gauss8(const Segment &segment, double u0, double u1);
    void integrateSegment(int index, long double &runningMm);
    /// Local parameter u in piece p at which the arc length from t = 0 is `arcLengthMm`.
    double inversePiece(const Piece &p, double arcLengthMm) const;

    std::vector<double> m_knots;
    std::vector<Segment> m_segments;
    std::vector<Piece> m_pieces;
    double m_lengthMm = 0.0;
};

/// Spacing figures of a closed polyline (the seam included), for summaries.
struct PathSpacing {
    double perimeterMm = 0.0;
    double minSpacingMm = 0.0;
    double maxSpacingMm = 0.0;
};
PathSpacing closedPathSpacing(std::span<const Eigen::Vector3d> pointsMm);

} // namespace coil
