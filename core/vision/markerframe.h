// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "cameracalibration.h"

#include "core/result.h"

#include <opencv2/core.hpp>

#include <array>
#include <optional>

namespace coil::vision {

/// The plate frame that the ArUco marker defines (README, "Photo conventions"): origin at the
/// marker's centre, x along its top edge from corner 0 to corner 1, y along its left edge
/// from corner 0 to corner 3, mm; corners in ArUco's order (clockwise from the top-left of the
/// marker as printed). The frame maps photo pixels to plate mm and back through the
/// homography of the plane, undistorting with the lens model when there is one.
class MarkerFrame {
public:
    /// cornersPx: the four marker corners in the photo (px, pixel centres at integers),
    /// ArUco order; the homography is exact through them.
    MarkerFrame(const std::array<cv::Point2d, 4> &cornersPx, double markerSideMm,
                std::optional<CameraCalibration> lens);

    /// The plate point seen at a photo pixel, mm.
    cv::Point2d toPlateMm(cv::Point2d photoPx) const;
    /// Where a plate point appears in the photo, px (lens distortion applied).
    cv::Point2d toPhotoPx(cv::Point2d plateMm) const;
    /// Photo px per plate mm around a plate point (the geometric mean over directions).
    double pxPerMmAt(cv::Point2d plateMm) const;
    /// Whether the plate point lies in front of the camera (not beyond the horizon).
    bool inFront(cv::Point2d plateMm) const;

    const std::array<cv::Point2d, 4> &cornersPx() const { return m_cornersPx; }
    double markerSideMm() const { return m_markerSideMm; }
    /// Plate mm -> undistorted (pinhole) px.
    const cv::Matx33d &plateToUndistortedPx() const { return m_plateToPx; }
    const std::optional<CameraCalibration> &lens() const { return m_lens; }

private:
    std::array<cv::Point2d, 4> m_cornersPx;
    double m_markerSideMm;
    std::optional<CameraCalibration> m_lens;
    cv::Matx33d m_plateToPx;
    cv::Matx33d m_pxToPlate;
};

/// The marker's corners in the plate frame, mm, ArUco order: (-s/2, -s/2), (s/2, -s/2),
/// (s/2, s/2), (-s/2, s/2) for side s.
std::array<cv::Point2d, 4> markerCornersMm(double markerSideMm);

/// The homography taking four points exactly onto four others (nullopt if degenerate).
std::optional<cv::Matx33d> homographyFrom4(const std::array<cv::Point2d, 4> &from,
                                           const std::array<cv::Point2d, 4> &to);

/// What the marker's fit says beyond its corners: how sure the plate frame is away from the
/// marker (the fit's noise, carried through the homography, which a small marker extrapolates
/// far), and whether the lens bends the marker's straight edges (a radial term about the
/// photo's centre, fitted beside the frame: barrel or pincushion distortion no one corrected).
class FrameCheck {
public:
    /// The parameters of one fit: photo px p, straightened by the radial term as
    /// p + (p - c) bend |p - c|^2 / R^2 (c the photo's centre, R its half diagonal), normalised
    /// as (px - centre) / sidePx and taken by the homography g (h33 = 1) to plate mm.
    struct Fit {
        cv::Matx<double, 8, 1> g;
        double bend = 0.0;
    };
    /// The covariance of g and the radial term (0 when it was not fitted).
    using Covariance = cv::Matx<double, 9, 9>;
    FrameCheck() = default;
    FrameCheck(cv::Point2d centrePx, double sidePx, std::optional<CameraCalibration> lens, cv::Size imageSize,
               Fit straight, std::optional<Fit> perSide, std::optional<Fit> bent, const Covariance &covariance,
               double bendSigma);

    /// The covariance (mm^2) of the plate position that the frame gives photo pixel p, and
    /// of the difference of the positions it gives two pixels (which shares most of it): the
    /// fit's noise, and how far a shift per side (a tone curve that moves the sides apart
    /// where the light differs) would move it.
    cv::Matx22d covarianceMm2(cv::Point2d photoPx) const;
    cv::Matx22d differenceCovarianceMm2(cv::Point2d photoPxA, cv::Point2d photoPxB) const;

    /// The radial term fitted with the frame: the fraction by which the lens moves a point at
    /// the photo's half diagonal outward (negative: barrel), and its standard error; none
    /// with a calibration (which undid the lens).
    std::optional<double> bend() const { return m_bent ? std::optional<double>(-m_bent->bend) : std::nullopt; }
    double bendSigma() const { return m_bendSigma; }
    /// Whether the marker's edges bow more than their noise can explain (5 standard errors).
    bool bendSignificant() const;
    /// How far from the straight frame's plate position of photo pixel p the bent fit puts
    /// it, mm: what the bend does to a position there.
    cv::Point2d bendShiftMm(cv::Point2d photoPx) const;
    /// The bow the bend gives the marker's longest side, px (the sagitta).
    double bendBowPx() const;

private:
    using Jacobian = cv::Matx<double, 2, 9>;
    cv::Point2d plateMm(const Fit &fit, cv::Point2d photoPx, Jacobian *jacobian) const;
    cv::Point2d toneModelShiftMm(cv::Point2d photoPx) const;

    cv::Point2d m_centre{0, 0};
    double m_sidePx = 1.0;
    std::optional<CameraCalibration> m_lens;
    cv::Point2d m_imageCentre{0, 0};
    double m_halfDiagonal = 1.0;
    Fit m_straight;
    std::optional<Fit> m_perSide;
    std::optional<Fit> m_bent;
    Covariance m_covariance = Covariance::zeros();
    double m_bendSigma = 0.0;
};

/// How the marker was seen: its mean side in the photo, how straight its edges are (the
/// RMS distance of the edge points from the four fitted lines, px), and how far the
/// camera's tone curve had moved them.
struct MarkerFit {
    double sidePx = 0.0;
    double edgeResidualPx = 0.0;
    /// The outline corrected by the marker's black runs, which no tone curve moves (false:
    /// too few runs seen, the outline as found).
    bool toneCorrected = false;
    /// How far inward the tone curve had moved the outline, px (about +0.5 on a gamma-encoded
    /// photo, 0 on a linear camera's).
    double toneShiftPx = 0.0;
    /// The frame's uncertainty and the lens's bend (when the outline and runs were fitted).
    std::optional<FrameCheck> check;
};

/// Finds ArUco marker markerId (DICT_4X4_50) and builds its frame. Detection runs on
/// grayLevel, a copy of grayFull downscaled by levelScale (<= 1, cv::INTER_AREA), with a
/// fall-back to grayFull; the corners are then refined on grayFull as the intersections of
/// straight lines fitted to the marker's four outer edges (in undistorted px when there is a
/// lens model), and moved to where the printed marker has them by the middles of its black
/// runs (from its outline to the first white cell of the code behind it), which no tone
/// curve moves. Errors say what was (not) found. `fit`, when given, receives how the marker
/// was seen (on success).
Result<MarkerFrame> locateMarker(const cv::Mat &grayFull, const cv::Mat &grayLevel, double levelScale,
                                 int markerId, double markerSideMm,
                                 const std::optional<CameraCalibration> &lens, MarkerFit *fit = nullptr);

} // namespace coil::vision
