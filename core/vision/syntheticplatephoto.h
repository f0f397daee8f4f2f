// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "cameracalibration.h"

#include "core/result.h"

#include <opencv2/core.hpp>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace coil::vision {

/// How the plate and its marks look, beyond the fixed scenes' plain grey plate: reflectances
/// 0..1 (BGR for the plate and the ink, grey for the metal) as lit by unit illumination.
struct PlateAppearance {
    cv::Vec3d plateBgr{0.5, 0.5, 0.5};
    /// Low-frequency blotches (tissue: blood, fat): up to blotchAmount of the way toward
    /// blotchBgr, in patches about blotchSizeMm across.
    cv::Vec3d blotchBgr{0.5, 0.5, 0.5};
    double blotchAmount = 0.0;
    double blotchSizeMm = 6.0;
    /// Fine texture: the plate's brightness varies by this fraction (sigma) over grains of
    /// textureSizeMm.
    double textureAmplitude = 0.0;
    double textureSizeMm = 0.15;
    cv::Vec3d dotBgr{0.08, 0.08, 0.08};
    /// Specks of dirt, dried blood or debris (SyntheticPlateScene::specks).
    cv::Vec3d speckBgr{0.12, 0.1, 0.1};
    /// A head's polished face, its steel rim (rimWidthMm wide at the outer edge; 0: none) and
    /// its bore.
    double headFace = 0.9;
    double headRim = 0.6;
    double rimWidthMm = 0.0;
    double bore = 0.1;
    /// Multiplies the camera's exposure (0.4: a dim photo).
    double exposure = 1.0;
    /// Stored as JPEG of this quality (1-100); 0: not compressed.
    int jpegQuality = 0;
};

/// A simulated top-view photo of the plate: what is on it (plate frame, mm) and how the
/// camera, lens and lighting see it.
struct SyntheticPlateScene {
    cv::Size imageSize{1600, 1200};

    /// The ArUco marker (DICT_4X4_50) centred at the plate origin, printed with a white margin
    /// of one cell (a sixth of its side).
    double markerSideMm = 20.0;
    int markerId = 0;

    std::vector<cv::Point2d> targetsMm;
    std::vector<cv::Point2d> anchorsMm;
    double targetDotDiameterMm = 1.5;
    double anchorHeadDiameterMm = 2.0;
    double anchorBoreDiameterMm = 1.0;

    /// The camera looks at viewCentreMm (shown at the image centre) from distanceMm, its axis
    /// tilted by tiltDeg from the plate normal toward the plate direction tiltAzimuthDeg and
    /// turned by rollDeg about itself; pxPerMm is the scale at the view centre without tilt.
    /// A shorter distance gives a stronger perspective.
    cv::Point2d viewCentreMm{0.0, 0.0};
    double pxPerMm = 15.0;
    double distanceMm = 300.0;
    double tiltDeg = 0.0;
    double tiltAzimuthDeg = 0.0;
    double rollDeg = 0.0;
    /// Lens distortion in OpenCV's model (k1 k2 p1 p2 [k3 [k4 k5 k6]]); empty: none.
    std::vector<double> distCoeffs;

    /// Optical blur (Gaussian sigma, px) and sensor noise (sigma per channel, grey levels).
    double blurSigmaPx = 1.0;
    double noiseSigma = 2.0;
    /// How the camera encodes the light it measured (blurred, noisy) into grey levels:
    /// Linear (a machine-vision camera's raw data), Srgb (the sRGB curve: every ordinary JPEG
    /// and PNG) or Phone (sRGB with a phone's S-shaped contrast curve on top: darker shadows,
    /// brighter highlights).
    enum class ToneCurve { Linear, Srgb, Phone };
    ToneCurve tone = ToneCurve::Linear;
    /// Illumination 1 +/- lightingGradient at the image edges along lightingAzimuthDeg, and a
    /// fall-off of vignetting toward the corners.
    double lightingGradient = 0.0;
    double lightingAzimuthDeg = 0.0;
    double vignetting = 0.0;
    /// Peak of the specular highlight on each anchor head, in units of full scale (0: none;
    /// above 1 the highlight saturates and blooms).
    double glare = 0.0;
    /// A light strip (tape, an instrument) covering this fraction of the width of target
    /// occludedTarget (-1: none), on the side away from the anchors.
    int occludedTarget = -1;
    double occludedFraction = 0.3;

