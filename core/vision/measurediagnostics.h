// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace coil::vision {

/// A blob one of the searches considered, and what became of it.
struct CandidateDiagnostic {
    enum class Search { Head, Bore, Dot };
    Search search = Search::Head;
    cv::Point2d centreMm;
    cv::Point2d centreViewPx; ///< in MeasureDiagnostics::topView
    double areaMm2 = 0.0;        ///< of its region in the search's mask (0: not known)
    double contrastLevels = 0.0; ///< the region's peak difference from the local plate
    bool accepted = false;       ///< became an anchor head or a target dot
    bool rejectedBySearch = false; ///< its region's size or shape did not fit the mark
    std::string reason;          ///< why not (empty when accepted)
};

/// How many of one kind's candidates passed each test, in turn.
struct StageCounts {
    int regions = 0;    ///< regions of the search masks of a plausible size (a twentieth of the mark or more)
    int candidates = 0; ///< distinct candidates of the mark's size and shape
    int roundEdge = 0;  ///< with a round edge of the mark's size (the edge fit)
    int contrast = 0;   ///< standing out from the plate as the mark must (a head: and its bore seen)
    int found = 0;      ///< distinct marks kept
};

/// What a measurement found on its way, whether it succeeded or not (for `measure --debug`
/// and the Measure dialog's diagnostics).
struct MeasureDiagnostics {
    bool markerFound = false;
    double markerSidePx = 0.0;         ///< mean side of the marker in the photo
    double markerEdgeResidualPx = 0.0; ///< RMS distance of its edge points from the fitted lines
    cv::Mat topView;                   ///< 8-bit grey, the rectified plate the searches ran on
    cv::Point2d topViewOriginMm;
    double topViewMmPerPx = 0.0;
    double plateNoiseLevels = 0.0; ///< the head search's robust noise, grey levels
    bool dotsSearched = false;     ///< false: the targets came from the plan (or no head was found)
    std::vector<CandidateDiagnostic> candidates;
    StageCounts heads, dots;

    /// One line: the marker, the heads' and dots' counts through the tests, the best head
    /// candidates' contrast against the plate.
    std::string summary() const;
};

/// The top view in colour with every candidate drawn as a circle of its mark's size: green
/// accepted, red rejected by a test after the search, grey rejected by the search (size or
/// shape); heads and bores thick, dots thin. Empty when there is no top view.
cv::Mat drawCandidateMap(const MeasureDiagnostics &diagnostics, double headDiameterMm, double dotDiameterMm);

} // namespace coil::vision
