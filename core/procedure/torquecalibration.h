// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "core/result.h"

#include <Eigen/Core>

#include <cstddef>
#include <vector>

namespace coil {

/// One calibration point: the handle's Hall signal against a reference torque (the paper
/// used an ATI Nano17 F/T sensor).
struct CalibrationPair {
    double hallCounts = 0.0; ///< ADC counts, usually averaged over a steady hold
    double torqueNmm = 0.0;  ///< reference torque, N·mm
};

/// A calibrated torque, with the warning that the counts lie outside the calibrated range
/// (the value is then a linear extrapolation from the nearest end of the range).
struct TorqueReading {
    double torqueNmm = 0.0;
    bool outsideCalibratedRange = false;
};

/// The map from Hall counts to torque: a least-squares polynomial of degree 1 to 3 over
/// the calibration pairs, required to be monotonic over the calibrated range (the counts
/// spanned by the pairs). The polynomial is fitted in counts normalised to [-1, 1] over
/// that range, which keeps the normal equations well conditioned.
///
/// Value type; const methods are safe from any thread.
class TorqueCalibration {
public:
    static constexpr int defaultDegree = 2;
    /// Pairs whose |reference torque| is below this are left out of the mean percentage
    /// error, where a tiny denominator makes it meaningless, N·mm.
    static constexpr double defaultPercentErrorFloorNmm = 0.2;

    /// Fits the pairs. Refuses, with a message naming the pair or value: a degree outside
    /// 1–3; fewer than degree + 2 pairs (one more than the coefficients, so that the fit
    /// is tested by a residual); a non-finite value; fewer than degree + 1 distinct counts;
    /// a fit that is flat, or whose slope changes sign within the calibrated range.
    static Result<TorqueCalibration> fit(const std::vector<CalibrationPair> &pairs,
                                         int degree = defaultDegree,
                                         double percentErrorFloorNmm = defaultPercentErrorFloorNmm);

    /// Torque for the given counts, N·mm; linear extrapolation outside the calibrated range.
    double torqueNmm(double hallCounts) const;
    /// torqueNmm() with the out-of-range warning.
    TorqueReading read(double hallCounts) const;
    bool outsideCalibratedRange(double hallCounts) const;

    int degree() const { return int(m_coefficients.size()) - 1; }
    double minCounts() const { return m_minCounts; }
    double maxCounts() const { return m_maxCounts; }
    /// Coefficients c_k of Σ c_k u^k, u = (counts − centre) / half-span of the range.
    const Eigen::VectorXd &normalizedCoefficients() const { return m_coefficients; }

    // How well the fit matches its own pairs.
    std::size_t pairCount() const { return m_pairCount; }
    /// Mean of |fit − reference| / |reference| over the pairs with |reference| at or above
    /// the floor, in percent; NaN when no pair reaches the floor.
    double meanAbsPercentError() const { return m_meanAbsPercentError; }
    std::size_t percentErrorPairCount() const { return m_percentErrorPairs; }
    double rmsErrorNmm() const { return m_rmsErrorNmm; }
    double maxErrorNmm() const { return m_maxErrorNmm; }

private:
    TorqueCalibration() = default;
    double normalized(double hallCounts) const;
    double polynomial(double u) const;
    double slope(double u) const; ///< d torque / d u

    Eigen::VectorXd m_coefficients;
    double m_minCounts = 0.0;
    double m_maxCounts = 0.0;
    std::size_t m_pairCount = 0;
    double m_meanAbsPercentError = 0.0;
    std::size_t m_percentErrorPairs = 0;
    double m_rmsErrorNmm = 0.0;
    double m_maxErrorNmm = 0.0;
};

} // namespace coil