    /// Specks of dirt, dried blood or debris on the plate: dark ellipses that are not marks
    /// (drawn over the dots, under the heads).
    struct Speck {
        cv::Point2d centreMm;
        double lengthMm = 1.5, widthMm = 0.75;
        double angleDeg = 0.0;
    };
    std::vector<Speck> specks;

    /// Seeds the noise and the small random choices (reflectances, glare spots).
    std::uint64_t seed = 1;

    /// The plate's look; unset: a grey plate of reflectance 0.45-0.55 with dark dots and
    /// bright heads (the fixed scenes).
    std::optional<PlateAppearance> appearance;
};

/// A random scene of seed `seed` (the same seed, the same scene): a plate of one of the kinds
/// labs use (pale translucent silicone, mid-grey, dark, porcine tissue), photographed from
/// above with a small tilt, under a random light (gradient, vignette, glare, dim exposure
/// with its sensor noise), blurred, maybe stored as JPEG of quality 80-100; nine targets on a
/// ring with one anchor 1.9-3 mm from each (dots visible: targetsFromPlan false; sometimes one
/// or two anchors 1.2-1.7 mm from theirs, their heads over part of the dot) or the paper's
/// three targets with three anchors 0.3-3 mm from each (dots may be covered: from the plan).
/// Sometimes specks (2:1 dark ellipses about a dot's size) lie on the plate, and sometimes
/// the camera is a phone's: a wide lens close to the plate, its distortion corrected by the
/// phone (|k1| <= 0.01) or not (k1 -0.05 to -0.15).
struct RandomPlateScene {
    SyntheticPlateScene scene;
    std::string plateKind; ///< "pale", "grey", "dark" or "tissue"
    /// Per anchor, the target it was aimed at.
    std::vector<int> intendedTarget;
    bool targetsFromPlan = false;
    /// One line with the seed and every random parameter, to re-render or report it.
    std::string description;
};
RandomPlateScene randomPlateScene(std::uint64_t seed, cv::Size imageSize = {1280, 960});

/// A scene's lens distortion k1 (0: a straight lens).
inline double lensK1(const SyntheticPlateScene &scene)
{
    return scene.distCoeffs.empty() ? 0.0 : scene.distCoeffs[0];
}

/// The scene's tone curve at a linear level 0..1 (clamped), 0..1, and its inverse.
double encodeTone(SyntheticPlateScene::ToneCurve tone, double linear);
double decodeTone(SyntheticPlateScene::ToneCurve tone, double encoded);
/// "linear", "sRGB" or "phone".
const char *toneName(SyntheticPlateScene::ToneCurve tone);

/// The photo and its exact ground truth.
struct SyntheticPlatePhoto {
    cv::Mat image; ///< 8-bit BGR
    /// The camera that took it (imageSize, cameraMatrix, the scene's distCoeffs).
    CameraCalibration camera;
    /// Plate mm -> undistorted px.
    cv::Matx33d plateToUndistortedPx;
    /// Exact photo positions (px, distorted), of the marker corners in ArUco order and of the
    /// centres of the targets and anchors in the scene's order.
    std::array<cv::Point2d, 4> markerCornersPx;
    std::vector<cv::Point2d> targetsPx;
    std::vector<cv::Point2d> anchorsPx;
    /// The occluding strip's corners, plate mm, in order around it (empty: none).
    std::vector<cv::Point2d> occluderMm;
};

/// Renders the scene. Every mark is drawn through the exact plate-to-photo mapping with
/// analytic anti-aliasing (discs become ellipses under perspective; the marker is 4x4
/// supersampled), then lit, blurred, made noisy and quantised. Errors for impossible scenes.
Result<SyntheticPlatePhoto> renderSyntheticPlatePhoto(const SyntheticPlateScene &scene);

} // namespace coil::vision
