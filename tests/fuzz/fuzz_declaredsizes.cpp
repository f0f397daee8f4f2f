// SPDX-License-Identifier: BSD-3-Clause
// The guard in front of VTK's legacy, XML and PLY readers: whatever the bytes, an answer
// (no crash, no hang, bounded memory), and an error that names the file.
#include "core/anatomy/declaredsizes.h"

#include <cstddef>
#include <cstdint>
#include <sstream>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    using coil::anatomy::DeclaringFormat;
    const std::string bytes(reinterpret_cast<const char *>(data), size);
    for (const auto format : {DeclaringFormat::VtkLegacy, DeclaringFormat::VtkXml, DeclaringFormat::Ply}) {
        std::istringstream in(bytes);
        const auto status = coil::anatomy::checkDeclaredSizes(in, size, format, "fuzz.vtk");
        if (!status.ok() && status.error().rfind("fuzz.vtk: ", 0) != 0)
            __builtin_trap();
    }
    return 0;
}
