// SPDX-License-Identifier: BSD-3-Clause
#include "syntheticplatephoto.h"

#include "markerframe.h"

#include "core/format.h"

#include <opencv2/aruco.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <cstdio>

namespace coil::vision {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
// Grey level of reflectance 1 under unit illumination: headroom for the lighting gradient.
constexpr double kExposure = 0.85 * 255.0;

cv::Point2d apply(const cv::Matx33d &h, cv::Point2d p)
{
    const cv::Vec3d q = h * cv::Vec3d(p.x, p.y, 1.0);
    return {q[0] / q[2], q[1] / q[2]};
}

// The pinhole camera of the scene and its lens.
class SceneCamera {
public:
    explicit SceneCamera(const SyntheticPlateScene &s)
    {
        const double f = s.pxPerMm * s.distanceMm;
        m_lens.cameraMatrix = cv::Matx33d(f, 0, (s.imageSize.width - 1) / 2.0, 0, f,
                                          (s.imageSize.height - 1) / 2.0, 0, 0, 1);
        m_lens.distCoeffs = s.distCoeffs;
        m_lens.imageSize = s.imageSize;

        // Plate frame: x right, y down, z into the plate, seen from above. The camera's z is
        // its viewing direction, tilted from the plate normal; its x is the plate x made
        // perpendicular to z, then rolled.
        const double tilt = s.tiltDeg * kDeg, azimuth = s.tiltAzimuthDeg * kDeg, roll = s.rollDeg * kDeg;
        const cv::Vec3d z(std::sin(tilt) * std::cos(azimuth), std::sin(tilt) * std::sin(azimuth), std::cos(tilt));
        cv::Vec3d x = cv::Vec3d(1, 0, 0) - z * z[0];
        x = cv::normalize(x);
        cv::Vec3d y = z.cross(x);
        const cv::Vec3d xr = std::cos(roll) * x + std::sin(roll) * y;
        const cv::Vec3d yr = z.cross(xr);
        const cv::Matx33d worldToCamera(xr[0], xr[1], xr[2], yr[0], yr[1], yr[2], z[0], z[1], z[2]);
        const cv::Vec3d centre = cv::Vec3d(s.viewCentreMm.x, s.viewCentreMm.y, 0) - s.distanceMm * z;
        const cv::Vec3d t = -(worldToCamera * centre);
        const cv::Matx33d rt(worldToCamera(0, 0), worldToCamera(0, 1), t[0], worldToCamera(1, 0),
                             worldToCamera(1, 1), t[1], worldToCamera(2, 0), worldToCamera(2, 1), t[2]);
        m_plateToPx = m_lens.cameraMatrix * rt;
        m_pxToPlate = m_plateToPx.inv();
    }

    cv::Point2d toPx(cv::Point2d mm) const { return distortPixel(m_lens, apply(m_plateToPx, mm)); }
    cv::Point2d toMm(cv::Point2d px) const { return apply(m_pxToPlate, undistortPixel(m_lens, px)); }

    // d(plate mm) / d(photo px) at a plate point: the inverse of the forward Jacobian.
    cv::Matx22d mmPerPxAt(cv::Point2d mm) const
    {
        const double h = 0.01;
        const cv::Point2d du = (toPx(mm + cv::Point2d(h, 0)) - toPx(mm - cv::Point2d(h, 0))) / (2 * h);
        const cv::Point2d dv = (toPx(mm + cv::Point2d(0, h)) - toPx(mm - cv::Point2d(0, h))) / (2 * h);
        return cv::Matx22d(du.x, dv.x, du.y, dv.y).inv();
    }

    // The photo pixels a plate rectangle covers, with a margin, clipped to the image.
    cv::Rect pixelBox(cv::Point2d minMm, cv::Point2d maxMm, cv::Size image) const
    {
        double x0 = 1e18, y0 = 1e18, x1 = -1e18, y1 = -1e18;
        for (int i = 0; i <= 8; ++i) {
            const double t = i / 8.0;
            for (const cv::Point2d mm : {cv::Point2d(minMm.x + t * (maxMm.x - minMm.x), minMm.y),
                                         cv::Point2d(minMm.x + t * (maxMm.x - minMm.x), maxMm.y),
                                         cv::Point2d(minMm.x, minMm.y + t * (maxMm.y - minMm.y)),
                                         cv::Point2d(maxMm.x, minMm.y + t * (maxMm.y - minMm.y))}) {
                const cv::Point2d px = toPx(mm);
                x0 = std::min(x0, px.x);
                y0 = std::min(y0, px.y);
                x1 = std::max(x1, px.x);
                y1 = std::max(y1, px.y);
            }
        }
        const cv::Rect box(cv::Point(static_cast<int>(std::floor(x0)) - 3, static_cast<int>(std::floor(y0)) - 3),
                           cv::Point(static_cast<int>(std::ceil(x1)) + 4, static_cast<int>(std::ceil(y1)) + 4));
        return box & cv::Rect(cv::Point(0, 0), image);
    }

