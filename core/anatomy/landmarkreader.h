// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "landmarkset.h"

#include "core/result.h"

#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace coil::anatomy {

/// Landmark files are tens of points; a million x,y,z rows are about 30 MiB of text.
inline constexpr std::uintmax_t kMaxLandmarkFileBytes = 64ull * 1024 * 1024;

/// One landmark file format. canRead() looks at the name only; read() checks that the
/// content is what the name says and returns every point or an error, never a part.
/// Readers are stateless and may be used from any thread.
class LandmarkReader {
public:
    virtual ~LandmarkReader() = default;
    virtual std::string_view formatName() const = 0;
    virtual bool canRead(const std::string &path) const = 0;
    virtual Result<LandmarkSet> read(const std::string &path) const = 0;
};

/// 3D Slicer markups JSON (.mrk.json), schema 1.0.x: ClosedCurve, Curve and Fiducial
/// (point list) markups; coordinateSystem LPS or RAS (LPS when absent); coordinateUnits
/// "mm" (or um, cm, m, converted) as a string or a triple. Points whose positionStatus is
/// not "defined", or whose position is empty, are skipped with a warning.
class MarkupsJsonReader final : public LandmarkReader {
public:
    std::string_view formatName() const override { return "3D Slicer markups (.mrk.json)"; }
    bool canRead(const std::string &path) const override;
    Result<LandmarkSet> read(const std::string &path) const override;
    /// The parser alone; `source` names the file in messages.
    static Result<LandmarkSet> parse(std::string_view text, const std::string &source);
};

/// 3D Slicer fiducial CSV (.fcsv), versions 4 and 5: "# CoordinateSystem = " 0/1 or
/// RAS/LPS (RAS when absent, as Slicer reads it), quoted fields with doubled quotes, and
/// the trailing unnamed columns Slicer 5.2+ appends (ignored).
class FcsvReader final : public LandmarkReader {
public:
    std::string_view formatName() const override { return "3D Slicer fiducials (.fcsv)"; }
    bool canRead(const std::string &path) const override;
    Result<LandmarkSet> read(const std::string &path) const override;
    static Result<LandmarkSet> parse(std::string_view text, const std::string &source);
};

/// Plain x,y,z rows in mm (.csv, .txt, .xyz): no convention is stated, LPS is assumed.
class CsvLandmarkReader final : public LandmarkReader {
public:
    std::string_view formatName() const override { return "x,y,z text (.csv)"; }
    bool canRead(const std::string &path) const override;
    Result<LandmarkSet> read(const std::string &path) const override;
    static Result<LandmarkSet> parse(std::string_view text, const std::string &source);
};

/// The points of a VTK poly data file: XML (.vtp) or legacy (.vtk). The convention comes
/// from a "SPACE" field-data array (.vtp) or a "SPACE=RAS|LPS" tag in the header (.vtk), as
/// 3D Slicer writes them; LPS when absent.
class VtkPointSetReader final : public LandmarkReader {
public:
    std::string_view formatName() const override { return "VTK point set (.vtp, .vtk)"; }
    bool canRead(const std::string &path) const override;
    Result<LandmarkSet> read(const std::string &path) const override;
};

/// Every landmark reader, in the order they are asked.
const std::vector<std::unique_ptr<LandmarkReader>> &landmarkReaders();

/// Reads a landmark file with the reader for its name. An unknown extension is an error
/// that lists the formats there are.
Result<LandmarkSet> readLandmarks(const std::string &path);

/// The file dialog filter for every landmark format ("*.mrk.json *.fcsv ...").
std::string landmarkFilePatterns();

} // namespace coil::anatomy
