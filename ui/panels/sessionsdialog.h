// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <QDateTime>
#include <QDialog>
#include <QString>

#include <functional>
#include <vector>

class QLabel;
class QPushButton;
class QTableWidget;

namespace coil::ui {

/// A recorded session as File → Sessions… lists it (value type; the app fills it in).
struct SessionListEntry {
    QString path;
    QDateTime started;     ///< invalid: not known
    int runs = -1;         ///< the runs begun in it; −1: not known
    double lengthS = 0.0;  ///< from its first sample to its last
    qint64 bytes = 0;      ///< on disk, its -wal and -shm with it
    bool recording = false; ///< the console's own session, still being written: never deleted
    QString problem;       ///< why it does not read (damaged, foreign); empty when it does
};

/// File → Sessions…: the recorded sessions with their date, runs, length and size, and the
/// room left on their disk; the ones chosen are deleted, after the operator confirms, each
/// with its -wal and -shm. The session being recorded cannot be chosen. A file that cannot
/// be deleted is named, and the rest go.
class SessionsDialog : public QDialog {
    Q_OBJECT
public:
    SessionsDialog(const QString &folder, std::vector<SessionListEntry> entries, QWidget *parent = nullptr);

    /// Asks before deleting: (count, bytes) → go ahead. A message box unless set (tests).
    void setConfirm(std::function<bool(int, qint64)> confirm) { m_confirm = std::move(confirm); }
    /// Deletes the sessions chosen (after the confirmation); returns the ones that could not be.
    QStringList deleteChosen();
    const std::vector<SessionListEntry> &entries() const { return m_entries; }

    /// "1.2 GB", "310 MB", "4 kB".
    static QString sizeText(qint64 bytes);
    /// "1 session", "3 sessions".
    static QString sessionCount(int n);

private:
    void fill();
    void updateButtons();

    QString m_folder;
    std::vector<SessionListEntry> m_entries;
    std::function<bool(int, qint64)> m_confirm;
    QTableWidget *m_table = nullptr;
    QLabel *m_summary = nullptr;
    QLabel *m_outcome = nullptr;
    QPushButton *m_delete = nullptr;
};

} // namespace coil::ui
