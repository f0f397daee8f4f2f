// SPDX-License-Identifier: BSD-3-Clause
#include "declaredsizes.h"

#include "core/format.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cstring>
#include <functional>
#include <optional>
#include <string_view>
#include <vector>

namespace coil::anatomy {

namespace {

constexpr std::size_t kChunkBytes = 1 << 20;

/// The chunk a file is read in: 1 MiB, or less for a smaller file.
std::size_t chunkBytes(std::uint64_t fileBytes)
{
    return std::size_t(std::clamp<std::uint64_t>(fileBytes + 1, 4096, kChunkBytes));
}
// Only a line's start can declare anything; the rest of a long (binary) line is skipped.
constexpr std::size_t kLinePrefixBytes = 512;

std::vector<std::string_view> tokens(std::string_view line)
{
    std::vector<std::string_view> out;
    std::size_t i = 0;
    while (i < line.size() && out.size() < 8) {
        while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r'))
            ++i;
        const std::size_t start = i;
        while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r')
            ++i;
        if (i > start)
            out.push_back(line.substr(start, i - start));
    }
    return out;
}

/// A non-negative decimal count; nullopt for anything else (signs, letters, overflow).
std::optional<std::uint64_t> count(std::string_view s)
{
    std::uint64_t value = 0;
    if (s.empty() || s.size() > 19)
        return std::nullopt;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
    if (ec != std::errc() || end != s.data() + s.size())
        return std::nullopt;
    return value;
}

/// Bytes of one binary value of a VTK legacy or PLY type name, at the least; 0 when the
/// name is not a type.
std::uint64_t typeBytes(std::string_view type)
{
    static constexpr std::array<std::pair<std::string_view, std::uint64_t>, 27> kTypes{{
        {"bit", 1}, {"unsigned_char", 1}, {"char", 1}, {"signed_char", 1}, {"uchar", 1}, {"int8", 1},
        {"uint8", 1}, {"short", 2}, {"unsigned_short", 2}, {"ushort", 2}, {"int16", 2}, {"uint16", 2},
        {"int", 4}, {"unsigned_int", 4}, {"uint", 4}, {"int32", 4}, {"uint32", 4}, {"long", 4},
        {"unsigned_long", 4}, {"vtkIdType", 4}, {"float", 4}, {"float32", 4}, {"double", 8},
        {"float64", 8}, {"vtktypeint64", 8}, {"vtktypeuint64", 8}, {"string", 1},
    }};
    for (const auto &[name, bytes] : kTypes)
        if (name == type)
            return bytes;
    return 0;
}

std::string shown(std::string_view line)
{
    std::string out;
    for (const char c : line.substr(0, 60))
        out += (static_cast<unsigned char>(c) >= 0x20 && static_cast<unsigned char>(c) < 0x7f) ? c : '.';
    return line.size() > 60 ? out + "…" : out;
}

/// Calls `onLine(number, first bytes of the line)` for every line of `in`, in bounded memory.
/// `onLine` returns false to stop early.
void forEachLine(std::istream &in, std::uint64_t fileBytes,
                 const std::function<bool(std::uint64_t, std::string_view)> &onLine)
{
    std::vector<char> chunk(chunkBytes(fileBytes));
    std::string line;
    bool truncated = false;
    std::uint64_t number = 1;
    while (in) {
        in.read(chunk.data(), std::streamsize(chunk.size()));
        const auto got = std::size_t(in.gcount());
        std::size_t i = 0;
        while (i < got) {
            const void *nl = std::memchr(chunk.data() + i, '\n', got - i);
            const std::size_t end = nl ? std::size_t(static_cast<const char *>(nl) - chunk.data()) : got;
            if (!truncated) {
                const std::size_t room = kLinePrefixBytes - line.size();
                line.append(chunk.data() + i, std::min(room, end - i));
                truncated = line.size() >= kLinePrefixBytes;
            }
            if (!nl)
                break;
            if (!onLine(number++, line))
                return;
            line.clear();
            truncated = false;
            i = end + 1;
        }
    }
    if (!line.empty())
        onLine(number, line);
}

struct Limits {
    std::uint64_t fileBytes = 0;
    bool ascii = true;
    const std::string &path;

