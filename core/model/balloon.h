// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "core/result.h"

#include <Eigen/Core>

#include <algorithm>
#include <array>

namespace coil {

/// Parameters of the three balloon stacks (paper, Balloon Mechanics Model; DESIGN.md
/// defaults). The films and the stack count are shared; the open-end correction and the
/// deflated length are each chamber's own, as a bench calibration measures them.
struct BalloonParams {
    double radiusMm = 4.0;             ///< a, film radius
    double filmThicknessMm = 0.038;    ///< h
    double youngsModulusNPerMm2 = 13.4; ///< E at 50 % strain
    std::array<double, 3> openEndCorrection{0.41, 0.41, 0.41}; ///< c_i < 1, open ends of the balloons
    int balloonsPerStack = 20;         ///< n
    std::array<double, 3> deflatedLengthMm{10.0, 10.0, 10.0}; ///< ℓ0,i
    double maxPressureKPa = 100.0;     ///< the saline ceiling
    /// The films' stiction band, per chamber, as a bench calibration measures it: below
    /// ps_i the stack responds to the pressure σ(p) = ps_i (p/ps_i)^e_i, flatter than the
    /// films' law (paper, Fig. 3c). 0: no band in the model.
    std::array<double, 3> stictionBelowKPa{0.0, 0.0, 0.0};
    std::array<double, 3> stictionExponent{1.0, 1.0, 1.0};
    /// The stacks' play (backlash), mm: a stack's length stays put until its curve ℓ_i(p)
    /// has moved half the play past it. playMm above the band, growing linearly to
    /// stictionPlayMm at 0 kPa within it. 0: no play in the model.
    std::array<double, 3> playMm{0.0, 0.0, 0.0};
    std::array<double, 3> stictionPlayMm{0.0, 0.0, 0.0};
};

/// Below this a chamber is taken to be in the films' stiction band when the model gives no
/// band of its own (DESIGN.md: the balloon model is off below about 5 kPa).
inline constexpr double kDefaultStictionBelowKPa = 5.0;

/// The stack length model ℓi(p) = n d_i(p) + ℓ0,i with d_i(p) = 1.324 c_i (p a⁴ / (E h))^(1/3),
/// p in N/mm² (1 kPa = 0.001 N/mm²), and its closed-form inverse, for each chamber i = 0, 1, 2.
///
/// Below about 5 kPa stiction between the films makes the real stack lag (DESIGN.md); with
/// a band given (BalloonParams::stictionBelowKPa), p is replaced by σ(p) there, and the
/// inverse by σ⁻¹. It is the controller's nominal model, not the plant.
class BalloonModel {
public:
    /// Checks the parameters; the message names the first bad field (and chamber).
    static Result<BalloonModel> create(const BalloonParams &params);

    const BalloonParams &params() const { return m_params; }

    double minLengthMm(int chamber) const { return m_params.deflatedLengthMm[chamber]; }
    double maxLengthMm(int chamber) const { return m_maxLengthMm[chamber]; }
    /// Stroke between 0 kPa and the pressure ceiling.
    double strokeMm(int chamber) const { return maxLengthMm(chamber) - minLengthMm(chamber); }
    Eigen::Vector3d minLengthsMm() const;
    Eigen::Vector3d maxLengthsMm() const;
    /// The longest of the three strokes.
    double maxStrokeMm() const;

    /// ℓi(p), checked: p must be finite and within [0, maxPressureKPa].
    Result<double> lengthMm(int chamber, double pressureKPa) const;
    /// pi(ℓ), checked: ℓ must be finite and within [minLengthMm(i), maxLengthMm(i)].
    Result<double> pressureKPa(int chamber, double lengthMm) const;

    /// ℓi(p) for a p the caller has already checked; clamps to the valid range.
    double lengthMmClamped(int chamber, double pressureKPa) const;
    /// pi(ℓ) for an ℓ the caller has already checked; clamps to the valid range.
    double pressureKPaClamped(int chamber, double lengthMm) const;
    /// The three chambers at once.
    Eigen::Vector3d lengthsMmClamped(const Eigen::Vector3d &pressuresKPa) const;
    Eigen::Vector3d pressuresKPaClamped(const Eigen::Vector3d &lengthsMm) const;
    /// The pressure the stack responds to, σ_i(p), and its inverse.
    double effectivePressureKPa(int chamber, double pressureKPa) const;
    double pressureOfEffectiveKPa(int chamber, double effectiveKPa) const;
    /// The play of chamber i's stack at pressure p, mm.
    double playMm(int chamber, double pressureKPa) const;
    /// The pressure below which chamber i counts as in the films' stiction band: the wider of
    /// the model's band (BalloonParams::stictionBelowKPa; 0 is none) and `atLeastKPa`, the band
    /// the controller assumes whatever the model says (AdaptationConfig::stictionBelowKPa).
    /// The one rule for the adaptation, the planning warning and the Manual warning.
    double stictionBandKPa(int chamber, double atLeastKPa = kDefaultStictionBelowKPa) const
    {
        return std::max(m_params.stictionBelowKPa[std::size_t(chamber)], atLeastKPa);
    }

private:
    explicit BalloonModel(const BalloonParams &params);

    BalloonParams m_params;
    /// n · 1.324 c_i (a⁴ / (E h) / 1000)^(1/3), mm per kPa^(1/3)
    std::array<double, 3> m_strokePerCbrtKPa{};
    std::array<double, 3> m_maxLengthMm{};
};

} // namespace coil
