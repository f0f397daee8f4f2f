// SPDX-License-Identifier: BSD-3-Clause
#include "core/procedure/torquefilter.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace coil {

TorqueFilter::TorqueFilter(Timestamp window, int minSamples)
    : m_window(window)
    , m_minSamples(std::size_t(std::max(1, minSamples)))
{
}

bool TorqueFilter::add(Timestamp time, double torqueNmm)
{
    if (!std::isfinite(torqueNmm) || (m_count > 0 && time < m_lastTime))
        return false;
    m_samples.push_back({time, torqueNmm});
    ++m_count;
    m_lastTime = time;
    while (m_samples.size() > m_minSamples && m_samples.front().time <= time - m_window)
        m_samples.pop_front();

    std::vector<double> values;
    values.reserve(m_samples.size());
    for (const Sample &s : m_samples)
        values.push_back(s.torqueNmm);
    const std::size_t middle = values.size() / 2;
    std::nth_element(values.begin(), values.begin() + long(middle), values.end());
    if (values.size() % 2 == 1) {
        m_medianNmm = values[middle];
    } else {
        const double upper = values[middle];
        const double lower = *std::max_element(values.begin(), values.begin() + long(middle));
        m_medianNmm = 0.5 * (lower + upper);
    }
    return true;
}

bool TorqueFilter::ready() const
{
    return m_count >= m_minSamples;
}

} // namespace coil
