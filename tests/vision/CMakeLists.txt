# SPDX-License-Identifier: BSD-3-Clause
add_executable(tst_vision
    scenes.cpp scenes.h
    tst_assignment.cpp
    tst_cameracalibration.cpp
    tst_foreigncamera.cpp
    tst_imageheader.cpp
    tst_opencvthreads.cpp
    tst_planfiles.cpp
    tst_realcamera.cpp
    tst_photosweep.cpp
    tst_platephoto.cpp
    tst_syntheticplatephoto.cpp
    tst_tonecurve.cpp
)
target_link_libraries(tst_vision PRIVATE CoilPilot::vision GTest::gtest_main)
gtest_discover_tests(tst_vision DISCOVERY_MODE PRE_TEST PROPERTIES LABELS unit)
target_compile_definitions(tst_vision PRIVATE COILPILOT_TEST_DATA_DIR="${COILPILOT_TEST_DATA_DIR}"
                                            COILPILOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
