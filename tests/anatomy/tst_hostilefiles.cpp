// SPDX-License-Identifier: BSD-3-Clause
// Files written to hurt: headers that declare far more than the file holds (VTK allocates
// what a header says), coordinates at 1e308, more landmarks than any annulus has. Each is
// refused by name before VTK or a container allocates; files as VTK's own writers make
// them still read.

#include "core/anatomy/declaredsizes.h"
#include "core/anatomy/landmarkreader.h"
#include "core/anatomy/meshreader.h"

#include <vtkNew.h>
#include <vtkPLYWriter.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataWriter.h>
#include <vtkSphereSource.h>
#include <vtkXMLPolyDataWriter.h>

#include <gtest/gtest.h>

#include <sys/resource.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

using namespace coil::anatomy;

namespace {

std::string tempPath(const std::string &name)
{
    const auto dir = std::filesystem::temp_directory_path() / "coilpilot-tst-hostile"
                     / testing::UnitTest::GetInstance()->current_test_info()->name();
    std::filesystem::create_directories(dir);
    return (dir / name).string();
}

std::string writeTemp(const std::string &name, const std::string &bytes)
{
    const std::string path = tempPath(name);
    std::ofstream(path, std::ios::binary) << bytes;
    return path;
}

std::string readAll(const std::string &path)
{
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Peak resident memory of this process so far, in MiB.
double peakMiB()
{
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return double(usage.ru_maxrss) / 1024.0;
}

// 15 points on an ellipse, 2 mm apart in z: a plausible annulus.
vtkSmartPointer<vtkPolyData> annulus()
{
    vtkNew<vtkPoints> points;
    for (int i = 0; i < 15; ++i) {
        const double a = 2.0 * M_PI * i / 15.0;
        points->InsertNextPoint(14.0 * std::cos(a), 11.0 * std::sin(a), 40.0 + 0.5 * std::sin(2 * a));
    }
    auto data = vtkSmartPointer<vtkPolyData>::New();
    data->SetPoints(points);
    return data;
}

std::string legacyAnnulus(bool binary)
{
    const std::string path = tempPath(binary ? "annulus-binary.vtk" : "annulus-ascii.vtk");
    vtkNew<vtkPolyDataWriter> writer;
    writer->SetInputData(annulus());
    writer->SetFileName(path.c_str());
    if (binary)
        writer->SetFileTypeToBinary();
    writer->Write();
    return readAll(path);
}

void expectRefused(const coil::Result<LandmarkSet> &set, const std::string &needle)
{
    ASSERT_FALSE(set.ok()) << "accepted; expected an error containing: " << needle;
    EXPECT_NE(set.error().find(needle), std::string::npos) << set.error();
}

} // namespace

TEST(HostileFiles, AVtpDeclaringATrillionPointsIsRefusedBeforeVtkAllocates)
{
    for (const char *count : {"1000000000000", "10000000000", "4000001"}) {
        const std::string xml = std::string("<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" "
                                            "byte_order=\"LittleEndian\">\n<PolyData>\n<Piece NumberOfPoints=\"")
                                + count
                                + "\" NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n"
                                  "<Points><DataArray type=\"Float32\" NumberOfComponents=\"3\" format=\"ascii\">0 0 0"
                                  "</DataArray></Points>\n</Piece>\n</PolyData>\n</VTKFile>\n";
        const std::string path = writeTemp("huge.vtp", xml);
        expectRefused(readLandmarks(path), "NumberOfPoints");
        auto mesh = readAnatomy(path);
        ASSERT_FALSE(mesh.ok());
        EXPECT_NE(mesh.error().find("huge.vtp: "), std::string::npos) << mesh.error();
    }
    EXPECT_LT(peakMiB(), 1024.0);
}

TEST(HostileFiles, ALegacyVtkDeclaringABillionPolygonsIsRefusedNamingTheLine)
{
    // GIVEN a good 15-point file as VTK writes it, with a POLYGONS line that declares a
    // billion cells (VTK's reader took 11.8 GB and crashed on this).
    std::string legacy = legacyAnnulus(false);
    ASSERT_TRUE(readLandmarks(writeTemp("good.vtk", legacy)).ok());
    legacy += "POLYGONS 1000000000 1000000001\n3 0 1 2\n";
    const std::string path = writeTemp("polygons.vtk", legacy);
    expectRefused(readLandmarks(path), "POLYGONS 1000000000 1000000001");
    auto mesh = readAnatomy(path);
    ASSERT_FALSE(mesh.ok());
    EXPECT_NE(mesh.error().find("line "), std::string::npos) << mesh.error();
    EXPECT_LT(peakMiB(), 1024.0);
}

TEST(HostileFiles, ABinaryLegacyVtkDeclaringMoreThanItHoldsIsRefused)
{
    // 178 bytes that declare a billion double points (VTK: 51 s and 23.5 GB).
    std::string bytes = "# vtk DataFile Version 5.1\nvtk output\nBINARY\nDATASET POLYDATA\nPOINTS 1000000000 double\n";
    bytes += std::string(178 - bytes.size(), '\x01');
    ASSERT_EQ(bytes.size(), 178u);
    expectRefused(readLandmarks(writeTemp("points.vtk", bytes)), "POINTS 1000000000 double");
    // Within the cap but more than the bytes can hold: 1000 doubles need 24 000 bytes.
    std::string small = "# vtk DataFile Version 4.2\nvtk output\nBINARY\nDATASET POLYDATA\nPOINTS 1000 double\n";
    small += std::string(300, '\x01');
    expectRefused(readLandmarks(writeTemp("small.vtk", small)), "truncated or its header is wrong");
    // A FIELD array and point data that declare more than the file holds.
    std::string field = legacyAnnulus(false) + "FIELD FieldData 1\nnames 1 900000000 string\nx\n";
    expectRefused(readLandmarks(writeTemp("field.vtk", field)), "names 1 900000000 string");
    std::string scalars = legacyAnnulus(false) + "POINT_DATA 3000000\nSCALARS s float 1\nLOOKUP_TABLE default\n0\n";
    expectRefused(readLandmarks(writeTemp("scalars.vtk", scalars)), "SCALARS");
    EXPECT_LT(peakMiB(), 1024.0);
}

TEST(HostileFiles, APlyDeclaringMoreVerticesThanItHoldsIsRefused)
{
    const std::string ply = "ply\nformat binary_little_endian 1.0\nelement vertex 3000000\nproperty float x\n"
                            "property float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                            "end_header\n"
                            + std::string(64, '\0');
    auto mesh = readAnatomy(writeTemp("huge.ply", ply));
    ASSERT_FALSE(mesh.ok());
    EXPECT_NE(mesh.error().find("element vertex 3000000"), std::string::npos) << mesh.error();
    auto noEnd = readAnatomy(writeTemp("noend.ply", "ply\nformat ascii 1.0\nelement vertex 3\n"));
    ASSERT_FALSE(noEnd.ok());
}

TEST(HostileFiles, FilesAsVtksWritersMakeThemPassTheGuard)
{
    // Every encoding VTK's writers produce: XML ascii, inline binary, raw appended and
    // zlib-compressed; legacy ascii and binary; binary PLY.
    vtkNew<vtkSphereSource> sphere;
    sphere->SetThetaResolution(120);
    sphere->SetPhiResolution(120);
    sphere->SetRadius(20.0);
    sphere->Update();
    int index = 0;
    for (int mode : {0, 1, 2, 3}) {
        const std::string path = tempPath("sphere" + std::to_string(index++) + ".vtp");
        vtkNew<vtkXMLPolyDataWriter> writer;
        writer->SetInputData(sphere->GetOutput());
        writer->SetFileName(path.c_str());
        if (mode == 0)
            writer->SetDataModeToAscii();
        if (mode == 1)
            writer->SetDataModeToBinary();
        if (mode == 2)
            writer->SetDataModeToAppended();
        if (mode == 3)
            writer->SetCompressorTypeToZLib();
        else
            writer->SetCompressorTypeToNone();
        ASSERT_EQ(writer->Write(), 1);
        auto mesh = readAnatomy(path);
        ASSERT_TRUE(mesh.ok()) << "mode " << mode << ": " << mesh.error();
        EXPECT_GT(mesh.value().triangles.size(), 3u * 20000u);
    }
    for (bool binary : {false, true}) {
        const std::string path = tempPath(binary ? "sphere-binary.vtk" : "sphere-ascii.vtk");
        vtkNew<vtkPolyDataWriter> writer;
        writer->SetInputData(sphere->GetOutput());
        writer->SetFileName(path.c_str());
        if (binary)
            writer->SetFileTypeToBinary();
        ASSERT_EQ(writer->Write(), 1);
        auto mesh = readAnatomy(path);
        ASSERT_TRUE(mesh.ok()) << path << ": " << mesh.error();
    }
    const std::string ply = tempPath("sphere.ply");
    vtkNew<vtkPLYWriter> writer;
    writer->SetInputData(sphere->GetOutput());
    writer->SetFileName(ply.c_str());
    writer->SetFileTypeToBinary();
    ASSERT_EQ(writer->Write(), 1);
    auto mesh = readAnatomy(ply);
    ASSERT_TRUE(mesh.ok()) << mesh.error();
}

TEST(HostileFiles, CoordinatesBeyondAHundredMetresAreRefusedByEveryReader)
{
    for (const char *value : {"1e308", "1e6", "-2e5"}) {
        const std::string v = value;
        std::string markups = R"({"@schema": "https://raw.githubusercontent.com/slicer/slicer/master/Modules/Loadable/Markups/Resources/Schema/markups-schema-v1.0.3.json#",
"markups": [{"type": "ClosedCurve", "coordinateSystem": "LPS", "controlPoints": [
{"label": "A", "position": [0, 0, 40]}, {"label": "B", "position": [10, 0, 40]},
{"label": "C", "position": [)" + v + R"(, 10, 40]}, {"label": "D", "position": [0, 10, 40]}]}]})";
        expectRefused(readLandmarks(writeTemp("far.mrk.json", markups)), "beyond");
        const std::string fcsv = "# Markups fiducial file version = 4.11\n# CoordinateSystem = LPS\n"
                                 "# columns = id,x,y,z,ow,ox,oy,oz,vis,sel,lock,label,desc,associatedNodeID\n"
                                 "1,0,0,40,0,0,0,1,1,1,0,F-1,,\n2,10,0,40,0,0,0,1,1,1,0,F-2,,\n3,"
                                 + v + ",10,40,0,0,0,1,1,1,0,F-3,,\n";
        expectRefused(readLandmarks(writeTemp("far.fcsv", fcsv)), "point 3 \"F-3\"");
        const std::string legacy = "# vtk DataFile Version 4.2\nannulus\nASCII\nDATASET POLYDATA\nPOINTS 3 double\n"
                                   "0 0 40 10 0 40 "
                                   + v + " 10 40\n";
        expectRefused(readLandmarks(writeTemp("far.vtk", legacy)), "beyond");
        const std::string xml = "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\">\n<PolyData>\n"
                                "<Piece NumberOfPoints=\"3\" NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" "
                                "NumberOfPolys=\"0\">\n<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" "
                                "format=\"ascii\">0 0 40 10 0 40 "
                                + v + " 10 40</DataArray></Points>\n</Piece>\n</PolyData>\n</VTKFile>\n";
        expectRefused(readLandmarks(writeTemp("far.vtp", xml)), "beyond");
        expectRefused(readLandmarks(writeTemp("far.csv", "0,0,40\n10,0,40\n" + v + ",10,40\n")), "beyond");
    }
}

