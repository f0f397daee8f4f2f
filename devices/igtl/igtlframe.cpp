// SPDX-License-Identifier: BSD-3-Clause
#include "igtlframe.h"

#include "core/format.h"

#include <igtl_util.h>

#include <algorithm>
#include <cmath>
#include <cstring>

namespace coil::devices {

namespace {

std::uint64_t bigEndian(std::string_view bytes, std::size_t at, std::size_t width)
{
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < width; ++i)
        v = (v << 8) | std::uint8_t(bytes[at + i]);
    return v;
}

float float32(std::string_view bytes, std::size_t at)
{
    const auto bits = std::uint32_t(bigEndian(bytes, at, 4));
    float f;
    std::memcpy(&f, &bits, sizeof f);
    return f;
}

bool printable(char c)
{
    return c >= 0x20 && c <= 0x7E;
}

/// A NUL-padded name field: up to its first NUL; `clean` replaces what is not printable.
std::string nameField(std::string_view field, bool clean)
{
    std::string out(field.substr(0, std::min(field.find('\0'), field.size())));
    if (clean)
        for (char &c : out)
            c = printable(c) ? c : '?';
    return out;
}

IgtlFrame refused(IgtlFrame f, const std::string &why)
{
    f.outcome = IgtlFrame::Outcome::Refused;
    f.error = format("{} from {}: {}", f.type, f.device.empty() ? std::string("(no name)") : f.device, why);
    f.tools.clear();
    f.points.clear();
    return f;
}

IgtlFrame outOfStep(IgtlFrame f, const std::string &why)
{
    f.outcome = IgtlFrame::Outcome::OutOfStep;
    f.error = why + ": not OpenIGTLink, or out of step";
    return f;
}

std::string upper(std::string s)
{
    for (char &c : s)
        c = (c >= 'a' && c <= 'z') ? char(c - 'a' + 'A') : c;
    return s;
}

/// What the metadata says of the tool `name`, when it says it is not seen: the most specific
/// key wins (`<name>TransformStatus`, `<name>Status`, then the message's own). PLUS and the
/// upstream library write OK for a valid transform; anything else (INVALID, MISSING,
/// OUT_OF_VIEW, OUT_OF_VOLUME, a value we do not know) is not a pose to steer by.
void applyStatus(const IgtlFrame &f, IgtlTool &tool)
{
    for (const std::string &key : {tool.name + "TransformStatus", tool.name + "Status", std::string("TransformStatus"),
                                   std::string("Status")}) {
        const auto entry = std::find_if(f.metadata.begin(), f.metadata.end(),
                                        [&](const auto &kv) { return upper(kv.first) == upper(key); });
        if (entry == f.metadata.end())
            continue;
        std::string value = upper(entry->second);
        value.erase(0, value.find_first_not_of(' '));
        value.erase(value.find_last_not_of(' ') + 1);
        if (value == "OK" || value == "VALID" || value == "TOOL_OK")
            return;
        tool.seen = false;
        tool.outOfVolume = value.find("VOLUME") != std::string::npos;
        tool.status = entry->first + " " + (entry->second.empty() ? std::string("(empty)") : entry->second.substr(0, 40));
        return;
    }
}

/// 12 float32 as a TRANSFORM has them: R11 R21 R31 R12 R22 R32 R13 R23 R33 TX TY TZ; an
/// error names what is wrong. `positionOnly` (a 3-D instrument) takes the translation and
/// leaves the rotation the identity, whatever was sent.
std::string matrixPose(std::string_view content, bool positionOnly, IgtlPose &pose)
{
    Eigen::Matrix3d r;
    Eigen::Vector3d t;
    for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 3; ++i)
            r(i, j) = float32(content, std::size_t(4 * (3 * j + i)));
    for (int i = 0; i < 3; ++i)
        t(i) = float32(content, std::size_t(36 + 4 * i));
    if (!t.allFinite() || (!positionOnly && !r.allFinite()))
        return "a matrix element is not a number";
    pose.positionMm = t;
    if (positionOnly)
        return {};
    // A shear or a scale with determinant 1 is not a rotation: check the columns are
    // orthonormal, not only the volume.
    const double offOrthonormal = (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    const double det = r.determinant();
    // Written so that a NaN (finite elements whose products overflow) fails too.
    if (!(offOrthonormal <= kIgtlRotationTolerance) || !(std::abs(det - 1.0) <= kIgtlRotationTolerance))
        return format("not a rotation (max |RtR - I| {}, det {})", offOrthonormal, det);
    pose.orientation = Eigen::Quaterniond(r).normalized();
    return {};
}

/// A position, then a quaternion ox oy oz w (`quaternionFloats` 4; 3: w implied; 0: none).
std::string positionPose(std::string_view content, int quaternionFloats, IgtlPose &pose)
{
    pose.positionMm = {float32(content, 0), float32(content, 4), float32(content, 8)};
    Eigen::Vector4d q(0, 0, 0, 1); // ox oy oz w
    if (quaternionFloats >= 3) {
        q.head<3>() = Eigen::Vector3d(float32(content, 12), float32(content, 16), float32(content, 20));
        const double v2 = q.head<3>().squaredNorm();
        q(3) = quaternionFloats == 4 ? double(float32(content, 24)) : std::sqrt(std::max(0.0, 1.0 - v2));
        if (quaternionFloats == 3 && v2 > 1.0 + 0.05)
            return format("a 3-element quaternion of norm {}", std::sqrt(v2));
    }
    if (!pose.positionMm.allFinite() || !q.allFinite())
        return "a coordinate is not a number";
    if (!(std::abs(q.norm() - 1.0) <= kIgtlQuaternionNormTolerance))
        return format("a quaternion of norm {}, not 1", q.norm());
    pose.orientation = Eigen::Quaterniond(q(3), q(0), q(1), q(2)).normalized();
    return {};
}

/// The tools of a tracking message's content; a tool that is seen and whose pose is wrong
/// refuses the whole message (what else it says came from the same broken sender).
IgtlFrame tracking(IgtlFrame f, std::string_view content)
{
    const bool tdata = f.type == "TDATA", qtdata = f.type == "QTDATA";
    const std::size_t element = tdata ? 70 : 50;
    if (f.type == "TRANSFORM" && content.size() != 48)
        return refused(std::move(f), format("a TRANSFORM's content is 48 bytes, not {}", content.size()));
    if (f.type == "POSITION" && content.size() != 12 && content.size() != 24 && content.size() != 28)
        return refused(std::move(f), format("a POSITION's content is 12, 24 or 28 bytes, not {}", content.size()));
    if ((tdata || qtdata) && content.size() % element != 0)
        return refused(std::move(f), format("a {}'s content is a multiple of {} bytes, not {}", f.type, element,
                                            content.size()));
    const std::size_t count = (tdata || qtdata) ? content.size() / element : 1;
    for (std::size_t i = 0; i < count; ++i) {
        IgtlTool tool;
        std::string_view data = content;
        int type = 2; // a 6-D instrument
        if (tdata || qtdata) {
            const std::string_view e = content.substr(i * element, element);
            tool.name = nameField(e.substr(0, 20), true);
            type = std::uint8_t(e[20]);
            data = e.substr(22);
        } else {
            tool.name = f.device;
        }
        applyStatus(f, tool);
        if (!tool.seen) {
            f.tools.push_back(std::move(tool)); // whatever its matrix: PLUS sends the identity
            continue;
        }
        // TDATA's type 3 is a 3-D instrument: a tip without an orientation.
        const std::string why = tdata || f.type == "TRANSFORM" ? matrixPose(data, tdata && type == 3, tool.pose)
                                : qtdata                       ? positionPose(data, 4, tool.pose)
                                                               : positionPose(data, int(data.size() - 12) / 4, tool.pose);
        if (!why.empty())
            return refused(std::move(f), (tdata || qtdata) ? format("element {} ({}): {}", i + 1, tool.name, why) : why);
        f.tools.push_back(std::move(tool));
    }
    return f;
}

/// The points of a POINT: name[64], group[32], RGBA u8[4], x y z f32, diameter f32, owner[20].
IgtlFrame pointList(IgtlFrame f, std::string_view content)
{
    constexpr std::size_t element = 136;
    if (content.size() % element != 0)
        return refused(std::move(f), format("a POINT's content is a multiple of 136 bytes, not {}", content.size()));
    if (content.size() / element > kIgtlMaxPoints)
        return refused(std::move(f), format("{} points (at most {})", content.size() / element, kIgtlMaxPoints));
    for (std::size_t at = 0; at < content.size(); at += element) {
        const std::string_view e = content.substr(at, element);
        f.points.push_back({nameField(e.substr(0, 64), true), {float32(e, 100), float32(e, 104), float32(e, 108)}});
    }
    return f;
}

/// The points of a POLYDATA: ten uint32 (points; vertices, lines, polygons, triangle strips:
/// each a count and a size in bytes; attributes), the points (x y z f32 each), then the cell
/// arrays (per cell: uint32 n, then n point ids). A curve's order is its first line's.
IgtlFrame polyData(IgtlFrame f, std::string_view content)
{
    if (content.size() < 40)
        return refused(std::move(f), format("a POLYDATA's content of {} bytes has no header (40)", content.size()));
    const auto word = [&](std::size_t at) { return bigEndian(content, at, 4); };
    const std::uint64_t n = word(0);
    if (n > kIgtlMaxPoints)
        return refused(std::move(f), format("{} points (at most {})", n, kIgtlMaxPoints));
    const std::uint64_t verticesBytes = word(8), linesCount = word(12), linesBytes = word(16);
    const std::uint64_t cellBytes = verticesBytes + linesBytes + word(24) + word(32);
    if (40 + 12 * n + cellBytes > content.size())
        return refused(std::move(f), format("{} points and {} bytes of cells exceed the content's {} bytes", n, cellBytes,
                                            content.size()));
    std::vector<Eigen::Vector3d> points;
    for (std::uint64_t i = 0; i < n; ++i) {
        const std::size_t at = std::size_t(40 + 12 * i);
        points.emplace_back(float32(content, at), float32(content, at + 4), float32(content, at + 8));
    }
    std::vector<std::size_t> order;
    const std::size_t lines = std::size_t(40 + 12 * n + verticesBytes);
    if (linesCount > 0 && linesBytes >= 4) {
        const std::uint64_t ids = word(lines);
        if (4 + 4 * ids > linesBytes)
            return refused(std::move(f), format("its first line of {} points overruns its {} bytes of lines", ids, linesBytes));
        for (std::uint64_t i = 0; i < ids; ++i) {
            const std::uint64_t id = word(lines + std::size_t(4 + 4 * i));
            if (id >= n)
                return refused(std::move(f), format("its first line names point {} of {}", id, n));
            order.push_back(std::size_t(id));
        }
        // A closed line ends where it began: that point once.
        if (order.size() > 1 && order.front() == order.back())
            order.pop_back();
    } else {
        for (std::size_t i = 0; i < points.size(); ++i)
            order.push_back(i);
    }
    for (std::size_t i : order)
        f.points.push_back({std::string(), points[i]});
    return f;
}

} // namespace

