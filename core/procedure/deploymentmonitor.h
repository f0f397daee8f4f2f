// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "core/loopstate.h"
#include "core/result.h"
#include "core/procedure/torquefilter.h"

#include <chrono>
#include <cstddef>

namespace coil {

/// Where a deployment is, as the torque tells it.
enum class DeploymentState {
    Waiting,   ///< the torque has not risen above friction: the coil does not bite (yet)
    Embedding, ///< the coil bites: torque rising as it embeds, toward the peak
    Dropping,  ///< a deep, sharp drop after a plausible peak, not yet lasting long enough
    Released,  ///< the drop lasted: the dual thread self-released, the anchor is implanted
};
const char *toString(DeploymentState state);

/// Thresholds of the deployment monitor. Fractions of the peak are of the largest torque so
/// far through the filterWindow median; fractions of the expected peak are of the medium's
/// preset.
struct DeploymentSettings {
    /// Window of the median filter every test below works on. 50 ms (five samples at
    /// 100 Hz) ignores spikes of one or two samples and lags a ramp by about 20 ms.
    Timestamp filterWindow = std::chrono::milliseconds(50);
    /// Window of the shorter median the reported peak comes from (it decides nothing).
    /// The peak is a sharp corner, which the 50 ms median cuts by about 5 %; a median of
    /// three samples (30 ms) cuts it by about 2 % and still ignores a one-sample spike.
    Timestamp peakFilterWindow = std::chrono::milliseconds(30);
    /// Engagement: the filtered torque rises above this fraction of the expected peak.
    /// 0.2 (0.25 N·mm EF30, 0.51 N·mm tissue) is above the driver's free-running friction
    /// (about 0.05–0.15 N·mm) and reached within the first turn or so of embedding.
    double engageFraction = 0.2;
    /// No engagement this long after the first sample is reported as noEngagement: the
    /// coil is not biting (no contact). 5 s: the slowest operators (0.75 turns/s) need
    /// under 2 s to engage; a bite needs far less than the 3–4 turns of a full embed.
    Timestamp noEngagementTimeout = std::chrono::seconds(5);
    /// A drop counts only after a peak of at least this fraction of the expected peak:
    /// an earlier drop is the coil slipping or the operator letting go, not a release.
    /// 0.5 leaves ample room for anchor-to-anchor spread (±8 %) and the handle's error
    /// (5 %) while excluding drops early in the embed.
    double minPeakFraction = 0.5;
    /// A drop is sharp when the torque falls from at least this fraction of the peak to
    /// the release level within maxDropDuration.
    double dropStartFraction = 0.7;
    /// The self-release falls within about 50 ms; 150 ms leaves room for the filter's lag
    /// and slower handles, and excludes an operator easing off over seconds.
    Timestamp maxDropDuration = std::chrono::milliseconds(150);
    /// The drop must reach at most this fraction of the peak. 0.35: after a release the
    /// driver turns against friction only (10–20 % of the peak), while an operator's
    /// re-grip typically loses about half the torque.
    double releaseFraction = 0.35;
    /// ...and stay there this long. 150 ms is half as long again as the longest re-grip
    /// (100 ms), and delays the "implanted" call by no more than a sixth of a second.
    Timestamp sustain = std::chrono::milliseconds(150);
};

/// What the monitor concluded, for the console and the session report.
struct DeploymentSummary {
    DeploymentState state = DeploymentState::Waiting;
    bool noEngagement = false;    ///< Waiting for longer than noEngagementTimeout
    double expectedPeakNmm = 0.0; ///< the medium's preset
    /// The deployment torque: the largest torque before the release (or so far), through
    /// the short median of peakFilterWindow.
    double peakNmm = 0.0;
    Timestamp peakTime{};
    /// When the filtered torque fell through the release level (valid once Released):
    /// 40–70 ms after the threads began to slip, in the simulation.
    Timestamp releaseTime{};
    /// When the drop had lasted `sustain` and the release was declared (once Released).
    Timestamp declaredTime{};
    double residualNmm = 0.0;     ///< filtered torque when the release was declared
    std::size_t transientDrops = 0; ///< deep drops that recovered before `sustain` (re-grips)
};

/// Watches the torque during a deployment: finds the peak when the anchor head meets the
/// surface and the sharp drop of the dual thread's self-release, and declares the anchor
/// implanted. It guards against a false release: on the median-filtered torque, a drop
/// counts only after a plausible peak (minPeakFraction of the expected one), only when it
/// is sharp (dropStartFraction to releaseFraction of the peak within maxDropDuration),
/// deep (to releaseFraction of the peak) and sustained (for `sustain`). So a re-grip dip
/// that recovers, spikes, sensor noise and an early slip do not release; a curve that
/// never rises is reported as no engagement.
///
/// Torque alone cannot tell a self-release from an operator letting go of the handle for
/// longer than `sustain` after a plausible peak; the Verify step must confirm.
///
/// Fed the handle's samples in time order (time is an argument: no clock). Value type;
/// not thread-safe: one thread (the control loop) feeds and reads it.
class DeploymentMonitor {
public:
    /// Refuses an expected peak that is not a positive number of N·mm and settings out of
    /// range (the message names the field): fractions in (0, 1] with releaseFraction below
    /// dropStartFraction, positive durations.
    static Result<DeploymentMonitor> create(double expectedPeakNmm,
                                            const DeploymentSettings &settings = {});

    /// Adds a sample (torque in N·mm) and updates the state; after Released, samples still
    /// feed filteredNmm() but no longer change the state or the summary. Refuses (returns false, counts it) a non-finite torque
    /// or a time earlier than the previous sample's.
    bool addSample(Timestamp time, double torqueNmm);

    DeploymentState state() const { return m_state; }
    bool released() const { return m_state == DeploymentState::Released; }
    /// Still Waiting, noEngagementTimeout after the first sample.
    bool noEngagement() const;
    DeploymentSummary summary() const;
    /// The newest filtered torque, N·mm.
    double filteredNmm() const { return m_filter.valueNmm(); }
    const DeploymentSettings &settings() const { return m_settings; }
    std::size_t rejectedSamples() const { return m_rejected; }

private:
    DeploymentMonitor(double expectedPeakNmm, const DeploymentSettings &settings);

    double m_expectedPeakNmm;
    DeploymentSettings m_settings;
    TorqueFilter m_filter;
    TorqueFilter m_peakFilter;
    DeploymentState m_state = DeploymentState::Waiting;
    Timestamp m_firstTime{};
    double m_peakNmm = 0.0; ///< of m_filter: what the thresholds are fractions of
    double m_reportedPeakNmm = 0.0; ///< of m_peakFilter
    Timestamp m_reportedPeakTime{};
    Timestamp
        m_lastHighTime {}; ///< last time the filtered torque was ≥ dropStartFraction of the peak
    Timestamp m_dropTime{};
    Timestamp m_declaredTime{};
    double m_residualNmm = 0.0;
    std::size_t m_transientDrops = 0;
    std::size_t m_rejected = 0;
};

} // namespace coil
