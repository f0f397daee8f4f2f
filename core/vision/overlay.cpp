// SPDX-License-Identifier: BSD-3-Clause
#include "overlay.h"
#include "platephoto.h"

#include "core/format.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace coil::vision {

namespace {

const cv::Scalar kMarker(0, 200, 0);
const cv::Scalar kTarget(255, 200, 0);
const cv::Scalar kAnchor(0, 220, 255);
const cv::Scalar kLink(255, 0, 255);
const cv::Scalar kUnmatched(0, 0, 255);
// Amber (orange, BGR): an anchor whose reading is doubtful, kept out of the figures.
const cv::Scalar kUncertain(0, 128, 255);

std::string mm(double v)
{
    return fixed(v, 2) + " mm";
}

cv::Point2d apply(const cv::Matx33d &h, cv::Point2d p)
{
    const cv::Vec3d q = h * cv::Vec3d(p.x, p.y, 1.0);
    return {q[0] / q[2], q[1] / q[2]};
}

double pxPerMmAt(const cv::Matx33d &plateToPx, cv::Point2d mm)
{
    const cv::Point2d dx = apply(plateToPx, mm + cv::Point2d(0.5, 0)) - apply(plateToPx, mm - cv::Point2d(0.5, 0));
    const cv::Point2d dy = apply(plateToPx, mm + cv::Point2d(0, 0.5)) - apply(plateToPx, mm - cv::Point2d(0, 0.5));
    return std::sqrt(std::abs(dx.x * dy.y - dx.y * dy.x));
}

cv::Point pt(cv::Point2d p)
{
    // Drawing with 4 fractional bits keeps the marks where the measurement put them.
    return {static_cast<int>(std::lround(p.x * 16)), static_cast<int>(std::lround(p.y * 16))};
}

int overlapArea(const cv::Rect &a, const cv::Rect &b)
{
    return (a & b).area();
}

} // namespace

std::vector<cv::Rect> placeLabels(const std::vector<LabelRequest> &labels, cv::Size image, double gapPx,
                                  const std::vector<cv::Rect> &keepClear)
{
    const cv::Rect frame(cv::Point(0, 0), image);
    // The rings, as boxes a label should not cover.
    std::vector<cv::Rect> rings;
    for (const auto &l : labels) {
        const int r = static_cast<int>(std::ceil(l.ringPx));
        rings.emplace_back(static_cast<int>(std::lround(l.centre.x)) - r, static_cast<int>(std::lround(l.centre.y)) - r,
                           2 * r + 1, 2 * r + 1);
    }
    std::vector<cv::Rect> placed = keepClear;
    std::vector<cv::Rect> out;
    for (std::size_t i = 0; i < labels.size(); ++i) {
        const LabelRequest &l = labels[i];
        const double base = std::atan2(l.preferred.y, l.preferred.x);
        cv::Rect best;
        long bestCost = -1;
        // Around the ring, nearest the preferred side first (every 30 degrees, alternating
        // sides), then one and two label heights farther out.
        for (int reach = 0; reach < 3 && bestCost != 0; ++reach) {
            for (int k = 0; k < 12 && bestCost != 0; ++k) {
                const double angle = base + (k % 2 ? 1 : -1) * ((k + 1) / 2) * std::numbers::pi / 6;
                const cv::Point2d direction(std::cos(angle), std::sin(angle));
                const double distance = l.ringPx + gapPx + reach * l.extent.height * 1.5;
                cv::Point2d corner = l.centre + direction * distance;
                // The box's edge nearest the mark touches the point: it grows away from it.
                corner.x -= direction.x < -0.3 ? l.extent.width : direction.x < 0.3 ? l.extent.width / 2.0 : 0;
                corner.y -= direction.y < -0.3 ? l.extent.height : direction.y < 0.3 ? l.extent.height / 2.0 : 0;
                const cv::Rect box(static_cast<int>(std::lround(corner.x)), static_cast<int>(std::lround(corner.y)),
                                   l.extent.width, l.extent.height);
                long cost = static_cast<long>(box.area() - overlapArea(box, frame)) * 4;
                for (const auto &p : placed)
                    cost += overlapArea(box, p) * 4;
                for (std::size_t j = 0; j < rings.size(); ++j)
                    cost += overlapArea(box, rings[j]) * (j == i ? 1 : 2);
                if (bestCost < 0 || cost < bestCost) {
                    bestCost = cost;
                    best = box;
                }
            }
        }
        placed.push_back(best);
        out.push_back(best);
    }
    return out;
}

