// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "devices/devicetypes.h"

#include "core/procedure/anchormedium.h"

#include <cstdint>
#include <optional>
#include <random>
#include <vector>

namespace coil::devices {

/// What the simulated handle is like. The defaults follow the paper where it gives a
/// number (peaks, preloads, 5 % error, 0.07 N·mm resolution) and plausible bench values
/// where it does not.
struct SimHandleParams {
    double sampleRateHz = 100.0;         ///< at least 1

    // The Hall sensor (DRV5055) as the ESP32's ADC reads it.
    double zeroCounts = 512.0;           ///< mid-supply at zero torque
    /// Gain at zero torque. 14.3 counts per N·mm makes one count 0.07 N·mm: the paper's
    /// nominal resolution.
    double countsPerNmm = 14.3;
    /// The magnet approaches the sensor as the flexure bends: the field grows a little
    /// faster than linearly (about 9 % extra at 5 N·mm), counts per (N·mm)².
    double curvatureCountsPerNmm2 = 0.25;
    double gainSpread = 0.03;            ///< handle-to-handle spread of the true gain (±)
    double adcNoiseCounts = 0.45;        ///< rms; about 0.03 N·mm at rest, as today
    /// Chance per sample that a radio burst corrupts one ADC reading by glitchCounts
    /// (either sign, half to twice that size).
    double glitchProbability = 0.002;
    double glitchCounts = 40.0;
    int maxCounts = 1023;                ///< the ADC saturates

    // The firmware's own calibration, which the torqueNmm of each sample comes from.
    double firmwareGainError = 0.07;       ///< its gain is off by ½ to 1 × this fraction, ±
    double firmwareCurvatureError = 0.3;   ///< its curvature by up to ± this fraction
    double firmwareOffsetErrorCounts = 0.3; ///< its zero by up to ± this

    // The driver and the anchors.
    double frictionNmm = 0.08; ///< driver turning free in the tool guide (±30 % per handle)
    double biteForceN = 0.3;             ///< below this contact force the coil does not bite
    double biteTurns = 0.25;             ///< once this far in, the coil pulls itself on
    double minEmbedTurns = 3.0;          ///< turns from bite to the head meeting the surface
    double maxEmbedTurns = 4.0;
    double peakSpread = 0.08;            ///< anchor-to-anchor spread of the peak (±)

    // The operator.
    double minTurnsPerS = 0.75;          ///< deployment
    double maxTurnsPerS = 1.5;
    double minLoadingTurnsPerS = 0.4;    ///< loading is done more carefully
    double maxLoadingTurnsPerS = 0.7;
    double regripProbability = 0.15;     ///< per deployment: one re-grip dip before the peak

    double batteryDrainPercentPerHour = 10.0;

    // The calibration fixture: the handle clamped in series with a reference torque sensor
    // (the paper's ATI Nano17, resolution 0.03 N·mm), sampled on its own clock.
    double referenceRateHz = 500.0;        ///< at least 1
    double referenceResolutionNmm = 0.03;  ///< its readings are whole multiples of this
    double referenceNoiseNmm = 0.012;      ///< rms, before the rounding
    /// Its first sample's time, s: its ticks fall between the handle's.
    double referencePhaseS = 0.0007;
};

/// One reading of the calibration fixture's reference torque sensor.
struct ReferenceTorqueSample {
    Timestamp time{};
    double torqueNmm = 0.0;
};

/// A physics-ish model of the torque-sensing delivery handle: the operator's turning, the
/// anchor's loading and deployment torque, the Hall sensor's nonlinear response with ADC
/// noise and glitches, and the firmware's imperfect calibration.
///
/// - Idle: the handle at rest, ADC noise around zero.
/// - Loading (beginLoading, then startTurning): the anchor threads into the driver at low
///   friction, then seats and the torque rises steadily with every turn — past the
///   preload unless stopTurning() is called.
/// - Deployment (beginDeployment, then startTurning): low friction until the contact
///   force (setContactForceN, at least biteForceN) lets the coil bite; the torque then
///   rises with the turns embedded (3–4 turns), steeply when the head meets the surface, to
///   a peak near the medium's (±8 % anchor to anchor), and drops within about 50 ms to a
///   low residual when the dual thread slips: released() and trueReleaseTime(). Some
///   anchors see one re-grip dip on the way (the torque falls by 35–70 % for 40–100 ms).
///   When the operator stops turning, their torque eases off to zero.
///
/// - Fixture (applyFixtureTorque): the handle clamped in a calibration fixture in series
///   with a reference torque sensor. The fixture holds a steady torque (no hand on the
///   handle); the torque follows a new setting within about 0.1 s. The reference sensor
///   reads the same torque with its own noise and resolution, at its own rate
///   (takeReferenceSamples); the handle's samples go on as always. What a calibration
///   captures; the control loop never reads the reference.
///
/// Seeded and deterministic for a given seed and command sequence; advances only in the
/// virtual time it is given. The reference sensor draws from a generator of its own, so a
/// handle's samples are the same with or without it. Not thread-safe: one thread (the
/// bench's) drives it.
class SimHandle {
public:
    explicit SimHandle(std::uint64_t seed, const SimHandleParams &params = {});