    const CameraCalibration &lens() const { return m_lens; }
    const cv::Matx33d &plateToPx() const { return m_plateToPx; }

private:
    CameraCalibration m_lens;
    cv::Matx33d m_plateToPx;
    cv::Matx33d m_pxToPlate;
};

// Coverage of a pixel by a plate region whose signed distance (mm, negative inside) is
// `distanceMm` with plate gradient `normalMm`: a one-pixel linear ramp across the edge
// measured in photo pixels, which is symmetric, so the edge stays where it is.
double coverage(double distanceMm, cv::Point2d normalMm, const cv::Matx22d &mmPerPx)
{
    const double gu = mmPerPx(0, 0) * normalMm.x + mmPerPx(1, 0) * normalMm.y;
    const double gv = mmPerPx(0, 1) * normalMm.x + mmPerPx(1, 1) * normalMm.y;
    const double mmPerPxAlongNormal = std::hypot(gu, gv);
    return std::clamp(0.5 - distanceMm / mmPerPxAlongNormal, 0.0, 1.0);
}

double discCoverage(cv::Point2d p, cv::Point2d centre, double radius, const cv::Matx22d &mmPerPx)
{
    const cv::Point2d d = p - centre;
    const double r = std::hypot(d.x, d.y);
    if (r < 1e-12)
        return 1.0;
    return coverage(r - radius, d / r, mmPerPx);
}

// The plate's blotches and grain, over the whole photo (the marks are painted over them).
void paintPlateTexture(std::array<cv::Mat1f, 3> &reflect, const PlateAppearance &look, const SyntheticPlateScene &s)
{
    cv::RNG rng(s.seed * 0xD1B54A32D192ED03ull + 7);
    const cv::Size size = s.imageSize;
    cv::Mat1f weight(size, 0.0f), grain(size, 0.0f);
    if (look.blotchAmount > 0) {
        // Random values on a coarse grid, smoothly interpolated: patches of about the size.
        const double cellPx = std::max(4.0, look.blotchSizeMm * s.pxPerMm);
        cv::Mat1f coarse(static_cast<int>(size.height / cellPx) + 3, static_cast<int>(size.width / cellPx) + 3);
        rng.fill(coarse, cv::RNG::UNIFORM, 0.0, 1.0);
        cv::Mat1f fine;
        cv::resize(coarse, fine, cv::Size(static_cast<int>(coarse.cols * cellPx), static_cast<int>(coarse.rows * cellPx)),
                   0, 0, cv::INTER_CUBIC);
        weight = fine(cv::Rect(cv::Point(0, 0), size)).clone();
        weight = (weight - 0.45) * (look.blotchAmount / 0.55);
        cv::max(weight, 0.0, weight);
        cv::min(weight, look.blotchAmount, weight);
    }
    if (look.textureAmplitude > 0) {
        rng.fill(grain, cv::RNG::NORMAL, 0.0, 1.0);
        const double sigmaPx = std::max(0.5, 0.5 * look.textureSizeMm * s.pxPerMm);
        cv::GaussianBlur(grain, grain, cv::Size(0, 0), sigmaPx);
        cv::Scalar mean, sd;
        cv::meanStdDev(grain, mean, sd);
        grain *= look.textureAmplitude / std::max(sd[0], 1e-9);
    }
    for (int c = 0; c < 3; ++c) {
        cv::Mat1f blotched = look.plateBgr[c] + weight * (look.blotchBgr[c] - look.plateBgr[c]);
        reflect[c] = blotched.mul(1.0f + grain);
    }
}

Status checkScene(const SyntheticPlateScene &s)
{
    if (s.imageSize.width < 32 || s.imageSize.height < 32 || s.imageSize.area() > 100'000'000)
        return Error{format("image size {}x{} px is out of range", s.imageSize.width, s.imageSize.height)};
    if (!(s.markerSideMm > 0) || s.markerId < 0 || s.markerId >= 50)
        return Error{"the marker needs a side > 0 mm and an id from 0 to 49"};
    if (!(s.pxPerMm > 0) || !(s.distanceMm > 0) || !(std::abs(s.tiltDeg) < 75))
        return Error{"the camera needs px/mm > 0, a distance > 0 and a tilt below 75 degrees"};
    if (!(s.targetDotDiameterMm > 0) || !(s.anchorHeadDiameterMm > 0)
        || !(s.anchorBoreDiameterMm >= 0 && s.anchorBoreDiameterMm < s.anchorHeadDiameterMm))
        return Error{"the dot and head diameters must be > 0 mm, the bore smaller than the head"};
    if (!(s.blurSigmaPx >= 0) || !(s.noiseSigma >= 0) || !(s.glare >= 0) || !(s.vignetting >= 0 && s.vignetting < 1)
        || !(std::abs(s.lightingGradient) < 1))
        return Error{"blur, noise and glare must be >= 0; gradient and vignetting below 1"};
    if (s.occludedTarget >= static_cast<int>(s.targetsMm.size()))
        return Error{format("occludedTarget {} is not one of the {} targets", s.occludedTarget, s.targetsMm.size())};
    if (s.appearance && (!(s.appearance->exposure > 0) || s.appearance->jpegQuality < 0
                         || s.appearance->jpegQuality > 100 || !(s.appearance->rimWidthMm >= 0)
                         || !(s.appearance->rimWidthMm < s.anchorHeadDiameterMm / 2 - s.anchorBoreDiameterMm / 2)))
        return Error{"the appearance needs an exposure > 0, a JPEG quality of 0-100 and a rim narrower than the face"};
    const std::size_t n = s.distCoeffs.size();
    if (n != 0 && n != 4 && n != 5 && n != 8)
        return Error{"distCoeffs needs 0, 4, 5 or 8 values"};
    return {};
}

// The strip over a target: a rectangle (centre, unit axis across it, half sizes), turned
// about the target to where it stays farthest from the anchor heads.
struct Strip {
    cv::Point2d centre, across;
    double halfAcross = 0.6, halfAlong = 1.5;

