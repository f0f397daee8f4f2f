// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <QDialog>
#include <QImage>
#include <QString>

#include <optional>

#include <vector>

class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QPushButton;
class QTableWidget;

namespace coil::ui {

/// What the operator asks to measure.
struct MeasureRequestView {
    QString imagePath;
    double markerSideMm = 20.0;
    QString targetsPath;     ///< empty: the photo's target dots
    QString calibrationPath; ///< empty: no lens calibration
};

/// A measured photo, as the dialog shows it (value type; the app fills it from core/vision).
struct MeasurementView {
    struct Row {
        int anchor = 0;
        int target = 0;
        double errorMm = 0.0;
        double anchorXMm = 0.0, anchorYMm = 0.0;
        double targetXMm = 0.0, targetYMm = 0.0;
    };
    QImage overlay;
    std::vector<Row> rows;
    int anchorsFound = 0;
    int targetsFound = 0;
    bool targetsFromPlan = false;
    int unmatchedAnchors = 0;
    double meanErrorMm = 0.0, medianErrorMm = 0.0, minErrorMm = 0.0, maxErrorMm = 0.0;
};

/// What a measurement found on its way, as the diagnostics show it (value type; the app
/// fills it from core/vision).
struct MeasureDiagnosticsView {
    struct Rejected {
        QString search; ///< "head", "bore" or "dot"
        double xPx = 0.0, yPx = 0.0; ///< in the top view
        double xMm = 0.0, yMm = 0.0;
        double areaMm2 = 0.0;
        double contrastLevels = 0.0;
        QString reason;
    };
    QImage topView;
    QImage candidateMap; ///< green accepted, red rejected after the search, grey by it
    QString summary;     ///< the one line a failure's error ends with
    std::vector<Rejected> rejected;
};

/// Measure implants: opens a top-view photo of the plate, asks the app to measure it
/// (signals; the measurement runs off the GUI thread), and shows the overlay with the
/// numbered matches and the table of errors. GUI thread.
class MeasureDialog : public QDialog {
    Q_OBJECT
public:
    explicit MeasureDialog(QWidget *parent = nullptr);

    /// Fills the form and asks for the measurement (also what Measure does).
    void measure(const MeasureRequestView &request);
    void showResult(const MeasurementView &view);
    void showError(const QString &message);
    /// A line under the summary: how many anchors this session implanted (the measurement
    /// is kept with them).
    void setImplantedAnchors(int count);
    /// What the last measurement found (its top view, candidate map and rejected
    /// candidates): "Show diagnostics" opens them. Cleared by each measure().
    void setDiagnostics(const MeasureDiagnosticsView &view);
    /// Opens the diagnostics (what "Show diagnostics" does); nullptr when there are none.
    QDialog *showDiagnostics();
    bool busy() const { return m_busy; }

signals:
    void measureRequested(const coil::ui::MeasureRequestView &request);
    void saveReportRequested(const QString &path);
    void saveOverlayRequested(const QString &path);

protected:
    void changeEvent(QEvent *event) override;

private:
    MeasureRequestView request() const;
    void setBusy(bool busy);
    void retranslate();
    void showSummary();

    struct FileRow {
        QLabel *label;
        QLineEdit *edit;
        QPushButton *browse;
    };

    FileRow m_image;
    QLabel *m_markerLabel;
    QDoubleSpinBox *m_marker;
    FileRow m_targets;
    FileRow m_calibration;
    QPushButton *m_measure;
    QLabel *m_overlay;
    QLabel *m_summary;
    QLabel *m_session;
    QTableWidget *m_table;
    QPushButton *m_saveReport;
    QPushButton *m_saveOverlay;
    QPushButton *m_showDiagnostics;
    std::optional<MeasureDiagnosticsView> m_diagnostics;
    bool m_busy = false;
    int m_implanted = -1; ///< negative: not told
    std::optional<MeasurementView> m_result; ///< what the summary and the table show
    QString m_error;                         ///< or why there is no result
};

} // namespace coil::ui
