// SPDX-License-Identifier: BSD-3-Clause
#include "devices/serial/pumpprotocol.h"

#include <cmath>
#include <cstddef>
#include <cstdint>

using namespace coil::devices::pump;

namespace {

// Every refusal says why, in one bounded line (it is logged for each garbled line).
void checkRefusal(const std::string &error)
{
    if (error.empty() || error.size() > 400 || error.find('\n') != std::string::npos)
        __builtin_trap();
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    const std::string_view line(reinterpret_cast<const char *>(data), size);

    // The console's side: a controller report.
    auto report = parseReport(line);
    if (!report.ok()) {
        checkRefusal(report.error());
    } else if (report.value().kind == Report::Kind::Telemetry) {
        const Telemetry &t = report.value().telemetry;
        for (const auto &c : t.chambers)
            if (!std::isfinite(c.measuredKPa) || !std::isfinite(c.setpointKPa) || !std::isfinite(c.volumeUl))
                __builtin_trap();
        // What the emulator writes, the driver reads back (when it fits a line: a reading of
        // 1e150 kPa, fine in "1e150", takes 150 digits in the wire's fixed notation).
        const std::string written = formatTelemetry(t);
        auto again = parseReport(written);
        if (written.size() <= kMaxLineBytes && !again.ok())
            __builtin_trap();
        if (again.ok()
            && (again.value().kind != Report::Kind::Telemetry
                || again.value().telemetry.state != t.state || again.value().telemetry.controllerMs != t.controllerMs))
            __builtin_trap();
    }

    // The emulator's side: a host command. One the codec reads, it writes back as it read it.
    auto command = parseCommand(line);
    if (!command.ok()) {
        checkRefusal(command.error());
    } else {
        auto again = parseCommand(formatCommand(command.value()));
        if (!again.ok() || again.value().kind != command.value().kind
            || again.value().channel != command.value().channel)
            __builtin_trap();
    }
    return 0;
}
