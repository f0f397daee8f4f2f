// SPDX-License-Identifier: BSD-3-Clause
#include "core/path/landmarkcsv.h"

#include "core/path/closedspline.h"
#include "core/csvfields.h"
#include "core/format.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>

namespace coil {

namespace {

bool parseDouble(std::string_view field, double &value)
{
    if (!field.empty() && field.front() == '+')
        field.remove_prefix(1);
    const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
    return ec == std::errc() && end == field.data() + field.size() && !field.empty();
}

} // namespace

Result<std::vector<Eigen::Vector3d>> parseLandmarkCsv(std::string_view text, std::size_t maxRows)
{
    static constexpr const char *kAxis[3] = {"x", "y", "z"};
    std::vector<Eigen::Vector3d> points;
    bool headerAllowed = true;
    CsvLines lines(text);
    while (lines.next()) {
        const std::size_t lineNumber = lines.lineNumber();
        const auto &fields = lines.fields();
        if (headerAllowed) {
            headerAllowed = false;
            // A line of names before the first point: no field of it is a number. A row
            // with a mistyped number is an error below, not a header.
            bool anyNumber = false;
            for (const auto &f : fields) {
                double v = 0.0;
                anyNumber = anyNumber || parseDouble(f, v);
            }
            if (!anyNumber)
                continue;
        }
        if (points.size() == maxRows)
            return Error{format("line {}: more than {} points: not a set of landmarks", lineNumber, maxRows)};
        if (fields.size() != 3)
            return Error{format("line {}: expected 3 fields x,y,z in mm, found {}", lineNumber,
                                fields.size())};
        Eigen::Vector3d point;
        for (int axis = 0; axis < 3; ++axis) {
            double value = 0.0;
            if (!parseDouble(fields[axis], value))
                return Error{format("line {}: {} is {}, not a number", lineNumber, kAxis[axis],
                                    quote(fields[axis], '\''))};
            if (!std::isfinite(value))
                return Error{format("line {}: {} is {}, not a finite number", lineNumber,
                                    kAxis[axis], quote(fields[axis], '\''))};
            if (std::abs(value) > kMaxLandmarkCoordinateMm)
                return Error{format("line {}: {} is {} mm, beyond ±{} mm: not a coordinate in mm",
                                    lineNumber, kAxis[axis], value, kMaxLandmarkCoordinateMm)};
            point(axis) = value;
        }
        points.push_back(point);
    }
    if (points.empty())
        return Error{"no landmark rows (expected x,y,z in mm)"};
    return points;
}

std::string writePointsCsv(const std::vector<Eigen::Vector3d> &points)
{
    std::string out = "x,y,z\n";
    out.reserve(points.size() * 40 + 8);
    for (const auto &p : points)
        out += fixed(p.x(), 7) + ',' + fixed(p.y(), 7) + ',' + fixed(p.z(), 7) + '\n';
    return out;
}

} // namespace coil
