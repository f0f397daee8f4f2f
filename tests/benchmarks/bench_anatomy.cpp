// SPDX-License-Identifier: BSD-3-Clause
// Import of a 1-million-point .vtp (target ≤ 1 s), written as 3D Slicer writes models:
// XML, appended binary, zlib-compressed, with a SPACE field. Two readings of the same file:
// as landmarks (every point) and as an anatomy mesh (2 million triangles, reduced to the
// display budget).

#include "core/anatomy/landmarkreader.h"
#include "core/anatomy/meshreader.h"

#include <vtkBinnedDecimation.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkQuadricClustering.h>
#include <vtkSphereSource.h>
#include <vtkStringArray.h>
#include <vtkXMLPolyDataWriter.h>

#include <benchmark/benchmark.h>

#include <filesystem>

namespace {

const std::string &millionPointFile()
{
    static const std::string path = [] {
        const std::string file = (std::filesystem::temp_directory_path() / "coilpilot-bench-1M.vtp").string();
        vtkNew<vtkSphereSource> sphere;
        sphere->SetRadius(40.0);
        sphere->SetThetaResolution(1000);
        sphere->SetPhiResolution(1002); // 1000 × 1000 + 2 poles = 1,000,002 points
        sphere->Update();
        vtkNew<vtkPolyData> data;
        data->ShallowCopy(sphere->GetOutput());
        vtkNew<vtkStringArray> space;
        space->SetName("SPACE");
        space->InsertNextValue("LPS");
        data->GetFieldData()->AddArray(space);
        vtkNew<vtkXMLPolyDataWriter> writer;
        writer->SetInputData(data);
        writer->SetDataModeToAppended();
        writer->SetCompressorTypeToZLib();
        writer->SetFileName(file.c_str());
        writer->Write();
        return file;
    }();
    return path;
}

void BM_ImportVtpLandmarks1M(benchmark::State &state)
{
    const std::string &file = millionPointFile();
    std::size_t points = 0;
    for (auto _ : state) {
        auto set = coil::anatomy::readLandmarks(file);
        if (!set) {
            state.SkipWithError(set.error().c_str());
            return;
        }
        points = set.value().pointsLpsMm.size();
        benchmark::DoNotOptimize(set.value().pointsLpsMm.data());
    }
    state.counters["points"] = double(points);
}
BENCHMARK(BM_ImportVtpLandmarks1M)->Unit(benchmark::kMillisecond)->MinTime(2.0);

void BM_ImportVtpMesh1M(benchmark::State &state)
{
    const std::string &file = millionPointFile();
    coil::anatomy::AnatomyOptions options;
    options.maxTriangles = std::size_t(state.range(0));
    std::size_t triangles = 0;
    for (auto _ : state) {
        auto mesh = coil::anatomy::readAnatomy(file, options);
        if (!mesh) {
            state.SkipWithError(mesh.error().c_str());
            return;
        }
        triangles = mesh.value().triangleCount();
        benchmark::DoNotOptimize(mesh.value().verticesLpsMm.data());
    }
    state.counters["triangles"] = double(triangles);
}
// The display budget (150k), and no reduction at all (every one of the 2 million triangles).
BENCHMARK(BM_ImportVtpMesh1M)->Arg(150'000)->Arg(100'000'000)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// The two reductions the console could use, on the same 2-million-triangle surface (the
// sphere above, 40 mm) to about the console's 60,000-triangle display budget: a grid of 98³
// cells of 0.82 mm (about two triangles per occupied cell). Binning is what the import uses
// (core/anatomy/polydatafile.cpp); quadric clustering places each cell's vertex where it
// best keeps the surface's shape.
vtkPolyData *twoMillionTriangles()
{
    static vtkNew<vtkSphereSource> sphere;
    static bool made = false;
    if (!made) {
        sphere->SetRadius(40.0);
        sphere->SetThetaResolution(1000);
        sphere->SetPhiResolution(1002);
        sphere->Update();
        made = true;
    }
    return sphere->GetOutput();
}

void BM_ReduceByBinning2M(benchmark::State &state)
{
    vtkPolyData *mesh = twoMillionTriangles();
    double triangles = 0;
    for (auto _ : state) {
        vtkNew<vtkBinnedDecimation> binning;
        binning->SetInputData(mesh);
        binning->AutoAdjustNumberOfDivisionsOff();
        binning->SetNumberOfDivisions(98, 98, 98);
        binning->SetPointGenerationModeToBinAverages();
        binning->ProducePointDataOff();
        binning->Update();
        triangles = double(binning->GetOutput()->GetNumberOfPolys());
    }
    state.counters["triangles"] = triangles;
}
BENCHMARK(BM_ReduceByBinning2M)->Unit(benchmark::kMillisecond)->MinTime(2.0);

void BM_ReduceByQuadricClustering2M(benchmark::State &state)
{
    vtkPolyData *mesh = twoMillionTriangles();
    double triangles = 0;
    for (auto _ : state) {
        vtkNew<vtkQuadricClustering> clustering;
        clustering->SetInputData(mesh);
        clustering->AutoAdjustNumberOfDivisionsOff();
        clustering->SetNumberOfDivisions(98, 98, 98);
        clustering->UseInputPointsOff();
        clustering->Update();
        triangles = double(clustering->GetOutput()->GetNumberOfPolys());
    }
    state.counters["triangles"] = triangles;
}
BENCHMARK(BM_ReduceByQuadricClustering2M)->Unit(benchmark::kMillisecond)->MinTime(2.0);

} // namespace

BENCHMARK_MAIN();
