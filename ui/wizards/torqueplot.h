// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "ui/wizards/calibrationview.h"

#include <QWidget>

namespace coil::ui {

/// The torque calibration's pairs, reference torque against the handle's raw counts, with
/// the live fit over the counts range and the tissue preload the range must cover.
/// QPainter on white, Okabe–Ito colours (as SweepPlot). GUI thread.
class TorquePlot : public QWidget {
    Q_OBJECT
public:
    explicit TorquePlot(QWidget *parent = nullptr);

    void setResult(const TorqueResultView &view);
    const TorqueResultView &result() const { return m_view; }
    QSize sizeHint() const override { return {420, 280}; }

protected:
    void paintEvent(QPaintEvent *event) override;

private:
    TorqueResultView m_view;
};

} // namespace coil::ui
