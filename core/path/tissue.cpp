// SPDX-License-Identifier: BSD-3-Clause
#include "core/path/tissue.h"

#include "core/format.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace coil {

SweptSurface sweptSurface(std::span<const PlateObservation> observations)
{
    SweptSurface s;
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    std::size_t used = 0;
    for (const auto &o : observations) {
        if (o.originMm.allFinite() && o.normal.allFinite()) {
            normal += o.normal;
            sum += o.originMm;
            ++used;
        }
    }
    if (used == 0 || !(normal.norm() > 1e-9))
        return s;
    s.normal = normal.normalized();
    s.nearMm = -std::numeric_limits<double>::infinity();
    s.farMm = std::numeric_limits<double>::infinity();
    for (const auto &o : observations) {
        if (!o.originMm.allFinite() || !o.normal.allFinite())
            continue;
        const double h = s.normal.dot(o.originMm);
        s.nearMm = std::max(s.nearMm, h);
        s.farMm = std::min(s.farMm, h);
    }
    s.centreMm = sum / double(used);
    s.observedS = observations.back().timeS - observations.front().timeS;
    s.valid = true;
    return s;
}

SweptSurface shifted(SweptSurface tissue, const Eigen::Vector3d &byMm)
{
    const double along = tissue.normal.dot(byMm);
    tissue.nearMm += along;
    tissue.farMm += along;
    tissue.centreMm += byMm;
    return tissue;
}

double clearanceMm(const SweptSurface &tissue, const Eigen::Vector3d &pointMm)
{
    return tissue.normal.dot(pointMm) - tissue.nearMm;
}

ClearanceClass classifyClearance(double clearance, double marginMm)
{
    if (!(clearance >= 0.0))
        return ClearanceClass::Inside; // NaN counts as inside: never as clear
    return clearance < marginMm ? ClearanceClass::WithinMargin : ClearanceClass::Clear;
}

const char *toString(ClearanceClass c)
{
    switch (c) {
    case ClearanceClass::Clear: return "clear";
    case ClearanceClass::WithinMargin: return "within the margin";
    case ClearanceClass::Inside: return "inside the swept volume";
    }
    return "inside the swept volume";
}

namespace {

ClearanceFinding finding(std::size_t i, double c, std::span<const Eigen::Vector3d> pathMm,
                         std::span<const Eigen::Vector3d> landmarksMm)
{
    ClearanceFinding f{i, c, 0, false};
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < landmarksMm.size(); ++k) {
        const double d = (landmarksMm[k] - pathMm[i]).squaredNorm();
        if (d < best) {
            best = d;
            f.landmark = k;
            f.haveLandmark = true;
        }
    }
    return f;
}

std::string where(const ClearanceFinding &f)
{
    std::string s = format("point {}", f.point + 1);
    if (f.haveLandmark)
        s += format(" (nearest landmark {})", f.landmark + 1);
    const double c = std::round(f.clearanceMm * 10.0) / 10.0;
    if (f.clearanceMm >= 0.0)
        s += format(", {} mm clear", c);
    else
        s += format(", {} mm inside it", -c);
    return s;
}

} // namespace

PathClearance checkPathClearance(const SweptSurface &tissue, std::span<const Eigen::Vector3d> pathMm,
                                 std::span<const Eigen::Vector3d> landmarksMm, double marginMm)
{
    PathClearance r;
    r.marginMm = marginMm;
    r.minClearanceMm = std::numeric_limits<double>::infinity();
    std::size_t worst = 0;
    bool haveFirst = false;
    for (std::size_t i = 0; i < pathMm.size(); ++i) {
        const double c = clearanceMm(tissue, pathMm[i]);
        const ClearanceClass k = classifyClearance(c, marginMm);
        if (k != ClearanceClass::Clear) {
            ++r.tooClose;
            if (k == ClearanceClass::Inside)
                ++r.inside;
            if (!haveFirst) {
                r.first = finding(i, c, pathMm, landmarksMm);
                haveFirst = true;
            }
        }
        if (!(c >= r.minClearanceMm)) { // NaN is the worst
            r.minClearanceMm = c;
            worst = i;
        }
    }
    if (!pathMm.empty())
        r.worst = finding(worst, r.minClearanceMm, pathMm, landmarksMm);
    return r;
}

std::string describe(const PathClearance &c, std::size_t pathSize)
{
    if (c.clear())
        return format("every path point stands at least {} mm clear of the plate's swept volume "
                      "(the closest {} mm)",
                      c.marginMm, std::round(c.minClearanceMm * 10.0) / 10.0);
    std::string s = format("{} of {} path points come closer than {} mm to the plate's swept volume", c.tooClose,
                           pathSize, c.marginMm);
    if (c.inside > 0)
        s += format(" ({} inside it)", c.inside);
    s += ": the first is " + where(c.first);
    if (c.worst.point != c.first.point)
        s += "; the worst is " + where(c.worst);
    return s;
}

double standOffShiftMm(const SweptSurface &tissue, std::span<const Eigen::Vector3d> pathMm, double standOffMm)
{
    double least = std::numeric_limits<double>::infinity();
    for (const auto &p : pathMm)
        least = std::min(least, clearanceMm(tissue, p));
    if (!std::isfinite(least))
        return 0.0;
    return std::max(0.0, standOffMm - least);
}

} // namespace coil
