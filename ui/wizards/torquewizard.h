// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "ui/wizards/calibrationview.h"

#include <QDialog>

class QButtonGroup;
class QDoubleSpinBox;
class QGroupBox;
class QLabel;
class QLineEdit;
class QPushButton;
class QRadioButton;
class QSpinBox;
class QTableWidget;

namespace coil::ui {

class TorquePlot;

/// File → Calibrate → Torque: pairs captured live — the handle's raw counts averaged over a
/// steady hold against a reference torque from the simulator's reference sensor (the fixture
/// set to a torque first), typed, or the mean of a reference log — in a table with their
/// spreads and residuals; Delete pair; the degree (1–3); the live fit's RMS and max residual,
/// whether it is monotonic and whether its range covers the tissue preload (a refusal is
/// shown as its message, Save off); a plot of the pairs and the fit; Save as…. The rules are
/// the other wizards': not modal, Esc here is the E-stop and never closes it. It knows no
/// device: it shows the values it is given and emits intents. GUI thread.
class TorqueWizard : public QDialog {
    Q_OBJECT
public:
    /// `simulatedReference`: the bench is the simulator (its reference sensor and fixture
    /// may be used); `maxFixtureNmm`: the fixture torque's bound.
    TorqueWizard(bool simulatedReference, double maxFixtureNmm, double preloadNmm, QWidget *parent = nullptr);

    TorqueCaptureIntent::Reference reference() const;
    void setReference(TorqueCaptureIntent::Reference reference);
    void setFixtureNmm(double nmm);
    void setTypedNmm(double nmm);
    void setReferenceFile(const QString &path);
    int degree() const;
    void setDegree(int degree);
    /// What Capture does (tests call it): emits captureRequested with the settings.
    void capture();
    /// A capture is under way (Capture is off until captureFailed or showResult).
    bool captureActive() const { return m_capturing; }
    /// The capture ended without a pair; the message says why.
    void captureFailed(const QString &message);
    /// The pairs and their live fit (after each capture, deletion or change of degree).
    void showResult(const TorqueResultView &view);
    /// Deletes the selected row's pair (what Delete pair does): emits deletePairRequested.
    void deleteSelectedPair();
    /// Save as… chose `path` (what the file dialog does; tests call it).
    void saveTo(const QString &path);
    void showSaved(const QString &path);
    void showSaveError(const QString &message);
    bool saveEnabled() const;

    QTableWidget *pairsTable() const { return m_table; }
    TorquePlot *plot() const { return m_plot; }
    const TorqueResultView &result() const { return m_result; }
    /// The fit's line (RMS, max, monotonic, the preload, or the refusal).
    QString fitText() const;
    QString captureStatusText() const;
    QString resultStatusText() const;

signals:
    void captureRequested(const coil::ui::TorqueCaptureIntent &intent);
    void deletePairRequested(int pair);
    void degreeChanged(int degree);
    void saveRequested(const QString &path);
    /// Esc pressed in here and not taken by the console's own shortcut: the E-stop all the same.
    void emergencyStopRequested();
    /// The window closed (the app takes the handle out of the fixture).
    void closed();

protected:
    void keyPressEvent(QKeyEvent *event) override;
    void closeEvent(QCloseEvent *event) override;
    void changeEvent(QEvent *event) override;

private:
    void retranslate();
    void updateReferenceWidgets();
    void updateButtons();
    void fillTable();
    void fillFit();
    void chooseReferenceFile();
    void chooseSaveFile();
    void setStatus(QLabel *label, const QString &text, bool error);

    bool m_simulated;
    double m_preloadNmm;
    QGroupBox *m_captureBox;
    QRadioButton *m_fromSim;
    QRadioButton *m_fromTyped;
    QRadioButton *m_fromFile;
    QButtonGroup *m_referenceGroup;
    QLabel *m_fixtureLabel;
    QDoubleSpinBox *m_fixture;
    QLabel *m_typedLabel;
    QDoubleSpinBox *m_typed;
    QLineEdit *m_file;
    QPushButton *m_browse;
    QPushButton *m_capture;
    QLabel *m_captureStatus;
    QTableWidget *m_table;
    QPushButton *m_delete;
    QLabel *m_degreeLabel;
    QSpinBox *m_degree;
    QLabel *m_fit;
    TorquePlot *m_plot;
    QLabel *m_resultStatus;
    QPushButton *m_save;
    QPushButton *m_close;
    QPushButton *m_estop;
    TorqueResultView m_result;
    bool m_capturing = false;
    bool m_captureFailedLast = false;
    QString m_captureError;
};

} // namespace coil::ui

Q_DECLARE_METATYPE(coil::ui::TorqueCaptureIntent)
