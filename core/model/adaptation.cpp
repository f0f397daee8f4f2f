// SPDX-License-Identifier: BSD-3-Clause
#include "core/model/adaptation.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>

namespace coil {

namespace {

using Vector9 = Eigen::Matrix<double, kAdaptedParameters, 1>;
using Matrix9 = Eigen::Matrix<double, kAdaptedParameters, kAdaptedParameters>;
using Matrix39 = Eigen::Matrix<double, 3, kAdaptedParameters>;

// The innovations' mean is taken over about half a second.
constexpr double kBiasTimeConstantS = 0.5;
constexpr double kMaxGainStep = 0.005;
constexpr double kMaxLengthStepMm = 0.05;

// The nominal curve's stroke past ℓ0 at each pressure, ℓ_i(p) − ℓ0,i.
Eigen::Vector3d nominalStrokesMm(const BalloonModel &balloon, const Eigen::Vector3d &pressuresKPa)
{
    Eigen::Vector3d out;
    for (int i = 0; i < 3; ++i)
        out(i) = balloon.lengthMmClamped(i, pressuresKPa(i)) - balloon.minLengthMm(i);
    return out;
}

// The adapted lengths for those strokes: ℓ̂_i = ℓ0,i + δ_i + g_i · stroke_i.
Eigen::Vector3d adaptedLengthsMm(const BalloonModel &balloon, const ModelEstimate &e, const Eigen::Vector3d &strokeMm)
{
    return balloon.minLengthsMm() + e.theta.segment<3>(3) + e.theta.head<3>().cwiseProduct(strokeMm);
}

} // namespace

ModelEstimate::ModelEstimate()
    : ModelEstimate(AdaptationConfig{})
{
}

ModelEstimate::ModelEstimate(const AdaptationConfig &config)
{
    theta.setZero();
    theta.head<3>().setOnes();
    covariance.setZero();
    for (int i = 0; i < 3; ++i) {
        covariance(i, i) = config.gainSigma * config.gainSigma;
        covariance(3 + i, 3 + i) = config.shiftSigmaMm * config.shiftSigmaMm;
        covariance(6 + i, 6 + i) = config.offsetSigmaMm * config.offsetSigmaMm;
    }
}

AdaptedModel::AdaptedModel(const BalloonModel &balloon, const Kinematics &kinematics, const AdaptationConfig &config)
    : m_balloon(balloon), m_kinematics(kinematics), m_config(config)
{
}

Eigen::Vector3d AdaptedModel::lengthsMm(const ModelEstimate &e, const Eigen::Vector3d &pressuresKPa) const
{
    return adaptedLengthsMm(m_balloon, e, nominalStrokesMm(m_balloon, pressuresKPa));
}

Eigen::Vector3d AdaptedModel::pressuresKPa(const ModelEstimate &e, const Eigen::Vector3d &lengthsMm) const
{
    Eigen::Vector3d out;
    for (int i = 0; i < 3; ++i) {
        const double l0 = m_balloon.minLengthMm(i);
        out(i) = m_balloon.pressureKPaClamped(i, l0 + (lengthsMm(i) - l0 - e.shiftMm(i)) / e.gain(i));
    }
    return out;
}

Eigen::Vector3d AdaptedModel::minLengthsMm(const ModelEstimate &e) const
{
    return m_balloon.minLengthsMm() + e.theta.segment<3>(3);
}

Eigen::Vector3d AdaptedModel::maxLengthsMm(const ModelEstimate &e) const
{
    Eigen::Vector3d out;
    for (int i = 0; i < 3; ++i)
        out(i) = m_balloon.minLengthMm(i) + e.shiftMm(i) + e.gain(i) * m_balloon.strokeMm(i);
    return out;
}

void AdaptedModel::tipAtLengths(const ModelEstimate &e, const Eigen::Vector3d &lengthsMm, Eigen::Vector3d &tipMm,
                                Eigen::Matrix3d &jacobian) const
{
    m_kinematics.toolTipWithJacobian(lengthsMm, tipMm, jacobian);
    tipMm += e.offsetMm();
}

Eigen::Vector3d AdaptedModel::tipMm(const ModelEstimate &e, const Eigen::Vector3d &pressuresKPa) const
{
    return m_kinematics.toolTip(lengthsMm(e, pressuresKPa)).positionMm + e.offsetMm();
}

UpdateOutcome AdaptedModel::update(ModelEstimate &e, const Eigen::Vector3d &readingMm,
                                   const Eigen::Vector3d &pressuresKPa, double readingNoiseMm, double dtS,
                                   bool use) const
{
    const AdaptationConfig &c = m_config;
    // The parameters wander: their covariance grows with time, read or not.
    for (int i = 0; i < 3; ++i) {
        e.covariance(i, i) += c.gainWalkPerSqrtS * c.gainWalkPerSqrtS * dtS;
        e.covariance(3 + i, 3 + i) += c.shiftWalkMmPerSqrtS * c.shiftWalkMmPerSqrtS * dtS;
        e.covariance(6 + i, 6 + i) += c.offsetWalkMmPerSqrtS * c.offsetWalkMmPerSqrtS * dtS;
    }
    if (!use)
        return UpdateOutcome::Frozen;

    // The nominal strokes at the pressures, once: the adapted lengths and each gain's column
    // of H are made from them.
    const Eigen::Vector3d strokeMm = nominalStrokesMm(m_balloon, pressuresKPa);
    Eigen::Vector3d predicted;
    Eigen::Matrix3d jacobian;
    m_kinematics.toolTipWithJacobian(adaptedLengthsMm(m_balloon, e, strokeMm), predicted, jacobian);
    predicted += e.offsetMm();
    const Eigen::Vector3d innovation = readingMm - predicted;
    if (!e.primed) {
        // The first reading: what the model does not explain is the offset, for now.
        e.theta.tail<3>() = (e.offsetMm() + innovation).cwiseMax(-c.maxOffsetMm).cwiseMin(c.maxOffsetMm);
        e.primed = true;
        return UpdateOutcome::Used;
    }

    // H = ∂tip/∂θ: a chamber's gain moves its length by its nominal stroke at p, its shift
    // by 1 mm per mm, the offset the tip directly. In the stiction band the gain is not
    // observed (its column is left 0) and the reading is worth less.
    Matrix39 h = Matrix39::Zero();
    const double noiseMm = std::max(std::isfinite(readingNoiseMm) ? readingNoiseMm : c.readingNoiseMm, c.minReadingNoiseMm);
    Eigen::Matrix3d r = Eigen::Matrix3d::Identity() * (noiseMm * noiseMm + c.modelNoiseMm * c.modelNoiseMm);
    double deepest = 0.0;
    for (int i = 0; i < 3; ++i) {
        const double band = m_balloon.stictionBandKPa(i, c.stictionBelowKPa);
        const double depth = band > 0.0 ? std::clamp(1.0 - pressuresKPa(i) / band, 0.0, 1.0) : 0.0;
        deepest = std::max(deepest, depth);
        if (depth == 0.0)
            h.col(i) = jacobian.col(i) * strokeMm(i);
        h.col(3 + i) = jacobian.col(i);
        const double sigma = c.bandLengthSigmaMm * depth;
        r += (sigma * sigma) * jacobian.col(i) * jacobian.col(i).transpose();
    }
    h.rightCols<3>().setIdentity();

    // Every product here is of fixed, small sizes: lazyProduct evaluates them coefficient by
    // coefficient, where the general product packs them for a blocked kernel meant for large
    // ones (with its packing, 40 % of the step in perf).
    const Eigen::Matrix<double, kAdaptedParameters, 3> ph = e.covariance.lazyProduct(h.transpose());
    const Eigen::Matrix3d hph = h.lazyProduct(ph);
    Eigen::Matrix3d s = hph + r;
    Eigen::LLT<Eigen::Matrix3d> llt(s);
    if (llt.info() != Eigen::Success)
        return UpdateOutcome::Frozen;
    Eigen::Matrix3d sInverse = s.inverse(); // positive definite (the factorisation succeeded)
    const double mahalanobis2 = innovation.dot(sInverse * innovation);
    const double biasWeight = -std::expm1(-dtS / kBiasTimeConstantS);
    e.biasMm += biasWeight * (innovation - e.biasMm);

    // Outside the gate a reading is not believed in full: its noise is taken as large as
    // makes it lie on the gate (a Huber-type weight), so that one wild reading moves the
    // estimate little and a model that is really off is still followed, slowly. Out of the
    // band, readings past the gate, or a mean innovation past maxBiasMm, count as the model
    // losing the robot; in the band the model is known to be off, and they do not.
    const double gate2 = c.outlierSigmas * c.outlierSigmas;
    const bool outlier = mahalanobis2 > gate2;
    // The mean is judged against what the estimate's own uncertainty explains: while it is
    // still learning (a new bench) a large mean is the model being learnt, not lost.
    const double predictedMm = std::sqrt(hph.trace());
    if (deepest == 0.0 && (outlier || e.biasMm.norm() > c.maxBiasMm + 3.0 * predictedMm))
        e.largeS += dtS;
    else if (deepest == 0.0)
        e.largeS = 0.0;
    const bool lost = e.largeS > c.maxLargeInnovationS;
    if (outlier) {
        ++e.outliers;
        const double inflate = mahalanobis2 / gate2;
        r += (inflate - 1.0) * s;
        s *= inflate;
        sInverse /= inflate;
    }

    // Kalman update, Joseph form (below; the covariance stays symmetric and positive).
    // A trust region: the model is linearised about the estimate, so that one reading moves
    // a gain by at most kMaxGainStep and a chamber's shift by at most kMaxLengthStepMm (the
    // offset, linear, is not held back); a large error is closed over several readings,
    // each linearised anew, instead of in one jump that overshoots (the extended filter's
    // divergence).
    // The gain is scaled down with the step and the covariance updated for the gain used
    // (Joseph form holds for any gain), so that a shortened step does not leave the
    // estimate believing it has learnt what it has not.
    const Eigen::Matrix<double, kAdaptedParameters, 3> fullGain = ph.lazyProduct(sInverse);
    const Vector9 delta = fullGain * innovation;
    const double scale = std::max({delta.head<3>().cwiseAbs().maxCoeff() / kMaxGainStep,
                                   delta.segment<3>(3).cwiseAbs().maxCoeff() / kMaxLengthStepMm, 1.0});
    e.theta += delta / scale;
    // The Joseph form (I − KH) P (I − KH)ᵀ + K R Kᵀ holds for any gain K. For K = K*/α, the
    // optimal gain K* = P Hᵀ S⁻¹ scaled down by α, it multiplies out (P symmetric, S = H P Hᵀ + R)
    // to P − (2/α − 1/α²) K* (P Hᵀ)ᵀ: one product of 9 × 3 by 3 × 9 (α = 1, the full step, is the
    // usual P − K* H P), made exactly symmetric. With the lengths and H P Hᵀ computed once,
    // 1.50 → 1.16–1.19 µs a planner step.
    const double shrink = (2.0 * scale - 1.0) / (scale * scale);
    e.covariance -= shrink * fullGain.lazyProduct(ph.transpose());
    e.covariance = (0.5 * (e.covariance + e.covariance.transpose())).eval();
    // Held within the physical bounds.
    for (int i = 0; i < 3; ++i) {
        e.theta(i) = std::clamp(e.theta(i), c.minGain, c.maxGain);
        const double maxShift = c.maxShiftFraction * m_balloon.minLengthMm(i);
        e.theta(3 + i) = std::clamp(e.theta(3 + i), -maxShift, maxShift);
        e.theta(6 + i) = std::clamp(e.theta(6 + i), -c.maxOffsetMm, c.maxOffsetMm);
    }
    ++e.updates;
    return lost ? UpdateOutcome::Lost : outlier ? UpdateOutcome::Outlier : UpdateOutcome::Used;
}

} // namespace coil
