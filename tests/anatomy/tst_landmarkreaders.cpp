// SPDX-License-Identifier: BSD-3-Clause
#include "core/anatomy/landmarkreader.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <tuple>

using namespace coil::anatomy;

namespace {

const std::string kData = COILPILOT_TEST_DATA_DIR "/anatomy/";

// The sample annulus as LPS, the truth every fixture encodes in its own layout.
std::vector<Eigen::Vector3d> sampleAnnulus()
{
    auto set = readLandmarks(COILPILOT_SOURCE_DIR "/resources/landmarks/sample-annulus.csv");
    EXPECT_TRUE(set.ok());
    return set.ok() ? set.value().pointsLpsMm : std::vector<Eigen::Vector3d>{};
}

std::string writeTemp(const std::string &name, const std::string &bytes)
{
    const auto dir = std::filesystem::temp_directory_path() / "coilpilot-tst-anatomy"
                     / testing::UnitTest::GetInstance()->current_test_info()->name();
    std::filesystem::create_directories(dir);
    const std::string path = (dir / name).string();
    std::ofstream(path, std::ios::binary) << bytes;
    return path;
}

struct Fixture {
    const char *file;
    CoordinateSystem system;
    bool stated;
    const char *curveType;
    const char *firstLabel;
};

class SlicerFixtures : public testing::TestWithParam<Fixture> {};

} // namespace

TEST_P(SlicerFixtures, ReadBackToTheSameLpsPoints)
{
    const Fixture f = GetParam();
    const auto truth = sampleAnnulus();
    auto set = readLandmarks(kData + f.file);
    ASSERT_TRUE(set.ok()) << set.error();
    const LandmarkSet &s = set.value();
    ASSERT_EQ(s.pointsLpsMm.size(), truth.size());
    for (std::size_t i = 0; i < truth.size(); ++i)
        EXPECT_LT((s.pointsLpsMm[i] - truth[i]).norm(), 1e-9) << f.file << " point " << i;
    EXPECT_EQ(s.source.system, f.system);
    EXPECT_EQ(s.source.stated, f.stated);
    EXPECT_EQ(s.curveType, f.curveType);
    ASSERT_EQ(s.labels.size(), truth.size());
    EXPECT_EQ(s.labels.front(), f.firstLabel);
}

INSTANTIATE_TEST_SUITE_P(
    Anatomy, SlicerFixtures,
    testing::Values(Fixture{"annulus-slicer5.mrk.json", CoordinateSystem::LPS, true, "ClosedCurve", "CC-1"},
                    Fixture{"annulus-slicer411-ras.mrk.json", CoordinateSystem::RAS, true, "Curve", "F-1"},
                    Fixture{"annulus-units-triple.mrk.json", CoordinateSystem::LPS, false, "Fiducial", "F-1"},
                    Fixture{"annulus-skipped.mrk.json", CoordinateSystem::LPS, true, "ClosedCurve", "CC-1"},
                    Fixture{"annulus-v4.fcsv", CoordinateSystem::RAS, true, "Fiducial", "F-1"},
                    Fixture{"annulus-v5.fcsv", CoordinateSystem::LPS, true, "Fiducial", "F-1"},
                    Fixture{"annulus-v52.fcsv", CoordinateSystem::RAS, true, "Fiducial", "Annulus, \"1\""},
                    Fixture{"annulus-space-ras.vtk", CoordinateSystem::RAS, true, "", ""}));

TEST(MarkupsJson, SkipsPointsThatAreNotDefinedAndSaysWhich)
{
    auto set = readLandmarks(kData + "annulus-skipped.mrk.json");
    ASSERT_TRUE(set.ok()) << set.error();
    ASSERT_EQ(set.value().warnings.size(), 3u);
    EXPECT_NE(set.value().warnings[0].find("skipped-missing"), std::string::npos);
    EXPECT_NE(set.value().warnings[0].find("missing"), std::string::npos);
    EXPECT_NE(set.value().warnings[1].find("preview"), std::string::npos);
    EXPECT_NE(set.value().warnings[2].find("skipped-empty"), std::string::npos);
}

