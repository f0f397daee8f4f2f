// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// What a photo file declares, read before OpenCV decodes it: a 950 KB PNG can declare
// 30000 × 30000 pixels and make the decoder allocate 2.7 GB, and a JPEG cut short decodes
// "successfully" with its lower part grey (libjpeg only warns). OpenCV-free, so it can be
// fuzzed.

#include "core/result.h"

#include <cstdint>
#include <string>
#include <string_view>

namespace coil::vision {

/// A 12 MP camera is the usual; 64 MP covers any camera a lab mounts over a plate, and keeps
/// the measurement's peak memory under 1 GB.
inline constexpr std::uint64_t kMaxPhotoPixels = 64'000'000;
/// The least side of a plate photo: the marker and the anchors need some pixels each.
inline constexpr std::uint64_t kMinPhotoSidePx = 200;

struct ImageHeader {
    std::string formatName; ///< "PNG", "JPEG", "TIFF", "BMP", "PNM", "WebP"
    std::uint64_t width = 0;
    std::uint64_t height = 0;
};

/// Reads the size a photo file declares: PNG, JPEG (which must also be complete: its
/// markers are walked to the end-of-image marker), TIFF, BMP, PNM and WebP. Refuses other
/// formats, a side under kMinPhotoSidePx, or more than kMaxPhotoPixels. `bytes` is the whole file;
/// errors name `path`.
Result<ImageHeader> readImageHeader(std::string_view bytes, const std::string &path);

} // namespace coil::vision
