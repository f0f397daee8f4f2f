// SPDX-License-Identifier: BSD-3-Clause
#include "auroratracker.h"

#include "devices/serial/serialport.h"
#include "devices/settingtext.h"
#include "devices/wirebytes.h"

#include "core/format.h"

#include <QJsonArray>
#include <QSerialPort>

#include <algorithm>
#include <cmath>

namespace coil::devices {

namespace {

using namespace std::chrono_literals;
constexpr auto kCommSettle = 100ms;    // after COMM's OKAY, before the new rate
constexpr auto kBreak = 250ms;
constexpr auto kNoFrames = 1000ms;     // tracking, yet no frame: the tracker is gone
constexpr std::size_t kMaxReplyBytes = 4096;

/// COMM's first digit for a baud rate; nothing for a rate the Aurora does not have.
std::optional<char> commDigit(qint32 baud)
{
    switch (baud) {
    case 9600: return '0';
    case 14400: return '1';
    case 19200: return '2';
    case 38400: return '3';
    case 57600: return '4';
    case 115200: return '5';
    case 921600: return '6';
    case 1228739: return '7';
    case 230400: return 'A';
    default: return std::nullopt;
    }
}

} // namespace

Result<AuroraTracker::Settings> AuroraTracker::settingsFrom(const QJsonObject &json,
                                                            const std::vector<std::string> &defaultTools)
{
    Settings s;
    if (!defaultTools.empty())
        s.tools = defaultTools;
    for (auto it = json.begin(); it != json.end(); ++it) {
        const std::string key = it.key().toStdString();
        const QJsonValue v = it.value();
        if (key == "driver")
            continue;
        if (key == "port") {
            if (!v.isString() || v.toString().isEmpty())
                return Error{"devices.tracker.port: must name the serial port, for example \"/dev/ttyUSB0\", got "
                             + shownValue(v)};
            s.port = v.toString();
        } else if (key == "baud") {
            if (!v.isDouble() || !commDigit(qint32(v.toDouble())) || v.toDouble() != std::floor(v.toDouble()))
                return Error{"devices.tracker.baud: must be one the Aurora has: 9600, 14400, 19200, 38400, 57600, "
                             "115200, 230400, 921600 or 1228739, got " + shownValue(v)};
            s.baud = qint32(v.toDouble());
        } else if (key == "mode") {
            if (v.toString() != QLatin1String("bx") && v.toString() != QLatin1String("tx"))
                return Error{"devices.tracker.mode: must be \"bx\" (binary) or \"tx\" (text), got " + shownValue(v)};
            s.binary = v.toString() == QLatin1String("bx");
        } else if (key == "reset") {
            if (v.toString() != QLatin1String("break") && v.toString() != QLatin1String("nul"))
                return Error{"devices.tracker.reset: must be \"break\" or \"nul\" (an emulator behind a pseudo-terminal), got "
                             + shownValue(v)};
            s.resetByNul = v.toString() == QLatin1String("nul");
        } else if (key == "tools") {
            if (!v.isArray() || v.toArray().isEmpty())
                return Error{"devices.tracker.tools: must list the tool names, in the order the tracker enables them, got "
                             + shownValue(v)};
            s.tools.clear();
            for (const QJsonValue &t : v.toArray()) {
                if (!t.isString() || t.toString().isEmpty())
                    return Error{"devices.tracker.tools: must list names (strings), got " + shownValue(t)};
                const std::string tool = t.toString().toStdString();
                // Two handles under one name: one of them would never be read.
                if (std::find(s.tools.begin(), s.tools.end(), tool) != s.tools.end())
                    return Error{"devices.tracker.tools: " + quote(tool) + " is listed twice"};
                s.tools.push_back(tool);
            }
        } else if (key == "rateHz") {
            if (!v.isDouble() || v.toDouble() < 1 || v.toDouble() > 100)
                return Error{"devices.tracker.rateHz: must be a number from 1 to 100, got " + shownValue(v)};
            s.rateHz = v.toDouble();
        } else {
            return Error{fieldName("devices.tracker", it.key())
                         + ": not a setting of the Aurora (port, baud, mode, reset, tools, rateHz)"};
        }
    }
    if (s.port.isEmpty())
        return Error{"devices.tracker.port: missing; it names the serial port, for example \"/dev/ttyUSB0\""};
    return s;
}

AuroraTracker::AuroraTracker(Settings settings)
    : PoseTracker("NDI Aurora " + settings.port.toStdString()), m_settings(std::move(settings))
{
    m_poses.resize(m_settings.tools.size());
    m_frameSeen.resize(m_settings.tools.size());
}

AuroraTracker::~AuroraTracker()
{
    onDisconnect();
}

Status AuroraTracker::onConnect()
{
    onDisconnect();
    auto port = openSerialPort(m_settings.port, 9600); // the Aurora's rate after a reset
    if (!port)
        return Error{port.error()};
    m_port = std::move(port).value();
    m_buffer.clear();
    m_handles.clear();
    m_pending.clear();
    for (ToolPose &p : m_poses)
        p = ToolPose{};
    std::fill(m_frameSeen.begin(), m_frameSeen.end(), Timestamp{});
    if (m_settings.resetByNul) {
        m_port->write("\0", 1);
        m_port->flush();
    } else {
        m_port->setBreakEnabled(true); // released by the first poll after 250 ms
    }
    m_phase = Phase::Reset;
    m_stats.phase = "reset";
    m_waiting = true;
    m_asking = "the reset";
    m_asked = m_phaseSince = Timestamp::min();
    return {};
}

void AuroraTracker::onDisconnect()
{
    if (m_port) {
        if (m_phase == Phase::Tracking) {
            const std::string stop = ndi::command("TSTOP:");
            m_port->write(stop.data(), qint64(stop.size()));
            m_port->flush();
        }
        m_port->close();
        m_port.reset();
    }
    m_phase = Phase::Reset;
    m_stats.phase = "closed";
}

void AuroraTracker::fail(const std::string &why)
{
    m_stats.lastProblem = why;
    onDisconnect();
    reportFault(why);
}

void AuroraTracker::request(const std::string &commandAndArgs, Timestamp now)
{
    const std::string line = ndi::command(commandAndArgs);
    m_port->write(line.data(), qint64(line.size()));
    m_port->flush();
    m_waiting = true;
    m_asking = commandAndArgs;
    m_asked = now;
}

void AuroraTracker::enter(Phase phase, Timestamp now)
{
    static constexpr const char *names[] = {"reset", "INIT", "COMM", "switching rate", "freeing stale handles",
                                            "initialising handles", "enabling handles", "TSTART", "tracking"};
    m_phase = phase;
    m_stats.phase = names[int(phase)];
    m_phaseSince = now;
}

std::optional<std::string> AuroraTracker::nextReply()
{
    while (!m_buffer.empty()) {
        const auto first = std::uint8_t(m_buffer[0]);
        if (first == 0xC4) {
            const auto bytes = std::span(reinterpret_cast<const std::uint8_t *>(m_buffer.data()), m_buffer.size());
            auto length = ndi::bxLength(bytes);
            if (!length) {
                ++m_stats.badReplies;
                m_stats.lastProblem = length.error();
                m_buffer.erase(0, 1); // resynchronise on the next header or line
                continue;
            }
            if (!length.value() || m_buffer.size() < *length.value())
                return std::nullopt; // the rest is on its way
            std::string reply = m_buffer.substr(0, *length.value());
            m_buffer.erase(0, *length.value());
            return reply;
        }
        if (first < 0x20 || first > 0x7E) {
            ++m_stats.badReplies; // noise between replies
            m_stats.lastProblem = format("byte 0x{} between replies", wire::hex(std::uint32_t(first), 2));
            m_buffer.erase(0, 1);
            continue;
        }
        const std::size_t end = m_buffer.find('\r');
        if (end == std::string::npos) {
            if (m_buffer.size() > kMaxReplyBytes) {
                ++m_stats.badReplies;
                m_stats.lastProblem = format("over {} bytes without an end", kMaxReplyBytes);
                m_buffer.clear();
            }
            return std::nullopt;
        }
        std::string reply = m_buffer.substr(0, end + 1);
        m_buffer.erase(0, end + 1);
        return reply;
    }
    return std::nullopt;
}

void AuroraTracker::applyFrame(const ndi::TrackingFrame &frame, Timestamp now)
{
    ++m_stats.frames;
    m_lastFrameAt = now;
    for (const ndi::HandleFrame &h : frame.handles) {
        const auto at = std::find(m_handles.begin(), m_handles.end(), h.handle);
        if (at == m_handles.end())
            continue;
        const std::size_t i = std::size_t(at - m_handles.begin());
        if (i >= m_poses.size())
            continue;
        ToolPose &p = m_poses[i];
        if (h.frame != p.frame || m_frameSeen[i] == Timestamp{})
            m_frameSeen[i] = now;
        p.time = m_frameSeen[i];
        p.status = h.status;
        p.frame = h.frame;
        p.rmsErrorMm = h.rmsError;
        p.positionMm = Eigen::Vector3d(h.positionMm[0], h.positionMm[1], h.positionMm[2]);
        const Eigen::Quaterniond q(h.q[0], h.q[1], h.q[2], h.q[3]);
        p.orientation = q.norm() > 0.5 ? q.normalized() : Eigen::Quaterniond::Identity();
        if (p.status == PoseStatus::Valid && q.norm() <= 0.5) {
            p.status = PoseStatus::Missing; // not a rotation: the frame is not believed
            ++m_stats.badReplies;
            m_stats.lastProblem = format("handle {}: a quaternion of norm {}", wire::hex(std::uint32_t(h.handle), 2), q.norm());
        }
    }
}

void AuroraTracker::onReply(const std::string &raw, Timestamp now)
{
    const bool binary = !raw.empty() && std::uint8_t(raw[0]) == 0xC4;
    if (binary) {
        if (m_phase != Phase::Tracking) {
            ++m_stats.badReplies;
            return;
        }
        auto frame = ndi::parseBx(std::span(reinterpret_cast<const std::uint8_t *>(raw.data()), raw.size()));
        m_waiting = false;
        if (!frame) {
            ++(frame.error().find("CRC") != std::string::npos ? m_stats.crcErrors : m_stats.badReplies);
            m_stats.lastProblem = frame.error();
            return;
        }
        applyFrame(frame.value(), now);
        return;
    }
    auto checked = ndi::checkedReply(raw);
    if (!checked) {
        ++m_stats.crcErrors;
        m_stats.lastProblem = checked.error();
        if (m_phase == Phase::Tracking)
            m_waiting = false; // ask again next time
        return; // in the bring-up, the timeout decides
    }
    const std::string payload = checked.value();
    if (payload == "RESET") {
        if (m_phase == Phase::Reset) {
            enter(Phase::Init, now);
            request("INIT:", now);
        }
        return;
    }
    m_waiting = false;
    if (auto code = ndi::errorCode(payload)) {
        ++m_stats.errorReplies;
        m_stats.lastProblem = format("{} answered ERROR{}", m_asking, wire::hex(std::uint32_t(*code), 2));
        if (m_phase != Phase::Tracking)
            fail("bring-up: " + m_stats.lastProblem);
        return;
    }
    const auto nextPending = [&](const std::string &verb, const std::string &suffix, const std::string &again) {
        if (!m_pending.empty()) {
            const int h = m_pending.front();
            m_pending.erase(m_pending.begin());
            if (verb == "PENA:")
                m_handles.push_back(h);
            request(verb + wire::hex(std::uint32_t(h), 2) + suffix, now);
        } else {
            request(again, now);
        }
    };
    const auto handles = [&]() -> std::optional<std::vector<int>> {
        auto list = ndi::parsePhsr(payload);
        if (!list) {
            fail("bring-up: " + list.error());
            return std::nullopt;
        }
        std::vector<int> out;
        for (const auto &[h, status] : list.value())
            out.push_back(h);
        return out;
    };
    switch (m_phase) {
    case Phase::Reset: return;
    case Phase::Init:
        if (m_settings.baud == 9600) {
            enter(Phase::FreeStale, now);
            request("PHSR:01", now);
        } else {
            enter(Phase::Comm, now);
            request(std::string("COMM:") + *commDigit(m_settings.baud) + "0000", now);
        }
        return;
    case Phase::Comm:
        enter(Phase::Switch, now); // OKAY came at the old rate; the new one after a pause
        return;
    case Phase::Switch: return;
    case Phase::FreeStale:
    case Phase::InitHandles:
    case Phase::EnableHandles: {
        const bool isList = m_asking.starts_with("PHSR");
        if (isList) {
            auto list = handles();
            if (!list)
                return;
            m_pending = *list;
            if (m_pending.empty()) {
                if (m_phase == Phase::FreeStale) {
                    enter(Phase::InitHandles, now);
                    request("PHSR:02", now);
                } else if (m_phase == Phase::InitHandles) {
                    enter(Phase::EnableHandles, now);
                    request("PHSR:03", now);
                } else {
                    if (m_handles.empty())
                        return fail("bring-up: the Aurora reports no tool plugged in");
                    enter(Phase::Start, now);
                    request("TSTART:", now);
                }
                return;
            }
        }
        if (m_phase == Phase::FreeStale)
            nextPending("PHF:", "", "PHSR:01");
        else if (m_phase == Phase::InitHandles)
            nextPending("PINIT:", "", "PHSR:02");
        else
            nextPending("PENA:", "D", "PHSR:03");
        return;
    }
    case Phase::Start:
        enter(Phase::Tracking, now);
        m_lastFrameAt = now;
        return;
    case Phase::Tracking: {
        if (m_settings.binary)
            return; // a text reply to a BX request: counted below
        auto frame = ndi::parseTx(payload);
        if (!frame) {
            ++m_stats.badReplies;
            m_stats.lastProblem = frame.error();
            return;
        }
        applyFrame(frame.value(), now);
        return;
    }
    }
}

void AuroraTracker::onPoll(Timestamp now)
{
    m_now = now;
    if (!m_port)
        return;
    if (m_asked == Timestamp::min()) {
        m_asked = m_phaseSince = now; // the reset's clock starts with the first poll
    }
    if (!m_settings.resetByNul && m_phase == Phase::Reset && m_port->isBreakEnabled() && now - m_asked >= kBreak)
        m_port->setBreakEnabled(false);
    m_port->waitForReadyRead(0);
    m_buffer += m_port->readAll().toStdString();
    if (m_port->error() == QSerialPort::ResourceError || !m_port->isOpen())
        return fail("the serial link to the Aurora is gone (" + m_port->errorString().toStdString() + ")");
    while (m_port) {
        auto reply = nextReply();
        if (!reply)
            break;
        onReply(*reply, now);
    }
    if (!m_port)
        return; // a reply failed the bring-up

    if (m_phase == Phase::Switch && now - m_phaseSince >= kCommSettle) {
        m_port->setBaudRate(m_settings.baud);
        m_port->clear();
        m_buffer.clear();
        enter(Phase::FreeStale, now);
        request("PHSR:01", now);
    }
    const auto limit = std::chrono::milliseconds(m_phase == Phase::Reset ? m_settings.resetMs : m_settings.replyMs);
    if (m_phase != Phase::Tracking) {
        if (m_waiting && now - m_asked > limit)
            fail(format("bring-up: no reply to {} within {} ms", m_asking, limit.count()));
        return;
    }
    if (now - m_lastFrameAt > kNoFrames)
        return fail(format("the Aurora has sent no frame for {} ms", kNoFrames.count()));
    if (m_waiting && now - m_asked > limit) {
        ++m_stats.timeouts; // lost: ask again
        m_waiting = false;
    }
    const auto period = std::chrono::nanoseconds(std::int64_t(1e9 / m_settings.rateHz));
    if (!m_waiting && now - m_asked >= period)
        request(m_settings.binary ? "BX:0001" : "TX:0001", now);
}

ToolPose AuroraTracker::latest(const std::string &tool) const
{
    for (std::size_t i = 0; i < m_settings.tools.size(); ++i) {
        if (m_settings.tools[i] != tool)
            continue;
        ToolPose p = m_poses[i];
        // A frame number that has stopped changing is old news, however often it is sent.
        if (p.valid() && (m_phase != Phase::Tracking || m_now - p.time > std::chrono::milliseconds(m_settings.staleMs)))
            p.status = PoseStatus::Missing;
        return p;
    }
    return ToolPose{};
}

} // namespace coil::devices
