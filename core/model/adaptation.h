// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// Online adaptation of the controller's model (issue 35): per chamber, the stroke gain g_i
// (the plant's open-end correction over the model's, c_i'/c_i) and the shift δ_i of its
// deflated length, and a small residual offset b of the tip, estimated from the tracked tip
// while the loop runs. The adapted stack length is
//     ℓ̂_i(p) = ℓ0,i + δ_i + g_i (ℓ_i(p) − ℓ0,i),     ℓ_i the nominal balloon model,
// and the adapted tip FK(ℓ̂(p)) + b.
//
// Why a Kalman filter on θ = (g, δ, b), each a slow random walk, and not a Broyden update of
// the Jacobian: the parameters are physical, so that their bounds are physical (a gain of
// 0.6 to 1.6, a shift of at most 30 % of ℓ0) and a reading can be judged against them; the
// Jacobian of the tip in θ is known in closed form from the kinematics, so that nothing has
// to be learnt that the model already knows; and the covariance says how well each
// parameter is known, which freezes what the readings do not excite (a chamber in its
// stiction band, a direction the path does not move in) instead of letting it wind up,
// which is what exponential forgetting does. The process noise bounds the covariance from
// below, so the filter keeps following a plant that changes (saline warming, a film
// creeping) at the rate the noise allows.

#include "core/model/balloon.h"
#include "core/model/kinematics.h"

#include <Eigen/Core>

#include <array>
#include <cstdint>

namespace coil {

inline constexpr int kAdaptedParameters = 9; ///< g_1..3, δ_1..3, b_x,y,z

/// Tuning and bounds of the adaptation. Lengths in mm, times in s.
struct AdaptationConfig {
    /// On by default: on benches whose plant is off its model per chamber (every real one)
    /// it traces with half the error of the offset filter and stops far less often
    /// (resources/guide/performance.md, "bench_tracking"); a profile turns it off with
    /// planner.adaptation.enabled false, which leaves the offset filter alone.
    bool enabled = true;
    /// Prior 1σ of each parameter: what a bench's plant is off a nominal profile by.
    double gainSigma = 0.1;
    double shiftSigmaMm = 1.0;
    double offsetSigmaMm = 1.0;
    /// Random-walk rates (1σ per √s): how fast each may change while the loop runs.
    double gainWalkPerSqrtS = 0.005;
    double shiftWalkMmPerSqrtS = 0.02;
    /// The offset is the fast part: it follows what the gains and shifts do not explain,
    /// while the gains and shifts learn over tens of seconds.
    double offsetWalkMmPerSqrtS = 0.12;
    /// Physical bounds: the estimate is held within them.
    double minGain = 0.6;
    double maxGain = 1.6;
    double maxShiftFraction = 0.3; ///< of the chamber's nominal ℓ0
    double maxOffsetMm = 10.0;
    /// The tracker's noise per axis (1σ) when the tracker does not say (its RMS per pose),
    /// and the least a reading is given whatever the tracker says.
    double readingNoiseMm = 0.3;
    double minReadingNoiseMm = 0.05;
    /// What no parameter explains, added to the tracker's noise (in quadrature): the play,
    /// the stacks' lag behind their pressures, the kinematics' own error. Large on purpose:
    /// it makes the gains and shifts learn over tens of seconds of a trace, from the
    /// systematic part of the error, and not from one frame's play or lag (0.3 mm: medians
    /// 0.14–0.77 mm over bench_tracking's random benches; 2 mm: 0.13–0.59 mm, and no goal
    /// skipped).
    double modelNoiseMm = 2.0;
    /// A chamber below this pressure is in the films' stiction band: its gain is not learnt
    /// there (the stack sticks and slips; it would hunt).
    double stictionBelowKPa = kDefaultStictionBelowKPa;
    /// How far off the model's length of a chamber may be deep in that band (1σ, falling
    /// to 0 at its edge): a reading taken there weighs less, and a large innovation there
    /// is not an outlier.
    double bandLengthSigmaMm = 1.5;
    /// Supervision: a reading past this many σ (Mahalanobis, 3 degrees of freedom; 4.6σ ≈
    /// p 0.0001) is an outlier, taken at a Huber weight. Out of the stiction band, outliers,
    /// or a mean innovation above maxBiasMm (plus 3× what the estimate's uncertainty
    /// explains), lasting longer than maxLargeInnovationS mean the model has lost the robot.
    double outlierSigmas = 4.6;
    double maxBiasMm = 2.0;
    double maxLargeInnovationS = 1.0;
};

/// The estimate, carried from one reading to the next (a value type).
struct ModelEstimate {
    Eigen::Matrix<double, kAdaptedParameters, 1> theta;
    Eigen::Matrix<double, kAdaptedParameters, kAdaptedParameters> covariance;
    bool primed = false;             ///< the offset has been set from a first reading
    Eigen::Vector3d biasMm = Eigen::Vector3d::Zero(); ///< the innovations' running mean
    double largeS = 0.0;             ///< how long the innovation has been too large
    std::uint64_t updates = 0;
    std::uint64_t outliers = 0;

