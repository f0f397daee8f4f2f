// SPDX-License-Identifier: BSD-3-Clause
#include "core/procedure/torquecalibration.h"

#include "core/format.h"

#include <Eigen/QR>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

namespace coil {

namespace {

/// A root in [-1, 1] of the slope c + b u + a u², if there is one.
std::optional<double> slopeRootInRange(double a, double b, double c)
{
    std::vector<double> roots;
    if (a == 0.0) {
        if (b != 0.0)
            roots.push_back(-c / b);
    } else {
        const double discriminant = b * b - 4.0 * a * c;
        if (discriminant >= 0.0) {
            // The stable form of the quadratic formula: no cancellation.
            const double q = -0.5 * (b + std::copysign(std::sqrt(discriminant), b));
            roots.push_back(q / a);
            if (q != 0.0)
                roots.push_back(c / q);
        }
    }
    for (double u : roots) {
        if (u >= -1.0 && u <= 1.0)
            return u;
    }
    return std::nullopt;
}

} // namespace

Result<TorqueCalibration> TorqueCalibration::fit(const std::vector<CalibrationPair> &pairs,
                                                 int degree, double percentErrorFloorNmm)
{
    if (degree < 1 || degree > 3)
        return Error{format("torque calibration degree must be 1, 2 or 3, got {}", degree)};
    if (!std::isfinite(percentErrorFloorNmm) || percentErrorFloorNmm < 0.0)
        return Error{format("torque calibration percentage-error floor must be a non-negative "
                            "number of N·mm, got {}", percentErrorFloorNmm)};
    const std::size_t needed = std::size_t(degree) + 2;
    if (pairs.size() < needed)
        return Error{format("a degree-{} torque calibration needs at least {} calibration pairs, "
                            "got {}", degree, needed, pairs.size())};
    for (std::size_t i = 0; i < pairs.size(); ++i) {
        if (!std::isfinite(pairs[i].hallCounts))
            return Error{format("calibration pair {} of {}: Hall counts {} is not a finite number",
                                i + 1, pairs.size(), pairs[i].hallCounts)};
        if (!std::isfinite(pairs[i].torqueNmm))
            return Error{format("calibration pair {} of {}: torque {} N·mm is not a finite number",
                                i + 1, pairs.size(), pairs[i].torqueNmm)};
    }
    std::vector<double> counts;
    for (const CalibrationPair &p : pairs)
        counts.push_back(p.hallCounts);
    std::sort(counts.begin(), counts.end());
    const auto distinct = std::size_t(std::unique(counts.begin(), counts.end()) - counts.begin());
    if (distinct < std::size_t(degree) + 1)
        return Error{format("the calibration pairs hold only {} distinct Hall counts values; a "
                            "degree-{} fit needs at least {}", distinct, degree, degree + 1)};

    TorqueCalibration calibration;
    calibration.m_minCounts = counts.front();
    calibration.m_maxCounts = counts[distinct - 1];
    calibration.m_pairCount = pairs.size();

    const long n = long(pairs.size());
    Eigen::MatrixXd design(n, degree + 1);
    Eigen::VectorXd torques(n);
    for (long i = 0; i < n; ++i) {
        const double u = calibration.normalized(pairs[std::size_t(i)].hallCounts);
        double power = 1.0;
        for (int k = 0; k <= degree; ++k, power *= u)
            design(i, k) = power;
        torques(i) = pairs[std::size_t(i)].torqueNmm;
    }
    const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(design);
    if (qr.rank() < degree + 1)
        return Error{format("the calibration pairs do not determine a degree-{} fit (their Hall "
                            "counts are too close together)", degree)};
    calibration.m_coefficients = qr.solve(torques);

    // A flat fit has no sign change to find, only rounding noise in its slope.
    const Eigen::VectorXd &c = calibration.m_coefficients;
    if (c.tail(degree).cwiseAbs().maxCoeff() <= 1e-9 * (1.0 + torques.cwiseAbs().maxCoeff()))
        return Error{format("the degree-{} torque calibration is flat over the calibrated range "
                            "{} to {} Hall counts: the torque does not change with the counts "
                            "(is the sensor connected?)",
                            degree, calibration.m_minCounts, calibration.m_maxCounts)};
    const double a2 = degree >= 3 ? 3.0 * c(3) : 0.0;
    const double a1 = degree >= 2 ? 2.0 * c(2) : 0.0;
    if (const auto u = slopeRootInRange(a2, a1, c(1))) {
        const double atCounts = calibration.m_minCounts
            + (*u + 1.0) * 0.5 * (calibration.m_maxCounts - calibration.m_minCounts);
        return Error{format("the degree-{} torque calibration is not monotonic over the calibrated "
                            "range {} to {} Hall counts: its slope changes sign near {} counts "
                            "(check the pairs, or fit a lower degree)",
                            degree, calibration.m_minCounts, calibration.m_maxCounts, fixed(atCounts, 1))};
    }

    double sumSquares = 0.0;
    double sumPercent = 0.0;
    for (const CalibrationPair &p : pairs) {
        const double error = std::abs(calibration.torqueNmm(p.hallCounts) - p.torqueNmm);
        sumSquares += error * error;
        calibration.m_maxErrorNmm = std::max(calibration.m_maxErrorNmm, error);
        if (std::abs(p.torqueNmm) >= percentErrorFloorNmm && p.torqueNmm != 0.0) {
            sumPercent += 100.0 * error / std::abs(p.torqueNmm);
            ++calibration.m_percentErrorPairs;
        }
    }
    calibration.m_rmsErrorNmm = std::sqrt(sumSquares / double(pairs.size()));
    calibration.m_meanAbsPercentError = calibration.m_percentErrorPairs > 0
                                            ? sumPercent / double(calibration.m_percentErrorPairs)
                                            : std::numeric_limits<double>::quiet_NaN();
    return calibration;
}

double TorqueCalibration::normalized(double hallCounts) const
{
    const double centre = 0.5 * (m_minCounts + m_maxCounts);
    const double halfSpan = 0.5 * (m_maxCounts - m_minCounts);
    return (hallCounts - centre) / halfSpan;
}

double TorqueCalibration::polynomial(double u) const
{
    double value = 0.0;
    for (long k = m_coefficients.size() - 1; k >= 0; --k)
        value = value * u + m_coefficients(k);
    return value;
}

double TorqueCalibration::slope(double u) const
{
    double value = 0.0;
    for (long k = m_coefficients.size() - 1; k >= 1; --k)
        value = value * u + double(k) * m_coefficients(k);
    return value;
}

double TorqueCalibration::torqueNmm(double hallCounts) const
{
    const double u = normalized(hallCounts);
    // Beyond the pairs a polynomial may turn back; a straight continuation stays monotonic.
    if (u < -1.0)
        return polynomial(-1.0) + slope(-1.0) * (u + 1.0);
    if (u > 1.0)
        return polynomial(1.0) + slope(1.0) * (u - 1.0);
    return polynomial(u);
}

TorqueReading TorqueCalibration::read(double hallCounts) const
{
    return {torqueNmm(hallCounts), outsideCalibratedRange(hallCounts)};
}

bool TorqueCalibration::outsideCalibratedRange(double hallCounts) const
{
    return !(hallCounts >= m_minCounts && hallCounts <= m_maxCounts);
}

} // namespace coil