Result<cv::Mat> drawImplantOverlay(const cv::Mat &photo, const ImplantMeasurement &m)
{
    if (photo.empty())
        return Error{"the photo is empty (no pixels)"};
    try {
        cv::Mat out;
        if (photo.depth() != CV_8U && photo.depth() != CV_16U)
            return Error{"the photo must have 8- or 16-bit pixels"};
        const cv::Mat eight = eightBitOf(photo);
        if (eight.channels() == 1)
            cv::cvtColor(eight, out, cv::COLOR_GRAY2BGR);
        else if (eight.channels() == 4)
            cv::cvtColor(eight, out, cv::COLOR_BGRA2BGR);
        else
            out = eight.clone();

        const double size = std::min(out.cols, out.rows);
        const int thick = std::max(1, static_cast<int>(std::lround(size / 600)));
        const double font = std::max(0.4, size / 1500);
        const int shift = 4;
        // Rings a little larger than the marks: 1.6 mm in radius at the mark's own scale.
        auto ringAt = [&](cv::Point2d plateMm) {
            return std::max(4, static_cast<int>(std::lround(1.6 * pxPerMmAt(m.plateToUndistortedPx, plateMm))));
        };
        // The labels are gathered as the marks are drawn and placed together at the end, so
        // that none covers another or a mark.
        struct Label {
            std::string text;
            cv::Scalar colour;
            int baseline = 0;
        };
        std::vector<Label> labels;
        std::vector<LabelRequest> requests;
        auto placeLabel = [&](const std::string &text, cv::Point2d centre, cv::Point2d direction, int ring,
                              const cv::Scalar &colour) {
            int baseline = 0;
            const cv::Size extent = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, font, thick, &baseline);
            labels.push_back({text, colour, baseline});
            requests.push_back({cv::Size(extent.width, extent.height + baseline), centre, double(ring), direction});
        };

        std::vector<cv::Point> outline;
        for (const auto &c : m.markerCornersPx)
            outline.push_back(pt(c));
        cv::polylines(out, outline, true, kMarker, thick, cv::LINE_AA, shift);
        const cv::Point2d centre = (m.markerCornersPx[0] + m.markerCornersPx[1] + m.markerCornersPx[2]
                                    + m.markerCornersPx[3]) / 4;
        cv::arrowedLine(out, pt(centre), pt(centre + (m.markerCornersPx[1] - m.markerCornersPx[0]) / 2),
                        cv::Scalar(0, 0, 255), thick, cv::LINE_AA, shift, 0.15);
        cv::arrowedLine(out, pt(centre), pt(centre + (m.markerCornersPx[3] - m.markerCornersPx[0]) / 2),
                        cv::Scalar(0, 255, 0), thick, cv::LINE_AA, shift, 0.15);

        for (std::size_t t = 0; t < m.targets.size(); ++t) {
            const cv::Point2d p = m.targets[t].centrePx;
            const int ring = ringAt(m.targets[t].centreMm);
            cv::circle(out, pt(p), ring << shift, kTarget, thick, cv::LINE_AA, shift);
            // The target's label sits opposite its anchors (whose labels point away from
            // it), so that the two never cover each other.
            cv::Point2d towardAnchors(0, 0);
            for (const auto &e : m.errors)
                if (e.targetIndex == static_cast<int>(t))
                    towardAnchors += e.anchorPx - e.targetPx;
            const cv::Point2d side = cv::norm(towardAnchors) > 1e-6 ? -towardAnchors / cv::norm(towardAnchors)
                                                                     : cv::Point2d(0.7071, -0.7071);
            placeLabel(format("T{}", t + 1), p, side, ring, kTarget);
        }
        std::vector<bool> matched(m.anchors.size(), false);
        for (const auto &e : m.errors) {
            matched[e.anchorIndex] = true;
            cv::line(out, pt(e.anchorPx), pt(e.targetPx), kLink, thick, cv::LINE_AA, shift);
        }
        for (std::size_t a = 0; a < m.anchors.size(); ++a) {
            const cv::Point2d p = m.anchors[a].centrePx;
            const bool uncertain = a < m.anchorConfidence.size() && m.anchorConfidence[a].uncertain;
            const cv::Scalar colour = !matched[a] ? kUnmatched : uncertain ? kUncertain : kAnchor;
            const int ring = ringAt(m.anchors[a].centreMm);
            cv::circle(out, pt(p), ring << shift, colour, thick, cv::LINE_AA, shift);
            std::string label = std::to_string(a + 1);
            // The label sits beyond the anchor as seen from its target, so that the labels
            // of anchors around one target fan out instead of piling up.
            cv::Point2d away(1, 1);
            for (const auto &e : m.errors) {
                if (e.anchorIndex != static_cast<int>(a))
                    continue;
                label += ": " + mm(e.errorMm);
                if (cv::norm(e.anchorPx - e.targetPx) > 1e-6)
                    away = e.anchorPx - e.targetPx;
            }
            if (!matched[a])
                label += ": unmatched";
            else if (uncertain)
                label += " (uncertain)";
            placeLabel(label, p, away / cv::norm(away), ring, colour);
        }

        const std::string summary =
            m.uncertainCount > 0
                ? format("{} anchors, {} matched, {}: mean {}, min {}, max {}", m.anchors.size(), m.errors.size(),
                         uncertaintyNote(m), mm(m.meanErrorMm), mm(m.minErrorMm), mm(m.maxErrorMm))
                : format("{} anchors, {} matched: mean {}, min {}, max {}", m.anchors.size(), m.errors.size(),
                         mm(m.meanErrorMm), mm(m.minErrorMm), mm(m.maxErrorMm));
        int baseline = 0;
        const cv::Size text = cv::getTextSize(summary, cv::FONT_HERSHEY_SIMPLEX, font, thick, &baseline);
        const cv::Rect summaryBox(0, 0, text.width + 20, text.height + baseline + 20);

        const std::vector<cv::Rect> boxes = placeLabels(requests, out.size(), 3.0 * thick, {summaryBox});
        for (std::size_t i = 0; i < labels.size(); ++i)
            cv::putText(out, labels[i].text, cv::Point(boxes[i].x, boxes[i].y + boxes[i].height - labels[i].baseline),
                        cv::FONT_HERSHEY_SIMPLEX, font, labels[i].colour, thick, cv::LINE_AA);
        cv::rectangle(out, summaryBox, cv::Scalar(0, 0, 0), cv::FILLED);
        cv::putText(out, summary, cv::Point(10, 10 + text.height), cv::FONT_HERSHEY_SIMPLEX, font,
                    cv::Scalar(255, 255, 255), thick, cv::LINE_AA);
        return out;
    } catch (const cv::Exception &e) {
        return Error{format("drawing the overlay failed: {}", e.what())};
    }
}

} // namespace coil::vision