std::uint64_t igtlCrc64(std::string_view bytes)
{
    // The library's function reads the bytes and keeps none.
    return crc64(reinterpret_cast<unsigned char *>(const_cast<char *>(bytes.data())), bytes.size(), 0);
}

IgtlFrame parseIgtlFrame(std::string_view bytes)
{
    IgtlFrame f;
    if (bytes.size() < kIgtlHeaderBytes)
        return f;
    f.version = std::uint16_t(bigEndian(bytes, 0, 2));
    f.type = nameField(bytes.substr(2, 12), false);
    f.device = nameField(bytes.substr(14, 20), true);
    f.timestamp = bigEndian(bytes, 34, 8);
    const std::uint64_t bodySize = bigEndian(bytes, 42, 8);
    const std::uint64_t crc = bigEndian(bytes, 50, 8);

    // What says the stream is not where a header should begin: hang up rather than guess.
    if (f.type.empty() || !std::all_of(f.type.begin(), f.type.end(), printable)) {
        f.type = nameField(f.type, true);
        return outOfStep(std::move(f), "a message type that is not a name");
    }
    if (f.version != 1 && f.version != 2)
        return outOfStep(std::move(f), format("header version {} (1 or 2 expected)", f.version));
    if (bodySize > kIgtlMaxBodyBytes)
        return outOfStep(std::move(f), format("a message announcing {} bytes", bodySize));

    if (bytes.size() < kIgtlHeaderBytes + bodySize)
        return f; // the rest is on its way
    f.outcome = IgtlFrame::Outcome::Message;
    f.size = kIgtlHeaderBytes + std::size_t(bodySize);
    const std::string_view body = bytes.substr(kIgtlHeaderBytes, std::size_t(bodySize));
    if (igtlCrc64(body) != crc)
        return refused(std::move(f), "its CRC-64 is wrong");

    std::string_view content = body;
    if (f.version == 2) {
        if (body.size() < kIgtlExtendedHeaderBytes)
            return refused(std::move(f), format("a version-2 body of {} bytes has no extended header", body.size()));
        const std::uint64_t extended = bigEndian(body, 0, 2);
        const std::uint64_t metaHeader = bigEndian(body, 2, 2);
        const std::uint64_t metaData = bigEndian(body, 4, 4);
        f.messageId = std::uint32_t(bigEndian(body, 8, 4));
        if (extended < kIgtlExtendedHeaderBytes)
            return refused(std::move(f), format("an extended header of {} bytes (12 at least)", extended));
        if (extended + metaHeader + metaData > body.size())
            return refused(std::move(f), format("extended header {} + metadata header {} + metadata {} bytes "
                                                "exceed the body's {}",
                                                extended, metaHeader, metaData, body.size()));
        const std::size_t contentEnd = body.size() - std::size_t(metaHeader + metaData);
        content = body.substr(std::size_t(extended), contentEnd - std::size_t(extended));
        // The metadata header: uint16 count, then per entry uint16 key size, uint16 value
        // encoding, uint32 value size; the keys and values follow, and must fill the rest.
        if (metaHeader == 0 && metaData != 0)
            return refused(std::move(f), format("{} bytes of metadata without a metadata header", metaData));
        if (metaHeader > 0) {
            const std::string_view header = body.substr(contentEnd, std::size_t(metaHeader));
            if (header.size() < 2)
                return refused(std::move(f), "a metadata header of 1 byte");
            const std::size_t count = std::size_t(bigEndian(header, 0, 2));
            if (header.size() != 2 + 8 * count)
                return refused(std::move(f), format("a metadata header of {} bytes for {} entries ({} expected)",
                                                    header.size(), count, 2 + 8 * count));
            std::uint64_t sum = 0;
            for (std::size_t i = 0; i < count; ++i)
                sum += bigEndian(header, 2 + 8 * i, 2) + bigEndian(header, 2 + 8 * i + 4, 4);
            if (sum != metaData)
                return refused(std::move(f), format("metadata entries of {} bytes in {} bytes of metadata", sum, metaData));
            std::size_t at = contentEnd + std::size_t(metaHeader);
            for (std::size_t i = 0; i < count; ++i) {
                const auto keySize = std::size_t(bigEndian(header, 2 + 8 * i, 2));
                const auto valueSize = std::size_t(bigEndian(header, 2 + 8 * i + 4, 4));
                // Kept to a line each: a megabyte of metadata is the sender's business.
                f.metadata.emplace_back(nameField(body.substr(at, std::min<std::size_t>(keySize, 256)), true),
                                        nameField(body.substr(at + keySize, std::min<std::size_t>(valueSize, 256)), true));
                at += keySize + valueSize;
            }
        }
    }
    if (f.type == "TRANSFORM" || f.type == "POSITION" || f.type == "TDATA" || f.type == "QTDATA")
        return tracking(std::move(f), content);
    if (f.type == "POINT")
        return pointList(std::move(f), content);
    if (f.type == "POLYDATA")
        return polyData(std::move(f), content);
    return f;
}

