// SPDX-License-Identifier: BSD-3-Clause
#include "core/model/balloon.h"

#include "core/format.h"

#include <algorithm>
#include <cmath>

namespace coil {

namespace {

Status positive(double value, const char *field)
{
    if (!std::isfinite(value) || value <= 0.0)
        return Error{format("balloon parameter {} must be a positive number, got {}", field, value)};
    return {};
}

} // namespace

Result<BalloonModel> BalloonModel::create(const BalloonParams &p)
{
    for (const auto &[value, field] : {std::pair{p.radiusMm, "radiusMm"},
                                       std::pair{p.filmThicknessMm, "filmThicknessMm"},
                                       std::pair{p.youngsModulusNPerMm2, "youngsModulusNPerMm2"},
                                       std::pair{p.maxPressureKPa, "maxPressureKPa"}}) {
        if (auto status = positive(value, field); !status)
            return Error{status.error()};
    }
    for (int i = 0; i < 3; ++i) {
        for (const auto &[value, field] : {std::pair{p.openEndCorrection[i], "openEndCorrection"},
                                           std::pair{p.deflatedLengthMm[i], "deflatedLengthMm"}}) {
            if (!std::isfinite(value) || value <= 0.0)
                return Error{format("balloon parameter {} of chamber {} must be a positive number, got {}",
                                    field, i + 1, value)};
        }
    }
    for (int i = 0; i < 3; ++i) {
        if (!std::isfinite(p.stictionBelowKPa[i]) || p.stictionBelowKPa[i] < 0.0
            || p.stictionBelowKPa[i] > p.maxPressureKPa)
            return Error{format("balloon parameter stictionBelowKPa of chamber {} must be from 0 to {} kPa, got {}",
                                i + 1, p.maxPressureKPa, p.stictionBelowKPa[i])};
        if (!std::isfinite(p.playMm[i]) || p.playMm[i] < 0.0 || p.playMm[i] > 10.0
            || !std::isfinite(p.stictionPlayMm[i]) || p.stictionPlayMm[i] < 0.0 || p.stictionPlayMm[i] > 10.0)
            return Error{format("balloon parameters playMm and stictionPlayMm of chamber {} must be from 0 to 10 mm, "
                                "got {} and {}", i + 1, p.playMm[i], p.stictionPlayMm[i])};
        if (!std::isfinite(p.stictionExponent[i]) || p.stictionExponent[i] < 1.0 || p.stictionExponent[i] > 6.0)
            return Error{format("balloon parameter stictionExponent of chamber {} must be from 1 to 6, got {}",
                                i + 1, p.stictionExponent[i])};
    }
    if (p.balloonsPerStack < 1)
        return Error{format("balloon parameter balloonsPerStack must be at least 1, got {}",
                            p.balloonsPerStack)};
    return BalloonModel(p);
}

BalloonModel::BalloonModel(const BalloonParams &p)
    : m_params(p)
{
    const double a4 = std::pow(p.radiusMm, 4);
    const double perKPa = a4 / (p.youngsModulusNPerMm2 * p.filmThicknessMm) / 1000.0;
    for (int i = 0; i < 3; ++i) {
        m_strokePerCbrtKPa[i] = p.balloonsPerStack * 1.324 * p.openEndCorrection[i] * std::cbrt(perKPa);
        m_maxLengthMm[i] = p.deflatedLengthMm[i] + m_strokePerCbrtKPa[i] * std::cbrt(p.maxPressureKPa);
    }
}

Eigen::Vector3d BalloonModel::minLengthsMm() const
{
    return {minLengthMm(0), minLengthMm(1), minLengthMm(2)};
}

Eigen::Vector3d BalloonModel::maxLengthsMm() const
{
    return {maxLengthMm(0), maxLengthMm(1), maxLengthMm(2)};
}

double BalloonModel::maxStrokeMm() const
{
    return std::max({strokeMm(0), strokeMm(1), strokeMm(2)});
}

Result<double> BalloonModel::lengthMm(int chamber, double pressureKPa) const
{
    if (!std::isfinite(pressureKPa) || pressureKPa < 0.0 || pressureKPa > m_params.maxPressureKPa)
        return Error{format("pressure {} kPa is outside 0 to {} kPa", pressureKPa,
                            m_params.maxPressureKPa)};
    return lengthMmClamped(chamber, pressureKPa);
}

Result<double> BalloonModel::pressureKPa(int chamber, double lengthMm) const
{
    if (!std::isfinite(lengthMm) || lengthMm < minLengthMm(chamber) || lengthMm > maxLengthMm(chamber))
        return Error{format("chamber {} length {} mm is outside {} to {} mm", chamber + 1, lengthMm,
                            minLengthMm(chamber), maxLengthMm(chamber))};
    return pressureKPaClamped(chamber, lengthMm);
}

double BalloonModel::lengthMmClamped(int chamber, double pressureKPa) const
{
    const double p = std::clamp(pressureKPa, 0.0, m_params.maxPressureKPa);
    return m_params.deflatedLengthMm[chamber] + m_strokePerCbrtKPa[chamber] * std::cbrt(effectivePressureKPa(chamber, p));
}

double BalloonModel::effectivePressureKPa(int chamber, double p) const
{
    const double ps = m_params.stictionBelowKPa[chamber];
    if (!(p < ps) || p <= 0.0)
        return p;
    return ps * std::pow(p / ps, m_params.stictionExponent[chamber]);
}

double BalloonModel::playMm(int chamber, double p) const
{
    const double above = m_params.playMm[chamber];
    const double ps = m_params.stictionBelowKPa[chamber];
    if (!(ps > 0.0) || !(p < ps))
        return above;
    const double depth = std::clamp(1.0 - p / ps, 0.0, 1.0);
    return above + (m_params.stictionPlayMm[chamber] - above) * depth;
}

double BalloonModel::pressureOfEffectiveKPa(int chamber, double sigma) const
{
    const double ps = m_params.stictionBelowKPa[chamber];
    if (!(sigma < ps) || sigma <= 0.0)
        return sigma;
    return ps * std::pow(sigma / ps, 1.0 / m_params.stictionExponent[chamber]);
}

double BalloonModel::pressureKPaClamped(int chamber, double lengthMm) const
{
    const double stroke = std::clamp(lengthMm, minLengthMm(chamber), maxLengthMm(chamber)) - minLengthMm(chamber);
    const double r = stroke / m_strokePerCbrtKPa[chamber];
    return std::min(pressureOfEffectiveKPa(chamber, r * r * r), m_params.maxPressureKPa);
}

Eigen::Vector3d BalloonModel::lengthsMmClamped(const Eigen::Vector3d &pressuresKPa) const
{
    return {lengthMmClamped(0, pressuresKPa(0)), lengthMmClamped(1, pressuresKPa(1)),
            lengthMmClamped(2, pressuresKPa(2))};
}

Eigen::Vector3d BalloonModel::pressuresKPaClamped(const Eigen::Vector3d &lengthsMm) const
{
    return {pressureKPaClamped(0, lengthsMm(0)), pressureKPaClamped(1, lengthsMm(1)),
            pressureKPaClamped(2, lengthsMm(2))};
}

} // namespace coil
