// SPDX-License-Identifier: BSD-3-Clause
// 3D Slicer's markups JSON, as Slicer 4.11 to 5.x writes it (markups-schema-v1.0.x).

#include "filebytes.h"
#include "landmarkreader.h"

#include "core/textencoding.h"
#include "core/format.h"
#include "core/json.h"

#include <algorithm>
#include <cmath>

namespace coil::anatomy {

namespace {

using json::Value;

constexpr std::string_view kSchemaStem = "markups-schema-v1.0.";

/// "markups[0].controlPoints[3].position" (line 40): the place a message points at.
std::string where(const std::string &path, const Value &value)
{
    return format("{} (line {})", path, value.line());
}

Result<double> unitToMm(const Value &units, const std::string &path)
{
    auto scaleOf = [](const std::string &unit) -> double {
        if (unit == "mm")
            return 1.0;
        if (unit == "um" || unit == "\xC2\xB5m")
            return 1e-3;
        if (unit == "cm")
            return 10.0;
        if (unit == "m")
            return 1000.0;
        return 0.0;
    };
    if (units.isString()) {
        const double scale = scaleOf(units.string());
        if (scale == 0.0)
            return Error{format("{} is {}; expected a length unit: mm, um, cm or m",
                                where(path, units), quote(units.string()))};
        return scale;
    }
    if (units.isArray()) {
        const auto &items = units.array();
        if (items.size() != 3)
            return Error{format("{} has {} entries; expected one unit per axis (3)",
                                where(path, units), items.size())};
        double scale = 0.0;
        for (std::size_t i = 0; i < 3; ++i) {
            if (!items[i].isString() || scaleOf(items[i].string()) == 0.0)
                return Error{format("{}[{}] is not a length unit (mm, um, cm or m)",
                                    where(path, units), i)};
            const double s = scaleOf(items[i].string());
            if (i > 0 && s != scale)
                return Error{format("{} mixes units across axes; expected one length unit",
                                    where(path, units))};
            scale = s;
        }
        return scale;
    }
    return Error{format("{} is {}; expected \"mm\" or [\"mm\", \"mm\", \"mm\"]", where(path, units),
                        json::typeName(units.type()))};
}

bool isSupportedType(const std::string &type)
{
    return type == "ClosedCurve" || type == "Curve" || type == "Fiducial" || type == "PointList";
}

} // namespace

bool MarkupsJsonReader::canRead(const std::string &path) const
{
    const std::string ext = lowerExtension(path);
    return ext == ".mrk.json" || ext == ".json";
}

Result<LandmarkSet> MarkupsJsonReader::read(const std::string &path) const
{
    auto text = readFileBytes(path, kMaxLandmarkFileBytes);
    if (!text)
        return Error{text.error()};
    return parse(text.value(), path);
}

Result<LandmarkSet> MarkupsJsonReader::parse(std::string_view text, const std::string &source)
{
    auto fail = [&](const std::string &what) { return Error{source + ": " + what}; };
    if (auto wide = wideTextProblem(text))
        return fail(*wide);
    if (text.find('\0') != std::string_view::npos)
        return fail("is a binary file, not 3D Slicer markups JSON");
    auto document = json::parse(text);
    if (!document)
        return fail("not valid JSON: " + document.error());
    const Value &root = document.value();
    if (!root.isObject())
        return fail(format("the document is {}; 3D Slicer markups are an object", json::typeName(root.type())));

    const Value *schema = root.find("@schema");
    if (!schema || !schema->isString())
        return fail("has no \"@schema\" string: not a 3D Slicer markups file");
    if (schema->string().find(kSchemaStem) == std::string::npos)
        return fail(format("{} is {}; this reader takes markups schema 1.0.x", where("@schema", *schema),
                           quote(schema->string())));

    const Value *markups = root.find("markups");
    if (!markups || !markups->isArray())
        return fail("has no \"markups\" array");
    if (markups->array().empty())
        return fail(where("markups", *markups) + " is empty");

    // The annulus is the file's closed curve; without one, its open curve; without either,
    // its point list. Two of the best kind are two annuli, or an annulus and something
    // else, and which is which is not for a reader to guess. Other markups (lines, planes,
    // registration fiducials beside a curve) are named in a warning.
    LandmarkSet set;
    set.formatName = "3D Slicer markups (.mrk.json)";
    auto rank = [](const std::string &type) {
        return type == "ClosedCurve" ? 3 : type == "Curve" ? 2 : isSupportedType(type) ? 1 : 0;
    };
    int chosen = -1, best = 0;
    std::vector<int> ofBest;
    for (std::size_t m = 0; m < markups->array().size(); ++m) {
        const Value &markup = markups->array()[m];
        const std::string path = format("markups[{}]", m);
        if (!markup.isObject())
            return fail(format("{} is {}; expected an object", where(path, markup), json::typeName(markup.type())));
        const Value *type = markup.find("type");
        if (!type || !type->isString())
            return fail(where(path, markup) + " has no \"type\" string");
        const int r = rank(type->string());
        if (r > best) {
            best = r;
            chosen = int(m);
            ofBest.clear();
        }
        if (r == best && r > 0)
            ofBest.push_back(int(m));
    }
    std::string otherTypes;
    for (std::size_t m = 0; m < markups->array().size(); ++m)
        if (int(m) != chosen)
            otherTypes += (otherTypes.empty() ? "" : ", ") + format("markups[{}] {}", m, markups->array()[m].find("type")->string());
    if (chosen < 0)
        return fail(format("holds only {} markups; expected a ClosedCurve, Curve or Fiducial list", otherTypes));
    if (ofBest.size() > 1) {
        std::string names;
        for (int m : ofBest) {
            const Value *label = markups->array()[std::size_t(m)].find("label");
            names += (names.empty() ? "" : ", ") + format("markups[{}]", m)
                     + (label && label->isString() ? " " + quote(label->string()) : std::string());
        }
        return fail(format("holds {} {} markups ({}): which is the annulus is not clear; keep only the annulus in the "
                           "file (in 3D Slicer: export that markup alone)",
                           ofBest.size(), markups->array()[std::size_t(chosen)].find("type")->string(), names));
    }
    if (!otherTypes.empty())
        set.warnings.push_back(format("{}: used markups[{}] ({}); ignored the other markups ({})", source, chosen,
                                      markups->array()[std::size_t(chosen)].find("type")->string(), otherTypes));

    const Value &markup = markups->array()[std::size_t(chosen)];
    const std::string base = format("markups[{}]", chosen);
    set.curveType = markup.find("type")->string();
    if (set.curveType == "PointList")
        set.curveType = "Fiducial";

    if (const Value *system = markup.find("coordinateSystem")) {
        const auto parsed = system->isString() ? parseCoordinateSystem(system->string()) : std::nullopt;
        if (!parsed)
            return fail(format("{} is {}; expected \"LPS\" or \"RAS\"", where(base + ".coordinateSystem", *system),
                               system->isString() ? quote(system->string()) : json::typeName(system->type())));
        set.source = {*parsed, true};
    }
    double scaleToMm = 1.0;
    if (const Value *units = markup.find("coordinateUnits")) {
        auto scale = unitToMm(*units, base + ".coordinateUnits");
        if (!scale)
            return fail(scale.error());
        scaleToMm = scale.value();
    }

    const Value *points = markup.find("controlPoints");
    if (points && !points->isArray())
        return fail(format("{} is {}; expected an array", where(base + ".controlPoints", *points),
                           json::typeName(points->type())));
    const std::size_t count = points ? points->array().size() : 0;
    if (count > kMaxLandmarks)
        return fail(format("{} has {} points, more than the {} a landmark set may have",
                           where(base + ".controlPoints", *points), count, kMaxLandmarks));
    for (std::size_t i = 0; i < count; ++i) {
        const Value &point = points->array()[i];
        const std::string path = format("{}.controlPoints[{}]", base, i);
        if (!point.isObject())
            return fail(format("{} is {}; expected an object", where(path, point), json::typeName(point.type())));
        std::string label;
        if (const Value *l = point.find("label"); l && l->isString())
            label = printableLine(l->string());
        const std::string name = label.empty() ? path : format("{} {}", path, quote(label));

        if (const Value *status = point.find("positionStatus")) {
            if (!status->isString())
                return fail(format("{} is {}; expected a string", where(path + ".positionStatus", *status),
                                   json::typeName(status->type())));
            const std::string &s = status->string();
            if (s != "defined") {
                if (s != "undefined" && s != "preview" && s != "missing")
                    return fail(format("{} is {}; expected defined, undefined, preview or missing",
                                       where(path + ".positionStatus", *status), quote(s)));
                set.warnings.push_back(format("{}: skipped {}: its position is {}", source, name, s));
                continue;
            }
        }
        const Value *position = point.find("position");
        if (!position || (position->isString() && position->string().empty())) {
            set.warnings.push_back(format("{}: skipped {}: it has no position", source, name));
            continue;
        }
        if (!position->isArray() || position->array().size() != 3)
            return fail(format("{} is {}; expected [x, y, z]", where(path + ".position", *position),
                               position->isArray() ? format("an array of {}", position->array().size())
                                                   : std::string(json::typeName(position->type()))));
        Eigen::Vector3d p;
        for (int axis = 0; axis < 3; ++axis) {
            const Value &c = position->array()[std::size_t(axis)];
            if (!c.isNumber())
                return fail(format("{}[{}] is {}, not a number", where(path + ".position", *position), axis,
                                   c.isString() ? quote(c.string()) : json::typeName(c.type())));
            p[axis] = c.number() * scaleToMm;
            if (!std::isfinite(p[axis]))
                return fail(format("{}[{}] is out of range", where(path + ".position", *position), axis));
        }
        set.pointsLpsMm.push_back(toLps(p, set.source.system));
        set.labels.push_back(label);
    }
    if (set.pointsLpsMm.size() < 3)
        return fail(format("{} has {} defined control points; at least 3 are needed", base, set.pointsLpsMm.size()));
    // An open curve is closed between its last point and its first: fine when its ends
    // nearly meet, a chord across the annulus when it is part of one.
    if (set.curveType == "Curve") {
        const auto &p = set.pointsLpsMm;
        std::vector<double> steps;
        for (std::size_t i = 1; i < p.size(); ++i)
            steps.push_back((p[i] - p[i - 1]).norm());
        std::nth_element(steps.begin(), steps.begin() + std::ptrdiff_t(steps.size() / 2), steps.end());
        const double medianStepMm = steps[steps.size() / 2];
        const double gapMm = (p.back() - p.front()).norm();
        if (gapMm > 3.0 * medianStepMm)
            return fail(format("{} is an open Curve whose ends are {} mm apart, its points {} mm: closing it would cut "
                               "across the annulus; mark the whole annulus (a ClosedCurve in 3D Slicer)",
                               base, fixed(gapMm, 1), fixed(medianStepMm, 1)));
        set.warnings.push_back(format("{}: {} is an open Curve: closed between its last and first points, {} mm apart",
                                      source, base, fixed(gapMm, 1)));
    }
    if (auto ok = checkLandmarkSet(set, source); !ok)
        return Error{ok.error()};
    return set;
}

} // namespace coil::anatomy
