// SPDX-License-Identifier: BSD-3-Clause
#include "markerframe.h"

#include "bilinear.h"

#include "core/format.h"

#include <opencv2/aruco.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace coil::vision {

namespace {

cv::Point2d apply(const cv::Matx33d &h, cv::Point2d p)
{
    const cv::Vec3d q = h * cv::Vec3d(p.x, p.y, 1.0);
    return {q[0] / q[2], q[1] / q[2]};
}

double cross(cv::Point2d a, cv::Point2d b)
{
    return a.x * b.y - a.y * b.x;
}

// A marker seen from the front is a convex quadrilateral whose corners turn one way.
bool isConvexQuad(const std::array<cv::Point2d, 4> &q)
{
    int sign = 0;
    for (int i = 0; i < 4; ++i) {
        const double c = cross(q[(i + 1) % 4] - q[i], q[(i + 2) % 4] - q[(i + 1) % 4]);
        const int s = c > 0 ? 1 : (c < 0 ? -1 : 0);
        if (s == 0 || (sign != 0 && s != sign))
            return false;
        sign = s;
    }
    return true;
}

// Level pixel -> full pixel for a cv::INTER_AREA downscale by `scale` (pixel centres at integers).
cv::Point2d levelToFull(cv::Point2f p, double scale)
{
    return {(p.x + 0.5) / scale - 0.5, (p.y + 0.5) / scale - 0.5};
}

// A line through `point` along unit `direction`, in undistorted px.
struct Line {
    cv::Point2d point, direction;
};

std::optional<cv::Point2d> intersect(const Line &a, const Line &b)
{
    const double det = cross(a.direction, b.direction);
    if (std::abs(det) < 1e-9)
        return std::nullopt;
    const double t = cross(b.point - a.point, b.direction) / det;
    return a.point + t * a.direction;
}

// Total least squares line through points.
std::optional<Line> fitLine(const std::vector<cv::Point2d> &points)
{
    if (points.size() < 2)
        return std::nullopt;
    cv::Point2d mean(0, 0);
    for (const auto &p : points)
        mean += p / static_cast<double>(points.size());
    double sxx = 0, sxy = 0, syy = 0;
    for (const auto &p : points) {
        const cv::Point2d d = p - mean;
        sxx += d.x * d.x;
        sxy += d.x * d.y;
        syy += d.y * d.y;
    }
    const double angle = 0.5 * std::atan2(2 * sxy, sxx - syy);
    return Line{mean, {std::cos(angle), std::sin(angle)}};
}

// The derivative-of-Gaussian slope of a profile sampled every half pixel, sigma one pixel
// (two samples), at sample i (the caller keeps i at least kSlopeHalf samples from either end).
constexpr int kSlopeHalf = 6;
double profileSlope(const std::vector<double> &profile, int i)
{
    static const std::array<double, 2 * kSlopeHalf + 1> kernel = [] {
        std::array<double, 2 * kSlopeHalf + 1> k{};
        double norm = 0;
        for (int j = -kSlopeHalf; j <= kSlopeHalf; ++j) {
            k[static_cast<std::size_t>(j + kSlopeHalf)] = j * std::exp(-j * j / 8.0);
            norm += j * k[static_cast<std::size_t>(j + kSlopeHalf)];
        }
        for (double &v : k)
            v /= norm; // a ramp of slope g per sample gives g
        return k;
    }();
    double s = 0;
    for (int j = -kSlopeHalf; j <= kSlopeHalf; ++j)
        s += kernel[static_cast<std::size_t>(j + kSlopeHalf)] * profile[static_cast<std::size_t>(i + j)];
    return s;
}

// The sub-sample position of the steepest slope of sign `sign` within [from, to], or nullopt.
std::optional<double> steepest(const std::vector<double> &profile, int from, int to, int sign)
{
    from = std::max(from, kSlopeHalf + 1);
    to = std::min(to, static_cast<int>(profile.size()) - kSlopeHalf - 2);
    int best = -1;
    double bestSlope = 1.0; // a grey level per sample at least: an edge, not noise
    for (int i = from; i <= to; ++i) {
        const double s = sign * profileSlope(profile, i);
        if (s > bestSlope) {
            bestSlope = s;
            best = i;
        }
    }
    if (best < 0 || best == from || best == to)
        return std::nullopt;
    const double l = sign * profileSlope(profile, best - 1), c = bestSlope, r = sign * profileSlope(profile, best + 1);
    const double curvature = l - 2 * c + r;
    return best + (curvature < 0 ? std::clamp(0.5 * (l - r) / curvature, -0.5, 0.5) : 0.0);
}

// The marker's outline (its black border against the white margin): points along each side,
// corner i to corner i+1, undistorted px.
using Outline = std::array<std::vector<cv::Point2d>, 4>;

// The marker's four outer edges located to sub-pixel accuracy along their whole length (in
// undistorted pixels when there is a lens model): far more edge pixels, and no blur bias at
// the corner's tip, than a corner detector on the corner's neighbourhood. searchPx bounds the
// coarse corners' error. nullopt when a side shows too little of its edge.
std::optional<Outline> findOutline(const cv::Mat &gray, const std::array<cv::Point2d, 4> &coarse, double searchPx,
                                   const std::optional<CameraCalibration> &lens)
{
    double sidePx = 0;
    for (int i = 0; i < 4; ++i)
        sidePx += cv::norm(coarse[(i + 1) % 4] - coarse[i]) / 4;
    // Stay within a cell (a sixth of the side) of the edge, clear of the code's inner edges.
    const double reach = std::min(searchPx, 0.12 * sidePx) + 3.0;
    const cv::Point2d centre = (coarse[0] + coarse[1] + coarse[2] + coarse[3]) / 4;

    // Profiles sampled every half pixel (steepest differentiates them).
    constexpr double step = 0.5;
    constexpr int half = kSlopeHalf;
    const int samples = 2 * static_cast<int>(std::ceil(reach / step)) + 1 + 2 * half;

    Outline outline;
    for (int side = 0; side < 4; ++side) {
        const cv::Point2d a = coarse[side], b = coarse[(side + 1) % 4];
        const cv::Point2d along = (b - a) / cv::norm(b - a);
        cv::Point2d outward(along.y, -along.x);
        if (outward.dot((a + b) / 2 - centre) < 0)
            outward = -outward;
        std::vector<double> profile(samples);
        const int count = std::max(8, static_cast<int>(sidePx / 4));
        for (int k = 0; k < count; ++k) {
            // The middle of the side: near the corners the blurred edge bends.
            const cv::Point2d base = a + (b - a) * (0.12 + 0.76 * k / (count - 1));
            const double from = -reach - half * step;
            bool inside = true;
            for (int i = 0; i < samples && inside; ++i)
                inside = sampleBilinear(gray, base + outward * (from + i * step), profile[i]);
            if (!inside)
                continue;
            // Black border inside, white margin outside: the edge rises outward.
            const auto edge = steepest(profile, 0, samples - 1, 1);
            if (!edge)
                continue;
            const cv::Point2d p = base + outward * (from + *edge * step);
            outline[side].push_back(lens ? undistortPixel(*lens, p) : p);
        }
        if (outline[side].size() < 6)
            return std::nullopt;
    }
    return outline;
}

// Straight lines through the outline's points, intersected: the corners (distorted again
// when there is a lens model). One round of outlier rejection per side (a speck of dust, a
// glint on the paper). nullopt unless every side keeps half its points and the corners stay
// within reach of the coarse ones.
std::optional<std::array<cv::Point2d, 4>> cornersOfOutline(const Outline &outline, const std::array<cv::Point2d, 4> &coarse,
                                                           double reach, const std::optional<CameraCalibration> &lens,
                                                           double *residualPx)
{
    std::array<Line, 4> lines;
    double squares = 0;
    int keptCount = 0;
    for (int side = 0; side < 4; ++side) {
        const std::vector<cv::Point2d> &edge = outline[side];
        auto line = fitLine(edge);
        std::vector<double> residuals;
        for (const auto &p : edge)
            residuals.push_back(std::abs(cross(p - line->point, line->direction)));
        std::vector<double> sorted = residuals;
        std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
        const double limit = std::max(0.3, 4.0 * sorted[sorted.size() / 2]);
        std::vector<cv::Point2d> kept;
        for (std::size_t i = 0; i < edge.size(); ++i) {
            if (residuals[i] <= limit)
                kept.push_back(edge[i]);
        }
        if (kept.size() < edge.size() / 2)
            return std::nullopt;
        line = fitLine(kept);
        lines[side] = *line;
        for (const auto &p : kept) {
            const double r = cross(p - line->point, line->direction);
            squares += r * r;
        }
        keptCount += static_cast<int>(kept.size());
    }

    std::array<cv::Point2d, 4> corners;
    for (int i = 0; i < 4; ++i) {
        // Corner i joins side i-1 (into it) and side i (out of it).
        const auto p = intersect(lines[(i + 3) % 4], lines[i]);
        if (!p)
            return std::nullopt;
        corners[i] = lens ? distortPixel(*lens, *p) : *p;
        if (cv::norm(corners[i] - coarse[i]) > reach + 2.0)
            return std::nullopt;
    }
    *residualPx = std::sqrt(squares / std::max(keptCount, 1));
    return corners;
}

// The marker as printed: which of its 6x6 cells (border included) are white, [row][col],
// rows along the frame's y, columns along its x.
using MarkerCells = std::array<std::array<bool, 6>, 6>;

MarkerCells markerCells(int markerId)
{
    cv::Mat bits;
    cv::aruco::drawMarker(cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50), markerId, 6, bits, 1);
    MarkerCells cells{};
    for (int r = 0; r < 6; ++r) {
        for (int c = 0; c < 6; ++c)
            cells[r][c] = bits.at<uchar>(r, c) != 0;
    }
    return cells;
}

