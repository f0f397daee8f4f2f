# SPDX-License-Identifier: BSD-3-Clause
find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore CommonDataModel IOXML IOLegacy IOGeometry IOPLY IOImage
             FiltersSources)
add_executable(tst_anatomy tst_hostilefiles.cpp tst_landmarkreaders.cpp tst_meshreaders.cpp)
target_link_libraries(tst_anatomy PRIVATE CoilPilot::anatomy GTest::gtest_main
    VTK::CommonCore VTK::CommonDataModel VTK::IOXML VTK::IOLegacy VTK::IOGeometry VTK::IOPLY VTK::IOImage
    VTK::FiltersSources)
vtk_module_autoinit(TARGETS tst_anatomy MODULES VTK::IOXML VTK::IOLegacy VTK::IOGeometry VTK::IOPLY VTK::IOImage
                    VTK::FiltersSources)
target_compile_definitions(tst_anatomy PRIVATE COILPILOT_TEST_DATA_DIR="${COILPILOT_TEST_DATA_DIR}"
                                               COILPILOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(tst_anatomy DISCOVERY_MODE PRE_TEST PROPERTIES LABELS unit)