TEST(MarkupsJson, NamesTheOtherMarkupsItIgnored)
{
    auto set = readLandmarks(kData + "annulus-units-triple.mrk.json");
    ASSERT_TRUE(set.ok()) << set.error();
    ASSERT_EQ(set.value().warnings.size(), 1u);
    EXPECT_NE(set.value().warnings[0].find("Plane"), std::string::npos);
}

TEST(MarkupsJson, ConvertsOtherLengthUnitsToMm)
{
    const std::string text = R"({"@schema": "x/markups-schema-v1.0.3.json#", "markups": [{"type": "Curve",
        "coordinateUnits": "cm", "controlPoints": [{"position": [1, 2, 3]}, {"position": [0, 0, 1]},
        {"position": [1, 0, 0]}]}]})";
    auto set = MarkupsJsonReader::parse(text, "units.mrk.json");
    ASSERT_TRUE(set.ok()) << set.error();
    EXPECT_LT((set.value().pointsLpsMm[0] - Eigen::Vector3d(10, 20, 30)).norm(), 1e-12);
}

namespace {

struct BadText {
    const char *name;
    const char *text;
    std::vector<const char *> mustSay; ///< every fragment must appear in the message
};

class BadMarkups : public testing::TestWithParam<BadText> {};
class BadFcsv : public testing::TestWithParam<BadText> {};

const char *kHead = R"({"@schema": "https://x/markups-schema-v1.0.3.json#", "markups": [{"type": "ClosedCurve", )";

std::string markupsWith(const std::string &rest)
{
    return std::string(kHead) + rest + "}]}";
}

} // namespace

TEST_P(BadMarkups, AreRefusedWithTheFileAndThePlace)
{
    const BadText b = GetParam();
    auto set = MarkupsJsonReader::parse(b.text, "bad.mrk.json");
    ASSERT_FALSE(set.ok()) << b.name;
    EXPECT_EQ(set.error().rfind("bad.mrk.json: ", 0), 0u) << set.error();
    for (const char *fragment : b.mustSay)
        EXPECT_NE(set.error().find(fragment), std::string::npos) << b.name << ": " << set.error();
}

const std::string kThree = R"("controlPoints": [{"position": [1, 2, 3]}, {"position": [4, 5, 6]}, )";
const std::string kTruncated = markupsWith(kThree).substr(0, 120);
const std::string kNaN = markupsWith(kThree + R"({"position": [NaN, 1, 2]}])");
const std::string kString = markupsWith(kThree + R"({"position": [1, "2.5", 2]}])");
const std::string kTwo = markupsWith(R"("controlPoints": [{"position": [1, 2, 3]}, {"position": [4, 5, 6]}])");
const std::string kSystem = markupsWith(R"("coordinateSystem": "IJK", )" + kThree + R"({"position": [1, 1, 1]}])");
const std::string kUnits = markupsWith(R"("coordinateUnits": "inch", )" + kThree + R"({"position": [1, 1, 1]}])");
const std::string kStatus = markupsWith(kThree + R"({"position": [1, 1, 1], "positionStatus": "maybe"}])");
const std::string kShort = markupsWith(kThree + R"({"position": [1, 1]}])");
const std::string kOtherSchema = R"({"@schema": "https://x/markups-schema-v2.0.0.json#", "markups": []})";
const std::string kLines = R"({"@schema": "x/markups-schema-v1.0.3.json#", "markups": [{"type": "Line"}]})";

