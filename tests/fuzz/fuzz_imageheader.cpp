// SPDX-License-Identifier: BSD-3-Clause
// The photo header check in front of OpenCV's decoders: whatever the bytes, an error naming
// the file, or a size within the cap.
#include "core/vision/imageheader.h"

#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    const std::string_view bytes(reinterpret_cast<const char *>(data), size);
    const auto header = coil::vision::readImageHeader(bytes, "fuzz.png");
    if (!header.ok() && header.error().rfind("fuzz.png: ", 0) != 0)
        __builtin_trap();
    if (header.ok()
        && (header.value().width == 0 || header.value().height == 0
            || header.value().width * header.value().height > coil::vision::kMaxPhotoPixels))
        __builtin_trap();
    return 0;
}
