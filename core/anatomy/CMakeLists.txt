# SPDX-License-Identifier: BSD-3-Clause
# Landmark and anatomy import. VTK stays inside this target: its public headers name only
# Eigen and standard types. Only non-Qt, non-rendering VTK modules (DESIGN.md).
find_package(VTK 9.1 REQUIRED COMPONENTS
    CommonCore CommonDataModel CommonExecutionModel IOXML IOLegacy IOGeometry IOPLY IOImage
    FiltersCore FiltersGeneral ImagingCore)

# The text parsers alone (no VTK), also compiled into the fuzz targets (tests/fuzz).
add_library(coilpilot_landmarktext STATIC
    coordinatesystem.cpp coordinatesystem.h
    csvlandmarkreader.cpp
    declaredsizes.cpp declaredsizes.h
    fcsvreader.cpp
    filebytes.cpp filebytes.h
    landmarkset.cpp landmarkset.h
    markupsjsonreader.cpp
)
target_link_libraries(coilpilot_landmarktext PUBLIC CoilPilot::core PRIVATE CoilPilot::files)

add_library(coilpilot_anatomy STATIC
    landmarkreader.cpp landmarkreader.h
    meshreader.cpp meshreader.h
    polydatafile.cpp polydatafile.h
    volumereader.cpp
    vtkerrors.cpp vtkerrors.h
    vtkpointsetreader.cpp
)
add_library(CoilPilot::anatomy ALIAS coilpilot_anatomy)
target_link_libraries(coilpilot_anatomy
    PUBLIC coilpilot_landmarktext CoilPilot::core
    PRIVATE VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel VTK::IOXML VTK::IOLegacy
            VTK::IOGeometry VTK::IOPLY VTK::IOImage VTK::FiltersCore VTK::FiltersGeneral VTK::ImagingCore
)
vtk_module_autoinit(TARGETS coilpilot_anatomy MODULES
    VTK::CommonCore VTK::CommonDataModel VTK::IOXML VTK::IOLegacy VTK::IOGeometry VTK::IOPLY VTK::IOImage
    VTK::FiltersCore VTK::FiltersGeneral VTK::ImagingCore)
