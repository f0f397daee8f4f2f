// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "ui/wizards/calibrationview.h"

#include <QDialog>

class QLabel;
class QTableWidget;
class QProgressBar;
class QPushButton;
class QStackedWidget;
class QVBoxLayout;

namespace coil::ui {

/// The E-STOP a window carries when it may cover the console's (the wizards): the same
/// red button, named "emergencyStop", acting on press.
QPushButton *emergencyStopButton(QWidget *parent);

/// What the calibration wizards (File → Calibrate) share: three pages — settings, the run
/// (progress, the kind's live plot, notes, Cancel), the result (the kind's figures, Save as…)
/// — and the rules: not modal, so that the console's E-stop button and Esc stay live (Esc
/// here never closes the dialog: it is the E-stop); a run that ends early says why and that
/// nothing was written; closing the window cancels a run. It knows no device: it shows the
/// values it is given and emits intents. GUI thread.
class CalibrationWizard : public QDialog {
    Q_OBJECT
public:
    enum class Page { Settings, Run, Result };
    Page page() const;
    /// The run's progress; when it ends early the run page says why (Run again, Close).
    void showProgress(const CalibrationProgressView &view);
    /// Save as… chose `path` (what the file dialog does; tests call it).
    void saveTo(const QString &path);
    /// The app wrote the profile / could not (the message names the path).
    void showSaved(const QString &path);
    void showSaveError(const QString &message);
    bool runActive() const { return m_running; }
    /// Why a run cannot start now (empty: it can): shown on the settings page, Start off.
    void setStartBlocked(const QString &reason);
    QString startBlockedText() const;
    bool saveEnabled() const;
    /// The line under the run (state, holds, bench time, why it ended).
    QString runStatusText() const;
    /// The line under the result (saved to, or why not).
    QString resultStatusText() const;

signals:
    void cancelRequested();
    void saveRequested(const QString &path);
    /// The wizard's own E-STOP (it covers the console's), or Esc in here.
    void emergencyStopRequested();

protected:
    explicit CalibrationWizard(QWidget *parent);
    /// Built by the subclass's constructor: its settings form, the run page's live plot, and
    /// the result page's content.
    void setPages(QWidget *settings, QWidget *live, QWidget *result);
    /// A settings page: the setting's label and field on one row, the explanation below.
    QWidget *settingsPage(QLabel *label, QWidget *field, QLabel *explanation);
    /// The result page's summary (selectable, wrapped) and its read-only table.
    static void setUpResult(QLabel *summary, QTableWidget *table, const QString &tableName);
    /// The Start button: the subclass emits its startRequested with its settings.
    virtual void start() = 0;
    /// Each progress, for the live plot.
    virtual void progressChanged(const CalibrationProgressView &view) = 0;
    /// To the result page (the subclass has filled it); Save on or off.
    void showResultPage(bool canSave);
    void setResultStatus(const QString &text, bool error);
    void setRunTitle(const QString &text);
    /// The file name Save as… proposes.
    virtual QString proposedFileName() const = 0;
    virtual void retranslate();

    void keyPressEvent(QKeyEvent *event) override;
    void closeEvent(QCloseEvent *event) override;
    void changeEvent(QEvent *event) override;

private:
    void setPage(Page page);
    void chooseFile();
    void updateRunStatus();

    QStackedWidget *m_pages;
    QLabel *m_runTitle;
    QProgressBar *m_progress;
    QLabel *m_runStatus;
    QLabel *m_notes;
    QLabel *m_resultStatus;
    QPushButton *m_start;
    QPushButton *m_cancel;
    QPushButton *m_again;
    QPushButton *m_save;
    QPushButton *m_close;
    QPushButton *m_estop;
    QLabel *m_blocked;
    QString m_blockedReason;
    CalibrationProgressView m_last;
    bool m_haveProgress = false;
    bool m_running = false;
};

} // namespace coil::ui
