// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "app/runtime/loopdata.h"

#include "devices/session/sessiondata.h"

#include <QJsonObject>

#include <optional>
#include <vector>

namespace coil::app {

/// The figures of a trace, from the loop's samples as they were published: live in
/// `coilpilot trace`, from the session in `replay --report` — the same samples give the
/// same figures. A goal's error is the true tip's (the tracker's reading on a real bench)
/// distance from it when it was reached. A goal counts as in contact when, since the
/// previous goal, the true contact force was above zero (on the simulator) or the loop
/// sensed contact with the plate (on a real bench); the free-space figures leave those
/// goals out.
class TraceFigures {
public:
    void add(const LoopSample &sample, const std::optional<devices::GroundTruth> &truth);

    /// The figures against the traced path (its goals in {B}): goal counts, error figures
    /// overall and in free space, per-goal errors and contact flags, contact time and forces.
    QJsonObject json(const std::vector<Eigen::Vector3d> &pathMm) const;

    std::size_t reached() const { return m_reached; }
    std::size_t skipped() const { return m_skipped; }
    std::size_t contactGoals() const;
    double timeInContactS() const { return m_contactS; }
    double maxSensedForceN() const { return m_maxSensedN; }

private:
    struct Goal {
        bool reached = false;
        Eigen::Vector3d tipMm = Eigen::Vector3d::Zero();
        bool contact = false;
    };
    Goal &goal(long index);

    std::vector<Goal> m_goals;
    std::size_t m_reached = 0;
    std::size_t m_skipped = 0;
    bool m_contactSinceGoal = false;
    bool m_tracing = false;
    bool m_haveTruth = false;
    bool m_havePrevious = false;
    Timestamp m_previous{};
    double m_contactS = 0.0;
    double m_maxSensedN = 0.0;
    double m_maxTrueN = 0.0;
};

} // namespace coil::app
