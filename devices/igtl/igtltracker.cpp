// SPDX-License-Identifier: BSD-3-Clause
#include "igtltracker.h"

#include "devices/settingtext.h"

#include "core/format.h"

#include "igtlframe.h"

#include <igtlQuaternionTrackingDataMessage.h>
#include <igtlTrackingDataMessage.h>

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
    m_unsupported.clear();
    m_unseenBy.clear();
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

void IgtlTracker::askForTrackingData()
{
    // A server that streams TRANSFORM unasked (PLUS, TrackerServer) skips these; one that
    // sends TDATA or QTDATA only when asked (the library's TrackingDataServer and
    // QuaternionTrackingDataServer) starts, at our rate.
    if (m_socket->state() != QAbstractSocket::ConnectedState)
        return;
    const auto resolutionMs = igtlInt32(std::lround(1000.0 / m_settings.rateHz));
    igtl::StartTrackingDataMessage::Pointer tdata = igtl::StartTrackingDataMessage::New();
    tdata->SetDeviceName("CoilPilot");
    tdata->SetResolution(resolutionMs);
    tdata->Pack();
    igtl::StartQuaternionTrackingDataMessage::Pointer qtdata = igtl::StartQuaternionTrackingDataMessage::New();
    qtdata->SetDeviceName("CoilPilot");
    qtdata->SetResolution(resolutionMs);
    qtdata->Pack();
    m_socket->write(static_cast<const char *>(tdata->GetPackPointer()), tdata->GetPackSize());
    m_socket->write(static_cast<const char *>(qtdata->GetPackPointer()), qtdata->GetPackSize());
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

namespace {

/// `name` added to `names` (at most 8), and whether it was new.
bool note(std::vector<std::string> &names, const std::string &name)
{
    const bool fresh = std::find(names.begin(), names.end(), name) == names.end();
    if (fresh && names.size() < 8)
        names.push_back(name);
    return fresh;
}

std::string joined(const std::vector<std::string> &names)
{
    std::string out;
    for (const std::string &name : names)
        out += (out.empty() ? "" : ", ") + name;
    return out;
}

bool trackingType(const std::string &type)
{
    return type == "TRANSFORM" || type == "POSITION" || type == "TDATA" || type == "QTDATA";
}

} // namespace

void IgtlTracker::take(const IgtlFrame &frame, Timestamp now)
{
    ++m_messages;
    m_lastMessage = now;
    m_goodOnLink = true;
    if (!trackingType(frame.type)) {
        // A STATUS, or the answer to our start requests: what a tracking server says besides.
        if (frame.type == "STATUS" || frame.type.starts_with("RTS_"))
            return;
        // An IMAGE, a STRING, a POINT: not tracking data. Say so while nothing is tracked, or
        // a server set to send something else would stream nothing with no hint why.
        note(m_unsupported, frame.type);
        if (m_poses.empty())
            m_health.lastProblem = format("received {}: not tracking data (the tracker takes TRANSFORM, POSITION, "
                                          "TDATA and QTDATA)",
                                          joined(m_unsupported));
        return;
    }
    for (const IgtlTool &t : frame.tools) {
        const auto tool = m_settings.tools.find(t.name);
        if (tool == m_settings.tools.end()) {
            // A pose under a name the profile does not map: say which names came, or a
            // misnamed tool would stream nothing with no hint why.
            if (note(m_unmapped, t.name) || m_poses.empty()) {
                std::vector<std::string> mapped;
                for (const auto &[device, toolName] : m_settings.tools)
                    mapped.push_back(device);
                m_health.lastProblem = format("received {} from {}, not mapped; the profile maps {}", frame.type,
                                              joined(m_unmapped), joined(mapped));
            }
            continue;
        }
        ToolPose &pose = m_poses[tool->second];
        pose.time = now;
        if (!t.seen) {
            // The sender says it cannot see the tool (PLUS: TransformStatus INVALID and an
            // identity matrix): a dropout, never a pose at the tracker's origin.
            pose.status = t.outOfVolume ? PoseStatus::OutOfVolume : PoseStatus::Missing;
            ++m_health.unseen;
            const std::uint64_t times = ++m_unseenBy[t.name];
            m_health.lastProblem = format("{} not seen, its sender says ({}): {} time(s)", t.name, t.status, times);
            continue;
        }
        pose.status = PoseStatus::Valid;
        pose.frame = ++m_frame;
        pose.positionMm = t.pose.positionMm;
        pose.orientation = t.pose.orientation;
    }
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
        askForTrackingData();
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
