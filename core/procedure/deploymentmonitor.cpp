// SPDX-License-Identifier: BSD-3-Clause
#include "core/procedure/deploymentmonitor.h"

#include "core/format.h"

#include <algorithm>
#include <cmath>

namespace coil {

const char *toString(DeploymentState state)
{
    switch (state) {
    case DeploymentState::Waiting: return "waiting";
    case DeploymentState::Embedding: return "embedding";
    case DeploymentState::Dropping: return "dropping";
    case DeploymentState::Released: return "released";
    }
    return "?";
}

namespace {

Status fraction(double value, const char *field)
{
    if (!std::isfinite(value) || value <= 0.0 || value > 1.0)
        return Error { format("deployment setting {} must be a fraction in (0, 1], got {}", field,
                              value) };
    return {};
}

Status positive(Timestamp value, const char *field)
{
    if (value <= Timestamp::zero())
        return Error{format("deployment setting {} must be a positive duration, got {} ms", field,
                            seconds(value) * 1000.0)};
    return {};
}

} // namespace

Result<DeploymentMonitor> DeploymentMonitor::create(double expectedPeakNmm,
                                                    const DeploymentSettings &s)
{
    if (!std::isfinite(expectedPeakNmm) || expectedPeakNmm <= 0.0)
        return Error { format(
            "the expected deployment peak must be a positive torque in N·mm, got {}",
            expectedPeakNmm) };
    for (const auto &[value, field] : {std::pair{s.engageFraction, "engageFraction"},
                                       std::pair{s.minPeakFraction, "minPeakFraction"},
                                       std::pair{s.dropStartFraction, "dropStartFraction"},
                                       std::pair{s.releaseFraction, "releaseFraction"}}) {
        if (auto status = fraction(value, field); !status)
            return Error{status.error()};
    }
    if (s.releaseFraction >= s.dropStartFraction)
        return Error{format("deployment setting releaseFraction ({}) must be below "
                            "dropStartFraction ({})", s.releaseFraction, s.dropStartFraction)};
    for (const auto &[value, field] : {std::pair{s.filterWindow, "filterWindow"},
                                       std::pair{s.peakFilterWindow, "peakFilterWindow"},
                                       std::pair{s.noEngagementTimeout, "noEngagementTimeout"},
                                       std::pair{s.maxDropDuration, "maxDropDuration"},
                                       std::pair{s.sustain, "sustain"}}) {
        if (auto status = positive(value, field); !status)
            return Error{status.error()};
    }
    return DeploymentMonitor(expectedPeakNmm, s);
}

DeploymentMonitor::DeploymentMonitor(double expectedPeakNmm, const DeploymentSettings &settings)
    : m_expectedPeakNmm(expectedPeakNmm)
    , m_settings(settings)
    , m_filter(settings.filterWindow)
    , m_peakFilter(settings.peakFilterWindow)
{
}

bool DeploymentMonitor::addSample(Timestamp time, double torqueNmm)
{
    if (!m_filter.add(time, torqueNmm)) {
        ++m_rejected;
        return false;
    }
    m_peakFilter.add(time, torqueNmm);
    if (m_filter.sampleCount() == 1)
        m_firstTime = time;
    if (m_state == DeploymentState::Released || !m_filter.ready())
        return true;

    if (m_peakFilter.valueNmm() > m_reportedPeakNmm) {
        m_reportedPeakNmm = m_peakFilter.valueNmm();
        m_reportedPeakTime = time;
    }
    const DeploymentSettings &s = m_settings;
    const double torque = m_filter.valueNmm();
    m_peakNmm = std::max(m_peakNmm, torque);
    if (torque >= s.dropStartFraction * m_peakNmm)
        m_lastHighTime = time;
    const bool deep = torque <= s.releaseFraction * m_peakNmm;

    switch (m_state) {
    case DeploymentState::Waiting:
        if (torque >= s.engageFraction * m_expectedPeakNmm)
            m_state = DeploymentState::Embedding;
        break;
    case DeploymentState::Embedding: {
        const bool plausiblePeak = m_peakNmm >= s.minPeakFraction * m_expectedPeakNmm;
        // A drop that took longer than maxDropDuration is an operator easing off (or the
        // medium relaxing), not the threads slipping: it never becomes a candidate.
        const bool sharp = time - m_lastHighTime <= s.maxDropDuration;
        if (plausiblePeak && deep && sharp) {
            m_state = DeploymentState::Dropping;
            m_dropTime = time;
        }
        break;
    }
    case DeploymentState::Dropping:
        if (!deep) {
            // It came back: a re-grip, not a release.
            m_state = DeploymentState::Embedding;
            ++m_transientDrops;
        } else if (time - m_dropTime >= s.sustain) {
            m_state = DeploymentState::Released;
            m_declaredTime = time;
            m_residualNmm = torque;
        }
        break;
    case DeploymentState::Released:
        break;
    }
    return true;
}

bool DeploymentMonitor::noEngagement() const
{
    return m_state == DeploymentState::Waiting && m_filter.sampleCount() > 0
           && m_filter.lastTime() - m_firstTime >= m_settings.noEngagementTimeout;
}

DeploymentSummary DeploymentMonitor::summary() const
{
    DeploymentSummary summary;
    summary.state = m_state;
    summary.noEngagement = noEngagement();
    summary.expectedPeakNmm = m_expectedPeakNmm;
    summary.peakNmm = m_reportedPeakNmm;
    summary.peakTime = m_reportedPeakTime;
    if (m_state == DeploymentState::Released) {
        summary.releaseTime = m_dropTime;
        summary.declaredTime = m_declaredTime;
        summary.residualNmm = m_residualNmm;
    }
    summary.transientDrops = m_transientDrops;
    return summary;
}

} // namespace coil
