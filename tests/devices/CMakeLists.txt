# SPDX-License-Identifier: BSD-3-Clause
add_executable(tst_devices tst_benchprofile.cpp tst_simbench.cpp tst_simhandle.cpp)
target_link_libraries(tst_devices PRIVATE CoilPilot::devices GTest::gtest_main)
target_compile_definitions(tst_devices PRIVATE COILPILOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(tst_devices DISCOVERY_MODE PRE_TEST PROPERTIES LABELS unit)

add_executable(tst_sessionfile tst_sessionfile.cpp)
target_link_libraries(tst_sessionfile PRIVATE CoilPilot::devices Qt6::Sql GTest::gtest)
gtest_discover_tests(tst_sessionfile DISCOVERY_MODE PRE_TEST PROPERTIES LABELS unit)

# The real drivers against emulators of the other side, over pseudo-terminals.
add_executable(tst_serialdevices tst_serialpump.cpp tst_combinedapi.cpp tst_aurora.cpp tst_serialhandle.cpp
    emulators/pumpfirmware.cpp emulators/pumpfirmware.h emulators/aurorafirmware.cpp emulators/aurorafirmware.h
    emulators/handlefirmware.cpp emulators/handlefirmware.h)
target_link_libraries(tst_serialdevices PRIVATE CoilPilot::devices Qt6::Core GTest::gtest)
target_include_directories(tst_serialdevices PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
gtest_discover_tests(tst_serialdevices DISCOVERY_MODE PRE_TEST PROPERTIES LABELS unit)
