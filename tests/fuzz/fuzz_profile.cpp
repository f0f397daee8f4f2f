// SPDX-License-Identifier: BSD-3-Clause
#include "devices/benchprofile.h"

#include <QByteArray>

#include <cstddef>
#include <cstdint>

using namespace coil::devices;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    const QByteArray json(reinterpret_cast<const char *>(data), qsizetype(size));
    auto profile = parseBenchProfile(json, "fuzz.json");
    if (!profile.ok()) {
        // Whatever comes in: one bounded line that names the file.
        const std::string &e = profile.error();
        if (e.rfind("fuzz.json: ", 0) != 0 || e.size() > 600 || e.find('\n') != std::string::npos)
            __builtin_trap();
        return 0;
    }
    // A profile that reads keeps the safety rules: the ceiling, two sensors, the devices
    // the loop needs.
    const BenchProfile &p = profile.value();
    if (!(p.limits.maxPressureKPa >= 1.0 && p.limits.maxPressureKPa <= 100.0)
        || p.balloon.maxPressureKPa != p.limits.maxPressureKPa || p.tipTool == p.referenceTool
        || !p.devices.contains("pressure") || !p.devices.contains("tracker") || p.source != "fuzz.json")
        __builtin_trap();
    return 0;
}