    /// Produces the samples due up to `now` (one every 1/sampleRateHz, from time zero).
    /// Earlier times are ignored.
    void advanceTo(Timestamp now);
    /// Samples produced since the last call, oldest first.
    std::vector<TorqueSample> takeSamples();

    // Commands, taking effect from the next sample.
    /// A new anchor is screwed into the driver. Stops turning.
    void beginLoading(AnchorMedium medium);
    /// A loaded anchor is pressed on the medium for implantation. Stops turning.
    void beginDeployment(AnchorMedium medium);
    /// Back to rest (the anchor implanted or put aside). Stops turning.
    void setIdle();
    /// The operator turns the handle at their (seeded) rate / lets go.
    void startTurning();
    void stopTurning();
    /// Clamps the handle in the calibration fixture (if it is not yet) and sets the torque
    /// the fixture holds, N·mm. Any loading or deployment ends; the operator's hands are off.
    void applyFixtureTorque(double torqueNmm);
    /// Takes the handle out of the fixture: idle.
    void releaseFixture();
    bool inFixture() const { return m_mode == Mode::Fixture; }
    /// The reference sensor's readings since the last call, oldest first (made only while
    /// the handle is in the fixture).
    std::vector<ReferenceTorqueSample> takeReferenceSamples();
    /// The reference sensor's newest reading, N·mm (0 before the first).
    double referenceTorqueNmm() const { return m_referenceNmm; }
    /// The force pressing the coil on the medium, N; the bench sets it every step.
    void setContactForceN(double forceN) { m_contactForceN = forceN; }

    bool turning() const { return m_turning; }
    double batteryPercent() const;

    // Ground truth, for tests and reports: never part of what the handle sends.
    /// The dual thread has self-released in the current deployment.
    bool released() const { return m_released; }
    /// When the threads started to slip (the top of the peak); empty until released.
    std::optional<Timestamp> trueReleaseTime() const;
    /// The largest true torque of the current deployment so far, N·mm (after the
    /// release: this anchor's peak).
    double truePeakNmm() const { return m_truePeakNmm; }
    /// The largest true torque of the current or last loading: the preload, N·mm.
    double trueLoadedPreloadNmm() const { return m_loadedPreloadNmm; }
    /// The torque on the handle now, N·mm.
    double trueTorqueNmm() const { return m_torqueNmm; }
    /// Turns of the current loading or deployment so far (deployment: since contact).
    double turns() const { return m_turns; }
    /// Hall counts the sensor gives for a torque, without noise (the true response).
    double trueCounts(double torqueNmm) const;

private:
    enum class Mode { Idle, Loading, Deployment, Fixture };

    void step(Timestamp time, double dt);
    /// Reference samples due before `limit` (or at it, when `inclusive`).
    void sampleReference(Timestamp limit, bool inclusive);
    double loadingTarget(double dt);
    double deploymentTarget(Timestamp time, double dt, double &lagS);
    double embeddedTorqueNmm() const;
    double firmwareTorqueNmm(int counts) const;
    double uniform(double low, double high);

    SimHandleParams m_params;
    std::mt19937_64 m_rng;
    std::normal_distribution<double> m_unitNormal{0.0, 1.0};
    std::uniform_real_distribution<double> m_unitUniform{0.0, 1.0};
    Timestamp m_period;

    // This handle (drawn once).
    double m_gainCountsPerNmm;
    double m_frictionNmm;
    double m_firmwareZeroCounts;
    double m_firmwareGain;
    double m_firmwareCurvature;
    double m_batteryStartPercent;

    // The procedure.
    Mode m_mode = Mode::Idle;
    bool m_turning = false;
    double m_contactForceN = 0.0;
    double m_turnsPerS = 1.0;
    double m_turns = 0.0;

    // The current anchor (drawn at beginLoading / beginDeployment).
    double m_seatTurns = 1.0;
    double m_loadingNmmPerTurn = 4.0;
    double m_peakNmm = 1.0;       ///< what the dual thread holds: the release torque
    double m_embedTurns = 3.5;
    double m_headTurns = 0.15;
    double m_dropS = 0.03;
    double m_residualNmm = 0.1;
    bool m_regripPlanned = false;
    double m_regripAtTurns = 0.0;
    double m_regripDepth = 0.5;
    double m_regripS = 0.07;
    bool m_inRegrip = false;
    Timestamp m_regripStart{};

    // The state of the torque.
    bool m_released = false;
    Timestamp m_releaseTime{};
    double m_dropFromNmm = 0.0;
    double m_smoothNmm = 0.0;     ///< the operator's torque through the driver's wind-up
    double m_handNoiseNmm = 0.0;  ///< tremor and stick-slip while turning
    double m_torqueNmm = 0.0;
    double m_truePeakNmm = 0.0;
    double m_loadedPreloadNmm = 0.0;

    Timestamp m_now{};
    Timestamp m_nextSample{};
    std::uint32_t m_sequence = 0;
    std::vector<TorqueSample> m_samples;

    // The calibration fixture.
    double m_fixtureNmm = 0.0;
    std::mt19937_64 m_referenceRng;
    Timestamp m_referencePeriod;
    Timestamp m_nextReference{};
    double m_referenceNmm = 0.0;
    std::vector<ReferenceTorqueSample> m_referenceSamples;
};

} // namespace coil::devices
