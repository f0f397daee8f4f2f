// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "core/model/benchfit.h"

#include <QWidget>

#include <vector>

namespace coil::ui {

/// The actuator sweep as it runs: per group (all chambers together, each alone, each pair)
/// the tracked tip's displacement from the group's first hold against the swept pressure
/// (the mean of the three together, the chamber's own alone, the pair's mean for a pair),
/// points as they come, up filled and down hollow. QPainter; GUI thread.
class SweepPlot : public QWidget {
    Q_OBJECT
public:
    explicit SweepPlot(QWidget *parent = nullptr);

    void setMaxKPa(double kPa);
    void setObservations(const std::vector<BenchObservation> &observations);
    /// Per group 0..6, the points drawn: (swept pressure kPa, displacement mm).
    std::vector<std::vector<QPointF>> points() const;
    QSize sizeHint() const override { return {640, 300}; }

protected:
    void paintEvent(QPaintEvent *event) override;

private:
    double m_maxKPa = 60.0;
    std::vector<BenchObservation> m_observations;
};

} // namespace coil::ui
