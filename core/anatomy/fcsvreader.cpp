// SPDX-License-Identifier: BSD-3-Clause
// 3D Slicer's fiducial CSV, versions 4.x and 5.x.

#include "filebytes.h"
#include "landmarkreader.h"

#include "core/format.h"
#include "core/textencoding.h"

#include <charconv>
#include <cmath>

namespace coil::anatomy {

namespace {

std::string_view trim(std::string_view s)
{
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t'))
        s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
        s.remove_suffix(1);
    return s;
}

/// Splits one row as Slicer writes and reads it: a field that starts with a quote runs to
/// the closing quote, and a doubled quote inside stands for one.
std::vector<std::string> splitRow(std::string_view row)
{
    std::vector<std::string> fields;
    std::string field;
    enum { Plain, Quoted, QuoteInQuoted } state = Plain;
    for (const char c : row) {
        switch (state) {
        case Plain:
            if (c == ',') {
                fields.push_back(std::move(field));
                field.clear();
            } else if (c == '"' && field.empty()) {
                state = Quoted;
            } else {
                field += c;
            }
            break;
        case Quoted:
            if (c == '"')
                state = QuoteInQuoted;
            else
                field += c;
            break;
        case QuoteInQuoted:
            if (c == ',') {
                fields.push_back(std::move(field));
                field.clear();
                state = Plain;
            } else if (c == '"') {
                field += '"';
                state = Quoted;
            } else {
                field += c;
                state = Plain;
            }
            break;
        }
    }
    fields.push_back(std::move(field));
    return fields;
}

bool parseDouble(std::string_view text, double &value)
{
    text = trim(text);
    if (!text.empty() && text.front() == '+')
        text.remove_prefix(1);
    if (text.empty())
        return false;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    return ec == std::errc() && end == text.data() + text.size() && std::isfinite(value);
}

std::string shown(std::string_view field)
{
    return quote(trim(field), '\'');
}

} // namespace

bool FcsvReader::canRead(const std::string &path) const
{
    return lowerExtension(path) == ".fcsv";
}

Result<LandmarkSet> FcsvReader::read(const std::string &path) const
{
    auto text = readFileBytes(path, kMaxLandmarkFileBytes);
    if (!text)
        return Error{text.error()};
    return parse(text.value(), path);
}

Result<LandmarkSet> FcsvReader::parse(std::string_view text, const std::string &source)
{
    auto fail = [&](int line, const std::string &what) {
        return Error{line > 0 ? format("{}: line {}: {}", source, line, what) : source + ": " + what};
    };
    if (auto wide = wideTextProblem(text))
        return fail(0, *wide);
    if (text.find('\0') != std::string_view::npos)
        return fail(0, "is a binary file, not a 3D Slicer .fcsv");
    if (text.substr(0, 3) == "\xEF\xBB\xBF")
        text.remove_prefix(3);

    LandmarkSet set;
    set.formatName = "3D Slicer fiducials (.fcsv)";
    set.curveType = "Fiducial";
    // Slicer before 4.11 wrote RAS and, before 4.6, did not say so.
    set.source = {CoordinateSystem::RAS, false};
    std::string version;
    std::size_t xColumn = 1, labelColumn = 11; // Slicer's fixed columns, unless a columns line says

    int lineNumber = 0, coordinateLine = 0;
    while (!text.empty()) {
        const auto newline = text.find('\n');
        const std::string_view raw = text.substr(0, newline);
        text.remove_prefix(newline == std::string_view::npos ? text.size() : newline + 1);
        ++lineNumber;
        const std::string_view line = trim(raw);
        if (line.empty())
            continue;
        if (line.front() == '#') {
            const std::string_view body = trim(line.substr(1));
            const auto eq = body.find('=');
            if (eq == std::string_view::npos)
                continue; // a free comment
            const std::string_view key = trim(body.substr(0, eq));
            const std::string_view value = trim(body.substr(eq + 1));
            if (key == "Markups fiducial file version") {
                version = std::string(value);
                if (!(version.starts_with("4.") || version.starts_with("5.")))
                    return fail(lineNumber, format("file version {} is not one this reader knows (4.x or 5.x)",
                                                   shown(value)));
            } else if (key == "CoordinateSystem") {
                std::optional<CoordinateSystem> stated = value == "0"   ? std::optional(CoordinateSystem::RAS)
                                                         : value == "1" ? std::optional(CoordinateSystem::LPS)
                                                                        : parseCoordinateSystem(value);
                if (!stated)
                    return fail(lineNumber, format("CoordinateSystem is {}; expected RAS, LPS, 0 or 1", shown(value)));
                // Two lines that disagree: one of them was edited by hand, and which is not known.
                if (coordinateLine > 0 && *stated != set.source.system)
                    return fail(lineNumber, format("CoordinateSystem is {} here and {} on line {}: which one the points "
                                                   "are in is not clear",
                                                   toString(*stated), toString(set.source.system), coordinateLine));
                set.source = {*stated, true};
                coordinateLine = lineNumber;
            } else if (key == "columns") {
                const auto names = splitRow(value);
                xColumn = names.size();
                labelColumn = std::string::npos;
                for (std::size_t i = 0; i < names.size(); ++i) {
                    const auto name = trim(names[i]);
                    if (name == "x" && xColumn == names.size())
                        xColumn = i;
                    if (name == "label")
                        labelColumn = i;
                }
                if (xColumn + 2 >= names.size() || trim(names[xColumn + 1]) != "y" || trim(names[xColumn + 2]) != "z")
                    return fail(lineNumber, "the columns line has no x,y,z columns");
            }
            continue;
        }
        if (version.empty())
            return fail(lineNumber, "a point comes before the \"# Markups fiducial file version\" line: "
                                    "not a 3D Slicer .fcsv");
        if (set.pointsLpsMm.size() == kMaxLandmarks)
            return fail(lineNumber, format("more than {} points: not a set of landmarks", kMaxLandmarks));
        const auto fields = splitRow(line);
        if (fields.size() < xColumn + 3)
            return fail(lineNumber, format("has {} fields; a point needs x, y and z in columns {} to {}", fields.size(),
                                           xColumn + 1, xColumn + 3));
        Eigen::Vector3d p;
        static constexpr const char *kAxis[] = {"x", "y", "z"};
        for (int axis = 0; axis < 3; ++axis)
            if (!parseDouble(fields[xColumn + std::size_t(axis)], p[axis]))
                return fail(lineNumber, format("{} is {}, not a number", kAxis[axis],
                                               shown(fields[xColumn + std::size_t(axis)])));
        set.pointsLpsMm.push_back(p);
        set.labels.push_back(labelColumn < fields.size() ? printableLine(fields[labelColumn]) : std::string());
    }
    if (version.empty())
        return fail(0, "has no \"# Markups fiducial file version\" line: not a 3D Slicer .fcsv");
    // The convention may be stated after the points in a hand-edited file; apply it last.
    for (auto &p : set.pointsLpsMm)
        p = toLps(p, set.source.system);
    if (set.pointsLpsMm.size() < 3)
        return fail(0, format("has {} points; at least 3 are needed", set.pointsLpsMm.size()));
    if (auto ok = checkLandmarkSet(set, source); !ok)
        return Error{ok.error()};
    return set;
}

} // namespace coil::anatomy