INSTANTIATE_TEST_SUITE_P(
    Anatomy, BadMarkups,
    testing::Values(BadText{"truncated", kTruncated.c_str(), {"not valid JSON", "line 1"}},
                    BadText{"NaN", kNaN.c_str(), {"not valid JSON", "NaN"}},
                    BadText{"string coordinate", kString.c_str(), {"controlPoints[2].position", "[1]", "\"2.5\"", "not a number"}},
                    BadText{"two points", kTwo.c_str(), {"2 defined control points", "at least 3"}},
                    BadText{"coordinate system", kSystem.c_str(), {"coordinateSystem", "IJK", "LPS"}},
                    BadText{"units", kUnits.c_str(), {"coordinateUnits", "inch"}},
                    BadText{"status", kStatus.c_str(), {"positionStatus", "maybe"}},
                    BadText{"two coordinates", kShort.c_str(), {"controlPoints[2].position", "expected [x, y, z]"}},
                    BadText{"other schema", kOtherSchema.c_str(), {"v2.0.0", "1.0.x"}},
                    BadText{"only lines", kLines.c_str(), {"Line", "ClosedCurve"}},
                    BadText{"no schema", R"({"markups": []})", {"@schema"}},
                    BadText{"an array", "[1, 2, 3]", {"an array"}},
                    BadText{"empty", "", {"not valid JSON"}}));

TEST_P(BadFcsv, AreRefusedWithTheFileAndTheLine)
{
    const BadText b = GetParam();
    auto set = FcsvReader::parse(b.text, "bad.fcsv");
    ASSERT_FALSE(set.ok()) << b.name;
    EXPECT_EQ(set.error().rfind("bad.fcsv: ", 0), 0u) << set.error();
    for (const char *fragment : b.mustSay)
        EXPECT_NE(set.error().find(fragment), std::string::npos) << b.name << ": " << set.error();
}

INSTANTIATE_TEST_SUITE_P(
    Anatomy, BadFcsv,
    testing::Values(
        BadText{"no version", "1,2,3,4\n5,6,7,8\n", {"line 1", "version"}},
        BadText{"letters", "# Markups fiducial file version = 5.0\n1,2,3,4\n2,abc,3,4\n", {"line 3", "x is 'abc'"}},
        BadText{"nan", "# Markups fiducial file version = 5.0\n1,2,3,nan\n", {"line 2", "z is 'nan'"}},
        BadText{"short row", "# Markups fiducial file version = 5.0\n1,2,3\n", {"line 2", "3 fields"}},
        BadText{"system", "# Markups fiducial file version = 5.0\n# CoordinateSystem = 7\n", {"line 2", "'7'"}},
        BadText{"two", "# Markups fiducial file version = 5.0\n1,0,0,0\n2,1,1,1\n", {"2 points", "at least 3"}},
        BadText{"version", "# Markups fiducial file version = 3.1\n", {"line 1", "3.1"}},
        BadText{"columns", "# Markups fiducial file version = 5.0\n# columns = id,a,b,c\n", {"line 2", "x,y,z"}}));

TEST(LandmarkFiles, AFileThatIsNotWhatItsNameSaysIsRefused)
{
    const std::string png = std::string("\x89PNG\r\n\x1a\n\0\0\0\rIHDR", 16);
    for (const char *name : {"annulus.mrk.json", "annulus.fcsv", "annulus.csv", "annulus.vtp", "annulus.vtk"}) {
        auto set = readLandmarks(writeTemp(name, png));
        ASSERT_FALSE(set.ok()) << name;
        EXPECT_NE(set.error().find(name), std::string::npos) << set.error();
    }
}

TEST(MarkupsJson, ABinaryFileIsNotParsed)
{
    auto set = MarkupsJsonReader::parse(std::string_view("{\"a\":\0}", 6), "bad.mrk.json");
    ASSERT_FALSE(set.ok());
    EXPECT_EQ(set.error(), "bad.mrk.json: is a binary file, not 3D Slicer markups JSON");
}

TEST(LandmarkFiles, UnknownExtensionsListTheFormatsThereAre)
{
    auto set = readLandmarks(writeTemp("annulus.xlsx", "1,2,3\n"));
    ASSERT_FALSE(set.ok());
    EXPECT_NE(set.error().find("'.xlsx' is not a landmark format"), std::string::npos) << set.error();
    EXPECT_NE(set.error().find(".mrk.json"), std::string::npos) << set.error();
}

TEST(LandmarkFiles, MissingAndEmptyFilesAreNamed)
{
    auto missing = readLandmarks("/nonexistent/annulus.fcsv");
    ASSERT_FALSE(missing.ok());
    EXPECT_EQ(missing.error(), "/nonexistent/annulus.fcsv: no such file");
    auto empty = readLandmarks(writeTemp("empty.mrk.json", ""));
    ASSERT_FALSE(empty.ok());
    EXPECT_NE(empty.error().find("is empty"), std::string::npos) << empty.error();
}

