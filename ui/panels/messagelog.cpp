// SPDX-License-Identifier: BSD-3-Clause
#include "ui/panels/messagelog.h"

#include <QBrush>
#include <QColor>

namespace coil::ui {

void MessageLogModel::append(const LoopMessage &message)
{
    if (int(m_rows.size()) >= kMaxRows) {
        beginRemoveRows({}, 0, 0);
        m_rows.pop_front();
        endRemoveRows();
    }
    beginInsertRows({}, int(m_rows.size()), int(m_rows.size()));
    m_rows.push_back(message);
    endInsertRows();
}

void MessageLogModel::clear()
{
    beginResetModel();
    m_rows.clear();
    endResetModel();
}

void MessageLogModel::retranslate()
{
    emit headerDataChanged(Qt::Horizontal, 0, ColumnCount - 1);
    if (!m_rows.empty())
        emit dataChanged(index(0, SeverityColumn), index(int(m_rows.size()) - 1, SeverityColumn), {Qt::DisplayRole});
}

QStringList MessageLogModel::severityNames()
{
    return {tr("info"), tr("warning"), tr("error")}; // in Severity's order
}

int MessageLogModel::rowCount(const QModelIndex &parent) const
{
    return parent.isValid() ? 0 : int(m_rows.size());
}

int MessageLogModel::columnCount(const QModelIndex &parent) const
{
    return parent.isValid() ? 0 : ColumnCount;
}

QVariant MessageLogModel::data(const QModelIndex &index, int role) const
{
    if (!index.isValid() || index.row() >= int(m_rows.size()))
        return {};
    const LoopMessage &m = m_rows[std::size_t(index.row())];
    if (role == Qt::DisplayRole) {
        switch (index.column()) {
        case TimeColumn: {
            const double s = seconds(m.time);
            return QStringLiteral("%1:%2").arg(int(s) / 60, 2, 10, QLatin1Char('0')).arg(s - 60 * (int(s) / 60), 6, 'f', 3, QLatin1Char('0'));
        }
        case SeverityColumn: return severityNames().at(int(m.severity));
        case TextColumn: return QString::fromStdString(m.text);
        }
    }
    if (role == Qt::ForegroundRole) {
        switch (m.severity) {
        case Severity::Error: return QBrush(QColor(0xff, 0x6b, 0x6b));
        case Severity::Warning: return QBrush(QColor(0xff, 0xc8, 0x57));
        case Severity::Info: return QBrush(QColor(0xe8, 0xed, 0xf2));
        }
    }
    if (role == Qt::ToolTipRole) // the whole message, which the log's line cuts at the panel's edge
        return QStringLiteral("<p>%1</p><p><i>%2</i></p>")
            .arg(QString::fromStdString(m.text).toHtmlEscaped(), QString::fromStdString(m.cause).toHtmlEscaped());
    return {};
}

QVariant MessageLogModel::headerData(int section, Qt::Orientation orientation, int role) const
{
    if (orientation != Qt::Horizontal || role != Qt::DisplayRole)
        return {};
    switch (section) {
    case TimeColumn: return tr("Time");
    case SeverityColumn: return tr("Level");
    case TextColumn: return tr("Message");
    }
    return {};
}

} // namespace coil::ui
