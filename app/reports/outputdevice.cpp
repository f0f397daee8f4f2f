// SPDX-License-Identifier: BSD-3-Clause
#include "app/reports/outputdevice.h"

namespace coil::app {

OutputDevice::OutputDevice(files::OutputBatch &batch, files::OutputBatch::Id file) : m_batch(batch), m_file(file)
{
    open(QIODevice::WriteOnly);
}

qint64 OutputDevice::writeData(const char *data, qint64 size)
{
    if (!m_error.empty())
        return -1;
    if (Status s = m_batch.append(m_file, std::string_view(data, std::size_t(size))); !s) {
        m_error = s.error();
        setErrorString(QString::fromStdString(m_error));
        return -1;
    }
    return size;
}

} // namespace coil::app