    /// The least a file can spend on `values` values: a digit and a separator each in text,
    /// the type's size in binary.
    std::uint64_t leastBytes(std::uint64_t values, std::uint64_t binaryBytes) const
    {
        return ascii ? (values == 0 ? 0 : 2 * values - 1) : values * std::max<std::uint64_t>(binaryBytes, 1);
    }

    Status check(std::string_view what, std::uint64_t declared, std::uint64_t cap, std::string_view noun,
                 std::uint64_t values,
                 std::uint64_t binaryBytes) const
    {
        if (declared > cap)
            return Error{format("{}: {} declares {}, more than the {} {} CoilPilot reads", path, what, declared, cap,
                                noun)};
        if (values > kMaxDeclaredValues)
            return Error{format("{}: {} declares {} values, more than the {} CoilPilot reads", path, what, values,
                                kMaxDeclaredValues)};
        if (const auto least = leastBytes(values, binaryBytes); least > fileBytes)
            return Error{format("{}: {} declares {} values, which need at least {} bytes, but the file has {}: "
                                "it is truncated or its header is wrong",
                                path, what, values, least, fileBytes)};
        return {};
    }
};

Status checkLegacy(std::istream &in, std::uint64_t fileBytes, const std::string &path)
{
    Limits limits{fileBytes, true, path};
    std::uint64_t attributeTuples = 0; // the count of the last POINT_DATA or CELL_DATA
    Status result;
    forEachLine(in, fileBytes, [&](std::uint64_t number, std::string_view line) {
        const auto t = tokens(line);
        if (t.empty() || number == 2) // line 2 is the file's title: free text
            return true;
        const std::string what = format("line {} ('{}')", number, shown(line));
        auto bad = [&](std::string_view why) {
            result = Error{format("{}: {}: {}", path, what, why)};
            return false;
        };
        const std::string_view key = t[0];
        if (number <= 4 && (key == "BINARY" || key == "ASCII") && t.size() == 1) {
            limits.ascii = key == "ASCII";
            return true;
        }
        auto numberAt = [&](std::size_t i) { return i < t.size() ? count(t[i]) : std::nullopt; };
        auto run = [&](Status s) {
            if (!s)
                result = std::move(s);
            return result.ok();
        };
        if (key == "POINTS") {
            const auto n = numberAt(1);
            if (!n)
                return bad("expected POINTS <count> <type>");
            return run(limits.check(what, *n, kMaxDeclaredPoints, "points", 3 * *n, t.size() > 2 ? typeBytes(t[2]) : 1));
        }
        if (key == "VERTICES" || key == "LINES" || key == "POLYGONS" || key == "TRIANGLE_STRIPS") {
            const auto n = numberAt(1);
            const auto size = numberAt(2);
            if (!n || !size)
                return bad(format("expected {} <cells> <size>", key));
            if (auto s = limits.check(what, *n, kMaxDeclaredCells, "cells", 0, 4); !s)
                return run(std::move(s));
            return run(limits.check(what, *size, kMaxDeclaredCellIds, "cell ids", *size, 4));
        }
        if (key == "POINT_DATA" || key == "CELL_DATA") {
            const auto n = numberAt(1);
            if (!n)
                return bad(format("expected {} <count>", key));
            attributeTuples = *n;
            return run(limits.check(what, *n, key == "POINT_DATA" ? kMaxDeclaredPoints : kMaxDeclaredCells,
                                    key == "POINT_DATA" ? "points" : "cells", 0, 1));
        }
        // Attribute arrays: their length is the last POINT_DATA or CELL_DATA count.
        std::uint64_t components = 0;
        std::uint64_t bytes = 1;
        if (key == "SCALARS" && t.size() >= 3) {
            components = t.size() >= 4 ? numberAt(3).value_or(0) : 1;
            bytes = typeBytes(t[2]);
        } else if ((key == "VECTORS" || key == "NORMALS") && t.size() >= 3) {
            components = 3;
            bytes = typeBytes(t[2]);
        } else if (key == "TENSORS" && t.size() >= 3) {
            components = 9;
            bytes = typeBytes(t[2]);
        } else if (key == "TEXTURE_COORDINATES" && t.size() >= 4) {
            components = numberAt(2).value_or(0);
            bytes = typeBytes(t[3]);
        } else if (key == "COLOR_SCALARS" && t.size() >= 3) {
            components = numberAt(2).value_or(0);
        } else if (key == "LOOKUP_TABLE" && t.size() >= 3) {
            const auto n = numberAt(2);
            if (!n)
                return bad("expected LOOKUP_TABLE <name> <size>");
            return run(limits.check(what, *n, kMaxDeclaredValues, "values", 4 * *n, 1));
        } else if (t.size() == 4 && typeBytes(t[3]) > 0 && count(t[1]) && count(t[2])) {
            // A FIELD's array: <name> <components> <tuples> <type>.
            const auto c = *count(t[1]);
            const auto n = *count(t[2]);
            if (c > 0 && n > kMaxDeclaredValues / c)
                return bad(format("declares {} × {} values, more than the {} CoilPilot reads", c, n,
                                  kMaxDeclaredValues));
            return run(limits.check(what, n, kMaxDeclaredValues, "values", c * n, typeBytes(t[3])));
        } else {
            return true;
        }
        if (components == 0 || components > 16)
            return bad(format("expected 1 to 16 components"));
        return run(limits.check(what, attributeTuples, kMaxDeclaredValues, "values", components * attributeTuples, bytes));
    });
    return result;
}

Status checkPly(std::istream &in, std::uint64_t fileBytes, const std::string &path)
{
    Limits limits{fileBytes, true, path};
    struct Element {
        std::string name;
        std::uint64_t count = 0;
        std::uint64_t properties = 0;
        std::uint64_t leastBytes = 0; ///< of one element in binary
        std::uint64_t line = 0;
    };
    std::vector<Element> elements;
    Status result;
    bool ended = false;
    forEachLine(in, fileBytes, [&](std::uint64_t number, std::string_view line) {
        const auto t = tokens(line);
        if (number > 10000)
            return false; // a header of 10 000 lines is not a PLY header
        if (t.empty())
            return true;
        if (t[0] == "end_header") {
            ended = true;
            return false;
        }
        if (t[0] == "format" && t.size() >= 2) {
            limits.ascii = t[1] == "ascii";
        } else if (t[0] == "element") {
            const auto n = t.size() >= 3 ? count(t[2]) : std::nullopt;
            if (!n) {
                result = Error{format("{}: line {} ('{}'): expected element <name> <count>", path, number, shown(line))};
                return false;
            }
            elements.push_back({std::string(t[1]), *n, 0, 0, number});
        } else if (t[0] == "property" && !elements.empty()) {
            auto &e = elements.back();
            ++e.properties;
            // A list spends at least its count; a scalar its type.
            e.leastBytes += t.size() >= 2 && t[1] == "list" ? (t.size() >= 3 ? typeBytes(t[2]) : 1)
                                                            : (t.size() >= 2 ? typeBytes(t[1]) : 1);
        }
        return true;
    });
    if (!result)
        return result;
    if (!ended)
        return Error{path + ": the PLY header has no end_header"};
    for (const auto &e : elements) {
        const std::uint64_t cap = e.name == "vertex" ? kMaxDeclaredPoints
                                  : e.name == "face" ? kMaxDeclaredCells
                                                     : kMaxDeclaredValues;
        const std::uint64_t perElement = std::max<std::uint64_t>(e.properties, 1);
        if (e.count > kMaxDeclaredValues / perElement)
            return Error{format("{}: line {} (element {} {}): more than the {} values CoilPilot reads", path, e.line,
                                e.name, e.count, kMaxDeclaredValues)};
        const std::uint64_t values = e.count * perElement;
        const std::uint64_t least = limits.ascii ? limits.leastBytes(values, 1)
                                                 : e.count * std::max<std::uint64_t>(e.leastBytes, 1);
        if (auto s = limits.check(format("line {} (element {} {})", e.line, e.name, e.count), e.count, cap,
                                  e.name == "vertex" ? "vertices" : e.name == "face" ? "faces" : "values", values, 1);
            !s)
            return s;
        if (least > fileBytes)
            return Error{format("{}: line {} (element {} {}) needs at least {} bytes, but the file has {}: it is "
                                "truncated or its header is wrong",
                                path, e.line, e.name, e.count, least, fileBytes)};
    }
    return {};
}

Status checkXml(std::istream &in, std::uint64_t fileBytes, const std::string &path)
{
    // The counts are attributes of <Piece> and <DataArray>; raw appended data follows
    // <AppendedData> and is not looked at. A compressed file may hold far more values than
    // bytes (zlib reaches about 1000:1), so only the caps apply to it.
    constexpr std::string_view kAttribute = "NumberOf";
    constexpr std::size_t kCarry = 96;
    std::uint64_t points = 0, cells = 0, components = 1;
    bool compressed = false;
    bool first = true;
    std::string buffer;
    std::vector<char> chunk(chunkBytes(fileBytes));
    while (in) {
        in.read(chunk.data(), std::streamsize(chunk.size()));
        buffer.append(chunk.data(), std::size_t(in.gcount()));
        if (first) {
            compressed = buffer.substr(0, 4096).find("compressor=") != std::string::npos;
            first = false;
        }
        const bool atEnd = !in;
        const auto appended = buffer.find("<AppendedData");
        const std::size_t limit = appended != std::string::npos ? appended
                                  : atEnd                       ? buffer.size()
                                                                : buffer.size() - std::min(buffer.size(), kCarry);
        for (auto at = buffer.find(kAttribute); at != std::string::npos && at < limit;
             at = buffer.find(kAttribute, at + 1)) {
            const auto quote = buffer.find("=\"", at);
            const auto name = std::string_view(buffer).substr(at, quote == std::string::npos ? 0 : quote - at);
            if (name != "NumberOfPoints" && name != "NumberOfVerts" && name != "NumberOfLines"
                && name != "NumberOfStrips" && name != "NumberOfPolys" && name != "NumberOfCells"
                && name != "NumberOfComponents" && name != "NumberOfTuples")
                continue;
            const auto close = buffer.find('"', quote + 2);
            const auto text = std::string_view(buffer).substr(quote + 2, close == std::string::npos ? 0 : close - quote - 2);
            const auto n = count(text);
            if (!n)
                return Error{format("{}: {}=\"{}\" is not a count", path, name, shown(text))};
            if (name == "NumberOfPoints")
                points += *n;
            else if (name == "NumberOfComponents")
                components = std::max(components, *n);
            else if (name == "NumberOfTuples") {
                if (*n > kMaxDeclaredValues)
                    return Error{format("{}: {}=\"{}\" is more than the {} values CoilPilot reads", path, name, *n,
                                        kMaxDeclaredValues)};
            } else
                cells += *n;
            if (points > kMaxDeclaredPoints)
                return Error{format("{}: NumberOfPoints=\"{}\" is more than the {} points CoilPilot reads", path,
                                    points, kMaxDeclaredPoints)};
            if (cells > kMaxDeclaredCells)
                return Error{format("{}: {}=\"{}\" makes more than the {} cells CoilPilot reads", path, name, cells,
                                    kMaxDeclaredCells)};
            if (components > 1024 || std::max(points, cells) * components > kMaxDeclaredValues)
                return Error{format("{}: NumberOfComponents=\"{}\" makes more than the {} values CoilPilot reads",
                                    path, components, kMaxDeclaredValues)};
        }
        if (appended != std::string::npos)
            break;
        buffer.erase(0, limit);
    }
    // Uncompressed, each point takes at least three bytes and each cell two.
    if (!compressed && (3 * points > fileBytes || 2 * cells > fileBytes))
        return Error{format("{}: declares {} points and {} cells, more than its {} bytes can hold: it is truncated "
                            "or its header is wrong",
                            path, points, cells, fileBytes)};
    return {};
}

} // namespace

Status checkDeclaredSizes(std::istream &in, std::uint64_t fileBytes, DeclaringFormat format, const std::string &path)
{
    switch (format) {
    case DeclaringFormat::VtkXml: return checkXml(in, fileBytes, path);
    case DeclaringFormat::VtkLegacy: return checkLegacy(in, fileBytes, path);
    case DeclaringFormat::Ply: return checkPly(in, fileBytes, path);
    }
    return {};
}

} // namespace coil::anatomy
