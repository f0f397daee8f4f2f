// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// One OpenIGTLink message taken from the front of a byte stream (protocols/openigtlink.md):
// a pure function of the bytes, so that the tracker's reading and the fuzzer share it. No
// Qt; the CRC-64 is libOpenIGTLink's.

#include <Eigen/Geometry>

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace coil::devices {

constexpr std::size_t kIgtlHeaderBytes = 58;
constexpr std::size_t kIgtlExtendedHeaderBytes = 12; ///< header version 2 (OpenIGTLink 3)
constexpr std::uint64_t kIgtlMaxBodyBytes = 16u << 20; ///< a tracking message is tens of bytes
constexpr std::size_t kIgtlMaxPoints = 1u << 20;       ///< in a POINT or a POLYDATA: more is not landmarks

/// A tool's pose, as sent (the sender's frame, mm).
struct IgtlPose {
    Eigen::Vector3d positionMm = Eigen::Vector3d::Zero();
    Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity(); ///< unit
};

/// One tool in a tracking message: a TRANSFORM's or a POSITION's (named by the device), or
/// one element of a TDATA or QTDATA (named by the element).
struct IgtlTool {
    std::string name; ///< printable ASCII, others replaced by '?'
    IgtlPose pose;    ///< when `seen`: finite, a rotation
    /// False when the sender marks the tool invalid, missing or out of view (version-2
    /// metadata: PLUS sends `TransformStatus` INVALID with an identity matrix): not a pose.
    bool seen = true;
    bool outOfVolume = false; ///< not seen, and the sender says it is out of the volume
    std::string status;       ///< not seen: "TransformStatus INVALID", as the metadata says it
};

/// One point of a POINT message (its element's name) or of a POLYDATA (no name), as sent:
/// not checked for being finite (the landmark import says which one is not).
struct IgtlPoint {
    std::string name;
    Eigen::Vector3d positionMm = Eigen::Vector3d::Zero();
};

struct IgtlFrame {
    enum class Outcome {
        Incomplete, ///< not a whole message yet: read more (nothing taken)
        Message,    ///< a whole message, its CRC-64 right (`tools` for a tracking message)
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
    /// Version 2: the key/value pairs after the content, as sent (printable ASCII, others '?').
    std::vector<std::pair<std::string, std::string>> metadata;
    /// TRANSFORM and POSITION: one tool, named by the device; TDATA, QTDATA: one per element.
    std::vector<IgtlTool> tools;
    /// POINT: one per element; POLYDATA: its points, in the order of its first line when it
    /// has one (a curve), else as listed. At most 2^20.
    std::vector<IgtlPoint> points;
    std::string error;          ///< Refused, OutOfStep: one line naming the field and value
};

/// The first message of `bytes`. Header version 1 (OpenIGTLink 1 and 2) or 2 (OpenIGTLink 3:
/// the body is extended header (12 bytes: uint16 its size, uint16 metadata header size,
/// uint32 metadata size, uint32 message id), content, metadata header, metadata). Checks the
/// CRC-64 of the whole body, the version-2 sizes against the body size, and the content of a
/// TRANSFORM (12 finite float32, the rotation orthonormal with determinant +1), a POSITION
/// (12, 24 or 28 bytes; a unit quaternion), a TDATA (70-byte elements: name, type, reserved,
/// a TRANSFORM's 12 float32; a 3-D instrument's position alone) or a QTDATA (50-byte
/// elements: name, type, reserved, position, quaternion). A tool the metadata marks not seen
/// (keys `<name>TransformStatus`, `<name>Status`, `TransformStatus`, `Status`; any value but
/// OK) is kept, unseen, whatever its matrix. POINT (136-byte elements: name, group, RGBA,
/// x y z, diameter, owner) and POLYDATA (its points; the cell arrays' sizes checked against
/// the content) give `points`. Other types are Messages without tools or points.
IgtlFrame parseIgtlFrame(std::string_view bytes);

/// `message` (a whole version-1 message, as libOpenIGTLink 1.11 packs it) in header version 2,
/// as the upstream library (3.x) writes it: extended header (12 bytes, message id), the
/// content, the metadata header and the metadata (US-ASCII) at the end, the CRC-64 over the
/// whole body. Keys longer than 65535 bytes are cut.
std::string igtlVersion2(std::string_view message, const std::vector<std::pair<std::string, std::string>> &metadata,
                         std::uint32_t messageId);

/// OpenIGTLink's CRC-64 (ECMA-182) of `bytes`, as the header carries it.
std::uint64_t igtlCrc64(std::string_view bytes);

/// How far a TRANSFORM's 3×3 may be from a rotation: max |RᵀR − I| and |det R − 1|. A float32
/// rotation is within 1e-6; a shear or a scale of 0.1 % is not.
constexpr double kIgtlRotationTolerance = 1e-3;
/// How far a POSITION's or QTDATA's quaternion may be from unit length; it is normalised. The
/// library's own example servers send norm 0.88, which its QuaternionToMatrix normalises too;
/// noise is far off.
constexpr double kIgtlQuaternionNormTolerance = 0.2;

} // namespace coil::devices
