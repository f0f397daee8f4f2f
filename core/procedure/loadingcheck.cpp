// SPDX-License-Identifier: BSD-3-Clause
#include "core/procedure/loadingcheck.h"

#include "core/format.h"

#include <algorithm>
#include <cmath>

namespace coil {

Result<LoadingCheck> LoadingCheck::create(double preloadNmm, const LoadingSettings &settings)
{
    if (!std::isfinite(preloadNmm) || preloadNmm <= 0.0)
        return Error { format("loading preload must be a positive torque in N·mm, got {}",
                              preloadNmm) };
    if (settings.filterWindow <= Timestamp::zero())
        return Error{format("loading filterWindow must be positive, got {} ms",
                            seconds(settings.filterWindow) * 1000.0)};
    if (!std::isfinite(settings.overshootWarnFraction) || settings.overshootWarnFraction < 0.0)
        return Error{format("loading overshootWarnFraction must be a non-negative fraction, got {}",
                            settings.overshootWarnFraction)};
    return LoadingCheck(preloadNmm, settings);
}

LoadingCheck::LoadingCheck(double preloadNmm, const LoadingSettings &settings)
    : m_preloadNmm(preloadNmm)
    , m_settings(settings)
    , m_filter(settings.filterWindow)
{
}

bool LoadingCheck::addSample(Timestamp time, double torqueNmm)
{
    if (!m_filter.add(time, torqueNmm)) {
        ++m_rejected;
        return false;
    }
    if (!m_filter.ready())
        return true;
    const double filtered = m_filter.valueNmm();
    m_peakNmm = std::max(m_peakNmm, filtered);
    if (!m_reached && filtered >= m_preloadNmm) {
        m_reached = true;
        m_reachedTime = time;
    }
    return true;
}

double LoadingCheck::overshootNmm() const
{
    return std::max(0.0, m_peakNmm - m_preloadNmm);
}

bool LoadingCheck::overshootWarning() const
{
    return overshootNmm() > m_settings.overshootWarnFraction * m_preloadNmm;
}

} // namespace coil
