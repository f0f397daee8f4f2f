// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "devices/devicetypes.h"

#include "core/result.h"

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace coil::devices::pump {

/// The pump controller's line protocol (protocols/pump-controller.md), both directions:
/// the console's driver writes commands and reads reports, the firmware emulator the
/// other way round. ASCII lines ending in '\n'; the codec never sees the '\n'.

/// The longest line either side accepts; a longer one is garbage (counted, dropped).
constexpr std::size_t kMaxLineBytes = 160;
/// The readings a telemetry line may carry: gauge pressure from a vacuum to ten bar, and
/// volumes within a litre. Beyond them a line is garbled, and refused as such.
constexpr double kMinPlausibleKPa = -110.0;
constexpr double kMaxPlausibleKPa = 1000.0;
constexpr double kMaxPlausibleVolumeUl = 1e6;
/// The firmware's ceiling: set points above it are refused with ERR.
constexpr double kCeilingKPa = 100.0;

/// `TEL,<ms>,p1,p2,p3,sp1,sp2,sp3,v1,v2,v3,<state>`
struct Telemetry {
    std::uint32_t controllerMs = 0;
    std::array<ChamberReading, 3> chambers{};
    PumpState state = PumpState::Idle;
};

/// What one line from the controller says.
struct Report {
    enum class Kind { Identity, Telemetry, Ack, Error, Event };
    Kind kind = Kind::Telemetry;
    Telemetry telemetry;       ///< Kind::Telemetry
    std::string word;          ///< Identity: the firmware version; Ack: the command; Error: the code; Event: the kind
    std::string detail;        ///< Identity: the channel count; Error: the text; Event: the detail
};

/// Reads one controller line. An error says what is wrong with it ("TEL has 9 fields, not
/// 12", "p2 is 'x1', not a number"), for the link's error count and log.
Result<Report> parseReport(std::string_view line);

/// Writes a telemetry line, as the firmware does (for the emulator).
std::string formatTelemetry(const Telemetry &t);

/// The host's commands.
struct Command {
    enum class Kind { Hello, Setpoint, Enable, Pid, Rate, Heartbeat, Vent, EStop, Clear };
    Kind kind = Kind::Hello;
    int channel = 0;        ///< Setpoint, Enable, Pid: 1–3
    double value = 0.0;     ///< Setpoint: kPa; Enable: 0 or 1; Rate: Hz
    double gains[3] = {};   ///< Pid: kp ki kd
    std::uint32_t sequence = 0; ///< Heartbeat
};

std::string formatCommand(const Command &c);
/// Reads one host line (for the emulator); errors say why, as the firmware's ERR does.
Result<Command> parseCommand(std::string_view line);

/// "IDLE", "RUN" or "FAULT" (core's toString) back to the state.
std::optional<PumpState> pumpStateFrom(std::string_view word);

} // namespace coil::devices::pump
