// SPDX-License-Identifier: BSD-3-Clause
#include "balloon.h"

#include "format.h"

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
                                       std::pair{p.openEndCorrection, "openEndCorrection"},
                                       std::pair{p.deflatedLengthMm, "deflatedLengthMm"},
                                       std::pair{p.maxPressureKPa, "maxPressureKPa"}}) {
        if (auto status = positive(value, field); !status)
            return Error{status.error()};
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
    m_strokePerCbrtKPa = p.balloonsPerStack * 1.324 * p.openEndCorrection * std::cbrt(perKPa);
    m_maxLengthMm = p.deflatedLengthMm + m_strokePerCbrtKPa * std::cbrt(p.maxPressureKPa);
}

Result<double> BalloonModel::lengthMm(double pressureKPa) const
{
    if (!std::isfinite(pressureKPa) || pressureKPa < 0.0 || pressureKPa > m_params.maxPressureKPa)
        return Error{format("pressure {} kPa is outside 0 to {} kPa", pressureKPa,
                            m_params.maxPressureKPa)};
    return lengthMmClamped(pressureKPa);
}

Result<double> BalloonModel::pressureKPa(double lengthMm) const
{
    if (!std::isfinite(lengthMm) || lengthMm < minLengthMm() || lengthMm > maxLengthMm())
        return Error{format("chamber length {} mm is outside {} to {} mm", lengthMm,
                            minLengthMm(), maxLengthMm())};
    return pressureKPaClamped(lengthMm);
}

double BalloonModel::lengthMmClamped(double pressureKPa) const
{
    const double p = std::clamp(pressureKPa, 0.0, m_params.maxPressureKPa);
    return m_params.deflatedLengthMm + m_strokePerCbrtKPa * std::cbrt(p);
}

double BalloonModel::pressureKPaClamped(double lengthMm) const
{
    const double stroke = std::clamp(lengthMm, minLengthMm(), maxLengthMm()) - minLengthMm();
    const double r = stroke / m_strokePerCbrtKPa;
    return std::min(r * r * r, m_params.maxPressureKPa);
}

} // namespace coil
