// SPDX-License-Identifier: BSD-3-Clause
// Meshes and volumes are written here with VTK's own writers (as 3D Slicer writes them) or
// byte by byte (NRRD, MetaImage), then read back through the anatomy readers.

#include "core/anatomy/meshreader.h"

#include <vtkFieldData.h>
#include <vtkImageData.h>
#include <vtkMatrix4x4.h>
#include <vtkNIFTIImageWriter.h>
#include <vtkNew.h>
#include <vtkOBJWriter.h>
#include <vtkPLYWriter.h>
#include <vtkPolyDataWriter.h>
#include <vtkSTLWriter.h>
#include <vtkSphereSource.h>
#include <vtkStringArray.h>
#include <vtkXMLPolyDataWriter.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>

using namespace coil::anatomy;

namespace {

std::string tempPath(const std::string &name)
{
    const auto dir = std::filesystem::temp_directory_path() / "coilpilot-tst-mesh"
                     / testing::UnitTest::GetInstance()->current_test_info()->name();
    std::filesystem::create_directories(dir);
    return (dir / name).string();
}

Eigen::Vector3d centroid(const SurfaceMesh &mesh)
{
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (const auto &v : mesh.verticesLpsMm)
        sum += v;
    return sum / double(mesh.verticesLpsMm.size());
}

double meanDistance(const SurfaceMesh &mesh, const Eigen::Vector3d &centre)
{
    double sum = 0.0;
    for (const auto &v : mesh.verticesLpsMm)
        sum += (v - centre).norm();
    return sum / double(mesh.verticesLpsMm.size());
}

vtkSmartPointer<vtkPolyData> sphere(const Eigen::Vector3d &centre, double radius, int resolution = 24)
{
    vtkNew<vtkSphereSource> source;
    source->SetCenter(centre.x(), centre.y(), centre.z());
    source->SetRadius(radius);
    source->SetThetaResolution(resolution);
    source->SetPhiResolution(resolution);
    source->Update();
    return source->GetOutput();
}

void addSpaceField(vtkPolyData *data, const char *space)
{
    vtkNew<vtkStringArray> array;
    array->SetName("SPACE");
    array->InsertNextValue(space);
    data->GetFieldData()->AddArray(array);
}

// A sphere of value 1000 in a background of −1000 (HU-like), centred on voxel `centre`.
std::vector<std::int16_t> sphereVoxels(int n, const Eigen::Vector3d &centre, double radiusVoxels)
{
    std::vector<std::int16_t> voxels(std::size_t(n) * n * n);
    for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i)
                voxels[std::size_t((k * n + j) * n + i)] =
                    (Eigen::Vector3d(i, j, k) - centre).norm() < radiusVoxels ? 1000 : -1000;
    return voxels;
}

} // namespace

TEST(MeshReaders, EverySurfaceFormatReadsBackInLps)
{
    // GIVEN a sphere at an off-centre LPS position, written in RAS (as 3D Slicer writes).
    const Eigen::Vector3d centreLps(12.0, -7.0, 40.0);
    const Eigen::Vector3d centreRas(-12.0, 7.0, 40.0);
    auto ras = sphere(centreRas, 9.0);
    const std::string header = "3D Slicer output. SPACE=RAS";

    std::vector<std::string> files;
    {
        vtkNew<vtkSTLWriter> w;
        w->SetInputData(ras);
        w->SetHeader(header.c_str());
        w->SetFileTypeToBinary();
        files.push_back(tempPath("sphere.stl"));
        w->SetFileName(files.back().c_str());
        ASSERT_EQ(w->Write(), 1);
    }
    {
        vtkNew<vtkPLYWriter> w;
        w->SetInputData(ras);
        w->AddComment("SPACE=RAS");
        files.push_back(tempPath("sphere.ply"));
        w->SetFileName(files.back().c_str());
        ASSERT_EQ(w->Write(), 1);
    }
    {
        vtkNew<vtkPolyDataWriter> w;
        w->SetInputData(ras);
        w->SetHeader(header.c_str());
        files.push_back(tempPath("sphere.vtk"));
        w->SetFileName(files.back().c_str());
        ASSERT_EQ(w->Write(), 1);
    }
    {
        vtkNew<vtkPolyData> copy;
        copy->DeepCopy(ras);
        addSpaceField(copy, "RAS");
        vtkNew<vtkXMLPolyDataWriter> w;
        w->SetInputData(copy);
        files.push_back(tempPath("sphere.vtp"));
        w->SetFileName(files.back().c_str());
        ASSERT_EQ(w->Write(), 1);
    }
    // WHEN each is read THEN the sphere is where it is in LPS, and RAS was found in the file.
    for (const auto &file : files) {
        auto mesh = readAnatomy(file);
        ASSERT_TRUE(mesh.ok()) << mesh.error();
        EXPECT_EQ(mesh.value().source.system, CoordinateSystem::RAS) << file;
        EXPECT_TRUE(mesh.value().source.stated) << file;
        EXPECT_LT((centroid(mesh.value()) - centreLps).norm(), 1e-3) << file;
        EXPECT_NEAR(meanDistance(mesh.value(), centreLps), 9.0, 1e-3) << file;
        EXPECT_GT(mesh.value().triangleCount(), 500u) << file;
    }
}

