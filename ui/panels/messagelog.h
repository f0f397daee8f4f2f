// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "core/loopstate.h"

#include <QAbstractTableModel>

#include <deque>

namespace coil::ui {

/// The operator message channel as a table: session time, severity, text. Keeps the
/// newest kMaxRows; the session file keeps them all.
class MessageLogModel : public QAbstractTableModel {
    Q_OBJECT
public:
    enum Column { TimeColumn, SeverityColumn, TextColumn, ColumnCount };
    static constexpr int kMaxRows = 2000;

    using QAbstractTableModel::QAbstractTableModel;

    void append(const LoopMessage &message);
    void clear();
    /// The language changed: the headers and the severities are shown anew. The messages
    /// themselves stay as the session recorded them (English), like any log.
    void retranslate();
    const LoopMessage &message(int row) const { return m_rows.at(std::size_t(row)); }
    /// The severities as the log names them, in the language of the moment.
    static QStringList severityNames();

    int rowCount(const QModelIndex &parent = {}) const override;
    int columnCount(const QModelIndex &parent = {}) const override;
    QVariant data(const QModelIndex &index, int role = Qt::DisplayRole) const override;
    QVariant headerData(int section, Qt::Orientation orientation, int role = Qt::DisplayRole) const override;

private:
    std::deque<LoopMessage> m_rows;
};

} // namespace coil::ui
