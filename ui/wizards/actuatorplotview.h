// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "ui/figures/calibrationplot.h"

#include <QWidget>

namespace coil::ui {

/// The actuator calibration's Fig. 3c in a widget: paintActuatorPlot scaled to the width,
/// its aspect kept. GUI thread.
class ActuatorPlotView : public QWidget {
    Q_OBJECT
public:
    explicit ActuatorPlotView(QWidget *parent = nullptr);
    void setPlot(const ActuatorPlot &plot);
    bool hasPlot() const { return m_have; }
    bool hasHeightForWidth() const override { return true; }
    int heightForWidth(int width) const override;
    QSize sizeHint() const override;
    /// The plot as it is drawn: its title and words in the console's language.
    ActuatorPlot shownPlot() const;

protected:
    void paintEvent(QPaintEvent *event) override;
    void changeEvent(QEvent *event) override;

private:
    ActuatorPlot m_plot;
    bool m_have = false;
};

} // namespace coil::ui