// A point of the marker in the frame, given by the side it is measured from (0 top, y = -h;
// 1 right, x = h; 2 bottom, y = h; 3 left, x = -h), its position along that side and its
// depth inward from it, mm.
cv::Point2d sidePointMm(int side, double h, double along, double depth)
{
    switch (side) {
    case 0: return {along, -h + depth};
    case 1: return {h - depth, along};
    case 2: return {along, h - depth};
    default: return {-h + depth, along};
    }
}

double depthFromSide(int side, double h, cv::Point2d mm)
{
    switch (side) {
    case 0: return mm.y + h;
    case 1: return h - mm.x;
    case 2: return h - mm.y;
    default: return mm.x + h;
    }
}

// The cell `depth` cells in from `side`, `along` cells along it (both 0..5).
bool cellIsWhite(const MarkerCells &cells, int side, int along, int depth)
{
    switch (side) {
    case 0: return cells[depth][along];
    case 1: return cells[along][5 - depth];
    case 2: return cells[5 - depth][along];
    default: return cells[along][depth];
    }
}


// One ray across a black run of the marker: from the white margin through the border and
// the black code cells behind it to the first white cell. Its two edges, undistorted px, and
// the run's width in cells.
struct BlackRun {
    int side = 0;
    int cells = 0;
    cv::Point2d outerPx, innerPx;
};