    ModelEstimate();
    explicit ModelEstimate(const AdaptationConfig &config); ///< at its prior: gains 1, shifts and offset 0
    double gain(int chamber) const { return theta(chamber); }
    double shiftMm(int chamber) const { return theta(3 + chamber); }
    Eigen::Vector3d offsetMm() const { return theta.tail<3>(); }
};

/// What one reading did to the estimate.
enum class UpdateOutcome {
    Used,     ///< the estimate took it
    Frozen,   ///< not taken: the caller held it back (contact, stale)
    Outlier,  ///< too far from the model's prediction: taken at a Huber weight (it moves the estimate little)
    Lost,     ///< the innovation has stayed too large: the model no longer follows the robot
};

/// The adapted model: the nominal balloon model and kinematics with an estimate's g, δ, b.
class AdaptedModel {
public:
    AdaptedModel(const BalloonModel &balloon, const Kinematics &kinematics, const AdaptationConfig &config);

    const BalloonModel &nominal() const { return m_balloon; }
    const AdaptationConfig &config() const { return m_config; }

    Eigen::Vector3d lengthsMm(const ModelEstimate &e, const Eigen::Vector3d &pressuresKPa) const;
    /// The pressures for `lengthsMm`, each clamped to its adapted range.
    Eigen::Vector3d pressuresKPa(const ModelEstimate &e, const Eigen::Vector3d &lengthsMm) const;
    Eigen::Vector3d minLengthsMm(const ModelEstimate &e) const;
    Eigen::Vector3d maxLengthsMm(const ModelEstimate &e) const;
    /// FK(ℓ̂(p)) + b: the adapted model's tip at the pressures.
    Eigen::Vector3d tipMm(const ModelEstimate &e, const Eigen::Vector3d &pressuresKPa) const;
    /// FK(ℓ) + b for stack lengths ℓ (the play's, not the curve's), and its Jacobian.
    void tipAtLengths(const ModelEstimate &e, const Eigen::Vector3d &lengthsMm, Eigen::Vector3d &tipMm,
                      Eigen::Matrix3d &jacobian) const;

    /// One reading r of the tip, taken when the chambers were at `pressuresKPa` (measured, at
    /// the reading's capture time), `dtS` after the one before, with the tracker's noise
    /// `readingNoiseMm` (NaN: the config's). Not `use`: the estimate only
    /// ages (its covariance grows); the supervision keeps its clock.
    UpdateOutcome update(ModelEstimate &e, const Eigen::Vector3d &readingMm, const Eigen::Vector3d &pressuresKPa,
                         double readingNoiseMm, double dtS, bool use) const;

private:
    BalloonModel m_balloon;
    Kinematics m_kinematics;
    AdaptationConfig m_config;
};

} // namespace coil
