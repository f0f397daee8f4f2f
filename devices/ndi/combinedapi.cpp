// SPDX-License-Identifier: BSD-3-Clause
#include "combinedapi.h"

#include "devices/wirebytes.h"

#include "core/format.h"

#include <charconv>
#include <cmath>
#include <cstring>

namespace coil::devices::ndi {

namespace {

std::optional<std::uint32_t> fromHex(std::string_view text)
{
    std::uint32_t v = 0;
    if (text.empty())
        return std::nullopt;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), v, 16);
    if (error != std::errc() || end != text.data() + text.size())
        return std::nullopt;
    return v;
}

/// A signed fixed-point field: sign + digits, scaled.
std::optional<double> signedField(std::string_view text, double scale)
{
    if (text.size() < 2 || (text[0] != '+' && text[0] != '-'))
        return std::nullopt;
    std::uint32_t v = 0;
    const auto digits = text.substr(1);
    const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), v);
    if (error != std::errc() || end != digits.data() + digits.size())
        return std::nullopt;
    return (text[0] == '-' ? -1.0 : 1.0) * double(v) * scale;
}

std::string signedText(double v, double scale, int digits)
{
    const long long n = std::llround(std::abs(v) / scale);
    std::string d = std::to_string(n);
    if (int(d.size()) < digits)
        d.insert(0, std::size_t(digits) - d.size(), '0');
    return (v < 0 && n != 0 ? "-" : "+") + d.substr(d.size() - std::size_t(digits));
}

Result<std::string> splitCrc(std::string_view line, const char *what)
{
    if (!line.empty() && line.back() == '\r')
        line.remove_suffix(1);
    if (line.size() < 4)
        return Error{format("{} {} is too short to carry a CRC", what, quote(line, '\''))};
    const std::string_view body = line.substr(0, line.size() - 4);
    const auto crc = fromHex(line.substr(line.size() - 4));
    if (!crc)
        return Error{format("{} ends in {}, not a four-hex CRC", what, quote(line.substr(line.size() - 4), '\''))};
    const std::uint16_t computed = crc16(body);
    if (*crc != computed)
        return Error{format("{} CRC is {}, its bytes give {}", what, wire::hex(*crc, 4), wire::hex(computed, 4))};
    return std::string(body);
}

} // namespace

std::uint16_t crc16(std::span<const std::uint8_t> bytes, std::uint16_t crc)
{
    for (const std::uint8_t b : bytes) {
        crc ^= b;
        for (int i = 0; i < 8; ++i)
            crc = (crc & 1) ? std::uint16_t((crc >> 1) ^ 0xA001) : std::uint16_t(crc >> 1);
    }
    return crc;
}

std::uint16_t crc16(std::string_view text, std::uint16_t crc)
{
    return crc16(std::span(reinterpret_cast<const std::uint8_t *>(text.data()), text.size()), crc);
}

std::string command(std::string_view commandAndArgs)
{
    return std::string(commandAndArgs) + wire::hex(crc16(commandAndArgs), 4) + "\r";
}

Result<std::string> checkedCommand(std::string_view line)
{
    return splitCrc(line, "the command");
}

Result<std::string> checkedReply(std::string_view line)
{
    return splitCrc(line, "the reply");
}

std::string reply(std::string_view payload)
{
    return std::string(payload) + wire::hex(crc16(payload), 4) + "\r";
}

std::optional<int> errorCode(std::string_view payload)
{
    if (payload.size() == 7 && payload.starts_with("ERROR"))
        if (auto code = fromHex(payload.substr(5)))
            return int(*code);
    return std::nullopt;
}

