// SPDX-License-Identifier: BSD-3-Clause
#include "landmarkreader.h"

#include "filebytes.h"

#include "core/format.h"

namespace coil::anatomy {

const std::vector<std::unique_ptr<LandmarkReader>> &landmarkReaders()
{
    static const auto readers = [] {
        std::vector<std::unique_ptr<LandmarkReader>> all;
        all.push_back(std::make_unique<MarkupsJsonReader>());
        all.push_back(std::make_unique<FcsvReader>());
        all.push_back(std::make_unique<VtkPointSetReader>());
        all.push_back(std::make_unique<CsvLandmarkReader>());
        return all;
    }();
    return readers;
}

std::string landmarkFilePatterns()
{
    return "*.mrk.json *.json *.fcsv *.vtp *.vtk *.csv *.txt *.xyz";
}

Result<LandmarkSet> readLandmarks(const std::string &path)
{
    for (const auto &reader : landmarkReaders())
        if (reader->canRead(path))
            return reader->read(path);
    std::string known;
    for (const auto &reader : landmarkReaders())
        known += (known.empty() ? "" : ", ") + std::string(reader->formatName());
    const std::string ext = lowerExtension(path);
    return Error{path + ": " + (ext.empty() ? std::string("has no extension") : quote(ext, '\'') + " is not a landmark format")
                 + "; expected one of: " + known};
}

} // namespace coil::anatomy
