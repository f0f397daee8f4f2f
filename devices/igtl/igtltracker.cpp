// SPDX-License-Identifier: BSD-3-Clause
#include "igtltracker.h"

#include "devices/settingtext.h"

#include "core/format.h"

#include <igtlMessageHeader.h>
#include <igtlPositionMessage.h>
#include <igtlTransformMessage.h>
#include <igtl_header.h>

#include <QJsonArray>
#include <QTcpSocket>

#include <cmath>
#include <cstring>

namespace coil::devices {

namespace {

using namespace std::chrono_literals;
constexpr auto kMaxBackoff = 2000ms;
constexpr std::uint64_t kMaxBodyBytes = 16u << 20; // a tracking message is tens of bytes

} // namespace

Result<IgtlTracker::Settings> IgtlTracker::settingsFrom(const QJsonObject &json,
                                                        const std::vector<std::string> &defaultTools)
{
    Settings s;
    for (const std::string &tool : defaultTools)
        s.tools[tool + "ToTracker"] = tool;
    for (auto it = json.begin(); it != json.end(); ++it) {
        const std::string key = it.key().toStdString();
        const QJsonValue v = it.value();
        if (key == "driver")
            continue;
        if (key == "host") {
            if (!v.isString() || v.toString().isEmpty())
                return Error{"devices.tracker.host: must name the OpenIGTLink server, for example \"localhost\", got "
                             + shownValue(v)};
            s.host = v.toString();
        } else if (key == "port") {
            if (!v.isDouble() || v.toDouble() != std::floor(v.toDouble()) || v.toDouble() < 1 || v.toDouble() > 65535)
                return Error{"devices.tracker.port: must be a TCP port, 1 to 65535 (18944 is OpenIGTLink's), got "
                             + shownValue(v)};
            s.port = quint16(v.toDouble());
        } else if (key == "tools") {
            if (!v.isObject() || v.toObject().isEmpty())
                return Error{"devices.tracker.tools: must map device names to tools, for example {\"TipToTracker\": \"Tip\"}, "
                             "got " + shownValue(v)};
            s.tools.clear();
            const QJsonObject tools = v.toObject();
            for (auto t = tools.begin(); t != tools.end(); ++t) {
                const std::string field = fieldName("devices.tracker.tools", t.key());
                if (!t.value().isString() || t.value().toString().isEmpty())
                    return Error{field + ": must name a tool, got " + shownValue(t.value())};
                if (t.key().toUtf8().size() > 20)
                    return Error{field + ": an OpenIGTLink device name has at most 20 characters"};
                const std::string tool = t.value().toString().toStdString();
                // Two devices feeding one tool: its pose would jump between two sensors.
                for (const auto &[device, named] : s.tools)
                    if (named == tool)
                        return Error{field + ": " + quote(tool) + " is already the tool of " + quote(device)};
                s.tools[t.key().toStdString()] = tool;
            }
        } else if (key == "rateHz") {
            if (!v.isDouble() || v.toDouble() < 1 || v.toDouble() > 1000)
                return Error{"devices.tracker.rateHz: must be a number from 1 to 1000, got " + shownValue(v)};
            s.rateHz = v.toDouble();
        } else {
            return Error{fieldName("devices.tracker", it.key())
                         + ": not a setting of the OpenIGTLink tracker (host, port, tools, rateHz)"};
        }
    }
    return s;
}

IgtlTracker::IgtlTracker(Settings settings)
    : PoseTracker(format("OpenIGTLink {}:{}", settings.host.toStdString(), settings.port)), m_settings(std::move(settings))
{
}

IgtlTracker::~IgtlTracker()
{
    onDisconnect();
}

std::vector<std::string> IgtlTracker::tools() const
{
    std::vector<std::string> out;
    for (const auto &[device, tool] : m_settings.tools)
        out.push_back(tool);
    return out;
}

bool IgtlTracker::linked() const
{
    return m_socket && m_socket->state() == QAbstractSocket::ConnectedState;
}

Status IgtlTracker::onConnect()
{
    onDisconnect();
    m_health = {};
    m_poses.clear();
    m_reconnects = 0;
    m_backoff = 100ms;
    m_nextDial = Timestamp::min(); // dial on the first poll
    return {};
}

void IgtlTracker::onDisconnect()
{
    if (m_socket) {
        m_socket->abort();
        m_socket.reset();
    }
    m_buffer.clear();
}

void IgtlTracker::dial(Timestamp now)
{
    m_socket = std::make_unique<QTcpSocket>();
    m_socket->setSocketOption(QAbstractSocket::KeepAliveOption, 1);
    m_socket->setSocketOption(QAbstractSocket::LowDelayOption, 1);
    m_socket->connectToHost(m_settings.host, m_settings.port);
    m_buffer.clear();
    m_lastMessage = now;
}

void IgtlTracker::drop(const std::string &why, Timestamp now)
{
    m_health.lastProblem = why;
    if (m_socket) {
        m_socket->abort();
        m_socket.reset();
    }
    m_buffer.clear();
    m_nextDial = now + m_backoff;
    m_backoff = std::min<std::chrono::milliseconds>(m_backoff * 2, kMaxBackoff);
}

bool IgtlTracker::readMessages(Timestamp now)
{
    while (m_buffer.size() >= IGTL_HEADER_SIZE) {
        igtl::MessageHeader::Pointer header = igtl::MessageHeader::New();
        header->InitPack();
        std::memcpy(header->GetPackPointer(), m_buffer.data(), IGTL_HEADER_SIZE);
        header->Unpack();
        const std::uint64_t body = std::uint64_t(header->GetBodySizeToRead());
        if (body > kMaxBodyBytes) {
            ++m_health.corrupt;
            drop(format("a message announcing {} bytes: not OpenIGTLink, or out of step", body), now);
            return false;
        }
        if (m_buffer.size() < IGTL_HEADER_SIZE + body)
            return true; // the rest is on its way
        const std::string type = header->GetDeviceType();
        const std::string device = header->GetDeviceName();
        const char *bodyBytes = m_buffer.data() + IGTL_HEADER_SIZE;
        const auto tool = m_settings.tools.find(device);
        bool understood = true;
        if (tool != m_settings.tools.end() && (type == "TRANSFORM" || type == "POSITION")) {
            ToolPose pose;
            pose.time = now;
            pose.status = PoseStatus::Valid;
            pose.frame = ++m_frame;
            if (type == "TRANSFORM") {
                igtl::TransformMessage::Pointer m = igtl::TransformMessage::New();
                m->SetMessageHeader(header);
                m->AllocatePack();
                std::memcpy(m->GetPackBodyPointer(), bodyBytes, body);
                understood = (m->Unpack(1) & igtl::MessageHeader::UNPACK_BODY) != 0;
                igtl::Matrix4x4 t;
                m->GetMatrix(t);
                Eigen::Matrix3d r;
                for (int i = 0; i < 3; ++i)
                    for (int j = 0; j < 3; ++j)
                        r(i, j) = t[i][j];
                pose.positionMm = {t[0][3], t[1][3], t[2][3]};
                const Eigen::Quaterniond q(r);
                pose.orientation = q.normalized();
                understood = understood && std::abs(r.determinant() - 1.0) < 0.05;
            } else {
                igtl::PositionMessage::Pointer m = igtl::PositionMessage::New();
                m->SetMessageHeader(header);
                m->AllocatePack();
                std::memcpy(m->GetPackBodyPointer(), bodyBytes, body);
                understood = (m->Unpack(1) & igtl::MessageHeader::UNPACK_BODY) != 0;
                float p[3], q[4];
                m->GetPosition(p);
                m->GetQuaternion(q); // ox oy oz w
                pose.positionMm = {p[0], p[1], p[2]};
                pose.orientation = Eigen::Quaterniond(q[3], q[0], q[1], q[2]);
                understood = understood && std::abs(pose.orientation.norm() - 1.0) < 0.05;
                pose.orientation.normalize();
            }
            understood = understood && pose.positionMm.allFinite();
            if (understood)
                m_poses[tool->second] = pose;
        }
        m_buffer.erase(0, IGTL_HEADER_SIZE + body);
        if (!understood) {
            ++m_health.corrupt; // a wrong CRC-64, or a transform that is not one
            m_health.lastProblem = format("{} from {}: its CRC or its contents are wrong, dropped", type, device);
            continue;
        }
        ++m_messages;
        m_lastMessage = now;
    }
    return true;
}

void IgtlTracker::onPoll(Timestamp now)
{
    m_now = now;
    if (!m_socket) {
        if (now >= m_nextDial)
            dial(now);
        return;
    }
    if (m_socket->state() == QAbstractSocket::UnconnectedState) {
        return drop(format("{}:{}: {}", m_settings.host.toStdString(), m_settings.port,
                           m_socket->errorString().toStdString()),
                    now);
    }
    if (m_socket->state() != QAbstractSocket::ConnectedState) {
        if (now - m_lastMessage > std::chrono::milliseconds(m_settings.silenceMs))
            drop(format("{}:{}: no answer", m_settings.host.toStdString(), m_settings.port), now);
        return;
    }
    if (!m_wasLinked) {
        m_wasLinked = true;
        m_lastMessage = now;
    }
    m_socket->waitForReadyRead(0);
    const QByteArray bytes = m_socket->readAll();
    m_buffer.append(bytes.constData(), std::size_t(bytes.size()));
    if (!readMessages(now))
        return;
    if (m_socket->state() != QAbstractSocket::ConnectedState || now - m_lastMessage > std::chrono::milliseconds(m_settings.silenceMs)) {
        ++m_reconnects;
        ++m_health.lost;
        m_wasLinked = false;
        drop(m_socket->state() != QAbstractSocket::ConnectedState ? "the server closed the connection"
                                                                   : format("nothing for {} ms", m_settings.silenceMs),
             now);
        return;
    }
    m_backoff = 100ms; // linked and talking: the next loss starts the back-off afresh
}

ToolPose IgtlTracker::latest(const std::string &tool) const
{
    const auto it = m_poses.find(tool);
    if (it == m_poses.end())
        return ToolPose{};
    ToolPose p = it->second;
    if (p.valid() && m_now - p.time > std::chrono::milliseconds(m_settings.staleMs))
        p.status = PoseStatus::Missing; // old news
    return p;
}

} // namespace coil::devices