TEST(LandmarkFiles, ATruncatedVtpIsAnErrorNotAnEmptySet)
{
    std::ifstream in(kData + "annulus-space-ras.vtk");
    const std::string legacy((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    auto truncated = readLandmarks(writeTemp("cut.vtk", legacy.substr(0, legacy.size() / 3)));
    EXPECT_FALSE(truncated.ok());
    const std::string xml = "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\">\n<PolyData>\n"
                            "<Piece NumberOfPoints=\"3\" NumberOfVerts=\"0\"";
    auto cut = readLandmarks(writeTemp("cut.vtp", xml));
    ASSERT_FALSE(cut.ok());
    EXPECT_NE(cut.error().find("cut.vtp"), std::string::npos) << cut.error();
}

namespace {

/// A markups file of the given markups, each {type, label, points}.
std::string markupsJson(const std::vector<std::tuple<std::string, std::string, std::vector<Eigen::Vector3d>>> &markups)
{
    std::string out = R"({"@schema": "https://raw.githubusercontent.com/slicer/slicer/master/Modules/Loadable/Markups/Resources/Schema/markups-schema-v1.0.3.json#", "markups": [)";
    for (std::size_t m = 0; m < markups.size(); ++m) {
        const auto &[type, label, points] = markups[m];
        out += (m ? ", " : "") + std::string(R"({"type": ")") + type + R"(", "label": ")" + label
               + R"(", "coordinateSystem": "LPS", "controlPoints": [)";
        for (std::size_t i = 0; i < points.size(); ++i)
            out += (i ? ", " : "") + std::string(R"({"label": "P)") + std::to_string(i + 1) + R"(", "position": [)"
                   + std::to_string(points[i].x()) + ", " + std::to_string(points[i].y()) + ", "
                   + std::to_string(points[i].z()) + "]}";
        out += "]}";
    }
    return out + "]}";
}

} // namespace

// Issue 28: an open half-annulus Curve was closed into a 68 mm loop without a word.
TEST(MarkupsJson, AnOpenCurveThatIsPartOfAnAnnulusIsRefusedAndANearlyClosedOneSaysItWasClosed)
{
    const auto annulus = sampleAnnulus();
    ASSERT_GE(annulus.size(), 12u);
    const std::vector<Eigen::Vector3d> half(annulus.begin(), annulus.begin() + std::ptrdiff_t(annulus.size() / 2 + 1));
    auto refused = readLandmarks(writeTemp("half.mrk.json", markupsJson({{"Curve", "half", half}})));
    ASSERT_FALSE(refused.ok());
    EXPECT_NE(refused.error().find("markups[0] is an open Curve whose ends are"), std::string::npos) << refused.error();
    EXPECT_NE(refused.error().find("closing it would cut across the annulus"), std::string::npos) << refused.error();

    auto whole = readLandmarks(writeTemp("whole.mrk.json", markupsJson({{"Curve", "whole", annulus}})));
    ASSERT_TRUE(whole.ok()) << whole.error();
    ASSERT_EQ(whole.value().warnings.size(), 1u);
    EXPECT_NE(whole.value().warnings[0].find("is an open Curve: closed between its last and first points"), std::string::npos)
        << whole.value().warnings[0];
}

// Issue 28: three registration fiducials and a closed curve fitted the path through the
// fiducials, with a warning only.
TEST(MarkupsJson, TheClosedCurveIsTheAnnulusWhateverComesFirstAndTwoOfThemAreRefused)
{
    const auto annulus = sampleAnnulus();
    const std::vector<Eigen::Vector3d> fiducials{{0, 0, 0}, {50, 0, 0}, {0, 50, 0}};
    auto set = readLandmarks(writeTemp("both.mrk.json", markupsJson({{"Fiducial", "registration", fiducials},
                                                                     {"ClosedCurve", "annulus", annulus}})));
    ASSERT_TRUE(set.ok()) << set.error();
    EXPECT_EQ(set.value().curveType, "ClosedCurve");
    EXPECT_EQ(set.value().pointsLpsMm.size(), annulus.size());
    ASSERT_EQ(set.value().warnings.size(), 1u);
    EXPECT_NE(set.value().warnings[0].find("used markups[1] (ClosedCurve); ignored the other markups (markups[0] Fiducial)"),
              std::string::npos)
        << set.value().warnings[0];

    auto two = readLandmarks(writeTemp("two.mrk.json", markupsJson({{"ClosedCurve", "annulus", annulus},
                                                                    {"ClosedCurve", "other", annulus}})));
    ASSERT_FALSE(two.ok());
    EXPECT_NE(two.error().find("holds 2 ClosedCurve markups (markups[0] \"annulus\", markups[1] \"other\")"),
              std::string::npos)
        << two.error();
}

// Issue 28: a .fcsv with two CoordinateSystem lines took the last (x and y mirrored); one
// of version 4 with none is RAS, as Slicer before 4.11 wrote it.
TEST(Fcsv, ContradictoryCoordinateSystemLinesAreRefusedAndAnOldFileWithNoneIsRas)
{
    const std::string header = "# Markups fiducial file version = 4.10\n";
    const std::string points = "vtkMRMLMarkupsFiducialNode_0,10,0,0,0,0,0,1,1,1,0,F-1,,\n"
                               "vtkMRMLMarkupsFiducialNode_1,0,10,0,0,0,0,1,1,1,0,F-2,,\n"
                               "vtkMRMLMarkupsFiducialNode_2,-10,0,0,0,0,0,1,1,1,0,F-3,,\n";
    auto two = readLandmarks(writeTemp("two.fcsv", header + "# CoordinateSystem = RAS\n" + points + "# CoordinateSystem = LPS\n"));
    ASSERT_FALSE(two.ok());
    EXPECT_NE(two.error().find("line 6: CoordinateSystem is LPS here and RAS on line 2"), std::string::npos) << two.error();
    auto same = readLandmarks(writeTemp("same.fcsv", header + "# CoordinateSystem = LPS\n" + points + "# CoordinateSystem = 1\n"));
    EXPECT_TRUE(same.ok()) << same.error();

    auto old = readLandmarks(writeTemp("old.fcsv", header + points));
    ASSERT_TRUE(old.ok()) << old.error();
    EXPECT_EQ(old.value().source.system, CoordinateSystem::RAS);
    EXPECT_FALSE(old.value().source.stated);
    EXPECT_NEAR(old.value().pointsLpsMm[0].x(), -10.0, 1e-12); // RAS x is LPS −x
}

TEST(LandmarkFiles, UnicodeTextSavedByWindowsIsNamedNotCalledBinary)
{
    std::string utf16 = "\xFF\xFE";
    for (char c : std::string("x,y,z\n1,2,3\n4,5,6\n7,8,10\n"))
        utf16 += std::string{c, '\0'};
    for (const char *name : {"wide.csv", "wide.fcsv", "wide.mrk.json"}) {
        auto set = readLandmarks(writeTemp(name, utf16));
        ASSERT_FALSE(set.ok()) << name;
        EXPECT_NE(set.error().find(std::string(name) + ": is UTF-16 (little-endian) text; CoilPilot reads UTF-8"),
                  std::string::npos)
            << set.error();
    }
}

// Issue 28: a markup label's control codes and newline were printed raw.
TEST(MarkupsJson, ControlCharactersInLabelsAreShownAsQuestionMarks)
{
    auto annulus = sampleAnnulus();
    std::string json = markupsJson({{"ClosedCurve", "annulus", annulus}});
    const std::string first = R"("label": "P1")";
    json.replace(json.find(first), first.size(), R"("label": "P1\nrm -rf\u001b[2J\u0007")");
    auto set = readLandmarks(writeTemp("labels.mrk.json", json));
    ASSERT_TRUE(set.ok()) << set.error();
    EXPECT_EQ(set.value().labels[0], "P1?rm -rf?[2J?");
}