    double distanceMm(cv::Point2d p) const
    {
        const cv::Point2d d = p - centre;
        const double u = std::max(std::abs(d.dot(across)) - halfAcross, 0.0);
        const double v = std::max(std::abs(d.x * across.y - d.y * across.x) - halfAlong, 0.0);
        return std::hypot(u, v);
    }
};

Strip occluderStrip(const SyntheticPlateScene &s)
{
    const cv::Point2d target = s.targetsMm[s.occludedTarget];
    // Its near edge cuts the dot at r (1 - 2 fraction) from the centre.
    const double offset = s.targetDotDiameterMm / 2 * (1 - 2 * s.occludedFraction);
    Strip best;
    double bestClearance = -1e9;
    for (int i = 0; i < 72; ++i) {
        const double angle = 2 * std::numbers::pi * i / 72;
        Strip strip;
        strip.across = {std::cos(angle), std::sin(angle)};
        strip.centre = target + strip.across * (offset + strip.halfAcross);
        double clearance = 1e9;
        for (const auto &a : s.anchorsMm)
            clearance = std::min(clearance, strip.distanceMm(a) - s.anchorHeadDiameterMm / 2);
        if (clearance > bestClearance) {
            bestClearance = clearance;
            best = strip;
        }
    }
    return best;
}

} // namespace

double encodeTone(SyntheticPlateScene::ToneCurve tone, double linear)
{
    const double v = std::clamp(linear, 0.0, 1.0);
    if (tone == SyntheticPlateScene::ToneCurve::Linear)
        return v;
    const double srgb = v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1 / 2.4) - 0.055;
    if (tone == SyntheticPlateScene::ToneCurve::Srgb)
        return srgb;
    // A phone's contrast curve: monotone (slope 1 - 0.35 cos 2 pi s > 0), fixing black,
    // mid-grey and white, darkening the shadows and brightening the highlights.
    return srgb - 0.35 * std::sin(2 * std::numbers::pi * srgb) / (2 * std::numbers::pi);
}

const char *toneName(SyntheticPlateScene::ToneCurve tone)
{
    switch (tone) {
    case SyntheticPlateScene::ToneCurve::Linear: return "linear";
    case SyntheticPlateScene::ToneCurve::Srgb: return "sRGB";
    case SyntheticPlateScene::ToneCurve::Phone: return "phone";
    }
    return "?";
}

