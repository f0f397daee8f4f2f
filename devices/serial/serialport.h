// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "core/result.h"

#include <QIODevice>
#include <QString>

#include <memory>

class QSerialPort;

namespace coil::devices {

/// Opens a serial port (a USB CDC device, a UART bridge, a pseudo-terminal) at `baud`,
/// 8N1 without flow control, and drops whatever was waiting in it: nothing from before is
/// an answer to us. The error names the port and the reason. On the calling thread.
Result<std::unique_ptr<QSerialPort>> openSerialPort(const QString &name, qint32 baud,
                                                    QIODevice::OpenMode mode = QIODevice::ReadWrite);

} // namespace coil::devices
