// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "core/files/outputbatch.h"

#include <QIODevice>

#include <string>

namespace coil::app {

/// A write-only QIODevice over one output of a files::OutputBatch, so that a QTextStream
/// writes a CSV or a sequence file straight into its temporary file. The first failed write
/// (a full disk) is kept in error(); the batch's commit() then puts nothing in place.
///
/// Threads: the batch's.
class OutputDevice : public QIODevice {
public:
    OutputDevice(files::OutputBatch &batch, files::OutputBatch::Id file);

    /// The first write error, naming the file; empty when none.
    const std::string &error() const { return m_error; }
    bool isSequential() const override { return true; }

protected:
    qint64 readData(char *, qint64) override { return -1; }
    qint64 writeData(const char *data, qint64 size) override;

private:
    files::OutputBatch &m_batch;
    files::OutputBatch::Id m_file;
    std::string m_error;
};

} // namespace coil::app