TEST(MeshReaders, ObjWithoutATagIsTakenAsLps)
{
    const Eigen::Vector3d centre(3.0, 4.0, 5.0);
    vtkNew<vtkOBJWriter> w;
    w->SetInputData(sphere(centre, 5.0));
    const std::string file = tempPath("sphere.obj");
    w->SetFileName(file.c_str());
    ASSERT_EQ(w->Write(), 1);
    auto mesh = readAnatomy(file);
    ASSERT_TRUE(mesh.ok()) << mesh.error();
    EXPECT_EQ(mesh.value().source.system, CoordinateSystem::LPS);
    EXPECT_FALSE(mesh.value().source.stated);
    EXPECT_LT((centroid(mesh.value()) - centre).norm(), 1e-3);
}

TEST(MeshReaders, LargeMeshesAreDecimatedForDisplayAndSaySo)
{
    vtkNew<vtkXMLPolyDataWriter> w;
    w->SetInputData(sphere(Eigen::Vector3d::Zero(), 10.0, 200)); // ~79k triangles
    const std::string file = tempPath("dense.vtp");
    w->SetFileName(file.c_str());
    ASSERT_EQ(w->Write(), 1);
    AnatomyOptions options;
    options.maxTriangles = 20'000;
    auto mesh = readAnatomy(file, options);
    ASSERT_TRUE(mesh.ok()) << mesh.error();
    EXPECT_LE(mesh.value().triangleCount(), 20'000u);
    EXPECT_GT(mesh.value().triangleCount(), 5'000u);
    ASSERT_FALSE(mesh.value().warnings.empty());
    EXPECT_NE(mesh.value().warnings.front().find("reduced from"), std::string::npos);
    EXPECT_NEAR(meanDistance(mesh.value(), Eigen::Vector3d::Zero()), 10.0, 0.1);
}

TEST(VolumeReader, NrrdWithObliqueAxesLandsWhereTheHeaderSays)
{
    // GIVEN a 40³ short volume whose voxel axes are rotated 30° about z and scaled 0.8 mm,
    // in RAS, with a sphere of radius 8 voxels at voxel (20, 18, 22).
    const int n = 40;
    const Eigen::Vector3d voxelCentre(20, 18, 22);
    const auto voxels = sphereVoxels(n, voxelCentre, 8.0);
    const double c = std::cos(M_PI / 6), s = std::sin(M_PI / 6), h = 0.8;
    Eigen::Matrix3d directions;
    directions << h * c, -h * s, 0, h * s, h * c, 0, 0, 0, h;
    const Eigen::Vector3d originRas(-30.0, 12.0, 5.0);
    const std::string file = tempPath("ct.nrrd");
    {
        std::ofstream out(file, std::ios::binary);
        out << "NRRD0004\n# Complete NRRD file format specification at:\n"
               "type: short\ndimension: 3\nspace: right-anterior-superior\nsizes: 40 40 40\n"
            << "space directions: (" << directions(0, 0) << "," << directions(1, 0) << "," << directions(2, 0)
            << ") (" << directions(0, 1) << "," << directions(1, 1) << "," << directions(2, 1) << ") ("
            << directions(0, 2) << "," << directions(1, 2) << "," << directions(2, 2) << ")\n"
            << "kinds: domain domain domain\nendian: little\nencoding: raw\n"
            << "space origin: (" << originRas.x() << "," << originRas.y() << "," << originRas.z() << ")\n\n";
        out.write(reinterpret_cast<const char *>(voxels.data()), std::streamsize(voxels.size() * 2));
    }
    // WHEN it is surfaced (Otsu picks the iso-value between −1000 and 1000)
    auto mesh = readAnatomy(file);
    ASSERT_TRUE(mesh.ok()) << mesh.error();
    // THEN the sphere's centre is the header's image of the voxel centre, in LPS.
    Eigen::Vector3d ras = originRas + directions * voxelCentre;
    const Eigen::Vector3d lps(-ras.x(), -ras.y(), ras.z());
    EXPECT_EQ(mesh.value().source.system, CoordinateSystem::RAS);
    EXPECT_LT((centroid(mesh.value()) - lps).norm(), 0.1);
    EXPECT_NEAR(meanDistance(mesh.value(), lps), 8.0 * h, 0.3);
}

TEST(VolumeReader, MetaImageIsLpsWithItsTransformMatrix)
{
    const int n = 32;
    const Eigen::Vector3d voxelCentre(14, 16, 15);
    const auto voxels = sphereVoxels(n, voxelCentre, 7.0);
    const std::string file = tempPath("ct.mha");
    {
        std::ofstream out(file, std::ios::binary);
        out << "ObjectType = Image\nNDims = 3\nBinaryData = True\nBinaryDataByteOrderMSB = False\n"
               "CompressedData = False\nTransformMatrix = 0 1 0 -1 0 0 0 0 1\nOffset = 10 20 30\n"
               "CenterOfRotation = 0 0 0\nAnatomicalOrientation = RAI\nElementSpacing = 0.5 0.5 1.5\n"
               "DimSize = 32 32 32\nElementType = MET_SHORT\nElementDataFile = LOCAL\n";
        out.write(reinterpret_cast<const char *>(voxels.data()), std::streamsize(voxels.size() * 2));
    }
    auto mesh = readAnatomy(file);
    ASSERT_TRUE(mesh.ok()) << mesh.error();
    // i runs along +y, j along −x (the matrix lists each axis's direction in turn).
    const Eigen::Vector3d expected(10 - 0.5 * 16, 20 + 0.5 * 14, 30 + 1.5 * 15);
    EXPECT_LT((centroid(mesh.value()) - expected).norm(), 0.2);
}

TEST(VolumeReader, NiftiUsesItsQformInRas)
{
    const int n = 32;
    vtkNew<vtkImageData> image;
    image->SetDimensions(n, n, n);
    image->SetSpacing(1.0, 1.0, 2.0);
    image->AllocateScalars(VTK_SHORT, 1);
    const auto voxels = sphereVoxels(n, Eigen::Vector3d(16, 12, 16), 6.0);
    std::copy(voxels.begin(), voxels.end(), static_cast<std::int16_t *>(image->GetScalarPointer()));
    vtkNew<vtkMatrix4x4> qform; // VTK data coordinates to RAS: a translation
    qform->SetElement(0, 3, 40.0);
    qform->SetElement(1, 3, -25.0);
    qform->SetElement(2, 3, 10.0);
    vtkNew<vtkNIFTIImageWriter> writer;
    writer->SetInputData(image);
    writer->SetQFormMatrix(qform);
    const std::string file = tempPath("ct.nii.gz");
    writer->SetFileName(file.c_str());
    writer->Write();
    auto mesh = readAnatomy(file);
    ASSERT_TRUE(mesh.ok()) << mesh.error();
    const Eigen::Vector3d ras(40.0 + 16, -25.0 + 12, 10.0 + 2.0 * 16);
    EXPECT_LT((centroid(mesh.value()) - Eigen::Vector3d(-ras.x(), -ras.y(), ras.z())).norm(), 0.2);
    EXPECT_EQ(mesh.value().source.system, CoordinateSystem::RAS);
}

TEST(MeshReaders, BadFilesAreRefusedByName)
{
    const std::string png = std::string("\x89PNG\r\n\x1a\n\0\0\0\rIHDR", 16);
    for (const char *name : {"heart.stl", "heart.ply", "heart.vtp", "heart.vtk", "ct.nrrd", "ct.mha", "ct.nii",
                             "ct.nii.gz"}) {
        const std::string file = tempPath(name);
        std::ofstream(file, std::ios::binary) << png;
        auto mesh = readAnatomy(file);
        ASSERT_FALSE(mesh.ok()) << name;
        EXPECT_NE(mesh.error().find(name), std::string::npos) << mesh.error();
        EXPECT_NE(mesh.error().find("not"), std::string::npos) << mesh.error();
    }
    // An empty mesh: a valid .vtp with points but no surface.
    vtkNew<vtkPolyData> pointsOnly;
    pointsOnly->DeepCopy(sphere(Eigen::Vector3d::Zero(), 1.0));
    pointsOnly->SetPolys(vtkNew<vtkCellArray>());
    vtkNew<vtkXMLPolyDataWriter> w;
    w->SetInputData(pointsOnly);
    const std::string empty = tempPath("points-only.vtp");
    w->SetFileName(empty.c_str());
    ASSERT_EQ(w->Write(), 1);
    auto mesh = readAnatomy(empty);
    ASSERT_FALSE(mesh.ok());
    EXPECT_NE(mesh.error().find("no surface"), std::string::npos) << mesh.error();

    auto unknown = readAnatomy(tempPath("heart.3mf"));
    ASSERT_FALSE(unknown.ok());
    EXPECT_NE(unknown.error().find("not an anatomy format"), std::string::npos);
}

TEST(VolumeReader, AnIsoValueOutsideTheVolumeIsAnError)
{
    const int n = 16;
    const auto voxels = sphereVoxels(n, Eigen::Vector3d(8, 8, 8), 4.0);
    const std::string file = tempPath("small.nrrd");
    {
        std::ofstream out(file, std::ios::binary);
        out << "NRRD0004\ntype: short\ndimension: 3\nsizes: 16 16 16\nendian: little\nencoding: raw\n\n";
        out.write(reinterpret_cast<const char *>(voxels.data()), std::streamsize(voxels.size() * 2));
    }
    AnatomyOptions options;
    options.isoValue = 5000.0;
    auto mesh = readAnatomy(file, options);
    ASSERT_FALSE(mesh.ok());
    EXPECT_NE(mesh.error().find("no surface at iso-value 5000"), std::string::npos) << mesh.error();
}

TEST(VolumeReader, NaNVoxelsAreIgnoredAndHugeVolumesRefusedBeforeReading)
{
    // A float volume with NaN outside its field of view, as float CTs have.
    const int n = 24;
    std::vector<float> voxels(std::size_t(n) * n * n);
    for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                const double r = (Eigen::Vector3d(i, j, k) - Eigen::Vector3d(12, 12, 12)).norm();
                voxels[std::size_t((k * n + j) * n + i)] = i < 3 ? std::nanf("") : (r < 6.0 ? 900.0f : -900.0f);
            }
    const std::string file = tempPath("nan.nrrd");
    {
        std::ofstream out(file, std::ios::binary);
        out << "NRRD0004\ntype: float\ndimension: 3\nsizes: 24 24 24\nendian: little\nencoding: raw\n\n";
        out.write(reinterpret_cast<const char *>(voxels.data()), std::streamsize(voxels.size() * 4));
    }
    auto mesh = readAnatomy(file);
    ASSERT_TRUE(mesh.ok()) << mesh.error();
    EXPECT_LT((centroid(mesh.value()) - Eigen::Vector3d(12, 12, 12)).norm(), 0.3);

    const std::string huge = tempPath("huge.nrrd");
    std::ofstream(huge, std::ios::binary) << "NRRD0004\ntype: short\ndimension: 3\nsizes: 5000 5000 5000\n"
                                             "endian: little\nencoding: raw\n\n0000";
    auto refused = readAnatomy(huge);
    ASSERT_FALSE(refused.ok());
    EXPECT_NE(refused.error().find("declares 1.25e+11 voxels"), std::string::npos) << refused.error();
}