TEST(HostileFiles, MoreLandmarksThanAnyAnnulusHasAreRefusedAtTheRowAfterTheCap)
{
    std::string csv;
    csv.reserve((kMaxLandmarks + 1) * 12);
    for (std::size_t i = 0; i <= kMaxLandmarks; ++i)
        csv += std::to_string(i % 97) + "," + std::to_string(i % 89) + ",1\n";
    expectRefused(readLandmarks(writeTemp("many.csv", csv)),
                  "line " + std::to_string(kMaxLandmarks + 1) + ": more than " + std::to_string(kMaxLandmarks) + " points");
    std::string fcsv = "# Markups fiducial file version = 4.11\n# CoordinateSystem = LPS\n";
    for (std::size_t i = 0; i <= kMaxLandmarks; ++i)
        fcsv += "1," + std::to_string(i % 97) + "," + std::to_string(i % 89) + ",1,0,0,0,1,1,1,0,F,,\n";
    expectRefused(readLandmarks(writeTemp("many.fcsv", fcsv)), "more than " + std::to_string(kMaxLandmarks) + " points");
    EXPECT_LT(peakMiB(), 1024.0);
}

TEST(HostileFiles, TheGuardReadsInBoundedMemoryWhateverTheLineLength)
{
    // A header, then 1.5 GiB with no line break, made up as it is read: a guard that kept a
    // line whole would pass the 1 GiB peak. It looks at the start of each line only.
    class Endless : public std::streambuf {
    public:
        explicit Endless(std::string head) : m_head(std::move(head)), m_chunk(1 << 20, 'x') {}
        std::uint64_t size() const { return m_head.size() + kBody; }

    protected:
        int_type underflow() override
        {
            if (!m_headDone) {
                m_headDone = true;
                setg(m_head.data(), m_head.data(), m_head.data() + m_head.size());
                return traits_type::to_int_type(m_head[0]);
            }
            if (m_served >= kBody)
                return traits_type::eof();
            m_served += m_chunk.size();
            setg(m_chunk.data(), m_chunk.data(), m_chunk.data() + m_chunk.size());
            return traits_type::to_int_type(m_chunk[0]);
        }

    private:
        const std::uint64_t kBody = 1536ull << 20;
        std::string m_head;
        std::string m_chunk;
        bool m_headDone = false;
        std::uint64_t m_served = 0;
    };
    Endless bytes("# vtk DataFile Version 4.2\nt\nBINARY\nDATASET POLYDATA\nPOINTS 10 float\n");
    std::istream in(&bytes);
    EXPECT_TRUE(checkDeclaredSizes(in, bytes.size(), DeclaringFormat::VtkLegacy, "long.vtk").ok());
    EXPECT_LT(peakMiB(), 1024.0);
}
