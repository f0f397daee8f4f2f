// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "ui/wizards/calibrationwizard.h"

#include <functional>

class QDoubleSpinBox;
class QLabel;
class QTableWidget;

namespace coil::ui {

class ActuatorPlotView;
class SweepPlot;

/// File → Calibrate → Actuator: the sweep's top (default 60 kPa, never above the ceiling)
/// and what will move; the run with a live plot of each sweep; the result — the paper's
/// Fig. 3c and, per chamber, the error before and after the fit above and below the
/// stiction band (max and RMS, mm and %) — and Save as…. GUI thread.
class ActuatorWizard : public CalibrationWizard {
    Q_OBJECT
public:
    /// `ceilingKPa`: the profile's limits.maxPressureKPa; `minKPa`: the lowest sweep top the
    /// fit can use; `biasKPa`: the others' pressure while one chamber is swept alone;
    /// `holdsFor`: the plan's number of holds for a sweep top.
    ActuatorWizard(double ceilingKPa, double minKPa, double biasKPa, std::function<int(double)> holdsFor,
                   QWidget *parent = nullptr);

    double maxKPa() const;
    void setMaxKPa(double kPa);
    /// The fit and its figures (or why it failed) to the result page.
    void showResult(const ActuatorResultView &view);
    QTableWidget *figuresTable() const { return m_table; }
    ActuatorPlotView *plotView() const { return m_plotView; }
    SweepPlot *sweepPlot() const { return m_sweep; }
    QString settingsText() const;
    QString summaryText() const;

signals:
    void startRequested(double maxKPa);

protected:
    void start() override;
    void progressChanged(const CalibrationProgressView &view) override;
    QString proposedFileName() const override;
    void retranslate() override;

private:
    void updateSettingsText();
    void fillTable();

    double m_ceilingKPa, m_minKPa, m_biasKPa;
    std::function<int(double)> m_holdsFor;
    QLabel *m_maxLabel;
    QDoubleSpinBox *m_max;
    QLabel *m_settingsText;
    SweepPlot *m_sweep;
    ActuatorPlotView *m_plotView;
    QLabel *m_summary;
    QTableWidget *m_table;
    ActuatorResultView m_result;
    bool m_haveResult = false;
};

} // namespace coil::ui