// The marker's black runs, each from the outline to the first white cell of the code behind
// it, located on rays across the middle half of each cell (clear of the neighbouring
// columns' runs) in the frame of outlineCorners.
std::vector<BlackRun> findRuns(const cv::Mat &gray, int markerId, double markerSideMm,
                               const std::array<cv::Point2d, 4> &outlineCorners,
                               const std::optional<CameraCalibration> &lens)
{
    const double h = markerSideMm / 2, cell = markerSideMm / 6;
    const MarkerFrame frame(outlineCorners, markerSideMm, lens);
    double sidePx = 0;
    for (int i = 0; i < 4; ++i)
        sidePx += cv::norm(outlineCorners[(i + 1) % 4] - outlineCorners[i]) / 4;
    const double cellPx = sidePx / 6;
    if (cellPx < 4)
        return {};
    const MarkerCells cells = markerCells(markerId);
    const double stepMm = 0.5 / (sidePx / markerSideMm); // profiles sampled every half pixel
    const double reachCells = std::min(0.3, 3.0 / cellPx); // the outline is within a pixel or so

    std::vector<double> profile;
    const double fromMm = -(reachCells + 0.25) * cell;
    auto sampleProfile = [&](int side, double along, double toCells) {
        const int samples = static_cast<int>(((toCells + reachCells + 0.25) * cell - fromMm) / stepMm) + 1;
        profile.assign(samples, 0.0);
        for (int i = 0; i < samples; ++i) {
            if (!sampleBilinear(gray, frame.toPhotoPx(sidePointMm(side, h, along, fromMm + i * stepMm)), profile[i]))
                return false;
        }
        return true;
    };
    auto sampleAt = [&](double depthCells) { return static_cast<int>(std::lround((depthCells * cell - fromMm) / stepMm)); };
    auto px = [&](int side, double along, double sample) {
        const cv::Point2d p = frame.toPhotoPx(sidePointMm(side, h, along, fromMm + sample * stepMm));
        return lens ? undistortPixel(*lens, p) : p;
    };

    // Rays across the middle half of each cell (clear of the neighbouring columns' runs).
    std::vector<BlackRun> runs;
    const int raysPerCell = std::clamp(static_cast<int>(cellPx / 4), 3, 12);
    for (int side = 0; side < 4; ++side) {
        for (int along = 1; along <= 4; ++along) {
            int white = 1;
            while (white <= 4 && !cellIsWhite(cells, side, along, white))
                ++white;
            if (white > 4)
                continue; // black through to the far side: no run ends in the code
            for (int k = 0; k < raysPerCell; ++k) {
                const double u = -h + (along + 0.25 + 0.5 * (k + 0.5) / raysPerCell) * cell;
                if (!sampleProfile(side, u, white))
                    continue;
                const auto outer = steepest(profile, sampleAt(-reachCells), sampleAt(reachCells), -1);
                const auto inner = steepest(profile, sampleAt(white - reachCells), sampleAt(white + reachCells), 1);
                if (!outer || !inner)
                    continue;
                runs.push_back({side, white, px(side, u, *outer), px(side, u, *inner)});
            }
        }
    }
    return runs;
}

// The marker's frame, fitted so that no tone curve moves it. A tone curve (and blur) moves
// an edge between the black ink and the white paper toward the black (or toward the white):
// on a gamma-encoded photo, which is every ordinary JPEG, about half a pixel inward at the
// marker's outline, so that a frame fitted to the outline alone is too large by that over
// the marker's side (0.25–2 % in our renders). The outline's points and the runs are fitted
// together (Gauss-Newton from the outline's corners), in photo px -> plate mm (g, h33 = 1)
// and that shift d:
// - the outline, all along each side: an edge sits at depth 0 + d;
// - a run's two edges are moved opposite ways, so its middle sits where the marker has it.
// nullopt when too little is seen or the fit fails (the outline's corners stand).
struct FrameFit {
    std::array<cv::Point2d, 4> cornersPx;
    double shiftMm = 0.0;
    double residualPx = 0.0;
    // The normalisation of the photo px, the parameters and the covariance of the homography's
    // and the radial term's.
    cv::Point2d centre;
    double sidePx = 1.0;
    FrameCheck::Fit fit;
    FrameCheck::Covariance covariance;
    double bendSigma = 0.0;
};

// The radial term's reach: the photo's half diagonal, and the photo px it takes p to.
cv::Point2d unbent(cv::Point2d p, double bend, cv::Point2d imageCentre, double halfDiagonal)
{
    const cv::Point2d d = p - imageCentre;
    return p + d * (bend * d.dot(d) / (halfDiagonal * halfDiagonal));
}