Result<TrackingFrame> parseTx(std::string_view payload)
{
    TrackingFrame out;
    std::size_t at = 0;
    const auto take = [&](std::size_t n) -> std::optional<std::string_view> {
        if (at + n > payload.size())
            return std::nullopt;
        const std::string_view s = payload.substr(at, n);
        at += n;
        return s;
    };
    const auto truncated = [&] { return Error{format("the TX reply ends early, at character {}", at)}; };
    const auto count = take(2);
    if (!count)
        return truncated();
    const auto n = fromHex(*count);
    if (!n)
        return Error{format("the TX handle count is {}, not hex", quote(*count, '\''))};
    for (std::uint32_t h = 0; h < *n; ++h) {
        HandleFrame f;
        const auto handle = take(2);
        if (!handle)
            return truncated();
        const auto id = fromHex(*handle);
        if (!id)
            return Error{format("handle {} is not hex", quote(*handle, '\''))};
        f.handle = int(*id);
        bool hasPose = true;
        for (const auto &[word, status] : {std::pair{std::string_view("MISSING"), PoseStatus::Missing},
                                           std::pair{std::string_view("DISABLED"), PoseStatus::Disabled},
                                           std::pair{std::string_view("UNOCCUPIED"), PoseStatus::Disabled}}) {
            if (payload.substr(at).starts_with(word)) {
                at += word.size();
                f.status = status;
                hasPose = false;
                break;
            }
        }
        if (hasPose) {
            f.status = PoseStatus::Valid;
            for (int i = 0; i < 4; ++i) {
                const auto text = take(6);
                if (!text)
                    return truncated();
                const auto v = signedField(*text, 1e-4);
                if (!v)
                    return Error{format("handle {}: quaternion field {} is not a signed number", *handle, quote(*text, '\''))};
                f.q[i] = *v;
            }
            for (int i = 0; i < 3; ++i) {
                const auto text = take(7);
                if (!text)
                    return truncated();
                const auto v = signedField(*text, 1e-2);
                if (!v)
                    return Error{format("handle {}: position field {} is not a signed number", *handle, quote(*text, '\''))};
                f.positionMm[i] = *v;
            }
            const auto rms = take(6);
            if (!rms)
                return truncated();
            const auto v = signedField(*rms, 1e-4);
            if (!v)
                return Error{format("handle {}: RMS error {} is not a signed number", *handle, quote(*rms, '\''))};
            f.rmsError = *v;
        }
        if (f.status != PoseStatus::Disabled) {
            const auto port = take(8);
            const auto frame = port ? take(8) : std::nullopt;
            if (!port || !frame)
                return truncated();
            const auto p = fromHex(*port);
            const auto fr = fromHex(*frame);
            if (!p || !fr)
                return Error{format("handle {}: port status or frame number is not hex", *handle)};
            f.portStatus = *p;
            f.frame = *fr;
            if (f.status == PoseStatus::Valid && (f.portStatus & kPortOutOfVolume))
                f.status = PoseStatus::OutOfVolume;
        }
        const auto newline = take(1);
        if (!newline)
            return truncated();
        if (*newline != "\n")
            return Error{format("handle {}: {} where the line should end", *handle, quote(*newline, '\''))};
        out.handles.push_back(f);
    }
    const auto system = take(4);
    if (!system)
        return truncated();
    const auto s = fromHex(*system);
    if (!s)
        return Error{format("the system status {} is not hex", quote(*system, '\''))};
    out.systemStatus = std::uint16_t(*s);
    if (at != payload.size())
        return Error{format("{} characters after the system status", payload.size() - at)};
    return out;
}

std::string encodeTx(const TrackingFrame &frame)
{
    std::string out = wire::hex(std::uint32_t(frame.handles.size()), 2);
    for (const HandleFrame &f : frame.handles) {
        out += wire::hex(std::uint32_t(f.handle), 2);
        if (f.status == PoseStatus::Missing)
            out += "MISSING";
        else if (f.status == PoseStatus::Disabled)
            out += "DISABLED";
        else {
            for (double q : f.q)
                out += signedText(q, 1e-4, 5);
            for (double p : f.positionMm)
                out += signedText(p, 1e-2, 6);
            out += signedText(f.rmsError, 1e-4, 5);
        }
        if (f.status != PoseStatus::Disabled)
            out += wire::hex(f.portStatus, 8) + wire::hex(f.frame, 8);
        out += "\n";
    }
    return out + wire::hex(frame.systemStatus, 4);
}

Result<std::optional<std::size_t>> bxLength(std::span<const std::uint8_t> bytes)
{
    if (bytes.size() < 6)
        return std::optional<std::size_t>();
    if (bytes[0] != 0xC4 || bytes[1] != 0xA5)
        return Error{format("a BX reply starts {} {}, not C4 A5", wire::hex(bytes[0], 2), wire::hex(bytes[1], 2))};
    const auto crc = wire::readLittle<std::uint16_t>(bytes, 4);
    if (crc != crc16(bytes.first(4)))
        return Error{"the BX header's CRC does not match"};
    return std::optional<std::size_t>(6 + std::size_t(wire::readLittle<std::uint16_t>(bytes, 2)) + 2);
}