double decodeTone(SyntheticPlateScene::ToneCurve tone, double encoded)
{
    // Every curve is monotone: bisection.
    double lo = 0, hi = 1;
    const double target = std::clamp(encoded, 0.0, 1.0);
    for (int i = 0; i < 60; ++i) {
        const double mid = 0.5 * (lo + hi);
        (encodeTone(tone, mid) < target ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

Result<SyntheticPlatePhoto> renderSyntheticPlatePhoto(const SyntheticPlateScene &s)
{
    if (Status valid = checkScene(s); !valid)
        return Error{valid.error()};
    try {
        const SceneCamera camera(s);
        std::mt19937_64 rng(s.seed);
        auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };

        const double plate = uniform(0.45, 0.55);
        const double dotReflectance = uniform(0.06, 0.14);
        const double headReflectance = uniform(0.85, 0.95);
        const double boreReflectance = uniform(0.08, 0.15);
        const double paper = 0.92, ink = 0.05, strip = 0.78;
        const std::optional<PlateAppearance> &look = s.appearance;
        auto grey = [](double v) { return cv::Vec3d(v, v, v); };

        // One reflectance plane for a grey scene, three (B, G, R) for a coloured one.
        const int planes = look ? 3 : 1;
        std::array<cv::Mat1f, 3> reflect;
        for (int c = 0; c < planes; ++c)
            reflect[c] = cv::Mat1f(s.imageSize, static_cast<float>(look ? look->plateBgr[c] : plate));
        if (look && (look->textureAmplitude > 0 || look->blotchAmount > 0))
            paintPlateTexture(reflect, *look, s);
        cv::Mat1f specular(s.imageSize, 0.0f);
        auto paint = [&](int x, int y, double alpha, const cv::Vec3d &value) {
            for (int c = 0; c < planes; ++c) {
                float &v = reflect[c](y, x);
                v = static_cast<float>(v * (1 - alpha) + value[c] * alpha);
            }
        };

        // The marker on its paper, 4x4 supersampled through the exact mapping at each pixel.
        cv::Mat bits;
        cv::aruco::drawMarker(cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50), s.markerId, 6, bits, 1);
        const double half = s.markerSideMm / 2, paperHalf = half + s.markerSideMm / 6, cell = s.markerSideMm / 6;
        const cv::Rect paperBox = camera.pixelBox({-paperHalf, -paperHalf}, {paperHalf, paperHalf}, s.imageSize);
        cv::parallel_for_(cv::Range(paperBox.y, paperBox.y + paperBox.height), [&](const cv::Range &rows) {
            for (int y = rows.start; y < rows.end; ++y) {
                for (int x = paperBox.x; x < paperBox.x + paperBox.width; ++x) {
                    const cv::Point2d p = camera.toMm({double(x), double(y)});
                    const cv::Point2d du = (camera.toMm({x + 0.5, double(y)}) - camera.toMm({x - 0.5, double(y)}));
                    const cv::Point2d dv = (camera.toMm({double(x), y + 0.5}) - camera.toMm({double(x), y - 0.5}));
                    int onPaper = 0;
                    double sum = 0;
                    for (int i = 0; i < 4; ++i) {
                        for (int j = 0; j < 4; ++j) {
                            const double a = (j - 1.5) / 4, b = (i - 1.5) / 4;
                            const cv::Point2d q = p + du * a + dv * b;
                            if (std::abs(q.x) >= paperHalf || std::abs(q.y) >= paperHalf)
                                continue;
                            ++onPaper;
                            if (std::abs(q.x) < half && std::abs(q.y) < half) {
                                const int col = std::clamp(static_cast<int>((q.x + half) / cell), 0, 5);
                                const int row = std::clamp(static_cast<int>((q.y + half) / cell), 0, 5);
                                sum += bits.at<uchar>(row, col) ? paper : ink;
                            } else {
                                sum += paper;
                            }
                        }
                    }
                    if (onPaper > 0)
                        paint(x, y, onPaper / 16.0, grey(sum / onPaper));
                }
            }
        });

        auto forDisc = [&](cv::Point2d centre, double radius, auto &&shade) {
            const cv::Matx22d mmPerPx = camera.mmPerPxAt(centre);
            const cv::Point2d extent(radius + 0.5, radius + 0.5);
            const cv::Rect box = camera.pixelBox(centre - extent, centre + extent, s.imageSize);
            for (int y = box.y; y < box.y + box.height; ++y) {
                for (int x = box.x; x < box.x + box.width; ++x)
                    shade(x, y, camera.toMm({double(x), double(y)}), mmPerPx);
            }
        };

        const double dotRadius = s.targetDotDiameterMm / 2;
        for (const auto &t : s.targetsMm) {
            forDisc(t, dotRadius, [&](int x, int y, cv::Point2d p, const cv::Matx22d &j) {
                const double a = discCoverage(p, t, dotRadius, j);
                if (a > 0)
                    paint(x, y, a, look ? look->dotBgr : grey(dotReflectance));
            });
        }

        // Specks: ellipses, through their scaled radius rho (1 on the edge), whose distance
        // from the edge is about (rho - 1) / |grad rho|.
        for (const auto &sp : s.specks) {
            const double a = sp.lengthMm / 2, b = sp.widthMm / 2;
            const cv::Point2d u(std::cos(sp.angleDeg * kDeg), std::sin(sp.angleDeg * kDeg)), v(-u.y, u.x);
            forDisc(sp.centreMm, a, [&](int x, int y, cv::Point2d p, const cv::Matx22d &j) {
                const cv::Point2d d = p - sp.centreMm;
                const double pu = d.dot(u) / a, pv = d.dot(v) / b;
                const double rho = std::hypot(pu, pv);
                if (rho < 1e-9) {
                    paint(x, y, 1.0, look ? look->speckBgr : grey(dotReflectance));
                    return;
                }
                const cv::Point2d gradient = (u * (pu / a) + v * (pv / b)) / rho;
                const double g = cv::norm(gradient);
                const double alpha = coverage((rho - 1) / g, gradient / g, j);
                if (alpha > 0)
                    paint(x, y, alpha, look ? look->speckBgr : grey(dotReflectance));
            });
        }

        const double headRadius = s.anchorHeadDiameterMm / 2, boreRadius = s.anchorBoreDiameterMm / 2;
        for (const auto &h : s.anchorsMm) {
            // A highlight off-centre on the polished rim, where the light's reflection falls.
            const double angle = uniform(0, 2 * std::numbers::pi);
            const cv::Point2d glareAt = h + uniform(0.55, 0.8) * headRadius * cv::Point2d(std::cos(angle), std::sin(angle));
            const double glareSigma = uniform(0.12, 0.2) * headRadius;
            forDisc(h, headRadius, [&](int x, int y, cv::Point2d p, const cv::Matx22d &j) {
                const double head = discCoverage(p, h, headRadius, j);
                const double bore = boreRadius > 0 ? discCoverage(p, h, boreRadius, j) : 0.0;
                if (head <= 0)
                    return;
                if (!look) {
                    paint(x, y, head, grey(headReflectance));
                } else if (look->rimWidthMm > 0) {
                    paint(x, y, head, grey(look->headRim));
                    const double face = discCoverage(p, h, headRadius - look->rimWidthMm, j);
                    if (face > 0)
                        paint(x, y, face, grey(look->headFace));
                } else {
                    paint(x, y, head, grey(look->headFace));
                }
                if (bore > 0)
                    paint(x, y, bore, grey(look ? look->bore : boreReflectance));
                if (s.glare > 0) {
                    const double d2 = (p - glareAt).dot(p - glareAt);
                    specular(y, x) += static_cast<float>(s.glare / 0.85 * std::exp(-d2 / (2 * glareSigma * glareSigma))
                                                         * (head - bore));
                }
            });
        }

        std::vector<cv::Point2d> occluderMm;
        if (s.occludedTarget >= 0) {
            const Strip st = occluderStrip(s);
            const cv::Point2d along(-st.across.y, st.across.x);
            const double reach = std::max(st.halfAcross, st.halfAlong) + 0.5;
            forDisc(st.centre, reach, [&](int x, int y, cv::Point2d p, const cv::Matx22d &j) {
                const cv::Point2d d = p - st.centre;
                const double u = d.dot(st.across), v = d.dot(along);
                const double a = coverage(std::abs(u) - st.halfAcross, st.across * (u < 0 ? -1 : 1), j)
                                 * coverage(std::abs(v) - st.halfAlong, along * (v < 0 ? -1 : 1), j);
                if (a > 0)
                    paint(x, y, a, grey(strip));
            });
            for (const double su : {-1.0, 1.0}) {
                for (const double sv : {-1.0, 1.0})
                    occluderMm.push_back(st.centre + st.across * (su * st.halfAcross) + along * (su * sv * st.halfAlong));
            }
        }

        // Light: a linear gradient and a vignette over the photo; the highlight is lit too.
        const double exposure = kExposure * (look ? look->exposure : 1.0);
        std::array<cv::Mat1f, 3> radiance;
        for (int c = 0; c < planes; ++c)
            radiance[c] = cv::Mat1f(s.imageSize);
        const double cx = (s.imageSize.width - 1) / 2.0, cy = (s.imageSize.height - 1) / 2.0;
        const double gx = std::cos(s.lightingAzimuthDeg * kDeg), gy = std::sin(s.lightingAzimuthDeg * kDeg);
        const double halfWidth = s.imageSize.width / 2.0, corner2 = cx * cx + cy * cy;
        cv::parallel_for_(cv::Range(0, s.imageSize.height), [&](const cv::Range &rows) {
            for (int y = rows.start; y < rows.end; ++y) {
                const float *g = specular.ptr<float>(y);
                for (int c = 0; c < planes; ++c) {
                    const float *r = reflect[c].ptr<float>(y);
                    float *out = radiance[c].ptr<float>(y);
                    for (int x = 0; x < s.imageSize.width; ++x) {
                        const double dx = x - cx, dy = y - cy;
                        const double light = (1 + s.lightingGradient * (dx * gx + dy * gy) / halfWidth)
                                             * (1 - s.vignetting * (dx * dx + dy * dy) / corner2);
                        out[x] = static_cast<float>(exposure * light * (r[x] + g[x]));
                    }
                }
            }
        });
        if (s.blurSigmaPx > 0) {
            for (int c = 0; c < planes; ++c)
                cv::GaussianBlur(radiance[c], radiance[c], cv::Size(0, 0), s.blurSigmaPx, s.blurSigmaPx,
                                 cv::BORDER_REPLICATE);
        }

        // A slightly warm white balance, independent noise per channel, then 8 bits (clipping
        // what the highlight overexposes).
        cv::RNG noiseRng(s.seed * 0x9E3779B97F4A7C15ull + 1);
        const double tint[3] = {0.93, 1.0, 1.05};
        std::vector<cv::Mat> channels(3);
        cv::Mat1f noise(s.imageSize);
        for (int c = 0; c < 3; ++c) {
            cv::Mat1f channel = radiance[std::min(c, planes - 1)] * tint[c];
            if (s.noiseSigma > 0) {
                noiseRng.fill(noise, cv::RNG::NORMAL, 0.0, s.noiseSigma);
                channel += noise;
            }
            if (s.tone != SyntheticPlateScene::ToneCurve::Linear) {
                for (int y = 0; y < channel.rows; ++y) {
                    float *v = channel.ptr<float>(y);
                    for (int x = 0; x < channel.cols; ++x)
                        v[x] = static_cast<float>(255.0 * encodeTone(s.tone, v[x] / 255.0));
                }
            }
            channel.convertTo(channels[c], CV_8U);
        }
        SyntheticPlatePhoto photo;
        cv::merge(channels, photo.image);
        if (look && look->jpegQuality > 0) {
            std::vector<uchar> bytes;
            cv::imencode(".jpg", photo.image, bytes, {cv::IMWRITE_JPEG_QUALITY, look->jpegQuality});
            photo.image = cv::imdecode(bytes, cv::IMREAD_COLOR);
        }
        photo.camera = camera.lens();
        photo.plateToUndistortedPx = camera.plateToPx();
        const auto cornersMm = markerCornersMm(s.markerSideMm);
        for (int i = 0; i < 4; ++i)
            photo.markerCornersPx[i] = camera.toPx(cornersMm[i]);
        for (const auto &t : s.targetsMm)
            photo.targetsPx.push_back(camera.toPx(t));
        for (const auto &a : s.anchorsMm)
            photo.anchorsPx.push_back(camera.toPx(a));
        photo.occluderMm = std::move(occluderMm);
        return photo;
    } catch (const cv::Exception &e) {
        return Error{format("rendering the synthetic photo failed: {}", e.what())};
    }
}

namespace {

cv::Point2d polar(double radius, double angle)
{
    return {radius * std::cos(angle), radius * std::sin(angle)};
}

double luma(const cv::Vec3d &bgr)
{
    return 0.114 * bgr[0] + 0.587 * bgr[1] + 0.299 * bgr[2];
}

} // namespace

RandomPlateScene randomPlateScene(std::uint64_t seed, cv::Size imageSize)
{
    std::mt19937_64 rng(seed * 0x2545F4914F6CDD1Dull + 17);
    auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
    auto chance = [&](double p) { return uniform(0, 1) < p; };
    auto jitter = [&](cv::Vec3d bgr, double by) {
        for (int c = 0; c < 3; ++c)
            bgr[c] = std::clamp(bgr[c] * uniform(1 - by, 1 + by), 0.0, 1.0);
        return bgr;
    };

    RandomPlateScene r;
    SyntheticPlateScene &s = r.scene;
    s.imageSize = imageSize;
    s.seed = seed;
    PlateAppearance look;

    // Exposure first: it turns the grey levels the kinds are known by into reflectances.
    // kExposure * exposure is the grey level of reflectance 1.
    look.exposure = uniform(0.95, 1.15);
    const double dim = chance(0.25) ? uniform(0.35, 0.5) : 1.0; // the whole photo at ~40 %
    const double levels = kExposure * look.exposure;
    const int kind = static_cast<int>(uniform(0, 4));
    double faceAbovePlate = 0; // grey levels at normal exposure
    double paleGrey = 0;       // a pale plate's grey level in its photos
    switch (kind) {
    case 0: { // pale translucent silicone (Ecoflex): grey 195-235, heads 20-45 levels brighter
        r.plateKind = "pale";
        paleGrey = uniform(195, 235);
        look.plateBgr = jitter(cv::Vec3d(1, 1, 1) * (paleGrey / levels), 0.03);
        faceAbovePlate = uniform(20, std::min(45.0, 254 - paleGrey));
        look.headFace = luma(look.plateBgr) + faceAbovePlate / levels;
        look.textureAmplitude = uniform(0, 0.015);
        break;
    }
    case 1: // mid-grey silicone
        r.plateKind = "grey";
        look.plateBgr = jitter(cv::Vec3d(1, 1, 1) * uniform(0.35, 0.6), 0.05);
        look.headFace = uniform(0.8, 0.95);
        look.textureAmplitude = uniform(0, 0.03);
        break;
    case 2: // dark (black-dyed) silicone
        r.plateKind = "dark";
        look.plateBgr = jitter(cv::Vec3d(1, 1, 1) * uniform(0.15, 0.25), 0.05);
        look.headFace = uniform(0.7, 0.95);
        look.textureAmplitude = uniform(0, 0.03);
        break;
    default: // porcine tissue: pink-red, blotches of blood or fat, a fine grain
        r.plateKind = "tissue";
        look.plateBgr = jitter({0.38, 0.32, 0.72}, 0.12);
        look.blotchBgr = chance(0.5) ? jitter({0.2, 0.15, 0.5}, 0.1) : jitter({0.7, 0.68, 0.8}, 0.08);
        look.blotchAmount = uniform(0.3, 0.8);
        look.blotchSizeMm = uniform(3, 10);
        look.textureAmplitude = uniform(0.03, 0.08);
        look.textureSizeMm = uniform(0.1, 0.3);
        look.headFace = uniform(0.8, 0.95);
        break;
    }
    look.headFace = std::min(look.headFace, 254.0 / levels);
    // A steel rim darker than the face (on a pale plate darker than the plate too), or none.
    if (chance(0.5)) {
        look.headRim = uniform(0.45, 0.75);
        look.rimWidthMm = uniform(0.08, 0.2);
    }
    look.bore = uniform(0.05, 0.2);
    // Black ink anywhere (on a dark plate the darkest, as a lab would print to see the dots);
    // coloured ink (blue, red, green) where it is clearly darker than the plate in grey.
    look.dotBgr = jitter(cv::Vec3d(1, 1, 1) * uniform(0.03, std::min(0.1, 0.4 * luma(look.plateBgr))), 0.1);
    if (chance(0.4)) {
        const cv::Vec3d inks[3] = {{0.45, 0.18, 0.08}, {0.1, 0.1, 0.5}, {0.15, 0.33, 0.1}};
        const cv::Vec3d colour = jitter(inks[static_cast<int>(uniform(0, 3))], 0.1);
        if (luma(colour) < 0.6 * luma(look.plateBgr))
            look.dotBgr = colour;
    }
    look.exposure *= dim;
    look.jpegQuality = chance(0.6) ? static_cast<int>(uniform(80, 101)) : 0;
    s.markerSideMm = uniform(12, 25);

    // Layout: nine targets on a ring beside the marker, one anchor 1.9-3 mm from each, the
    // dots found in the photo; or the paper's three targets, three anchors 0.3-3 mm from each,
    // the targets from the plan.
    r.targetsFromPlan = chance(0.5);
    const double paperHalf = s.markerSideMm / 2 + s.markerSideMm / 6;
    const double ring = r.targetsFromPlan ? 12.0 : uniform(18, 24);
    const double turn = uniform(0, 2 * std::numbers::pi);
    const cv::Point2d centre(paperHalf + ring + uniform(5, 8), uniform(-4, 4));
    const int targets = r.targetsFromPlan ? 3 : 9;
    for (int i = 0; i < targets; ++i)
        s.targetsMm.push_back(centre + polar(ring, turn + 2 * std::numbers::pi * i / targets));
    const double minError = r.targetsFromPlan ? 0.3 : 1.9;
    for (int t = 0; t < targets; ++t) {
        for (int k = 0; k < (r.targetsFromPlan ? 3 : 1); ++k) {
            for (int attempt = 0; attempt < 500; ++attempt) {
                const cv::Point2d a = s.targetsMm[t] + polar(uniform(minError, 3.0), uniform(0, 2 * std::numbers::pi));
                const bool clear = std::all_of(s.anchorsMm.begin(), s.anchorsMm.end(), [&](cv::Point2d b) {
                    return cv::norm(a - b) >= s.anchorHeadDiameterMm + 0.4;
                });
                if (clear) {
                    s.anchorsMm.push_back(a);
                    r.intendedTarget.push_back(t);
                    break;
                }
            }
        }
    }

    // The camera sees the marker's paper and every mark with a margin.
    cv::Point2d lo(-paperHalf - 2, -paperHalf - 2), hi(paperHalf + 2, paperHalf + 2);
    for (const auto &p : s.targetsMm) {
        lo = {std::min(lo.x, p.x - 5), std::min(lo.y, p.y - 5)};
        hi = {std::max(hi.x, p.x + 5), std::max(hi.y, p.y + 5)};
    }
    s.viewCentreMm = (lo + hi) / 2;
    s.pxPerMm = 0.8 * std::min(imageSize.width / (hi.x - lo.x), imageSize.height / (hi.y - lo.y));
    s.distanceMm = uniform(250, 450);
    s.tiltDeg = uniform(0, 15);
    s.tiltAzimuthDeg = uniform(0, 360);
    s.rollDeg = uniform(-10, 10);
    s.blurSigmaPx = uniform(0.6, 1.8);
    // Sensor noise; a dim photo has the gain up, hence more.
    s.noiseSigma = dim < 1 ? uniform(2, 5) : uniform(0.5, 3);
    s.lightingGradient = uniform(0, 0.35);
    s.lightingAzimuthDeg = uniform(0, 360);
    s.vignetting = uniform(0, 0.35);
    s.glare = chance(0.7) ? uniform(0.3, 2.0) : 0.0;
    // The camera's tone curve: a machine-vision camera's linear data, or (as every ordinary
    // JPEG) sRGB, or a phone's contrast curve on top. Drawn last, so that the other draws,
    // and the example photos made from them, are as they were.
    const double toneDraw = uniform(0, 1);
    s.tone = toneDraw < 0.25 ? SyntheticPlateScene::ToneCurve::Linear
           : toneDraw < 0.7  ? SyntheticPlateScene::ToneCurve::Srgb
                             : SyntheticPlateScene::ToneCurve::Phone;

    // A pale plate is known by the grey levels its photos show (above), which are encoded:
    // under a curve, the reflectances that give those levels.
    if (paleGrey > 0 && s.tone != SyntheticPlateScene::ToneCurve::Linear) {
        const double plateLight = 255.0 * decodeTone(s.tone, paleGrey / 255.0) / levels;
        look.plateBgr *= plateLight / (paleGrey / levels);
        look.headFace = std::min(255.0 * decodeTone(s.tone, (paleGrey + faceAbovePlate) / 255.0) / levels, 254.0 / levels);
    }

    // Drawn after everything above, so that the scenes without these are as they were.
    // Dots under heads: one or two anchors set close to their targets, their heads over the
    // dot's edge (a head's edge 0.05-0.55 mm into the dot) -- the good case.
    int dotsUnderHeads = 0;
    if (!r.targetsFromPlan && chance(0.3)) {
        const int moves = chance(0.5) ? 2 : 1;
        for (int m = 0; m < moves; ++m) {
            const auto i = static_cast<std::size_t>(uniform(0, static_cast<double>(s.anchorsMm.size())));
            const cv::Point2d target = s.targetsMm[static_cast<std::size_t>(r.intendedTarget[i])];
            const cv::Point2d a = target + polar(uniform(1.2, 1.7), uniform(0, 2 * std::numbers::pi));
            bool clear = true;
            for (std::size_t j = 0; j < s.anchorsMm.size(); ++j)
                clear = clear && (j == i || cv::norm(a - s.anchorsMm[j]) >= s.anchorHeadDiameterMm + 0.4);
            if (clear) {
                s.anchorsMm[i] = a;
                ++dotsUnderHeads;
            }
        }
    }
    // Specks (dirt, dried blood, debris): 2:1 dark ellipses about a dot's size, near the
    // anchors, where one could be taken for a target.
    if (chance(0.35)) {
        look.speckBgr = jitter(look.plateBgr * uniform(0.1, 0.5), 0.1);
        const int count = 1 + static_cast<int>(uniform(0, 3));
        for (int k = 0, attempt = 0; k < count && attempt < 200; ++attempt) {
            SyntheticPlateScene::Speck sp;
            sp.lengthMm = uniform(1.3, 2.6);
            sp.widthMm = sp.lengthMm / uniform(1.7, 2.5);
            sp.angleDeg = uniform(0, 180);
            const cv::Point2d near = s.anchorsMm[static_cast<std::size_t>(uniform(0, static_cast<double>(s.anchorsMm.size())))];
            sp.centreMm = near + polar(uniform(1.8, 4.0), uniform(0, 2 * std::numbers::pi));
            const double reach = sp.lengthMm / 2 + 0.3;
            bool clear = std::abs(sp.centreMm.x) > paperHalf + reach + 1 || std::abs(sp.centreMm.y) > paperHalf + reach + 1;
            for (const auto &a : s.anchorsMm)
                clear = clear && cv::norm(sp.centreMm - a) > reach + s.anchorHeadDiameterMm / 2;
            for (const auto &t : s.targetsMm)
                clear = clear && cv::norm(sp.centreMm - t) > reach + s.targetDotDiameterMm / 2;
            for (const auto &o : s.specks)
                clear = clear && cv::norm(sp.centreMm - o.centreMm) > reach + o.lengthMm / 2 + 0.3;
            if (clear) {
                s.specks.push_back(sp);
                ++k;
            }
        }
    }
    // A phone's camera: a wide lens (focal length 0.75-1.1 times the image width) close to
    // the plate, its barrel distortion corrected in the phone or not.
    double focalPx = s.pxPerMm * s.distanceMm;
    if (chance(0.25)) {
        focalPx = uniform(0.75, 1.1) * imageSize.width;
        s.distanceMm = focalPx / s.pxPerMm;
        s.distCoeffs = {chance(0.5) ? uniform(-0.15, -0.05) : uniform(-0.01, 0.01), 0.0, 0.0, 0.0};
    }
    s.appearance = look;

    char text[640];
    std::snprintf(text, sizeof text,
                  "seed %llu: %s plate BGR %.2f %.2f %.2f (face +%.0f), blotches %.2f, texture %.3f; face %.2f "
                  "rim %.2f/%.2f mm bore %.2f; ink BGR %.2f %.2f %.2f; exposure %.2f%s, noise %.1f, blur %.1f px, "
                  "JPEG q%d, %s tone; marker %.1f mm, %.1f px/mm, tilt %.1f; gradient %.2f vignette %.2f glare %.1f; %s; "
                  "%d dots under heads, %zu specks; focal %.0f px, k1 %.3f",
                  static_cast<unsigned long long>(seed), r.plateKind.c_str(), look.plateBgr[0], look.plateBgr[1],
                  look.plateBgr[2], faceAbovePlate, look.blotchAmount, look.textureAmplitude, look.headFace,
                  look.headRim, look.rimWidthMm, look.bore, look.dotBgr[0], look.dotBgr[1], look.dotBgr[2],
                  look.exposure, dim < 1 ? " (dim)" : "", s.noiseSigma, s.blurSigmaPx, look.jpegQuality,
                  toneName(s.tone),
                  s.markerSideMm, s.pxPerMm, s.tiltDeg, s.lightingGradient, s.vignetting, s.glare,
                  r.targetsFromPlan ? "3 targets x 3 anchors, from the plan" : "9 targets x 1 anchor, from the photo",
                  dotsUnderHeads, s.specks.size(), focalPx, lensK1(s));
    r.description = text;
    return r;
}

} // namespace coil::vision
