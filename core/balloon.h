// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "result.h"

namespace coil {

/// Parameters of one balloon stack (paper, Balloon Mechanics Model; DESIGN.md defaults).
struct BalloonParams {
    double radiusMm = 4.0;             ///< a, film radius
    double filmThicknessMm = 0.038;    ///< h
    double youngsModulusNPerMm2 = 13.4; ///< E at 50 % strain
    double openEndCorrection = 0.41;   ///< c < 1, open ends of the balloons
    int balloonsPerStack = 20;         ///< n
    double deflatedLengthMm = 10.0;    ///< ℓ0
    double maxPressureKPa = 100.0;     ///< the saline ceiling
};

/// The stack length model ℓ(p) = n d(p) + ℓ0 with d(p) = 1.324 c (p a⁴ / (E h))^(1/3),
/// p in N/mm² (1 kPa = 0.001 N/mm²), and its closed-form inverse.
///
/// The model is known to be off below about 5 kPa, where stiction between the films makes
/// the real stack lag (DESIGN.md); it is the controller's nominal model, not the plant.
class BalloonModel {
public:
    /// Checks the parameters; the message names the first bad field.
    static Result<BalloonModel> create(const BalloonParams &params);

    const BalloonParams &params() const { return m_params; }

    double minLengthMm() const { return m_params.deflatedLengthMm; }
    double maxLengthMm() const { return m_maxLengthMm; }
    /// Stroke between 0 kPa and the pressure ceiling.
    double strokeMm() const { return m_maxLengthMm - m_params.deflatedLengthMm; }

    /// ℓ(p), checked: p must be finite and within [0, maxPressureKPa].
    Result<double> lengthMm(double pressureKPa) const;
    /// p(ℓ), checked: ℓ must be finite and within [minLengthMm, maxLengthMm].
    Result<double> pressureKPa(double lengthMm) const;

    /// ℓ(p) for a p the caller has already checked; clamps to the valid range.
    double lengthMmClamped(double pressureKPa) const;
    /// p(ℓ) for an ℓ the caller has already checked; clamps to the valid range.
    double pressureKPaClamped(double lengthMm) const;

private:
    explicit BalloonModel(const BalloonParams &params);

    BalloonParams m_params;
    double m_strokePerCbrtKPa = 0.0; ///< n · 1.324 c (a⁴ / (E h) / 1000)^(1/3), mm per kPa^(1/3)
    double m_maxLengthMm = 0.0;
};

} // namespace coil
