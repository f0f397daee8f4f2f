// SPDX-License-Identifier: BSD-3-Clause
#include "simhandle.h"

#include <algorithm>
#include <cmath>

namespace coil::devices {

namespace {

// Loading: the anchor threads into the driver against this friction, then seats.
constexpr double threadingFrictionNmm = 0.15;
// Torque tops out where the threads would strip.
constexpr double maxLoadingNmm = 12.0;
// The embedded coil's own resistance reaches this fraction of the peak when the head
// meets the surface; the head contact adds the rest.
constexpr double bodyFractionOfPeak = 0.6;
// The coil tip scraping on the surface before it bites, N·mm per N of contact force.
constexpr double scrapeNmmPerN = 0.2;
// How fast the torque on the handle follows the operator (the catheter's wind-up), s.
constexpr double turningLagS = 0.02;
constexpr double easingOffLagS = 0.06;
constexpr double releaseLagS = 0.008;
// The operator's tremor and stick-slip: correlation per sample, rms floor and fraction.
constexpr double handNoiseCorrelation = 0.8;
constexpr double handNoiseFloorNmm = 0.01;
constexpr double handNoiseFraction = 0.015;

} // namespace

SimHandle::SimHandle(std::uint64_t seed, const SimHandleParams &params)
    : m_params(params)
    , m_rng(seed)
    , m_period(std::chrono::nanoseconds(std::llround(1e9 / std::max(1.0, params.sampleRateHz))))
    , m_referenceRng(seed ^ 0x9e3779b97f4a7c15ull)
    , m_referencePeriod(std::chrono::nanoseconds(std::llround(1e9 / std::max(1.0, params.referenceRateHz))))
    , m_nextReference(std::chrono::nanoseconds(std::llround(1e9 * std::max(0.0, params.referencePhaseS))))
{
    const SimHandleParams &p = m_params;
    m_gainCountsPerNmm = p.countsPerNmm * (1.0 + uniform(-p.gainSpread, p.gainSpread));
    m_frictionNmm = p.frictionNmm * uniform(0.7, 1.3);
    // The firmware was calibrated once, against this very sensor, with a small error.
    m_firmwareZeroCounts
        = p.zeroCounts + uniform(-p.firmwareOffsetErrorCounts, p.firmwareOffsetErrorCounts);
    // Its gain is off by half to all of firmwareGainError, either way: the paper's 5 %
    // is an average error, not a best case.
    const double gainError = uniform(0.5, 1.0) * p.firmwareGainError;
    m_firmwareGain
        = m_gainCountsPerNmm * (1.0 + (m_unitUniform(m_rng) < 0.5 ? -gainError : gainError));
    m_firmwareCurvature = p.curvatureCountsPerNmm2
                          * (1.0 + uniform(-p.firmwareCurvatureError, p.firmwareCurvatureError));
    m_batteryStartPercent = uniform(85.0, 100.0);
}

double SimHandle::uniform(double low, double high)
{
    return low + (high - low) * m_unitUniform(m_rng);
}

void SimHandle::advanceTo(Timestamp now)
{
    while (m_nextSample <= now) {
        // The reference reads the torque as it is between two of the handle's steps.
        sampleReference(m_nextSample, false);
        const double dt = seconds(m_period);
        m_now = m_nextSample;
        step(m_now, dt);
        m_nextSample += m_period;
    }
    sampleReference(now, true);
}

void SimHandle::sampleReference(Timestamp limit, bool inclusive)
{
    std::normal_distribution<double> noise(0.0, 1.0);
    while (m_nextReference < limit || (inclusive && m_nextReference == limit)) {
        if (m_mode == Mode::Fixture) {
            const double q = m_params.referenceResolutionNmm;
            const double read = m_torqueNmm + m_params.referenceNoiseNmm * noise(m_referenceRng);
            m_referenceNmm = q > 0.0 ? q * std::round(read / q) : read;
            m_referenceSamples.push_back({m_nextReference, m_referenceNmm});
            if (m_referenceSamples.size() > 50000)
                m_referenceSamples.erase(m_referenceSamples.begin(), m_referenceSamples.begin() + 25000);
        }
        m_nextReference += m_referencePeriod;
    }
}

std::vector<ReferenceTorqueSample> SimHandle::takeReferenceSamples()
{
    std::vector<ReferenceTorqueSample> out;
    out.swap(m_referenceSamples);
    return out;
}

void SimHandle::applyFixtureTorque(double torqueNmm)
{
    m_mode = Mode::Fixture;
    m_turning = false;
    m_fixtureNmm = torqueNmm;
}

void SimHandle::releaseFixture()
{
    setIdle();
}

std::vector<TorqueSample> SimHandle::takeSamples()
{
    std::vector<TorqueSample> out;
    out.swap(m_samples);
    return out;
}

void SimHandle::beginLoading(AnchorMedium medium)
{
    const SimHandleParams &p = m_params;
    m_mode = Mode::Loading;
    m_turning = false;
    m_turns = 0.0;
    m_released = false;
    m_loadedPreloadNmm = 0.0;
    m_turnsPerS = uniform(p.minLoadingTurnsPerS, p.maxLoadingTurnsPerS);
    m_seatTurns = uniform(0.8, 1.5);
    // Once seated the preload is reached within half to four fifths of a turn.
    m_loadingNmmPerTurn = mediumPreset(medium).preloadNmm / uniform(0.5, 0.8);
}

void SimHandle::beginDeployment(AnchorMedium medium)
{
    const SimHandleParams &p = m_params;
    m_mode = Mode::Deployment;
    m_turning = false;
    m_turns = 0.0;
    m_released = false;
    m_truePeakNmm = 0.0;
    m_inRegrip = false;
    m_turnsPerS = uniform(p.minTurnsPerS, p.maxTurnsPerS);
    m_peakNmm = mediumPreset(medium).expectedPeakNmm * (1.0 + uniform(-p.peakSpread, p.peakSpread));
    m_embedTurns = uniform(p.minEmbedTurns, p.maxEmbedTurns);
    m_headTurns = uniform(0.1, 0.2);
    m_dropS = uniform(0.02, 0.04);
    m_residualNmm = m_frictionNmm + uniform(0.05, 0.15) * m_peakNmm;
    m_regripPlanned = m_unitUniform(m_rng) < p.regripProbability;
    m_regripAtTurns = uniform(0.4, 1.0) * (m_embedTurns + 0.8 * m_headTurns);
    m_regripDepth = uniform(0.35, 0.7);
    m_regripS = uniform(0.04, 0.10);
}

void SimHandle::setIdle()
{
    m_mode = Mode::Idle;
    m_turning = false;
}

void SimHandle::startTurning()
{
    m_turning = true;
}

void SimHandle::stopTurning()
{
    m_turning = false;
}

double SimHandle::batteryPercent() const
{
    return std::max(0.0, m_batteryStartPercent
                             - seconds(m_now) / 3600.0 * m_params.batteryDrainPercentPerHour);
}

std::optional<Timestamp> SimHandle::trueReleaseTime() const
{
    if (!m_released)
        return std::nullopt;
    return m_releaseTime;
}

double SimHandle::trueCounts(double torqueNmm) const
{
    return m_params.zeroCounts + m_gainCountsPerNmm * torqueNmm
           + m_params.curvatureCountsPerNmm2 * torqueNmm * torqueNmm;
}

double SimHandle::firmwareTorqueNmm(int counts) const
{
    // The inverse of the firmware's quadratic counts(τ) = z + g τ + c τ².
    const double rise = double(counts) - m_firmwareZeroCounts;
    const double discriminant
        = std::max(0.0, m_firmwareGain * m_firmwareGain + 4.0 * m_firmwareCurvature * rise);
    return 2.0 * rise / (m_firmwareGain + std::sqrt(discriminant));
}

double SimHandle::loadingTarget(double dt)
{
    if (!m_turning)
        return 0.0; // the operator lets go; the preload stays in the threads
    m_turns += m_turnsPerS * dt;
    if (m_turns < m_seatTurns)
        return threadingFrictionNmm;
    return std::min(maxLoadingNmm,
                    threadingFrictionNmm + m_loadingNmmPerTurn * (m_turns - m_seatTurns));
}

double SimHandle::embeddedTorqueNmm() const
{
    const double friction
        = m_frictionNmm + scrapeNmmPerN * std::clamp(m_contactForceN, 0.0, m_params.biteForceN);
    const double bodyAtHeadNmm = bodyFractionOfPeak * m_peakNmm;
    if (m_turns <= m_embedTurns)
        return friction + (bodyAtHeadNmm - friction) * m_turns / m_embedTurns;
    // The head pressed ever harder on the surface: rising until the threads let go.
    return bodyAtHeadNmm + (m_peakNmm - bodyAtHeadNmm) * (m_turns - m_embedTurns) / m_headTurns;
}

double SimHandle::deploymentTarget(Timestamp time, double dt, double &lagS)
{
    if (m_released) {
        // The driver unscrews from the anchor: only friction is left.
        const double level = m_turning ? m_residualNmm : 0.0;
        const double since = seconds(time - m_releaseTime);
        lagS = m_turning ? releaseLagS : easingOffLagS;
        if (since < m_dropS)
            return m_dropFromNmm + (level - m_dropFromNmm) * since / m_dropS;
        return level;
    }
    if (!m_turning) {
        lagS = easingOffLagS;
        return 0.0;
    }
    if (m_inRegrip) {
        if (seconds(time - m_regripStart) < m_regripS)
            return (1.0 - m_regripDepth) * embeddedTorqueNmm();
        m_inRegrip = false;
    }

    // Before it bites the coil only scrapes the surface; after, it pulls itself on.
    if (m_turns >= m_params.biteTurns || m_contactForceN >= m_params.biteForceN)
        m_turns += m_turnsPerS * dt;
    if (m_regripPlanned && m_turns >= m_regripAtTurns) {
        m_regripPlanned = false;
        m_inRegrip = true;
        m_regripStart = time;
        return (1.0 - m_regripDepth) * embeddedTorqueNmm();
    }
    return embeddedTorqueNmm();
}

void SimHandle::step(Timestamp time, double dt)
{
    double lagS = turningLagS;
    double target = 0.0;
    switch (m_mode) {
    case Mode::Idle:
        break;
    case Mode::Loading:
        target = loadingTarget(dt);
        if (!m_turning)
            lagS = easingOffLagS;
        break;
    case Mode::Deployment:
        target = deploymentTarget(time, dt, lagS);
        break;
    case Mode::Fixture:
        target = m_fixtureNmm;
        break;
    }
    m_smoothNmm += (target - m_smoothNmm) * (1.0 - std::exp(-dt / lagS));
    const bool slips
        = m_mode == Mode::Deployment && !m_released && m_turning && m_smoothNmm >= m_peakNmm;
    if (slips) {
        // The head is on the surface and the torque has reached what the dual thread
        // holds, and cannot pass it: the threads slip from the next sample on.
        m_smoothNmm = m_peakNmm;
        m_released = true;
        m_releaseTime = time;
        m_dropFromNmm = m_peakNmm;
    }

    const bool handOn = m_mode != Mode::Idle && m_turning;
    const double handSigma
        = handOn ? handNoiseFloorNmm + handNoiseFraction * std::abs(m_smoothNmm) : 0.0;
    m_handNoiseNmm = handNoiseCorrelation * m_handNoiseNmm
        + std::sqrt(1.0 - handNoiseCorrelation * handNoiseCorrelation) * handSigma
            * m_unitNormal(m_rng);
    m_torqueNmm = m_smoothNmm + m_handNoiseNmm;

    if (m_mode == Mode::Deployment)
        m_truePeakNmm = std::max(m_truePeakNmm, m_torqueNmm);
    if (m_mode == Mode::Loading)
        m_loadedPreloadNmm = std::max(m_loadedPreloadNmm, m_torqueNmm);

    double counts = trueCounts(m_torqueNmm) + m_params.adcNoiseCounts * m_unitNormal(m_rng);
    if (m_unitUniform(m_rng) < m_params.glitchProbability) {
        const double size = m_params.glitchCounts * uniform(0.5, 2.0);
        counts += m_unitUniform(m_rng) < 0.5 ? -size : size;
    }
    const int adc = int(std::clamp(std::lround(counts), 0L, long(m_params.maxCounts)));

    m_samples.push_back({time, firmwareTorqueNmm(adc), adc, ++m_sequence});
    // Nobody is reading: keep the newest, as the link's buffer would.
    if (m_samples.size() > 10000)
        m_samples.erase(m_samples.begin(), m_samples.begin() + 5000);
}

} // namespace coil::devices