// The plate point (mm) of normalised photo point p under homography g (h33 = 1), and its
// gradient in g.
cv::Point2d homographyPoint(const cv::Matx<double, 8, 1> &g, cv::Point2d p, double dx[8], double dy[8])
{
    const double w = g(6) * p.x + g(7) * p.y + 1.0;
    const double x = (g(0) * p.x + g(1) * p.y + g(2)) / w, y = (g(3) * p.x + g(4) * p.y + g(5)) / w;
    if (dx) {
        const double gx[8] = {p.x / w, p.y / w, 1 / w, 0, 0, 0, -x * p.x / w, -x * p.y / w};
        const double gy[8] = {0, 0, 0, p.x / w, p.y / w, 1 / w, -y * p.x / w, -y * p.y / w};
        std::copy(gx, gx + 8, dx);
        std::copy(gy, gy + 8, dy);
    }
    return {x, y};
}

// What is fitted beside the homography: one shift for the whole outline; a shift per side
// (a tone curve that moves the edges by different amounts where the light differs); or one
// shift and a radial term about the photo's centre (no lens model only).
enum class FrameModel { OneShift, ShiftPerSide, Bent };

std::optional<FrameFit> fitOutlineAndRuns(const Outline &outline, const std::vector<BlackRun> &runs,
                                          const std::array<cv::Point2d, 4> &outlineCorners, double markerSideMm,
                                          const std::optional<CameraCalibration> &lens, cv::Size imageSize,
                                          FrameModel model)
{
    const bool fitBend = model == FrameModel::Bent, perSide = model == FrameModel::ShiftPerSide;
    const double h = markerSideMm / 2, cell = markerSideMm / 6;
    if (runs.size() < 6)
        return std::nullopt;
    struct Edge {
        int side;
        cv::Point2d px;
    };
    std::vector<Edge> edges;
    for (int side = 0; side < 4; ++side) {
        for (const auto &p : outline[static_cast<std::size_t>(side)])
            edges.push_back({side, p});
    }
    std::array<cv::Point2d, 4> undistorted;
    for (int i = 0; i < 4; ++i)
        undistorted[i] = lens ? undistortPixel(*lens, outlineCorners[i]) : outlineCorners[i];
    double sidePx = 0;
    cv::Point2d centre(0, 0);
    for (int i = 0; i < 4; ++i) {
        sidePx += cv::norm(undistorted[(i + 1) % 4] - undistorted[i]) / 4;
        centre += undistorted[i] / 4.0;
    }
    const cv::Point2d imageCentre((imageSize.width - 1) / 2.0, (imageSize.height - 1) / 2.0);
    const double halfDiagonal = 0.5 * std::hypot(imageSize.width, imageSize.height);
    // Photo px, normalised about the centre and side, to plate mm.
    auto normalised = [&](cv::Point2d p) { return (p - centre) / sidePx; };
    std::array<cv::Point2d, 4> from;
    for (int i = 0; i < 4; ++i)
        from[i] = normalised(undistorted[i]);
    const auto g0 = homographyFrom4(from, markerCornersMm(markerSideMm));
    if (!g0)
        return std::nullopt;
    // g(kShift + side): the tone's shift d, mm (one for all sides unless perSide); g(kBend):
    // the radial term.
    constexpr int kShift = 8, kBend = 12, kParams = 13;
    using Params = cv::Matx<double, kParams, 1>;
    using Row = cv::Matx<double, 1, kParams>;
    Params g = Params::zeros();
    auto shiftOf = [&](int side) { return kShift + (perSide ? side : 0); };
    for (int k = 0; k < 8; ++k)
        g(k) = (*g0)(k / 3, k % 3);
    auto homography = [&] {
        cv::Matx<double, 8, 1> out;
        for (int k = 0; k < 8; ++k)
            out(k) = g(k);
        return out;
    };

    // A point's depth from its side in the frame, and its gradient in g.
    auto depthOf = [&](int side, cv::Point2d photoPx, Row &grad) {
        const cv::Point2d d = photoPx - imageCentre;
        const double rho2 = d.dot(d) / (halfDiagonal * halfDiagonal);
        const cv::Point2d p = normalised(photoPx + d * (g(kBend) * rho2));
        double dx[8], dy[8];
        const cv::Matx<double, 8, 1> hg = homography();
        const cv::Point2d mm = homographyPoint(hg, p, dx, dy);
        const double sx = side == 1 ? -1 : side == 3 ? 1 : 0, sy = side == 0 ? 1 : side == 2 ? -1 : 0;
        grad = Row::zeros();
        for (int k = 0; k < 8; ++k)
            grad(k) = sx * dx[k] + sy * dy[k];
        if (fitBend) {
            // Through the normalised point: d(mm)/d(p) of the homography, p moving by d rho2 / side.
            const double w = g(6) * p.x + g(7) * p.y + 1.0;
            const cv::Point2d dp = d * (rho2 / sidePx);
            const double dmx = ((g(0) - mm.x * g(6)) * dp.x + (g(1) - mm.x * g(7)) * dp.y) / w;
            const double dmy = ((g(3) - mm.y * g(6)) * dp.x + (g(4) - mm.y * g(7)) * dp.y) / w;
            grad(kBend) = sx * dmx + sy * dmy;
        }
        return depthFromSide(side, h, mm);
    };
    // Residuals, mm: the outline's edges first, then the runs' middles.
    const std::size_t count = edges.size() + runs.size();
    std::vector<double> residuals(count);
    std::vector<char> used(count, 1);
    auto residual = [&](std::size_t i, Row &grad) {
        if (i < edges.size()) {
            const double depth = depthOf(edges[i].side, edges[i].px, grad);
            grad(shiftOf(edges[i].side)) = -1;
            return depth - g(shiftOf(edges[i].side));
        }
        const BlackRun &r = runs[i - edges.size()];
        Row outer, inner;
        const double middle = 0.5 * (depthOf(r.side, r.outerPx, outer) + depthOf(r.side, r.innerPx, inner));
        grad = 0.5 * (outer + inner);
        return middle - 0.5 * r.cells * cell;
    };
    cv::Matx<double, kParams, kParams> normal;
    auto solve = [&] {
        for (int iteration = 0; iteration < 20; ++iteration) {
            normal = cv::Matx<double, kParams, kParams>::zeros();
            Params b = Params::zeros();
            for (std::size_t i = 0; i < count; ++i) {
                Row grad;
                residuals[i] = residual(i, grad);
                if (used[i]) {
                    normal += grad.t() * grad;
                    b += grad.t() * residuals[i];
                }
            }
            // The parameters not fitted are held at 0 (their gradients are 0).
            for (int k = perSide ? kShift + 4 : kShift + 1; k < kParams; ++k) {
                if (k != kBend || !fitBend)
                    normal(k, k) = 1.0;
            }
            Params delta;
            if (!cv::solve(normal, b, delta, cv::DECOMP_CHOLESKY))
                return false;
            g -= delta;
            if (cv::norm(delta) < 1e-9 * (1 + cv::norm(g)))
                break;
        }
        return true;
    };
    if (!solve())
        return std::nullopt;
    // One round of outlier rejection in each kind (a speck on the paper, a glint), then the
    // fit again.
    const double mmPerPx = markerSideMm / sidePx;
    auto reject = [&](std::size_t first, std::size_t last) {
        std::vector<double> sorted;
        for (std::size_t i = first; i < last; ++i)
            sorted.push_back(std::abs(residuals[i]));
        std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
        const double limit = std::max(0.3 * mmPerPx, 4.0 * sorted[sorted.size() / 2]);
        std::size_t kept = 0;
        for (std::size_t i = first; i < last; ++i) {
            used[i] = std::abs(residuals[i]) <= limit;
            kept += used[i];
        }
        return kept;
    };
    if (reject(0, edges.size()) < edges.size() / 2 || reject(edges.size(), count) < runs.size() / 2 || !solve())
        return std::nullopt;
    // More than a twentieth of the side is no tone curve; a radial term that moves the
    // half diagonal by a fifth is no lens.
    for (int side = 0; side < 4; ++side) {
        if (!(std::abs(g(shiftOf(side))) < 0.05 * markerSideMm))
            return std::nullopt;
    }
    if (!(std::abs(g(kBend)) < 0.2))
        return std::nullopt;

    FrameFit out;
    out.centre = centre;
    out.sidePx = sidePx;
    out.fit = {homography(), g(kBend)};
    const cv::Matx33d toPx = cv::Matx33d(g(0), g(1), g(2), g(3), g(4), g(5), g(6), g(7), 1.0).inv();
    const auto cornersMm = markerCornersMm(markerSideMm);
    for (int i = 0; i < 4; ++i) {
        const cv::Vec3d q = toPx * cv::Vec3d(cornersMm[i].x, cornersMm[i].y, 1.0);
        if (!(std::abs(q[2]) > 1e-12))
            return std::nullopt;
        const cv::Point2d p = centre + sidePx * cv::Point2d(q[0] / q[2], q[1] / q[2]);
        out.cornersPx[i] = lens ? distortPixel(*lens, p) : p;
        if (!(cv::norm(out.cornersPx[i] - outlineCorners[i]) <= 0.1 * sidePx))
            return std::nullopt;
    }
    double squares = 0, allSquares = 0;
    int n = 0, all = 0;
    for (std::size_t i = 0; i < count; ++i) {
        if (!used[i])
            continue;
        allSquares += residuals[i] * residuals[i];
        ++all;
        if (i < edges.size()) {
            squares += residuals[i] * residuals[i];
            ++n;
        }
    }
    out.residualPx = std::sqrt(squares / std::max(n, 1)) / mmPerPx;
    out.shiftMm = g(kShift);
    // The parameters' covariance: the residuals' variance times the inverse normal matrix.
    // Neighbouring outline points, a pixel apart, share some of their noise (the blur, the
    // bilinear samples): the variance is counted twice over to allow for that.
    const int fitted = 9 + (perSide ? 3 : 0) + (fitBend ? 1 : 0);
    const double variance = 2.0 * allSquares / std::max(all - fitted, 1);
    const cv::Matx<double, kParams, kParams> covariance = variance * normal.inv(cv::DECOMP_CHOLESKY);
    for (int r = 0; r < 9; ++r) {
        for (int c = 0; c < 9; ++c)
            out.covariance(r, c) = covariance(r < 8 ? r : kBend, c < 8 ? c : kBend) * (fitBend || (r < 8 && c < 8));
    }
    out.bendSigma = fitBend ? std::sqrt(covariance(kBend, kBend)) : 0.0;
    return out;
}

} // namespace

