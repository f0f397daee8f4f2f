// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// One OpenIGTLink message taken from the front of a byte stream (protocols/openigtlink.md):
// a pure function of the bytes, so that the tracker's reading and the fuzzer share it. No
// Qt; the CRC-64 is libOpenIGTLink's.

#include <Eigen/Geometry>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace coil::devices {

constexpr std::size_t kIgtlHeaderBytes = 58;
constexpr std::size_t kIgtlExtendedHeaderBytes = 12; ///< header version 2 (OpenIGTLink 3)
constexpr std::uint64_t kIgtlMaxBodyBytes = 16u << 20; ///< a tracking message is tens of bytes

/// A TRANSFORM's or a POSITION's pose, as sent (the sender's frame, mm).
struct IgtlPose {
    Eigen::Vector3d positionMm = Eigen::Vector3d::Zero();
    Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity(); ///< unit
};

struct IgtlFrame {
    enum class Outcome {
        Incomplete, ///< not a whole message yet: read more (nothing taken)
        Message,    ///< a whole message, its CRC-64 right (`pose` for a TRANSFORM or POSITION)
        Refused,    ///< a whole message that is wrong (CRC, layout, not a rotation): skip `size` bytes, count it
        OutOfStep,  ///< not OpenIGTLink, or the stream lost its place: nothing after can be trusted
    };
    Outcome outcome = Outcome::Incomplete;
    std::size_t size = 0;       ///< header + body: what a Message or a Refused takes from the stream
    std::uint16_t version = 0;  ///< header version: 1, or 2 (extended header and metadata in the body)
    std::string type;           ///< "TRANSFORM"; printable ASCII
    std::string device;         ///< "TipToTracker"; printable ASCII, others replaced by '?'
    std::uint64_t timestamp = 0; ///< seconds since 1970 in the high 32 bits, fraction × 2³² in the low
    std::uint32_t messageId = 0; ///< version 2
    std::size_t metadataEntries = 0; ///< version 2: key/value pairs after the content
    std::optional<IgtlPose> pose; ///< a TRANSFORM or POSITION whose contents are a pose
    std::string error;          ///< Refused, OutOfStep: one line naming the field and value
};

/// The first message of `bytes`. Header version 1 (OpenIGTLink 1 and 2) or 2 (OpenIGTLink 3:
/// the body is extended header (12 bytes: uint16 its size, uint16 metadata header size,
/// uint32 metadata size, uint32 message id), content, metadata header, metadata). Checks the
/// CRC-64 of the whole body, the version-2 sizes against the body size, and the content of a
/// TRANSFORM (12 finite float32, the rotation orthonormal with determinant +1) or POSITION
/// (12, 24 or 28 bytes; a unit quaternion). Other types are Messages without a pose.
IgtlFrame parseIgtlFrame(std::string_view bytes);

/// OpenIGTLink's CRC-64 (ECMA-182) of `bytes`, as the header carries it.
std::uint64_t igtlCrc64(std::string_view bytes);

/// How far a TRANSFORM's 3×3 may be from a rotation: max |RᵀR − I| and |det R − 1|. A float32
/// rotation is within 1e-6; a shear or a scale of 0.1 % is not.
constexpr double kIgtlRotationTolerance = 1e-3;

} // namespace coil::devices
