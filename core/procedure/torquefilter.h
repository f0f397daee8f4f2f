// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "core/loopstate.h"

#include <cstddef>
#include <deque>

namespace coil {

/// A running median of torque samples over a short time window: the noise filter of the
/// loading check and the deployment monitor. A median rather than a mean, so that a
/// spike of one or two samples (an ADC glitch, a garbled frame) does not move it at all,
/// while a step still passes after half the window.
///
/// The window holds the samples of the last `window` but never fewer than the last
/// `minSamples`, so the filter works at any sample rate. Value type; not thread-safe.
class TorqueFilter {
public:
    explicit TorqueFilter(Timestamp window = std::chrono::milliseconds(50), int minSamples = 3);

    /// Adds one sample. Refuses (returns false, changes nothing) a non-finite torque or a
    /// time earlier than the last sample's.
    bool add(Timestamp time, double torqueNmm);

    /// At least minSamples samples have been added.
    bool ready() const;
    /// The median of the window, N·mm; 0 before the first sample.
    double valueNmm() const { return m_medianNmm; }
    /// Time of the newest sample.
    Timestamp lastTime() const { return m_lastTime; }
    std::size_t sampleCount() const { return m_count; }

private:
    struct Sample {
        Timestamp time;
        double torqueNmm;
    };

    Timestamp m_window;
    std::size_t m_minSamples;
    std::deque<Sample> m_samples;
    std::size_t m_count = 0;
    Timestamp m_lastTime{};
    double m_medianNmm = 0.0;
};

} // namespace coil
