// SPDX-License-Identifier: BSD-3-Clause
#include "syntheticplatephoto.h"

#include "markerframe.h"

#include "core/format.h"

#include <opencv2/aruco.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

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

        cv::Mat1f reflect(s.imageSize, static_cast<float>(plate));
        cv::Mat1f specular(s.imageSize, 0.0f);
        auto paint = [&](int x, int y, double alpha, double value) {
            float &v = reflect(y, x);
            v = static_cast<float>(v * (1 - alpha) + value * alpha);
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
                        paint(x, y, onPaper / 16.0, sum / onPaper);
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
                    paint(x, y, a, dotReflectance);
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
                paint(x, y, head, headReflectance);
                if (bore > 0)
                    paint(x, y, bore, boreReflectance);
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
                    paint(x, y, a, strip);
            });
            for (const double su : {-1.0, 1.0}) {
                for (const double sv : {-1.0, 1.0})
                    occluderMm.push_back(st.centre + st.across * (su * st.halfAcross) + along * (su * sv * st.halfAlong));
            }
        }

        // Light: a linear gradient and a vignette over the photo; the highlight is lit too.
        cv::Mat1f radiance(s.imageSize);
        const double cx = (s.imageSize.width - 1) / 2.0, cy = (s.imageSize.height - 1) / 2.0;
        const double gx = std::cos(s.lightingAzimuthDeg * kDeg), gy = std::sin(s.lightingAzimuthDeg * kDeg);
        const double halfWidth = s.imageSize.width / 2.0, corner2 = cx * cx + cy * cy;
        cv::parallel_for_(cv::Range(0, s.imageSize.height), [&](const cv::Range &rows) {
            for (int y = rows.start; y < rows.end; ++y) {
                const float *r = reflect.ptr<float>(y);
                const float *g = specular.ptr<float>(y);
                float *out = radiance.ptr<float>(y);
                for (int x = 0; x < s.imageSize.width; ++x) {
                    const double dx = x - cx, dy = y - cy;
                    const double light = (1 + s.lightingGradient * (dx * gx + dy * gy) / halfWidth)
                                         * (1 - s.vignetting * (dx * dx + dy * dy) / corner2);
                    out[x] = static_cast<float>(kExposure * light * (r[x] + g[x]));
                }
            }
        });
        if (s.blurSigmaPx > 0)
            cv::GaussianBlur(radiance, radiance, cv::Size(0, 0), s.blurSigmaPx, s.blurSigmaPx, cv::BORDER_REPLICATE);

        // A slightly warm white balance, independent noise per channel, then 8 bits (clipping
        // what the highlight overexposes).
        cv::RNG noiseRng(s.seed * 0x9E3779B97F4A7C15ull + 1);
        const double tint[3] = {0.93, 1.0, 1.05};
        std::vector<cv::Mat> channels(3);
        cv::Mat1f noise(s.imageSize);
        for (int c = 0; c < 3; ++c) {
            cv::Mat1f channel = radiance * tint[c];
            if (s.noiseSigma > 0) {
                noiseRng.fill(noise, cv::RNG::NORMAL, 0.0, s.noiseSigma);
                channel += noise;
            }
            channel.convertTo(channels[c], CV_8U);
        }
        SyntheticPlatePhoto photo;
        cv::merge(channels, photo.image);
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

} // namespace coil::vision
