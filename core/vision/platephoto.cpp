// SPDX-License-Identifier: BSD-3-Clause
#include "platephoto.h"

#include "blobcandidates.h"
#include "blobrefine.h"
#include "imageheader.h"
#include "markerframe.h"
#include "topview.h"

#include "core/files/pathcheck.h"
#include "core/format.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <string_view>

namespace coil::vision {

namespace {

// The marker is found and the blobs detected on a copy of about this size; only the sub-pixel
// steps read the full-resolution photo, and only around the marker's corners and the blobs.
constexpr int kLevelMaxSidePx = 1200;

Status checkOptions(const MeasureOptions &o)
{
    auto positive = [](double v) { return std::isfinite(v) && v > 0; };
    if (o.markerId < 0 || o.markerId >= 50)
        return Error{format("the marker id must be 0 to 49 (DICT_4X4_50), not {}", o.markerId)};
    if (!positive(o.markerSideMm))
        return Error{format("the marker side must be > 0 mm, not {}", o.markerSideMm)};
    if (!positive(o.maxMatchDistanceMm))
        return Error{format("the maximum match distance must be > 0 mm, not {}", o.maxMatchDistanceMm)};
    if (!positive(o.targetDotDiameterMm) || !positive(o.anchorHeadDiameterMm)
        || !(o.anchorBoreDiameterMm >= 0 && o.anchorBoreDiameterMm < o.anchorHeadDiameterMm))
        return Error{"the dot, head and bore diameters must be > 0 mm, the bore smaller than the head"};
    if (o.anchorsPerTarget < 1)
        return Error{format("anchors per target must be >= 1, not {}", o.anchorsPerTarget)};
    if (o.planTargetsMm && o.planTargetsMm->empty())
        return Error{"the plan gives no targets"};
    return {};
}

Result<cv::Mat> toGray8(const cv::Mat &photo)
{
    if (photo.depth() != CV_8U && photo.depth() != CV_16U)
        return Error{"the photo must have 8- or 16-bit pixels"};
    cv::Mat gray;
    switch (photo.channels()) {
    case 1: gray = photo; break;
    case 3: cv::cvtColor(photo, gray, cv::COLOR_BGR2GRAY); break;
    case 4: cv::cvtColor(photo, gray, cv::COLOR_BGRA2GRAY); break;
    default: return Error{format("the photo has {} channels; expected 1, 3 or 4", photo.channels())};
    }
    return eightBitOf(gray);
}

// The marker, its white margin (one cell, README) and a head's width around it.
bool onMarkerPaper(cv::Point2d mm, const MeasureOptions &o)
{
    const double half = o.markerSideMm / 2 + o.markerSideMm / 6 + o.anchorHeadDiameterMm / 2;
    return std::abs(mm.x) < half && std::abs(mm.y) < half;
}

// Several candidates of one blob (a dot split by an occluder's edge) give one blob: the
// best-supported.
std::vector<RefinedBlob> distinct(std::vector<RefinedBlob> blobs, double minSeparationMm)
{
    std::sort(blobs.begin(), blobs.end(),
              [](const RefinedBlob &a, const RefinedBlob &b) { return a.inlierFraction > b.inlierFraction; });
    std::vector<RefinedBlob> kept;
    for (const auto &b : blobs) {
        const bool duplicate = std::any_of(kept.begin(), kept.end(), [&](const RefinedBlob &k) {
            return cv::norm(k.centreMm - b.centreMm) < minSeparationMm;
        });
        if (!duplicate)
            kept.push_back(b);
    }
    return kept;
}

// The candidates of one blob found by several searches and thresholds lie within a pixel or
// two of each other and start the same fit: the first of them is enough.
std::vector<std::size_t> withoutNearDuplicates(const std::vector<cv::Point2d> &candidatesMm, double minSeparationMm)
{
    std::vector<std::size_t> kept;
    for (std::size_t i = 0; i < candidatesMm.size(); ++i) {
        if (std::none_of(kept.begin(), kept.end(),
                         [&](std::size_t k) { return cv::norm(candidatesMm[k] - candidatesMm[i]) < minSeparationMm; }))
            kept.push_back(i);
    }
    return kept;
}

// The blobs found, and what became of each candidate.
struct LocatedBlobs {
    std::vector<RefinedBlob> blobs;     ///< distinct
    std::vector<std::size_t> fitted;    ///< the candidates fitted (indices), one per group of near duplicates
    std::vector<const char *> whyNot;   ///< per fitted candidate: nullptr when it gave a blob
};

// Whether a refineBlob reason is the edge fit's (the tests after it are the contrast's).
bool isEdgeFitReason(const char *why)
{
    return why && (std::string_view(why) == "outside the photo" || std::string_view(why) == "no round bore edge"
                   || std::string_view(why) == "no round edge"
                   || std::string_view(why) == "too little of the edge on the circle");
}

void countStages(const LocatedBlobs &located, StageCounts &counts)
{
    counts.candidates = static_cast<int>(located.fitted.size());
    counts.roundEdge = static_cast<int>(std::count_if(located.whyNot.begin(), located.whyNot.end(),
                                                      [](const char *w) { return !isEdgeFitReason(w); }));
    counts.contrast = static_cast<int>(std::count(located.whyNot.begin(), located.whyNot.end(), nullptr));
    counts.found = static_cast<int>(located.blobs.size());
}

// Locates the blobs at the candidates in two rounds: free circle fits give the blobs' radius
// in this photo (the median, robust to a few bad fits), then every candidate is fitted again
// with that radius, which holds the centre of a partly covered blob in place.
LocatedBlobs locateBlobs(const cv::Mat &gray, const MarkerFrame &frame, const std::vector<cv::Point2d> &candidatesMm,
                         BlobKind kind, double diameterMm, double boreDiameterMm, const std::vector<PlateDisc> &masks)
{
    LocatedBlobs located;
    located.fitted = withoutNearDuplicates(candidatesMm, 0.15 * diameterMm);
    located.whyNot.assign(located.fitted.size(), nullptr);
    std::vector<double> radii;
    for (std::size_t i = 0; i < located.fitted.size(); ++i) {
        if (auto blob = refineBlob(gray, frame, candidatesMm[located.fitted[i]], kind, diameterMm, boreDiameterMm,
                                   masks, std::nullopt, &located.whyNot[i]))
            radii.push_back(blob->radiusMm);
    }
    if (radii.empty())
        return located;
    std::nth_element(radii.begin(), radii.begin() + radii.size() / 2, radii.end());
    const double radiusMm = radii[radii.size() / 2];
    std::vector<RefinedBlob> blobs;
    for (std::size_t i = 0; i < located.fitted.size(); ++i) {
        located.whyNot[i] = nullptr;
        if (auto blob = refineBlob(gray, frame, candidatesMm[located.fitted[i]], kind, diameterMm, boreDiameterMm,
                                   masks, radiusMm, &located.whyNot[i]))
            blobs.push_back(*blob);
    }
    located.blobs = distinct(std::move(blobs), 0.5 * diameterMm);
    return located;
}

// Records the regions a search considered that its size and shape rules rejected.
void recordCandidates(MeasureDiagnostics &d, const TopView &view, const std::vector<BlobCandidate> &regions,
                      CandidateDiagnostic::Search search)
{
    for (const auto &r : regions) {
        if (!r.rejected)
            continue;
        CandidateDiagnostic c;
        c.search = search;
        c.centreMm = r.centreMm;
        c.centreViewPx = (r.centreMm - view.originMm) / view.mmPerPx;
        c.areaMm2 = r.areaMm2;
        c.contrastLevels = r.contrast;
        c.rejectedBySearch = true;
        c.reason = r.rejected;
        d.candidates.push_back(c);
    }
}

// Records what became of the candidates fitted (`searches`: which search gave each), with the
// size and contrast of the first-threshold region each came from.
void recordFitted(MeasureDiagnostics &d, const TopView &view, const LocatedBlobs &located,
                  const std::vector<cv::Point2d> &candidatesMm, const std::vector<CandidateDiagnostic::Search> &searches,
                  const std::vector<BlobCandidate> &regions, const std::vector<BlobCandidate> &boreRegions,
                  double diameterMm)
{
    for (std::size_t i = 0; i < located.fitted.size(); ++i) {
        CandidateDiagnostic c;
        c.search = searches[located.fitted[i]];
        c.centreMm = candidatesMm[located.fitted[i]];
        c.centreViewPx = (c.centreMm - view.originMm) / view.mmPerPx;
        // The region it came from, when the search's first threshold gave it whole.
        double nearest = 0.5 * diameterMm;
        for (const auto &r : c.search == CandidateDiagnostic::Search::Bore ? boreRegions : regions) {
            if (!r.rejected && cv::norm(r.centreMm - c.centreMm) < nearest) {
                nearest = cv::norm(r.centreMm - c.centreMm);
                c.areaMm2 = r.areaMm2;
                c.contrastLevels = r.contrast;
            }
        }
        c.accepted = located.whyNot[i] == nullptr;
        if (!c.accepted)
            c.reason = located.whyNot[i];
        d.candidates.push_back(c);
    }
}

// Limits past which an anchor's reading is doubtful (flagged, and kept out of the figures):
// - the edge strays from a circle by more than half a pixel RMS (a sharp bore's edge points
//   scatter by about a tenth): blur, a damaged or tilted head, a mark across it;
// - less than 70 % of the edge lies on the circle: glare, a neighbour or an occluder takes much of it;
// - the face stands out from the plate by less than 3 sigmas of its noise, and no darker rim
//   rings it: a faint head that noise could move.
constexpr double kMaxResidualPx = 0.5;
constexpr double kMinInlierFraction = 0.7;
constexpr double kMinContrastSigmas = 3.0;
// - the plate frame, carried from the marker to the anchor, is uncertain by more than this
//   (RMS): far from a small marker in a noisy photo, an error is a few times that off;
// - the lens's bend that the marker's edges show would move the error by more than this.
constexpr double kMaxFrameSigmaMm = 0.03;
constexpr double kMaxLensShiftMm = 0.05;

// Two decimals are enough for a reason's figure.
double rounded(double v)
{
    return std::round(v * 100) / 100;
}

AnchorConfidence confidenceOf(const RefinedBlob &h, double pxPerMm)
{
    AnchorConfidence c;
    c.fitResidualMm = h.residualMm;
    c.fitResidualPx = h.residualMm * pxPerMm;
    c.contrastLevels = h.contrastLevels;
    c.contrastSigmas = h.contrastLevels / std::max(h.plateSigma, 0.5);
    c.rimBelowPlateLevels = h.rimBelowPlate;
    c.edgeInlierFraction = h.inlierFraction;
    c.boreFound = h.boreFound;
    if (c.fitResidualPx > kMaxResidualPx)
        c.reasons.push_back(format("edge off a circle by {} px RMS", rounded(c.fitResidualPx)));
    if (c.edgeInlierFraction < kMinInlierFraction)
        c.reasons.push_back(format("only {} % of the edge on the circle", std::lround(100 * c.edgeInlierFraction)));
    if (c.contrastSigmas < kMinContrastSigmas && h.rimBelowPlate < kMinContrastSigmas * std::max(h.plateSigma, 0.5))
        c.reasons.push_back(format("faint: {} grey levels ({} sigma) above the plate", rounded(c.contrastLevels),
                                   rounded(c.contrastSigmas)));
    c.uncertain = !c.reasons.empty();
    return c;
}

// What a lens that bends the marker's edges does, and what to do about it.
std::string lensWarning(const FrameCheck &check, double worstShiftMm)
{
    return format("the lens bends straight lines: the marker's edges bow by {} px (a distortion of {} % at the "
                  "photo's corners), which moves the errors by up to {} mm{}. Calibrate the camera and measure "
                  "with --calibration",
                  rounded(check.bendBowPx()), rounded(100 * check.bend().value_or(0.0)), rounded(worstShiftMm),
                  worstShiftMm > kMaxLensShiftMm
                      ? format("; the anchors it moves by more than {} mm are uncertain", kMaxLensShiftMm)
                      : std::string());
}

std::vector<cv::Point2d> sortedByPlateXY(std::vector<cv::Point2d> points)
{
    std::sort(points.begin(), points.end(), [](cv::Point2d a, cv::Point2d b) {
        return a.x != b.x ? a.x < b.x : a.y < b.y;
    });
    return points;
}

Result<ImplantMeasurement> measure(const cv::Mat &photo, const MeasureOptions &options, MeasureDiagnostics &d)
{
    if (Status valid = checkOptions(options); !valid)
        return Error{valid.error()};
    if (photo.empty())
        return Error{"the photo is empty (no pixels)"};
    const auto grayResult = toGray8(photo);
    if (!grayResult)
        return Error{grayResult.error()};
    const cv::Mat &gray = grayResult.value();
    if (options.calibration && options.calibration->imageSize != gray.size())
        return Error{format("the calibration is for {}x{} px photos, this one is {}x{} px",
                            options.calibration->imageSize.width, options.calibration->imageSize.height,
                            gray.cols, gray.rows)};

    cv::Mat level = gray;
    double levelScale = 1.0;
    const int longSide = std::max(gray.cols, gray.rows);
    if (longSide > kLevelMaxSidePx) {
        const double s = static_cast<double>(kLevelMaxSidePx) / longSide;
        cv::resize(gray, level, cv::Size(static_cast<int>(std::lround(gray.cols * s)),
                                         static_cast<int>(std::lround(gray.rows * s))),
                   0, 0, cv::INTER_AREA);
        levelScale = static_cast<double>(level.cols) / gray.cols;
    }

    MarkerFit markerFit;
    const auto frameResult = locateMarker(gray, level, levelScale, options.markerId, options.markerSideMm,
                                          options.calibration, &markerFit);
    if (!frameResult)
        return Error{frameResult.error()};
    const MarkerFrame &frame = frameResult.value();
    d.markerFound = true;
    d.markerSidePx = markerFit.sidePx;
    d.markerEdgeResidualPx = markerFit.edgeResidualPx;
    const TopView view = makeTopView(level, levelScale, frame);
    d.topView = view.image;
    d.topViewOriginMm = view.originMm;
    d.topViewMmPerPx = view.mmPerPx;
    // What was found, after the reason, when the marker was.
    // A lens that bends the marker's edges may be why the marks were not found where they are.
    const bool lensBends = markerFit.check && markerFit.check->bendSignificant();
    auto failed = [&](const std::string &why) {
        return Error{why + "; found: " + d.summary()
                     + (lensBends ? format("; the lens bends straight lines (the marker's edges bow by {} px): calibrate "
                                           "the camera and measure with --calibration",
                                           rounded(markerFit.check->bendBowPx()))
                                  : std::string())};
    };

    // Anchor heads first: they may cover part of a target dot, and their bores are dark dots
    // that are not targets. A head is a candidate where its face stands out from the plate
    // by the noise (on a pale plate that may be 20 grey levels) or where its bore is a dark
    // hole (which it is on every plate but a dark one, where the face stands out instead).
    using Search = CandidateDiagnostic::Search;
    const CandidateContrast headContrast{0.0, 4.0};
    std::vector<cv::Point2d> headCandidates;
    std::vector<Search> headSearches;
    std::vector<BlobCandidate> headRegions, boreRegions;
    auto addHeadCandidates = [&](const std::vector<cv::Point2d> &found, Search search) {
        for (const cv::Point2d rough : found) {
            if (onMarkerPaper(rough, options))
                continue;
            headCandidates.push_back(rough);
            headSearches.push_back(search);
        }
    };
    addHeadCandidates(findBlobCandidatesMm(view, BlobKind::BrightDisc, options.anchorHeadDiameterMm, headContrast,
                                           &headRegions, &d.plateNoiseLevels),
                      Search::Head);
    if (options.anchorBoreDiameterMm > 0)
        addHeadCandidates(findBlobCandidatesMm(view, BlobKind::DarkDot, options.anchorBoreDiameterMm, {}, &boreRegions),
                          Search::Bore);
    auto offPaper = [&](std::vector<BlobCandidate> regions) {
        std::erase_if(regions, [&](const BlobCandidate &r) { return onMarkerPaper(r.centreMm, options); });
        return regions;
    };
    headRegions = offPaper(std::move(headRegions));
    boreRegions = offPaper(std::move(boreRegions));
    d.heads.regions = static_cast<int>(headRegions.size() + boreRegions.size());
    const LocatedBlobs locatedHeads = locateBlobs(gray, frame, headCandidates, BlobKind::BrightDisc,
                                                  options.anchorHeadDiameterMm, options.anchorBoreDiameterMm, {});
    const std::vector<RefinedBlob> &heads = locatedHeads.blobs;
    countStages(locatedHeads, d.heads);
    recordCandidates(d, view, headRegions, Search::Head);
    recordCandidates(d, view, boreRegions, Search::Bore);
    recordFitted(d, view, locatedHeads, headCandidates, headSearches, headRegions, boreRegions,
                 options.anchorHeadDiameterMm);
    if (heads.empty())
        return failed(format("no anchor heads found: no bright {} mm disc with a dark {} mm bore off the marker",
                             options.anchorHeadDiameterMm, options.anchorBoreDiameterMm));
    if (options.expectedAnchorCount > 0 && static_cast<int>(heads.size()) != options.expectedAnchorCount)
        return failed(format("found {} anchor heads, expected {}", heads.size(), options.expectedAnchorCount));

    std::vector<cv::Point2d> targetsMm;
    if (options.planTargetsMm) {
        targetsMm = *options.planTargetsMm;
    } else {
        d.dotsSearched = true;
        std::vector<PlateDisc> headDiscs;
        // A head fitted on its bore covers its nominal size (and a steel rim a little more).
        for (const auto &h : heads)
            headDiscs.push_back({h.centreMm, options.anchorBoreDiameterMm > 0 ? options.anchorHeadDiameterMm / 2 : h.radiusMm});
        auto onHead = [&](cv::Point2d p) {
            return std::any_of(headDiscs.begin(), headDiscs.end(),
                               [&](const PlateDisc &h) { return cv::norm(p - h.centreMm) < h.radiusMm; });
        };
        // Ink a lab would choose is at most about 60 % of the plate's brightness in grey (black
        // on any plate; blue, red or green on a pale one or on tissue); the refinement then asks
        // for 75 %. A grainy plate (tissue) raises the noise, hence only 3 sigmas.
        const CandidateContrast dotContrast{0.2, 3.0};
        std::vector<cv::Point2d> dotCandidates;
        std::vector<BlobCandidate> dotRegions;
        for (const cv::Point2d rough :
             findBlobCandidatesMm(view, BlobKind::DarkDot, options.targetDotDiameterMm, dotContrast, &dotRegions)) {
            if (!onHead(rough) && !onMarkerPaper(rough, options))
                dotCandidates.push_back(rough);
        }
        std::erase_if(dotRegions, [&](const BlobCandidate &r) { return onHead(r.centreMm) || onMarkerPaper(r.centreMm, options); });
        d.dots.regions = static_cast<int>(dotRegions.size());
        const LocatedBlobs locatedDots = locateBlobs(gray, frame, dotCandidates, BlobKind::DarkDot,
                                                     options.targetDotDiameterMm, 0.0, headDiscs);
        countStages(locatedDots, d.dots);
        recordCandidates(d, view, dotRegions, Search::Dot);
        recordFitted(d, view, locatedDots, dotCandidates, std::vector<Search>(dotCandidates.size(), Search::Dot),
                     dotRegions, {}, options.targetDotDiameterMm);
        const std::vector<RefinedBlob> &dots = locatedDots.blobs;
        if (dots.empty())
            return failed(format("no target dots found: no dark {} mm dot off the marker and the anchor heads "
                                 "(a dot under a head cannot be seen: give the targets from the plan)",
                                 options.targetDotDiameterMm));
        for (const auto &dot : dots)
            targetsMm.push_back(dot.centreMm);
        targetsMm = sortedByPlateXY(std::move(targetsMm));
    }
    if (options.expectedTargetCount > 0 && static_cast<int>(targetsMm.size()) != options.expectedTargetCount)
        return failed(format("found {} target dots, expected {}{}", targetsMm.size(), options.expectedTargetCount,
                            static_cast<int>(targetsMm.size()) < options.expectedTargetCount
                                ? " (a dot under an anchor head cannot be seen: give the targets from the plan)"
                                : ""));

    std::vector<RefinedBlob> sortedHeads = heads;
    std::sort(sortedHeads.begin(), sortedHeads.end(), [](const RefinedBlob &a, const RefinedBlob &b) {
        return a.centreMm.x != b.centreMm.x ? a.centreMm.x < b.centreMm.x : a.centreMm.y < b.centreMm.y;
    });
    std::vector<cv::Point2d> anchorsMm;
    for (const auto &h : sortedHeads)
        anchorsMm.push_back(h.centreMm);

    ImplantMeasurement m;
    m.markerCornersPx = frame.cornersPx();
    m.plateToUndistortedPx = frame.plateToUndistortedPx();
    m.targetsFromPlan = options.planTargetsMm.has_value();
    for (const auto &h : sortedHeads) {
        m.anchors.push_back({frame.toPhotoPx(h.centreMm), h.centreMm});
        m.anchorConfidence.push_back(confidenceOf(h, frame.pxPerMmAt(h.centreMm)));
    }
    m.plannedAnchorCount = options.plannedAnchorCount;
    if (options.plannedAnchorCount > 0 && static_cast<int>(anchorsMm.size()) != options.plannedAnchorCount)
        m.warnings.push_back(format("the photo shows {} anchor heads, the plan {} ({} targets x {})", anchorsMm.size(),
                                    options.plannedAnchorCount, targetsMm.size(),
                                    options.plannedAnchorCount / std::max<std::size_t>(targetsMm.size(), 1)));
    for (const auto &p : targetsMm)
        m.targets.push_back({frame.toPhotoPx(p), p});

    const std::vector<int> targetOf = matchAnchorsToTargets(anchorsMm, targetsMm, options.matching,
                                                            options.anchorsPerTarget, options.maxMatchDistanceMm);
    std::vector<bool> targetUsed(targetsMm.size(), false);
    for (int a = 0; a < static_cast<int>(anchorsMm.size()); ++a) {
        const int t = targetOf[a];
        if (t < 0) {
            m.unmatchedAnchors.push_back(a);
            continue;
        }
        targetUsed[t] = true;
        m.errors.push_back({a, t, m.anchors[a].centrePx, m.anchors[a].centreMm, m.targets[t].centrePx,
                            m.targets[t].centreMm, cv::norm(anchorsMm[a] - targetsMm[t]),
                            m.anchorConfidence[a].uncertain});
    }
    for (int t = 0; t < static_cast<int>(targetsMm.size()); ++t) {
        if (!targetUsed[t])
            m.unmatchedTargets.push_back(t);
    }
    // More dots than the heads can have been aimed at: a speck, debris or a bubble taken for a
    // dot (and perhaps paired with a head in its dot's place), or an anchor missing.
    const std::size_t perTarget = std::size_t(std::max(options.anchorsPerTarget, 1));
    if (!m.targetsFromPlan && targetsMm.size() * perTarget > anchorsMm.size())
        m.warnings.push_back(format("the photo shows {} target dots for {} anchor heads{}: a speck, debris or a "
                                    "bubble may have been taken for a dot, or an anchor is missing",
                                    targetsMm.size(), anchorsMm.size(),
                                    perTarget > 1 ? format(" ({} per target)", perTarget) : std::string()));
    if (!m.targetsFromPlan && !m.unmatchedTargets.empty()) {
        std::string names;
        for (int t : m.unmatchedTargets)
            names += (names.empty() ? "" : ", ") + std::to_string(t + 1);
        m.warnings.push_back(format("no anchor at dot{} {} (of {}): the figures are over the anchors matched",
                                    m.unmatchedTargets.size() > 1 ? "s" : "", names, targetsMm.size()));
    }
    // A planned target with no anchor is a finding (an anchor lost, or never set), not a
    // detail: the figures are over the anchors that are there.
    if (m.targetsFromPlan && !m.unmatchedTargets.empty()) {
        std::string names;
        for (int t : m.unmatchedTargets)
            names += (names.empty() ? "" : ", ") + std::to_string(t + 1);
        m.warnings.push_back(format("no anchor at planned target{} {} (of {}): the figures are over the anchors found",
                                    m.unmatchedTargets.size() > 1 ? "s" : "", names, targetsMm.size()));
    }
    // What the frame's own uncertainty and the lens's bend do to each error, from where the
    // anchor and its target are in the photo (a dot in the photo shares most of the frame's
    // error with its anchor; a target from the plan does not).
    if (markerFit.check) {
        const FrameCheck &check = *markerFit.check;
        if (lensBends)
            m.lensBend = check.bend();
        double worstShift = 0;
        for (auto &e : m.errors) {
            AnchorConfidence &c = m.anchorConfidence[static_cast<std::size_t>(e.anchorIndex)];
            const cv::Point2d a = frame.toPhotoPx(e.anchorMm), t = frame.toPhotoPx(e.targetMm);
            const cv::Matx22d covariance = m.targetsFromPlan ? check.covarianceMm2(a) : check.differenceCovarianceMm2(a, t);
            c.frameSigmaMm = std::sqrt(std::max(0.0, covariance(0, 0) + covariance(1, 1)));
            if (lensBends) {
                const cv::Point2d shift = m.targetsFromPlan ? check.bendShiftMm(a) : check.bendShiftMm(a) - check.bendShiftMm(t);
                c.lensShiftMm = cv::norm(shift);
                worstShift = std::max(worstShift, c.lensShiftMm);
            }
            if (c.frameSigmaMm > kMaxFrameSigmaMm)
                c.reasons.push_back(format("the plate frame is uncertain by {} mm here (far from the marker, or a noisy "
                                           "photo)", rounded(c.frameSigmaMm)));
            if (c.lensShiftMm > kMaxLensShiftMm)
                c.reasons.push_back(format("the lens bends the photo by about {} mm here", rounded(c.lensShiftMm)));
            c.uncertain = !c.reasons.empty();
            e.uncertain = c.uncertain;
        }
        if (lensBends)
            m.warnings.push_back(lensWarning(check, worstShift));
    }
    if (m.errors.empty())
        return failed(format("none of the {} anchor heads lies within {} mm of one of the {} targets",
                             anchorsMm.size(), options.maxMatchDistanceMm, targetsMm.size()));

    // The figures are over the certain anchors; the uncertain ones are counted apart (all
    // of them are in the figures only when none is certain, and then every one is flagged).
    std::vector<double> errors;
    for (const auto &e : m.errors) {
        if (!e.uncertain)
            errors.push_back(e.errorMm);
    }
    m.certainCount = static_cast<int>(errors.size());
    m.uncertainCount = static_cast<int>(m.errors.size()) - m.certainCount;
    if (errors.empty()) {
        for (const auto &e : m.errors)
            errors.push_back(e.errorMm);
        m.warnings.push_back(format("every one of the {} matched anchors is uncertain: the figures are over all of them",
                                    m.errors.size()));
    }
    std::sort(errors.begin(), errors.end());
    m.minErrorMm = errors.front();
    m.maxErrorMm = errors.back();
    m.meanErrorMm = std::accumulate(errors.begin(), errors.end(), 0.0) / errors.size();
    const std::size_t mid = errors.size() / 2;
    m.medianErrorMm = errors.size() % 2 ? errors[mid] : 0.5 * (errors[mid - 1] + errors[mid]);
    return m;
}

// A 64 MP photo stored uncompressed (TIFF, BMP) is 192 MB.
constexpr std::uintmax_t kMaxPhotoFileBytes = 256ull << 20;

} // namespace

Result<ImplantMeasurement> measureImplants(const cv::Mat &photo, const MeasureOptions &options,
                                           MeasureDiagnostics *diagnostics)
{
    MeasureDiagnostics local;
    MeasureDiagnostics &d = diagnostics ? *diagnostics : local;
    d = {};
    try {
        return measure(photo, options, d);
    } catch (const cv::Exception &e) {
        return Error{format("OpenCV failed while measuring the photo: {}", e.what())};
    } catch (const std::exception &e) {
        return Error{format("measuring the photo failed: {}", e.what())};
    }
}

cv::Mat eightBitOf(const cv::Mat &photo)
{
    if (photo.depth() != CV_16U)
        return photo;
    double largest = 0.0;
    cv::minMaxLoc(photo.reshape(1), nullptr, &largest);
    int bits = 8;
    while (bits < 16 && largest > double((1 << bits) - 1))
        ++bits;
    cv::Mat out;
    photo.convertTo(out, CV_8U, 255.0 / double((1 << bits) - 1));
    return out;
}

Result<cv::Mat> readPlatePhoto(const std::string &path)
{
    try {
        std::error_code ec;
        if (auto why = files::whyNotReadableFile(path))
            return Error{format("{}: {}", path, *why)};
        const auto size = std::filesystem::file_size(path, ec);
        if (ec || size == 0)
            return Error{format("{}: the file is empty", path)};
        if (size > kMaxPhotoFileBytes)
            return Error{format("{}: {} MiB is larger than a photo CoilPilot reads ({} MiB)", path,
                                size >> 20, kMaxPhotoFileBytes >> 20)};
        std::ifstream in(path, std::ios::binary);
        std::string bytes(size, '\0');
        if (!in || !in.read(bytes.data(), std::streamsize(size)))
            return Error{format("{}: cannot read it", path)};
        // The declared size and the JPEG's completeness are checked before the decoder
        // allocates a pixel: decoders trust headers and only warn about a cut-short JPEG.
        if (auto header = readImageHeader(bytes, path); !header)
            return Error{header.error()};
        const cv::Mat buffer(1, int(bytes.size()), CV_8U, bytes.data());
        // Any depth, so that 16-bit data is not cut to its top 8 bits (12-bit data would be
        // 0–15); the EXIF orientation is still applied.
        cv::Mat photo = cv::imdecode(buffer, cv::IMREAD_ANYDEPTH | cv::IMREAD_ANYCOLOR);
        if (photo.empty())
            return Error{format("{}: the image data is corrupt or truncated, or the file is unreadable", path)};
        if (photo.depth() != CV_8U && photo.depth() != CV_16U)
            return Error{format("{}: the photo has {}-bit pixels that are not integers; expected 8 or 16 bits", path,
                                photo.elemSize1() * 8)};
        photo = eightBitOf(photo);
        if (photo.channels() == 1)
            cv::cvtColor(photo, photo, cv::COLOR_GRAY2BGR);
        else if (photo.channels() == 4)
            cv::cvtColor(photo, photo, cv::COLOR_BGRA2BGR);
        return photo;
    } catch (const cv::Exception &e) {
        return Error{format("{}: reading the image failed: {}", path, e.what())};
    } catch (const std::exception &e) {
        return Error{format("{}: reading the image failed: {}", path, e.what())};
    }
}

Result<ImplantMeasurement> measureImplantPhoto(const std::string &path, const MeasureOptions &options)
{
    const auto photo = readPlatePhoto(path);
    if (!photo)
        return Error{photo.error()};
    auto m = measureImplants(photo.value(), options);
    if (!m)
        return Error{format("{}: {}", path, m.error())};
    return m;
}

} // namespace coil::vision
