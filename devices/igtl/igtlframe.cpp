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
    f.pose.reset();
    return f;
}

IgtlFrame outOfStep(IgtlFrame f, const std::string &why)
{
    f.outcome = IgtlFrame::Outcome::OutOfStep;
    f.error = why + ": not OpenIGTLink, or out of step";
    return f;
}

/// The content of a TRANSFORM: R11 R21 R31 R12 R22 R32 R13 R23 R33 TX TY TZ.
IgtlFrame transform(IgtlFrame f, std::string_view content)
{
    if (content.size() != 48)
        return refused(std::move(f), format("a TRANSFORM's content is 48 bytes, not {}", content.size()));
    Eigen::Matrix3d r;
    Eigen::Vector3d t;
    for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 3; ++i)
            r(i, j) = float32(content, std::size_t(4 * (3 * j + i)));
    for (int i = 0; i < 3; ++i)
        t(i) = float32(content, std::size_t(36 + 4 * i));
    if (!r.allFinite() || !t.allFinite())
        return refused(std::move(f), "a matrix element is not a number");
    // A shear or a scale with determinant 1 is not a rotation: check the columns are
    // orthonormal, not only the volume.
    const double offOrthonormal = (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    const double det = r.determinant();
    // Written so that a NaN (finite elements whose products overflow) fails too.
    if (!(offOrthonormal <= kIgtlRotationTolerance) || !(std::abs(det - 1.0) <= kIgtlRotationTolerance))
        return refused(std::move(f), format("not a rotation (max |RtR - I| {}, det {})", offOrthonormal, det));
    IgtlPose pose;
    pose.positionMm = t;
    pose.orientation = Eigen::Quaterniond(r).normalized();
    f.pose = pose;
    return f;
}

/// The content of a POSITION: x y z, then the quaternion ox oy oz w (w implied in 24 bytes,
/// none in 12).
IgtlFrame position(IgtlFrame f, std::string_view content)
{
    const std::size_t n = content.size();
    if (n != 12 && n != 24 && n != 28)
        return refused(std::move(f), format("a POSITION's content is 12, 24 or 28 bytes, not {}", n));
    IgtlPose pose;
    pose.positionMm = {float32(content, 0), float32(content, 4), float32(content, 8)};
    Eigen::Vector4d q(0, 0, 0, 1); // ox oy oz w
    if (n >= 24) {
        q.head<3>() = Eigen::Vector3d(float32(content, 12), float32(content, 16), float32(content, 20));
        const double v2 = q.head<3>().squaredNorm();
        q(3) = n == 28 ? double(float32(content, 24)) : std::sqrt(std::max(0.0, 1.0 - v2));
        if (n == 24 && v2 > 1.0 + 0.05)
            return refused(std::move(f), format("a 3-element quaternion of norm {}", std::sqrt(v2)));
    }
    if (!pose.positionMm.allFinite() || !q.allFinite())
        return refused(std::move(f), "a coordinate is not a number");
    if (!(std::abs(q.norm() - 1.0) <= 0.05))
        return refused(std::move(f), format("a quaternion of norm {}, not 1", q.norm()));
    pose.orientation = Eigen::Quaterniond(q(3), q(0), q(1), q(2)).normalized();
    f.pose = pose;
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
            f.metadataEntries = count;
        }
    }
    if (f.type == "TRANSFORM")
        return transform(std::move(f), content);
    if (f.type == "POSITION")
        return position(std::move(f), content);
    return f;
}

} // namespace coil::devices
