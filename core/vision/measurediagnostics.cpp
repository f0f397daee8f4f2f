// SPDX-License-Identifier: BSD-3-Clause
#include "measurediagnostics.h"

#include "core/format.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace coil::vision {

namespace {

double rounded(double v, double step = 0.01)
{
    return std::round(v / step) * step;
}

std::string countsText(const char *kind, const StageCounts &c)
{
    return format("{}: {} regions, {} candidates of the size, {} with a round edge, {} standing out from the plate, {} kept",
                  kind, c.regions, c.candidates, c.roundEdge, c.contrast, c.found);
}

} // namespace

std::string MeasureDiagnostics::summary() const
{
    if (!markerFound)
        return "no marker, so no plate to search";
    std::string s = format("marker {} px, edge fit {} px RMS; ", rounded(markerSidePx, 0.1),
                           rounded(markerEdgeResidualPx, 0.001));
    s += countsText("heads", heads);
    std::vector<double> best;
    for (const auto &c : candidates) {
        if (c.search == CandidateDiagnostic::Search::Head)
            best.push_back(c.contrastLevels);
    }
    std::sort(best.begin(), best.end(), std::greater<>());
    if (!best.empty()) {
        s += " (the brightest regions ";
        for (std::size_t i = 0; i < std::min<std::size_t>(3, best.size()); ++i)
            s += format("{}{}", i ? ", " : "", rounded(best[i], 0.1));
        s += format(" grey levels above the plate, its noise {})", rounded(plateNoiseLevels, 0.1));
    }
    if (dotsSearched)
        s += "; " + countsText("dots", dots);
    return s;
}

cv::Mat drawCandidateMap(const MeasureDiagnostics &d, double headDiameterMm, double dotDiameterMm)
{
    if (d.topView.empty() || !(d.topViewMmPerPx > 0))
        return {};
    cv::Mat map;
    cv::cvtColor(d.topView, map, cv::COLOR_GRAY2BGR);
    // Grey first, so that the verdicts after the search are drawn over it.
    for (const int pass : {0, 1}) {
        for (const auto &c : d.candidates) {
            const bool searchRejected = c.rejectedBySearch;
            if ((pass == 0) != searchRejected)
                continue;
            const bool dot = c.search == CandidateDiagnostic::Search::Dot;
            const double radiusPx = 0.5 * (dot ? dotDiameterMm : headDiameterMm) / d.topViewMmPerPx;
            const cv::Scalar colour = c.accepted ? cv::Scalar(0, 200, 0)
                                      : searchRejected ? cv::Scalar(150, 150, 150)
                                                       : cv::Scalar(0, 0, 230);
            constexpr int shift = 4;
            const cv::Point centre(static_cast<int>(std::lround(c.centreViewPx.x * (1 << shift))),
                                   static_cast<int>(std::lround(c.centreViewPx.y * (1 << shift))));
            cv::circle(map, centre, static_cast<int>(std::lround(std::max(radiusPx, 2.0) * (1 << shift))), colour,
                       dot ? 1 : 2, cv::LINE_AA, shift);
        }
    }
    return map;
}

} // namespace coil::vision
