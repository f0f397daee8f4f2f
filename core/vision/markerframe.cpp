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

// The marker's four outer edges (its black border against the white margin) located to
// sub-pixel accuracy along their whole length, fitted with straight lines in undistorted
// pixels, and intersected: far more edge pixels, and no blur bias at the corner's tip, than
// a corner detector on the corner's neighbourhood. searchPx bounds the coarse corners' error.
std::optional<std::array<cv::Point2d, 4>> refineCornersOnEdges(const cv::Mat &gray,
                                                                const std::array<cv::Point2d, 4> &coarse,
                                                                double searchPx,
                                                                const std::optional<CameraCalibration> &lens,
                                                                double *residualPx)
{
    double sidePx = 0;
    for (int i = 0; i < 4; ++i)
        sidePx += cv::norm(coarse[(i + 1) % 4] - coarse[i]) / 4;
    // Stay within a cell (a sixth of the side) of the edge, clear of the code's inner edges.
    const double reach = std::min(searchPx, 0.12 * sidePx) + 3.0;
    const cv::Point2d centre = (coarse[0] + coarse[1] + coarse[2] + coarse[3]) / 4;

    // A derivative-of-Gaussian (sigma one pixel) on profiles sampled every half pixel.
    constexpr double step = 0.5;
    constexpr int half = 6;
    double kernel[2 * half + 1];
    double norm = 0;
    for (int j = -half; j <= half; ++j) {
        kernel[j + half] = j * std::exp(-j * j / 8.0);
        norm += j * kernel[j + half];
    }
    const int samples = 2 * static_cast<int>(std::ceil(reach / step)) + 1 + 2 * half;

    std::array<Line, 4> lines;
    double squares = 0;
    int keptCount = 0;
    for (int side = 0; side < 4; ++side) {
        const cv::Point2d a = coarse[side], b = coarse[(side + 1) % 4];
        const cv::Point2d along = (b - a) / cv::norm(b - a);
        cv::Point2d outward(along.y, -along.x);
        if (outward.dot((a + b) / 2 - centre) < 0)
            outward = -outward;
        std::vector<cv::Point2d> edge;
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
            int best = -1;
            double bestSlope = 1.0;
            std::vector<double> slope(samples, 0.0);
            for (int i = half; i < samples - half; ++i) {
                double s = 0;
                for (int j = -half; j <= half; ++j)
                    s += kernel[j + half] * profile[i + j];
                // Black border inside, white margin outside: the edge rises outward.
                slope[i] = s / norm;
                if (slope[i] > bestSlope) {
                    bestSlope = slope[i];
                    best = i;
                }
            }
            if (best <= half || best >= samples - half - 1)
                continue;
            const double l = slope[best - 1], c = slope[best], r = slope[best + 1];
            const double curvature = l - 2 * c + r;
            const double offset = curvature < 0 ? std::clamp(0.5 * (l - r) / curvature, -0.5, 0.5) : 0.0;
            const cv::Point2d p = base + outward * (from + (best + offset) * step);
            edge.push_back(lens ? undistortPixel(*lens, p) : p);
        }
        if (edge.size() < 6)
            return std::nullopt;
        // One round of outlier rejection (a speck of dust, a glint on the paper).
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
    cv::aruco::detectMarkers(grayLevel, dictionary, corners, ids, parameters);
    if (std::count(ids.begin(), ids.end(), markerId) == 0 && levelScale < 1.0) {
        // A marker too small for the downscaled copy may still be found at full size.
        scale = 1.0;
        corners.clear();
        ids.clear();
        cv::aruco::detectMarkers(grayFull, dictionary, corners, ids, parameters);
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

    std::array<cv::Point2d, 4> coarse;
    for (int i = 0; i < 4; ++i)
        coarse[i] = levelToFull(corners[at][i], scale);
    double sidePx = 0;
    for (int i = 0; i < 4; ++i)
        sidePx += cv::norm(coarse[(i + 1) % 4] - coarse[i]) / 4;

    double residualPx = 0;
    const auto refined = refineCornersOnEdges(grayFull, coarse, 2.0 / scale + 2.0, lens, &residualPx);
    if (!refined)
        return Error{format("the edges of ArUco marker {} could not be located precisely (blurred, glared "
                            "or covered)", markerId)};
    const std::array<cv::Point2d, 4> &cornersPx = *refined;
    if (!isConvexQuad(cornersPx) || sidePx < 8)
        return Error{format("ArUco marker {} is too small or too oblique in the photo", markerId)};
    if (!homographyFrom4(markerCornersMm(markerSideMm), cornersPx))
        return Error{format("ArUco marker {} gives a degenerate plate frame", markerId)};
    if (fit)
        *fit = {sidePx, residualPx};
    return MarkerFrame(cornersPx, markerSideMm, lens);
}

} // namespace coil::vision