MarkerFrame::MarkerFrame(const std::array<cv::Point2d, 4> &cornersPx, double markerSideMm,
                         std::optional<CameraCalibration> lens)
    : m_cornersPx(cornersPx)
    , m_markerSideMm(markerSideMm)
    , m_lens(std::move(lens))
{
    std::array<cv::Point2d, 4> undistorted = cornersPx;
    if (m_lens) {
        for (auto &p : undistorted)
            p = undistortPixel(*m_lens, p);
    }
    // The caller has checked the corners (locateMarker) or made them (tests); a degenerate
    // quadrilateral leaves the identity, whose numbers no check downstream accepts.
    m_plateToPx = homographyFrom4(markerCornersMm(markerSideMm), undistorted).value_or(cv::Matx33d::eye());
    m_pxToPlate = m_plateToPx.inv();
}

cv::Point2d MarkerFrame::toPlateMm(cv::Point2d photoPx) const
{
    return apply(m_pxToPlate, m_lens ? undistortPixel(*m_lens, photoPx) : photoPx);
}

cv::Point2d MarkerFrame::toPhotoPx(cv::Point2d plateMm) const
{
    const cv::Point2d px = apply(m_plateToPx, plateMm);
    return m_lens ? distortPixel(*m_lens, px) : px;
}

