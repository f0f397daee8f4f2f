// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "core/loopstate.h"
#include "core/result.h"
#include "core/procedure/torquefilter.h"

#include <chrono>
#include <cstddef>

namespace coil {

/// Tuning of the loading check.
struct LoadingSettings {
    /// Window of the median filter, whose output must reach the preload. 50 ms holds five
    /// samples at the handle's 100 Hz: enough to ignore a spike of one or two samples and
    /// to take the 0.03 N·mm noise down, at a lag of about 20 ms on a ramp — on loading
    /// ramps of 2–6 N·mm/s a call 0.04–0.12 N·mm late, 1–3 % of the preload.
    Timestamp filterWindow = std::chrono::milliseconds(50);
    /// An overshoot (filtered peak above the preload) larger than this fraction of the
    /// preload raises overshootWarning(). 0.10: 0.25 N·mm for EF30, 0.42 N·mm for tissue,
    /// well above the 2–3 % of a careful operator (a commented-out line of the paper gives
    /// mean loading torques of 2.55 and 4.33 N·mm for the 2.5 and 4.2 N·mm targets).
    double overshootWarnFraction = 0.10;
};

/// Watches the torque while an anchor is screwed into the driver, says when the preload
/// is reached, and how far the operator went past it.
///
/// Fed the handle's samples in time order (time is an argument: no clock). Value type;
/// not thread-safe: one thread (the control loop) feeds and reads it.
class LoadingCheck {
public:
    /// Refuses a preload that is not a positive number, a window that is not positive, or
    /// a negative or non-finite warning fraction.
    static Result<LoadingCheck> create(double preloadNmm, const LoadingSettings &settings = {});

    /// Adds a sample (torque in N·mm). Refuses (returns false, counts it) a non-finite
    /// torque or a time earlier than the previous sample's.
    bool addSample(Timestamp time, double torqueNmm);

    double preloadNmm() const { return m_preloadNmm; }
    const LoadingSettings &settings() const { return m_settings; }

    /// The filtered torque has reached the preload (latched).
    bool preloadReached() const { return m_reached; }
    /// The sample time at which it did; zero before.
    Timestamp reachedTime() const { return m_reachedTime; }
    /// The newest filtered torque, N·mm.
    double filteredNmm() const { return m_filter.valueNmm(); }
    /// The largest filtered torque so far, N·mm.
    double peakNmm() const { return m_peakNmm; }
    /// How far the filtered peak went above the preload, N·mm; 0 when it did not.
    double overshootNmm() const;
    /// overshootNmm() as a percentage of the preload.
    double overshootPercent() const { return 100.0 * overshootNmm() / m_preloadNmm; }
    /// The overshoot exceeds settings().overshootWarnFraction of the preload.
    bool overshootWarning() const;
    /// Samples refused by addSample.
    std::size_t rejectedSamples() const { return m_rejected; }

private:
    LoadingCheck(double preloadNmm, const LoadingSettings &settings);

    double m_preloadNmm;
    LoadingSettings m_settings;
    TorqueFilter m_filter;
    bool m_reached = false;
    Timestamp m_reachedTime{};
    double m_peakNmm = 0.0;
    std::size_t m_rejected = 0;
};

} // namespace coil
