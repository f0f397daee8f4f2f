// SPDX-License-Identifier: BSD-3-Clause
#include "igtltracker.h"

#include "devices/settingtext.h"

#include "core/format.h"

#include "igtlframe.h"

#include <QJsonArray>
#include <QTcpSocket>

#include <algorithm>
#include <cmath>

namespace coil::devices {

namespace {

using namespace std::chrono_literals;
constexpr auto kFirstBackoff = 100ms;
constexpr auto kMaxBackoff = 2000ms;
constexpr auto kSteadyLink = 1000ms; // a connection up this long, delivering, ends the back-off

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
    m_unmapped.clear();
    m_backoff = kFirstBackoff;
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
    m_wasLinked = false;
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
    m_wasLinked = false;
    m_nextDial = now + m_backoff;
    m_backoff = std::min<std::chrono::milliseconds>(m_backoff * 2, kMaxBackoff);
}

bool IgtlTracker::readMessages(Timestamp now)
{
    std::size_t at = 0;
    for (;;) {
        const IgtlFrame frame = parseIgtlFrame(std::string_view(m_buffer).substr(at));
        if (frame.outcome == IgtlFrame::Outcome::Incomplete)
            break; // the rest is on its way
        if (frame.outcome == IgtlFrame::Outcome::OutOfStep) {
            // Nothing after it can be trusted: hang up and dial again. A link given up is a
            // link lost, whoever ended it (probe fails a device that lost its link).
            ++m_health.corrupt;
            ++m_reconnects;
            ++m_health.lost;
            ++m_health.disconnects;
            drop(frame.error, now);
            return false;
        }
        if (frame.outcome == IgtlFrame::Outcome::Refused) {
            ++m_health.corrupt; // a wrong CRC-64, a version-2 layout that does not add up, a transform that is not one
            m_health.lastProblem = frame.error + ", dropped";
        } else {
            take(frame, now);
        }
        at += frame.size;
    }
    m_buffer.erase(0, at);
    return true;
}

void IgtlTracker::take(const IgtlFrame &frame, Timestamp now)
{
    ++m_messages;
    m_lastMessage = now;
    m_goodOnLink = true;
    const auto tool = m_settings.tools.find(frame.device);
    if (tool == m_settings.tools.end()) {
        if (!frame.pose)
            return; // a STATUS, a STRING, an IMAGE: not for a tracker
        // A pose under a name the profile does not map: say which names came, or a
        // misnamed tool would stream nothing with no hint why.
        const bool fresh = std::find(m_unmapped.begin(), m_unmapped.end(), frame.device) == m_unmapped.end();
        if (fresh && m_unmapped.size() < 8)
            m_unmapped.push_back(frame.device);
        if (fresh || m_poses.empty()) {
            std::string received, mapped;
            for (const std::string &name : m_unmapped)
                received += (received.empty() ? "" : ", ") + name;
            for (const auto &[device, toolName] : m_settings.tools)
                mapped += (mapped.empty() ? "" : ", ") + device;
            m_health.lastProblem = format("received {} from {}, not mapped; the profile maps {}", frame.type,
                                          received, mapped);
        }
        return;
    }
    if (!frame.pose)
        return;
    ToolPose pose;
    pose.time = now;
    pose.status = PoseStatus::Valid;
    pose.frame = ++m_frame;
    pose.positionMm = frame.pose->positionMm;
    pose.orientation = frame.pose->orientation;
    m_poses[tool->second] = pose;
}

void IgtlTracker::onPoll(Timestamp now)
{
    m_now = now;
    if (!m_socket) {
        if (now >= m_nextDial)
            dial(now);
        return;
    }
    if (!m_wasLinked) {
        // A server that sent and closed between two polls still sent: read it below.
        const bool sentAndClosed = m_socket->state() == QAbstractSocket::UnconnectedState && m_socket->bytesAvailable() > 0;
        if (m_socket->state() == QAbstractSocket::UnconnectedState && !sentAndClosed) {
            return drop(format("{}:{}: {}", m_settings.host.toStdString(), m_settings.port,
                               m_socket->errorString().toStdString()),
                        now);
        }
        if (m_socket->state() != QAbstractSocket::ConnectedState && !sentAndClosed) {
            if (now - m_lastMessage > std::chrono::milliseconds(m_settings.silenceMs))
                drop(format("{}:{}: no answer", m_settings.host.toStdString(), m_settings.port), now);
            return;
        }
        m_wasLinked = true;
        m_goodOnLink = false;
        m_linkedAt = now;
        m_lastMessage = now;
    }
    // Linked, or linked until just now: what the server sent before it went still counts.
    if (m_socket->state() == QAbstractSocket::ConnectedState)
        m_socket->waitForReadyRead(0);
    const QByteArray bytes = m_socket->readAll();
    m_buffer.append(bytes.constData(), std::size_t(bytes.size()));
    if (!readMessages(now))
        return;
    const bool closed = m_socket->state() != QAbstractSocket::ConnectedState;
    if (closed || now - m_lastMessage > std::chrono::milliseconds(m_settings.silenceMs)) {
        ++m_reconnects;
        ++m_health.lost; // a connection lost: whatever it would have carried never came
        ++m_health.disconnects;
        drop(closed ? "the server closed the connection" : format("nothing for {} ms", m_settings.silenceMs), now);
        return;
    }
    // The back-off starts afresh only after a connection that carried valid messages and
    // stayed up: a peer that accepts and hangs up at once is dialled ever more slowly.
    if (m_goodOnLink && now - m_linkedAt >= kSteadyLink)
        m_backoff = kFirstBackoff;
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