double MarkerFrame::pxPerMmAt(cv::Point2d plateMm) const
{
    const double h = 0.05;
    const cv::Point2d dx = (toPhotoPx(plateMm + cv::Point2d(h, 0)) - toPhotoPx(plateMm - cv::Point2d(h, 0))) / (2 * h);
    const cv::Point2d dy = (toPhotoPx(plateMm + cv::Point2d(0, h)) - toPhotoPx(plateMm - cv::Point2d(0, h))) / (2 * h);
    return std::sqrt(std::abs(cross(dx, dy)));
}

bool MarkerFrame::inFront(cv::Point2d plateMm) const
{
    // The marker centre is in front; a point is too if the homography's w keeps its sign.
    const double wCentre = (m_plateToPx * cv::Vec3d(0, 0, 1))[2];
    return (m_plateToPx * cv::Vec3d(plateMm.x, plateMm.y, 1))[2] * wCentre > 0;
}

std::array<cv::Point2d, 4> markerCornersMm(double markerSideMm)
{
    const double h = markerSideMm / 2;
    return {cv::Point2d(-h, -h), cv::Point2d(h, -h), cv::Point2d(h, h), cv::Point2d(-h, h)};
}

std::optional<cv::Matx33d> homographyFrom4(const std::array<cv::Point2d, 4> &from,
                                           const std::array<cv::Point2d, 4> &to)
{
    // h33 = 1; two linear equations per correspondence.
    cv::Matx<double, 8, 8> a;
    cv::Matx<double, 8, 1> b;
    for (int i = 0; i < 4; ++i) {
        const double x = from[i].x, y = from[i].y, u = to[i].x, v = to[i].y;
        const double rowU[8] = {x, y, 1, 0, 0, 0, -u * x, -u * y};
        const double rowV[8] = {0, 0, 0, x, y, 1, -v * x, -v * y};
        for (int k = 0; k < 8; ++k) {
            a(2 * i, k) = rowU[k];
            a(2 * i + 1, k) = rowV[k];
        }
        b(2 * i) = u;
        b(2 * i + 1) = v;
    }
    cv::Matx<double, 8, 1> h;
    if (!cv::solve(a, b, h, cv::DECOMP_LU))
        return std::nullopt;
    return cv::Matx33d(h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), 1.0);
}

