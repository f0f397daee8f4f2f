// SPDX-License-Identifier: BSD-3-Clause
#include "ui/panels/sessionsdialog.h"

#include <QDialogButtonBox>
#include <QFile>
#include <QFileInfo>
#include <QHeaderView>
#include <QLabel>
#include <QLocale>
#include <QMessageBox>
#include <QPushButton>
#include <QStorageInfo>
#include <QTableWidget>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>

namespace coil::ui {

namespace {

enum Column { kStarted, kRuns, kLength, kSize, kFile, kColumns };

QString lengthText(double s)
{
    if (!std::isfinite(s) || s <= 0.0)
        return QStringLiteral("–");
    const qint64 total = qint64(std::llround(s));
    return total >= 3600 ? QStringLiteral("%1:%2:%3").arg(total / 3600).arg(total / 60 % 60, 2, 10, QLatin1Char('0')).arg(total % 60, 2, 10, QLatin1Char('0'))
                         : QStringLiteral("%1:%2").arg(total / 60).arg(total % 60, 2, 10, QLatin1Char('0'));
}

} // namespace

QString SessionsDialog::sizeText(qint64 bytes)
{
    const QLocale locale;
    if (bytes >= 1'000'000'000)
        return QStringLiteral("%1 GB").arg(locale.toString(double(bytes) / 1e9, 'f', 1));
    if (bytes >= 1'000'000)
        return QStringLiteral("%1 MB").arg(locale.toString(double(bytes) / 1e6, 'f', 0));
    if (bytes >= 1000)
        return QStringLiteral("%1 kB").arg(locale.toString(double(bytes) / 1e3, 'f', 0));
    return QStringLiteral("%1 B").arg(bytes);
}

QString SessionsDialog::sessionCount(int n)
{
    return n == 1 ? tr("1 session") : tr("%1 sessions").arg(n);
}

SessionsDialog::SessionsDialog(const QString &folder, std::vector<SessionListEntry> entries, QWidget *parent)
    : QDialog(parent), m_folder(folder), m_entries(std::move(entries))
{
    setObjectName(QStringLiteral("sessionsDialog"));
    setWindowTitle(tr("Sessions"));
    std::sort(m_entries.begin(), m_entries.end(), [](const SessionListEntry &a, const SessionListEntry &b) {
        return a.started != b.started ? a.started > b.started : a.path > b.path; // newest first
    });
    auto *layout = new QVBoxLayout(this);
    m_summary = new QLabel(this);
    m_summary->setObjectName(QStringLiteral("sessionsSummary"));
    m_summary->setWordWrap(true);
    layout->addWidget(m_summary);
    m_table = new QTableWidget(0, kColumns, this);
    m_table->setObjectName(QStringLiteral("sessionsTable"));
    m_table->setHorizontalHeaderLabels({tr("Started"), tr("Runs"), tr("Length"), tr("Size"), tr("File")});
    m_table->setSelectionBehavior(QAbstractItemView::SelectRows);
    m_table->setSelectionMode(QAbstractItemView::ExtendedSelection);
    m_table->setEditTriggers(QAbstractItemView::NoEditTriggers);
    m_table->verticalHeader()->hide();
    m_table->horizontalHeader()->setStretchLastSection(true);
    layout->addWidget(m_table, 1);
    m_outcome = new QLabel(this);
    m_outcome->setObjectName(QStringLiteral("sessionsOutcome"));
    m_outcome->setWordWrap(true);
    layout->addWidget(m_outcome);
    auto *buttons = new QDialogButtonBox(QDialogButtonBox::Close, this);
    m_delete = buttons->addButton(tr("Delete chosen…"), QDialogButtonBox::ActionRole);
    m_delete->setObjectName(QStringLiteral("deleteSessions"));
    layout->addWidget(buttons);
    connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
    connect(m_delete, &QPushButton::clicked, this, [this] { deleteChosen(); });
    connect(m_table, &QTableWidget::itemSelectionChanged, this, &SessionsDialog::updateButtons);
    m_confirm = [this](int count, qint64 bytes) {
        return QMessageBox::question(this, tr("Delete sessions"),
                                     tr("Delete %1 (%2)? They cannot be replayed or reported afterwards.")
                                         .arg(sessionCount(count), sizeText(bytes)),
                                     QMessageBox::Yes | QMessageBox::Cancel, QMessageBox::Cancel)
               == QMessageBox::Yes;
    };
    resize(760, 420);
    fill();
}

void SessionsDialog::fill()
{
    m_table->setRowCount(0);
    qint64 total = 0;
    for (const SessionListEntry &e : m_entries) {
        const int row = m_table->rowCount();
        m_table->insertRow(row);
        total += e.bytes;
        const QString started = e.started.isValid() ? QLocale().toString(e.started, QLocale::ShortFormat) : tr("unknown");
        const QString runs = !e.problem.isEmpty() ? tr("unreadable") : e.runs >= 0 ? QString::number(e.runs) : QStringLiteral("–");
        const QStringList cells{e.recording ? tr("%1 (recording now)").arg(started) : started, runs, lengthText(e.lengthS),
                                sizeText(e.bytes), QFileInfo(e.path).fileName()};
        for (int c = 0; c < kColumns; ++c) {
            auto *item = new QTableWidgetItem(cells[c]);
            item->setToolTip(e.problem.isEmpty() ? e.path : e.path + QStringLiteral("\n") + e.problem);
            if (c == kRuns || c == kLength || c == kSize)
                item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
            if (e.recording)
                item->setFlags(item->flags() & ~Qt::ItemIsSelectable);
            m_table->setItem(row, c, item);
        }
    }
    m_table->resizeColumnsToContents();
    const QStorageInfo disk(m_folder);
    m_summary->setText(tr("%1 in %2, %3 in all; %4 free on its disk.")
                           .arg(sessionCount(int(m_entries.size())), m_folder, sizeText(total),
                                disk.isValid() ? sizeText(disk.bytesAvailable()) : tr("unknown")));
    updateButtons();
}

void SessionsDialog::updateButtons()
{
    m_delete->setEnabled(!m_table->selectionModel()->selectedRows().isEmpty());
}

QStringList SessionsDialog::deleteChosen()
{
    std::vector<std::size_t> chosen;
    qint64 bytes = 0;
    for (const QModelIndex &index : m_table->selectionModel()->selectedRows()) {
        const std::size_t k = std::size_t(index.row());
        if (k < m_entries.size() && !m_entries[k].recording) {
            chosen.push_back(k);
            bytes += m_entries[k].bytes;
        }
    }
    if (chosen.empty() || !m_confirm(int(chosen.size()), bytes))
        return {};
    QStringList failed;
    std::vector<SessionListEntry> kept;
    std::sort(chosen.begin(), chosen.end());
    for (std::size_t k = 0; k < m_entries.size(); ++k) {
        if (!std::binary_search(chosen.begin(), chosen.end(), k)) {
            kept.push_back(m_entries[k]);
            continue;
        }
        // The session itself first: one that cannot go keeps its -wal, and loses nothing.
        for (const char *suffix : {"", "-wal", "-shm"}) {
            QFile file(m_entries[k].path + QLatin1String(suffix));
            if (file.exists() && !file.remove()) {
                failed << tr("%1: %2").arg(file.fileName(), file.errorString());
                if (*suffix == '\0')
                    kept.push_back(m_entries[k]);
                break;
            }
        }
    }
    const int deleted = int(m_entries.size() - kept.size());
    m_entries = std::move(kept);
    fill();
    m_outcome->setText(failed.isEmpty() ? tr("Deleted: %1.").arg(sessionCount(deleted))
                                        : tr("Deleted: %1; not deleted: %2").arg(sessionCount(deleted), failed.join(QStringLiteral("; "))));
    return failed;
}

} // namespace coil::ui
