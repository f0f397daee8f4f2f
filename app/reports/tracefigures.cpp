// SPDX-License-Identifier: BSD-3-Clause
#include "app/reports/tracefigures.h"

#include "app/reports/report.h"

#include <QJsonArray>

#include <algorithm>
#include <cmath>

namespace coil::app {

TraceFigures::Goal &TraceFigures::goal(long index)
{
    const auto i = std::size_t(index);
    if (i >= m_goals.size())
        m_goals.resize(i + 1);
    return m_goals[i];
}

void TraceFigures::add(const LoopSample &s, const std::optional<devices::GroundTruth> &truth)
{
    // The trace runs from its first automatic step on the path to its last goal; the
    // approach before it and the venting after it are not part of it.
    const bool onPath = s.mode == LoopMode::Auto && s.target < 0 && s.goalCount > 0;
    if (onPath)
        m_tracing = true;
    // The simulator's truth when it is there (the loop's sense of contact also takes in a
    // near miss within its 1 mm band), what the loop sensed on a real bench.
    const bool contact = truth ? truth->contactForceN > 0.0 : s.inContact;
    if (m_tracing) {
        if (contact && m_havePrevious)
            m_contactS += seconds(s.time - m_previous);
        m_contactSinceGoal = m_contactSinceGoal || contact;
        m_maxSensedN = std::max(m_maxSensedN, s.contactForceEstimateN);
        if (truth) {
            m_haveTruth = true;
            m_maxTrueN = std::max(m_maxTrueN, truth->contactForceN);
        }
    }
    m_previous = s.time;
    m_havePrevious = true;
    if (s.skippedGoal >= 0) {
        ++m_skipped;
        goal(s.skippedGoal).contact = m_contactSinceGoal;
        m_contactSinceGoal = false;
    }
    if (s.reachedGoal >= 0) {
        ++m_reached;
        Goal &g = goal(s.reachedGoal);
        g.reached = true;
        g.tipMm = truth ? truth->tipMm : s.tipMm;
        g.contact = m_contactSinceGoal;
        m_contactSinceGoal = false;
    }
    if (m_tracing && s.goalCount > 0 && m_reached + m_skipped >= s.goalCount)
        m_tracing = false;
}

std::size_t TraceFigures::contactGoals() const
{
    return std::size_t(std::count_if(m_goals.begin(), m_goals.end(), [](const Goal &g) { return g.contact; }));
}

QJsonObject TraceFigures::json(const std::vector<Eigen::Vector3d> &pathMm) const
{
    std::vector<double> all, free;
    QJsonArray perGoal, contactPerGoal;
    for (std::size_t i = 0; i < pathMm.size(); ++i) {
        const Goal g = i < m_goals.size() ? m_goals[i] : Goal{};
        contactPerGoal.append(g.contact);
        if (!g.reached) {
            perGoal.append(QJsonValue());
            continue;
        }
        const double e = (g.tipMm - pathMm[i]).norm();
        perGoal.append(e);
        all.push_back(e);
        if (!g.contact)
            free.push_back(e);
    }
    const ErrorStats stats = errorStats(all);
    const ErrorStats freeStats = errorStats(free);
    // With nothing to take them from there are no figures: null, not a made-up 0.
    auto figure = [](const std::vector<double> &set, double v) { return set.empty() ? QJsonValue() : QJsonValue(v); };
    return QJsonObject{{QStringLiteral("goals"), qint64(pathMm.size())},
                       {QStringLiteral("goalsReached"), qint64(m_reached)},
                       {QStringLiteral("goalsSkipped"), qint64(m_skipped)},
                       {QStringLiteral("finished"), !pathMm.empty() && m_reached + m_skipped >= pathMm.size()},
                       {QStringLiteral("medianErrorMm"), figure(all, stats.medianMm)},
                       {QStringLiteral("p95ErrorMm"), figure(all, stats.p95Mm)},
                       {QStringLiteral("maxErrorMm"), figure(all, stats.maxMm)},
                       {QStringLiteral("minErrorMm"), figure(all, stats.minMm)},
                       {QStringLiteral("meanErrorMm"), figure(all, stats.meanMm)},
                       {QStringLiteral("freeSpaceGoals"), qint64(free.size())},
                       {QStringLiteral("freeSpaceMedianErrorMm"), figure(free, freeStats.medianMm)},
                       {QStringLiteral("freeSpaceMaxErrorMm"), figure(free, freeStats.maxMm)},
                       {QStringLiteral("contactGoals"), qint64(contactGoals())},
                       {QStringLiteral("timeInContactS"), m_contactS},
                       {QStringLiteral("maxSensedContactForceN"), m_maxSensedN},
                       {QStringLiteral("maxTrueContactForceN"), m_haveTruth ? QJsonValue(m_maxTrueN) : QJsonValue()},
                       {QStringLiteral("errorMmPerGoal"), perGoal},
                       {QStringLiteral("contactPerGoal"), contactPerGoal}};
}

} // namespace coil::app