Result<MarkerFrame> locateMarker(const cv::Mat &grayFull, const cv::Mat &grayLevel, double levelScale,
                                 int markerId, double markerSideMm,
                                 const std::optional<CameraCalibration> &lens, MarkerFit *fit)
{
    const auto dictionary = cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50);
    const auto parameters = cv::aruco::DetectorParameters::create();
    parameters->cornerRefinementMethod = cv::aruco::CORNER_REFINE_SUBPIX;

    std::vector<std::vector<cv::Point2f>> corners;
    std::vector<int> ids;
    double scale = levelScale;
    auto detect = [&](const cv::Mat &image) {
        corners.clear();
        ids.clear();
        cv::aruco::detectMarkers(image, dictionary, corners, ids, parameters);
    };
    auto found = [&] { return std::count(ids.begin(), ids.end(), markerId) > 0; };
    std::vector<std::vector<cv::Point2f>> alternatives; // the marker's other outlines
    detect(grayLevel);
    if (!found() && levelScale < 1.0) {
        // A marker too small for the downscaled copy may still be found at full size.
        scale = 1.0;
        detect(grayFull);
    }
    if (!found()) {
        // The marker's paper on the plate is a square too, one cell outside the marker's:
        // ArUco keeps only the larger of two candidates that close and reads the paper's
        // margin as the border (seen on gamma-encoded photos of grey plates, where the
        // paper stands out from the plate). Both kept, then the same marker found twice
        // counted once, its other outlines kept to try should the first not refine.
        parameters->minMarkerDistanceRate = 0.01;
        scale = levelScale;
        detect(grayLevel);
        if (!found() && levelScale < 1.0) {
            scale = 1.0;
            detect(grayFull);
        }
        std::vector<std::vector<cv::Point2f>> distinct;
        std::vector<int> distinctIds;
        for (std::size_t i = 0; i < ids.size(); ++i) {
            const cv::Point2f c = (corners[i][0] + corners[i][1] + corners[i][2] + corners[i][3]) / 4;
            const double side = cv::norm(corners[i][1] - corners[i][0]);
            bool again = false;
            for (std::size_t j = 0; j < distinct.size() && !again; ++j) {
                const auto &d = distinct[j];
                again = distinctIds[j] == ids[i] && cv::norm(c - (d[0] + d[1] + d[2] + d[3]) / 4) < 0.25 * side;
            }
            if (!again) {
                distinct.push_back(corners[i]);
                distinctIds.push_back(ids[i]);
            } else if (ids[i] == markerId) {
                alternatives.push_back(corners[i]);
            }
        }
        corners = std::move(distinct);
        ids = std::move(distinctIds);
    }

    const auto count = std::count(ids.begin(), ids.end(), markerId);
    if (count == 0) {
        std::string others;
        for (const int id : ids)
            others += (others.empty() ? "" : ", ") + std::to_string(id);
        return Error{format("no ArUco marker id {} (DICT_4X4_50) found in the photo{}", markerId,
                            others.empty() ? std::string() : format(" (found ids {})", others))};
    }
    if (count > 1)
        return Error{format("{} ArUco markers with id {} in the photo; the plate frame needs exactly one",
                            count, markerId)};
    const auto at = std::find(ids.begin(), ids.end(), markerId) - ids.begin();
    alternatives.insert(alternatives.begin(), corners[static_cast<std::size_t>(at)]);

    // The outline's sub-pixel edges, from the first of the marker's coarse outlines that gives
    // them.
    std::array<cv::Point2d, 4> coarse;
    double sidePx = 0, residualPx = 0;
    std::optional<Outline> outline;
    std::optional<std::array<cv::Point2d, 4>> refined;
    for (std::size_t k = 0; k < alternatives.size() && !refined; ++k) {
        sidePx = 0;
        for (int i = 0; i < 4; ++i)
            coarse[i] = levelToFull(alternatives[k][i], scale);
        for (int i = 0; i < 4; ++i)
            sidePx += cv::norm(coarse[(i + 1) % 4] - coarse[i]) / 4;
        const double searchPx = 2.0 / scale + 2.0;
        outline = findOutline(grayFull, coarse, searchPx, lens);
        if (outline)
            refined = cornersOfOutline(*outline, coarse, std::min(searchPx, 0.12 * sidePx) + 3.0, lens, &residualPx);
    }
    if (!refined)
        return Error{format("the edges of ArUco marker {} could not be located precisely (blurred, glared "
                            "or covered)", markerId)};
    // The outline and the runs together, for a frame no tone curve moves.
    const double pxPerMm = sidePx / markerSideMm;
    const std::vector<BlackRun> runs = findRuns(grayFull, markerId, markerSideMm, *refined, lens);
    const auto joint = fitOutlineAndRuns(*outline, runs, *refined, markerSideMm, lens, grayFull.size(),
                                         FrameModel::OneShift);
    std::optional<FrameCheck> check;
    if (joint) {
        // The same fit with a shift per side: how far the frame would move were the tone
        // curve to move the sides differently; and with a radial term: whether a lens no one
        // corrected bends the edges.
        const auto perSide = fitOutlineAndRuns(*outline, runs, *refined, markerSideMm, lens, grayFull.size(),
                                               FrameModel::ShiftPerSide);
        const auto bent = lens ? std::nullopt
                               : fitOutlineAndRuns(*outline, runs, *refined, markerSideMm, lens, grayFull.size(),
                                                   FrameModel::Bent);
        // The frame's uncertainty is the bent fit's where there is one: without a calibration
        // a bend within the edges' noise is as likely as none.
        check = FrameCheck(joint->centre, joint->sidePx, lens, grayFull.size(), joint->fit,
                           perSide ? std::optional<FrameCheck::Fit>(perSide->fit) : std::nullopt,
                           bent ? std::optional<FrameCheck::Fit>(bent->fit) : std::nullopt,
                           bent ? bent->covariance : joint->covariance, bent ? bent->bendSigma : 0.0);
        refined = joint->cornersPx;
        residualPx = joint->residualPx;
    }
    const std::array<cv::Point2d, 4> &cornersPx = *refined;
    if (!isConvexQuad(cornersPx) || sidePx < 8)
        return Error{format("ArUco marker {} is too small or too oblique in the photo", markerId)};
    if (!homographyFrom4(markerCornersMm(markerSideMm), cornersPx))
        return Error{format("ArUco marker {} gives a degenerate plate frame", markerId)};
    if (fit)
        *fit = {sidePx, residualPx, joint.has_value(), joint ? joint->shiftMm * pxPerMm : 0.0, check};
    return MarkerFrame(cornersPx, markerSideMm, lens);
}

namespace {
// A bend is the lens's only when the edges bow by this many standard errors: below it, tone
// curves under uneven light and vignetting bow them too (4.8 in 200 random renders).
constexpr double kBendSigmas = 5.0;
} // namespace