std::string igtlVersion2(std::string_view message, const std::vector<std::pair<std::string, std::string>> &metadata,
                         std::uint32_t messageId)
{
    const auto put = [](std::string &out, std::uint64_t v, int bytes) {
        for (int i = bytes - 1; i >= 0; --i)
            out.push_back(char((v >> (8 * i)) & 0xFF));
    };
    std::string metaHeader, metaData;
    put(metaHeader, metadata.size(), 2);
    for (const auto &[key, value] : metadata) {
        const std::string k = key.substr(0, 0xFFFF);
        put(metaHeader, k.size(), 2);
        put(metaHeader, 3, 2); // US-ASCII (IANA 3)
        put(metaHeader, value.size(), 4);
        metaData += k + value;
    }
    std::string body;
    put(body, kIgtlExtendedHeaderBytes, 2);
    put(body, metaHeader.size(), 2);
    put(body, metaData.size(), 4);
    put(body, messageId, 4);
    body += message.substr(std::min(message.size(), kIgtlHeaderBytes));
    body += metaHeader + metaData;
    std::string out(message.substr(0, std::min(message.size(), kIgtlHeaderBytes)));
    out.resize(kIgtlHeaderBytes, '\0');
    out[0] = 0;
    out[1] = 2; // header version 2
    std::string sizes;
    put(sizes, body.size(), 8);
    put(sizes, igtlCrc64(body), 8);
    out.replace(42, 16, sizes);
    return out + body;
}

} // namespace coil::devices
