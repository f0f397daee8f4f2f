# SPDX-License-Identifier: BSD-3-Clause
add_executable(tst_core
    tst_balloon.cpp
    tst_benchfit.cpp
    tst_closedspline.cpp
    tst_dls.cpp
    tst_format.cpp
    tst_json.cpp
    tst_kinematics.cpp
    tst_landmarkcsv.cpp
    tst_planner.cpp
    tst_adaptation.cpp
    tst_procedure.cpp
    tst_registration.cpp
    tst_tissue.cpp
    tst_torquecalibration.cpp
    tst_torquedeployment.cpp
    tst_torqueloading.cpp
    tst_torquemedium.cpp
)
target_link_libraries(tst_core PRIVATE CoilPilot::core GTest::gtest_main)
target_compile_definitions(tst_core PRIVATE COILPILOT_TEST_DATA_DIR="${COILPILOT_TEST_DATA_DIR}")
gtest_discover_tests(tst_core DISCOVERY_MODE PRE_TEST PROPERTIES LABELS unit)
