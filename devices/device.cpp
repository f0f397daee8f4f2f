// SPDX-License-Identifier: BSD-3-Clause
#include "device.h"

namespace coil::devices {

Status Device::connect()
{
    if (m_state == DeviceState::Connected || m_state == DeviceState::Streaming)
        return {};
    Status status = onConnect();
    if (!status) {
        m_state = DeviceState::Disconnected;
        return Error{m_name + ": " + status.error()};
    }
    m_faultReason.clear();
    m_state = DeviceState::Connected;
    return {};
}

void Device::start()
{
    if (m_state != DeviceState::Connected)
        return;
    onStart();
    if (m_state == DeviceState::Connected)
        m_state = DeviceState::Streaming;
}

void Device::stop()
{
    if (m_state != DeviceState::Streaming)
        return;
    onStop();
    if (m_state == DeviceState::Streaming)
        m_state = DeviceState::Connected;
}

void Device::disconnect()
{
    if (m_state == DeviceState::Disconnected)
        return;
    onDisconnect();
    m_state = DeviceState::Disconnected;
}

void Device::poll(Timestamp now)
{
    if (m_state == DeviceState::Connected || m_state == DeviceState::Streaming)
        onPoll(now);
}

void Device::reportFault(std::string reason)
{
    m_faultReason = std::move(reason);
    m_state = DeviceState::Fault;
}

} // namespace coil::devices
