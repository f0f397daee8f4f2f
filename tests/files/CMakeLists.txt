# SPDX-License-Identifier: BSD-3-Clause
add_executable(tst_files tst_files.cpp)
target_link_libraries(tst_files PRIVATE CoilPilot::files GTest::gtest_main)
gtest_discover_tests(tst_files DISCOVERY_MODE PRE_TEST PROPERTIES LABELS unit)