FrameCheck::FrameCheck(cv::Point2d centrePx, double sidePx, std::optional<CameraCalibration> lens, cv::Size imageSize,
                       Fit straight, std::optional<Fit> perSide, std::optional<Fit> bent,
                       const Covariance &covariance, double bendSigma)
    : m_centre(centrePx), m_sidePx(sidePx), m_lens(std::move(lens)),
      m_imageCentre((imageSize.width - 1) / 2.0, (imageSize.height - 1) / 2.0),
      m_halfDiagonal(0.5 * std::hypot(imageSize.width, imageSize.height)), m_straight(straight),
      m_perSide(perSide), m_bent(bent), m_covariance(covariance), m_bendSigma(bendSigma)
{
    // A bend fitted larger than its standard error is known no better than its own size:
    // short of significance it is as likely the lens's as the noise's (and past it, it is
    // said and its shifts flagged too). Its variance is raised to its square (its
    // correlations kept), so that the anchors it would move are as unsure as that. A 4.4-sigma bend of a phone's lens (k1 -0.115) had left an anchor
    // 40 mm from the marker certain and 0.11 mm off (tst_foreigncamera, scene 52).
    if (m_bent && m_bendSigma > 0.0 && std::abs(m_bent->bend) > m_bendSigma) {
        const double k = std::abs(m_bent->bend) / m_bendSigma;
        for (int i = 0; i < 9; ++i) {
            m_covariance(8, i) *= k;
            m_covariance(i, 8) *= k;
        }
    }
}

cv::Point2d FrameCheck::plateMm(const Fit &fit, cv::Point2d photoPx, Jacobian *jacobian) const
{
    const cv::Point2d p = m_lens ? undistortPixel(*m_lens, photoPx) : photoPx;
    const cv::Point2d q = (unbent(p, fit.bend, m_imageCentre, m_halfDiagonal) - m_centre) / m_sidePx;
    double dx[8], dy[8];
    const cv::Point2d mm = homographyPoint(fit.g, q, dx, dy);
    if (jacobian) {
        for (int k = 0; k < 8; ++k) {
            (*jacobian)(0, k) = dx[k];
            (*jacobian)(1, k) = dy[k];
        }
        // The radial term moves q by d rho^2 / side, through the homography's derivative.
        const cv::Point2d d = p - m_imageCentre;
        const cv::Point2d dq = d * (d.dot(d) / (m_halfDiagonal * m_halfDiagonal) / m_sidePx);
        const auto &g = fit.g;
        const double w = g(6) * q.x + g(7) * q.y + 1.0;
        (*jacobian)(0, 8) = ((g(0) - mm.x * g(6)) * dq.x + (g(1) - mm.x * g(7)) * dq.y) / w;
        (*jacobian)(1, 8) = ((g(3) - mm.y * g(6)) * dq.x + (g(4) - mm.y * g(7)) * dq.y) / w;
    }
    return mm;
}

cv::Point2d FrameCheck::toneModelShiftMm(cv::Point2d photoPx) const
{
    return m_perSide ? plateMm(*m_perSide, photoPx, nullptr) - plateMm(m_straight, photoPx, nullptr) : cv::Point2d(0, 0);
}

cv::Matx22d FrameCheck::covarianceMm2(cv::Point2d photoPx) const
{
    Jacobian j;
    plateMm(m_bent ? *m_bent : m_straight, photoPx, &j);
    const cv::Vec2d model(toneModelShiftMm(photoPx));
    return j * m_covariance * j.t() + model * model.t();
}

cv::Matx22d FrameCheck::differenceCovarianceMm2(cv::Point2d photoPxA, cv::Point2d photoPxB) const
{
    Jacobian a, b;
    plateMm(m_bent ? *m_bent : m_straight, photoPxA, &a);
    plateMm(m_bent ? *m_bent : m_straight, photoPxB, &b);
    const Jacobian j = a - b;
    const cv::Vec2d model(toneModelShiftMm(photoPxA) - toneModelShiftMm(photoPxB));
    return j * m_covariance * j.t() + model * model.t();
}

bool FrameCheck::bendSignificant() const
{
    return m_bent && m_bendSigma > 0 && std::abs(m_bent->bend) > kBendSigmas * m_bendSigma;
}

cv::Point2d FrameCheck::bendShiftMm(cv::Point2d photoPx) const
{
    if (!m_bent)
        return {0, 0};
    return plateMm(*m_bent, photoPx, nullptr) - plateMm(m_straight, photoPx, nullptr);
}

double FrameCheck::bendBowPx() const
{
    if (!m_bent)
        return 0.0;
    // A square of the marker's size at its place in the photo, bent by the lens (the inverse
    // of the fitted term, to first order): the largest shift of a side's middle across the
    // chord of its bent ends.
    const cv::Point2d unit[4] = {{-0.5, -0.5}, {0.5, -0.5}, {0.5, 0.5}, {-0.5, 0.5}};
    auto bent = [&](cv::Point2d p) { return unbent(p, -m_bent->bend, m_imageCentre, m_halfDiagonal); };
    double bow = 0;
    for (int i = 0; i < 4; ++i) {
        const cv::Point2d a = m_centre + m_sidePx * unit[i], b = m_centre + m_sidePx * unit[(i + 1) % 4];
        const cv::Point2d ba = bent(a), bb = bent(b), bm = bent(0.5 * (a + b));
        bow = std::max(bow, std::abs(cross(bm - ba, (bb - ba) / cv::norm(bb - ba))));
    }
    return bow;
}

} // namespace coil::vision