Result<TrackingFrame> parseBx(std::span<const std::uint8_t> bytes)
{
    auto length = bxLength(bytes);
    if (!length)
        return Error{length.error()};
    if (!length.value() || bytes.size() < *length.value())
        return Error{format("the BX reply is {} bytes, shorter than its header says", bytes.size())};
    const std::size_t bodyLength = *length.value() - 8;
    const auto body = bytes.subspan(6, bodyLength);
    if (wire::readLittle<std::uint16_t>(bytes, 6 + bodyLength) != crc16(body))
        return Error{"the BX body's CRC does not match"};
    TrackingFrame out;
    std::size_t at = 0;
    const auto need = [&](std::size_t n) { return at + n <= body.size(); };
    if (!need(1))
        return Error{"the BX body is empty"};
    const int count = body[at++];
    for (int h = 0; h < count; ++h) {
        if (!need(2))
            return Error{"the BX body ends inside a handle"};
        HandleFrame f;
        f.handle = body[at++];
        const int status = body[at++];
        if (status == 1) {
            if (!need(32))
                return Error{"the BX body ends inside a transform"};
            for (int i = 0; i < 4; ++i, at += 4)
                f.q[i] = wire::readLittle<float>(body, at);
            for (int i = 0; i < 3; ++i, at += 4)
                f.positionMm[i] = wire::readLittle<float>(body, at);
            f.rmsError = wire::readLittle<float>(body, at);
            at += 4;
            f.status = PoseStatus::Valid;
        } else if (status == 2) {
            f.status = PoseStatus::Missing;
        } else if (status == 4) {
            f.status = PoseStatus::Disabled;
        } else {
            return Error{format("handle {}: status {} is not 1, 2 or 4", f.handle, status)};
        }
        if (f.status != PoseStatus::Disabled) {
            if (!need(8))
                return Error{"the BX body ends inside a port status"};
            f.portStatus = wire::readLittle<std::uint32_t>(body, at);
            f.frame = wire::readLittle<std::uint32_t>(body, at + 4);
            at += 8;
            if (f.status == PoseStatus::Valid && (f.portStatus & kPortOutOfVolume))
                f.status = PoseStatus::OutOfVolume;
        }
        // The RMS error too (found by fuzz_combinedapi): it is shown and recorded with the pose.
        for (double v : {f.q[0], f.q[1], f.q[2], f.q[3], f.positionMm[0], f.positionMm[1], f.positionMm[2], f.rmsError})
            if (!std::isfinite(v))
                return Error{format("handle {}: a transform value is not finite", f.handle)};
        out.handles.push_back(f);
    }
    if (!need(2))
        return Error{"the BX body ends before the system status"};
    out.systemStatus = wire::readLittle<std::uint16_t>(body, at);
    return out;
}

std::vector<std::uint8_t> encodeBx(const TrackingFrame &frame)
{
    std::vector<std::uint8_t> body;
    body.push_back(std::uint8_t(frame.handles.size()));
    for (const HandleFrame &f : frame.handles) {
        body.push_back(std::uint8_t(f.handle));
        const bool valid = f.status == PoseStatus::Valid || f.status == PoseStatus::OutOfVolume;
        body.push_back(valid ? 1 : f.status == PoseStatus::Missing ? 2 : 4);
        if (valid) {
            for (double v : {f.q[0], f.q[1], f.q[2], f.q[3], f.positionMm[0], f.positionMm[1], f.positionMm[2], f.rmsError})
                wire::appendLittle(body, float(v));
        }
        if (f.status != PoseStatus::Disabled) {
            wire::appendLittle(body, f.portStatus);
            wire::appendLittle(body, f.frame);
        }
    }
    wire::appendLittle(body, frame.systemStatus);
    std::vector<std::uint8_t> out{0xC4, 0xA5};
    wire::appendLittle(out, std::uint16_t(body.size()));
    wire::appendLittle(out, crc16(out));
    out.insert(out.end(), body.begin(), body.end());
    wire::appendLittle(out, crc16(body));
    return out;
}

Result<std::vector<std::pair<int, int>>> parsePhsr(std::string_view payload)
{
    if (payload.size() < 2)
        return Error{"the PHSR reply is empty"};
    const auto n = fromHex(payload.substr(0, 2));
    if (!n || payload.size() != 2 + 5 * std::size_t(*n))
        return Error{format("the PHSR reply {} is not NN then NN five-hex entries", quote(payload, '\''))};
    std::vector<std::pair<int, int>> out;
    for (std::size_t i = 0; i < *n; ++i) {
        const auto h = fromHex(payload.substr(2 + 5 * i, 2));
        const auto s = fromHex(payload.substr(4 + 5 * i, 3));
        if (!h || !s)
            return Error{format("PHSR entry {} is not hex", i + 1)};
        out.emplace_back(int(*h), int(*s));
    }
    return out;
}

} // namespace coil::devices::ndi
