// SPDX-License-Identifier: BSD-3-Clause
#include "pumpprotocol.h"

#include "core/format.h"

#include <charconv>
#include <cmath>
#include <tuple>
#include <vector>

namespace coil::devices::pump {

namespace {

std::vector<std::string_view> split(std::string_view line, char separator)
{
    std::vector<std::string_view> out;
    std::size_t start = 0;
    while (true) {
        const std::size_t at = line.find(separator, start);
        out.push_back(line.substr(start, at == std::string_view::npos ? std::string_view::npos : at - start));
        if (at == std::string_view::npos)
            return out;
        start = at + 1;
    }
}

std::vector<std::string_view> words(std::string_view line)
{
    std::vector<std::string_view> out;
    for (std::string_view w : split(line, ' '))
        if (!w.empty())
            out.push_back(w);
    return out;
}

template <typename T>
std::optional<T> number(std::string_view text)
{
    T value{};
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (error != std::errc() || end != text.data() + text.size())
        return std::nullopt;
    if constexpr (std::is_floating_point_v<T>) {
        if (!std::isfinite(value))
            return std::nullopt;
    }
    return value;
}

Error notANumber(std::string_view field, std::string_view text)
{
    return Error{format("{} is {}, not a number", field, quote(text, '\''))};
}

/// A number with `decimals` places, whatever the process's C locale (QCoreApplication sets
/// it from the environment: printf would write "1,50" under LANG=de_DE on the wire).
std::string fixed(double v, int decimals)
{
    // Room for the largest double in fixed notation (309 digits) and its decimals: a smaller
    // buffer made to_chars fail, and a finite value went on the wire as "nan".
    char buffer[400];
    const auto [end, error] = std::to_chars(buffer, buffer + sizeof buffer, v, std::chars_format::fixed, decimals);
    return error == std::errc() ? std::string(buffer, end) : std::string("nan");
}

} // namespace

std::optional<PumpState> pumpStateFrom(std::string_view word)
{
    for (PumpState s : {PumpState::Idle, PumpState::Run, PumpState::Fault})
        if (word == toString(s))
            return s;
    return std::nullopt;
}

Result<Report> parseReport(std::string_view line)
{
    if (!line.empty() && line.back() == '\r')
        line.remove_suffix(1);
    if (line.size() > kMaxLineBytes)
        return Error{format("a line of {} bytes (at most {})", line.size(), kMaxLineBytes)};
    Report r;
    if (line.starts_with("TEL,")) {
        const auto f = split(line, ',');
        if (f.size() != 12)
            return Error{format("TEL has {} fields, not 12", f.size())};
        const auto ms = number<std::uint32_t>(f[1]);
        if (!ms)
            return notANumber("the time", f[1]);
        r.telemetry.controllerMs = *ms;
        static constexpr const char *names[3][3] = {{"p1", "p2", "p3"}, {"sp1", "sp2", "sp3"}, {"v1", "v2", "v3"}};
        for (int group = 0; group < 3; ++group) {
            for (int ch = 0; ch < 3; ++ch) {
                const std::string_view text = f[std::size_t(2 + 3 * group + ch)];
                const auto v = number<double>(text);
                if (!v)
                    return notANumber(names[group][ch], text);
                // A reading no syringe pump's sensor gives is a garbled line, not a pressure.
                const auto [low, high, unit] = group == 2 ? std::tuple(-kMaxPlausibleVolumeUl, kMaxPlausibleVolumeUl, "µL")
                                                          : std::tuple(kMinPlausibleKPa, kMaxPlausibleKPa, "kPa");
                if (!(*v >= low && *v <= high))
                    return Error{format("{} is {} {}, beyond any reading ({} to {} {})", names[group][ch],
                                        quote(text, '\''), unit, low, high, unit)};
                ChamberReading &c = r.telemetry.chambers[std::size_t(ch)];
                (group == 0 ? c.measuredKPa : group == 1 ? c.setpointKPa : c.volumeUl) = *v;
            }
        }
        const auto state = pumpStateFrom(f[11]);
        if (!state)
            return Error{format("the state is {}, not IDLE, RUN or FAULT", quote(f[11], '\''))};
        r.telemetry.state = *state;
        return r;
    }
    const auto w = words(line);
    if (w.empty())
        return Error{"an empty line"};
    const auto rest = [&](std::size_t from) {
        std::string out;
        for (std::size_t i = from; i < w.size(); ++i)
            out += (out.empty() ? "" : " ") + std::string(w[i]);
        return out;
    };
    if (w[0] == "ID") {
        if (w.size() != 4 || w[1] != "coilpump")
            return Error{format("{} is not a coilpump identity (ID coilpump <version> <channels>)", quote(line, '\''))};
        r.kind = Report::Kind::Identity;
        r.word = std::string(w[2]);
        r.detail = std::string(w[3]);
        return r;
    }
    if (w[0] == "ACK" && w.size() >= 2) {
        r.kind = Report::Kind::Ack;
        r.word = std::string(w[1]);
        r.detail = rest(2);
        return r;
    }
    if (w[0] == "ERR" && w.size() >= 2) {
        r.kind = Report::Kind::Error;
        r.word = std::string(w[1]);
        r.detail = rest(2);
        return r;
    }
    if (w[0] == "EVT" && w.size() >= 2) {
        r.kind = Report::Kind::Event;
        r.word = std::string(w[1]);
        r.detail = rest(2);
        return r;
    }
    return Error{format("{} is not a controller report", quote(line, '\''))};
}

std::string formatTelemetry(const Telemetry &t)
{
    std::string out = "TEL," + std::to_string(t.controllerMs);
    for (const auto &c : t.chambers)
        out += "," + fixed(c.measuredKPa, 2);
    for (const auto &c : t.chambers)
        out += "," + fixed(c.setpointKPa, 2);
    for (const auto &c : t.chambers)
        out += "," + fixed(c.volumeUl, 1);
    return out + "," + toString(t.state);
}

std::string formatCommand(const Command &c)
{
    using K = Command::Kind;
    switch (c.kind) {
    case K::Hello: return "HELLO";
    case K::Setpoint: return format("SP {} ", c.channel) + fixed(c.value, 3);
    case K::Enable: return format("EN {} {}", c.channel, c.value != 0.0 ? 1 : 0);
    case K::Pid:
        return format("PID {} ", c.channel) + fixed(c.gains[0], 4) + " " + fixed(c.gains[1], 4) + " " + fixed(c.gains[2], 4);
    case K::Rate: return format("RATE {}", std::lround(c.value));
    case K::Heartbeat: return format("HB {}", c.sequence);
    case K::Vent: return "VENT";
    case K::EStop: return "ESTOP";
    case K::Clear: return "CLEAR";
    }
    return {};
}

Result<Command> parseCommand(std::string_view line)
{
    if (!line.empty() && line.back() == '\r')
        line.remove_suffix(1);
    const auto w = words(line);
    if (w.empty())
        return Error{"empty"};
    using K = Command::Kind;
    Command c;
    const auto channel = [&](std::size_t i) -> Status {
        const auto ch = number<int>(w[i]);
        if (!ch || *ch < 1 || *ch > 3)
            return Error{format("channel {} is not 1, 2 or 3", quote(w[i], '\''))};
        c.channel = *ch;
        return {};
    };
    const auto arity = [&](std::size_t n) -> Status {
        if (w.size() != n)
            return Error{format("{} takes {} arguments, not {}", w[0], n - 1, w.size() - 1)};
        return {};
    };
    const std::string_view verb = w[0];
    if (verb == "HELLO" || verb == "VENT" || verb == "ESTOP" || verb == "CLEAR") {
        if (Status s = arity(1); !s)
            return Error{s.error()};
        c.kind = verb == "HELLO" ? K::Hello : verb == "VENT" ? K::Vent : verb == "ESTOP" ? K::EStop : K::Clear;
        return c;
    }
    if (verb == "SP" || verb == "EN") {
        if (Status s = arity(3); !s)
            return Error{s.error()};
        if (Status s = channel(1); !s)
            return Error{s.error()};
        const auto v = number<double>(w[2]);
        if (!v)
            return notANumber(verb == "SP" ? "the set point" : "the enable flag", w[2]);
        c.kind = verb == "SP" ? K::Setpoint : K::Enable;
        c.value = *v;
        return c;
    }
    if (verb == "PID") {
        if (Status s = arity(5); !s)
            return Error{s.error()};
        if (Status s = channel(1); !s)
            return Error{s.error()};
        for (int i = 0; i < 3; ++i) {
            const auto g = number<double>(w[std::size_t(2 + i)]);
            if (!g)
                return notANumber("a gain", w[std::size_t(2 + i)]);
            c.gains[i] = *g;
        }
        c.kind = K::Pid;
        return c;
    }
    if (verb == "RATE" || verb == "HB") {
        if (Status s = arity(2); !s)
            return Error{s.error()};
        const auto v = number<std::uint32_t>(w[1]);
        if (!v)
            return notANumber(verb == "RATE" ? "the rate" : "the sequence", w[1]);
        c.kind = verb == "RATE" ? K::Rate : K::Heartbeat;
        c.value = double(*v);
        c.sequence = *v;
        return c;
    }
    return Error{format("{} is not a command", quote(verb, '\''))};
}

} // namespace coil::devices::pump
