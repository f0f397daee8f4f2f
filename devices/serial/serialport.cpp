// SPDX-License-Identifier: BSD-3-Clause
#include "serialport.h"

#include <QSerialPort>

namespace coil::devices {

Result<std::unique_ptr<QSerialPort>> openSerialPort(const QString &name, qint32 baud, QIODevice::OpenMode mode)
{
    auto port = std::make_unique<QSerialPort>();
    port->setPortName(name);
    port->setBaudRate(baud);
    port->setDataBits(QSerialPort::Data8);
    port->setParity(QSerialPort::NoParity);
    port->setStopBits(QSerialPort::OneStop);
    port->setFlowControl(QSerialPort::NoFlowControl);
    if (!port->open(mode))
        return Error{"cannot open " + name.toStdString() + ": " + port->errorString().toStdString()};
    port->clear();
    return port;
}

} // namespace coil::devices
