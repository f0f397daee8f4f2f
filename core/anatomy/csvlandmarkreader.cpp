// SPDX-License-Identifier: BSD-3-Clause
#include "filebytes.h"
#include "landmarkreader.h"

#include "core/textencoding.h"
#include "core/path/landmarkcsv.h"

namespace coil::anatomy {

bool CsvLandmarkReader::canRead(const std::string &path) const
{
    const std::string ext = lowerExtension(path);
    return ext == ".csv" || ext == ".txt" || ext == ".xyz";
}

Result<LandmarkSet> CsvLandmarkReader::read(const std::string &path) const
{
    auto text = readFileBytes(path, kMaxLandmarkFileBytes);
    if (!text)
        return Error{text.error()};
    return parse(text.value(), path);
}

Result<LandmarkSet> CsvLandmarkReader::parse(std::string_view text, const std::string &source)
{
    if (auto wide = wideTextProblem(text))
        return Error{source + ": " + *wide};
    if (text.find('\0') != std::string_view::npos)
        return Error{source + ": is a binary file, not x,y,z text"};
    auto points = parseLandmarkCsv(text, kMaxLandmarks);
    if (!points)
        return Error{source + ": " + points.error()};
    if (points.value().size() < 3)
        return Error{source + ": has " + std::to_string(points.value().size())
                     + " points; at least 3 are needed"};
    LandmarkSet set;
    set.formatName = "x,y,z text (.csv)";
    set.pointsLpsMm = std::move(points).value();
    set.labels.assign(set.pointsLpsMm.size(), std::string());
    if (auto ok = checkLandmarkSet(set, source); !ok)
        return Error{ok.error()};
    return set;
}

} // namespace coil::anatomy
