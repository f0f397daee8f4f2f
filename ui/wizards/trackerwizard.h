// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "ui/wizards/calibrationwizard.h"

class QLabel;
class QSpinBox;
class QTableWidget;

namespace coil::ui {

class TipMap;

/// File → Calibrate → Tracker: the number of poses (default 20); the run with a top view of
/// the model's tips and the tracked tips so far; the result — per pose its pressures,
/// frames, residual and leave-one-out TRE with an Exclude box (the app registers again at
/// once), FRE and TRE, the change of trackerToBase — and Save as…. A refusal (fewer than 6
/// poses, coplanar, the tracker dropped out) is shown as its message, Save off. GUI thread.
class TrackerWizard : public CalibrationWizard {
    Q_OBJECT
public:
    /// `minPoses`: what a registration needs; `poseMinKPa`..`poseMaxKPa`: the poses' range.
    TrackerWizard(int minPoses, double poseMinKPa, double poseMaxKPa, QWidget *parent = nullptr);

    int poses() const;
    void setPoses(int poses);
    /// The registration (again after each exclusion) to the result page.
    void showResult(const TrackerResultView &view);
    /// What ticking pose k's Exclude box does.
    void setPoseExcluded(int pose, bool excluded);
    QTableWidget *posesTable() const { return m_table; }
    TipMap *tipMap() const { return m_map; }
    QString summaryText() const;

signals:
    void startRequested(int poses);
    /// The operator ticked or cleared pose k's Exclude box (from 0).
    void poseExclusionChanged(int pose, bool excluded);

protected:
    void start() override;
    void progressChanged(const CalibrationProgressView &view) override;
    QString proposedFileName() const override;
    void retranslate() override;

private:
    void updateSettingsText();
    void fillTable();
    void fillSummary();

    int m_minPoses;
    double m_poseMinKPa, m_poseMaxKPa;
    QLabel *m_posesLabel;
    QSpinBox *m_poses;
    QLabel *m_settingsText;
    TipMap *m_map;
    TipMap *m_resultMap; ///< the run's tips beside the table
    QLabel *m_summary;
    QTableWidget *m_table;
    TrackerResultView m_result;
    bool m_haveResult = false;
    bool m_filling = false;
};

} // namespace coil::ui
