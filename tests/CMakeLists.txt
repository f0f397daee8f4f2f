# SPDX-License-Identifier: BSD-3-Clause
# One folder per layer, mirroring the source tree; data/ holds the fixtures.
# Labels: unit (Qt-free and headless), gui (widgets, offscreen), render (Qt3D under Xvfb).
include(GoogleTest)
set(COILPILOT_TEST_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data")

add_subdirectory(core)
add_subdirectory(files)
add_subdirectory(vision)
add_subdirectory(anatomy)
add_subdirectory(devices)
add_subdirectory(app)
add_subdirectory(ui)
add_subdirectory(translations)
if(COILPILOT_BUILD_BENCHMARKS)
    add_subdirectory(benchmarks)
endif()

# A short bounded fuzz run of the text parsers (libFuzzer, built with clang on the side).
add_test(NAME fuzz_parsers
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run_fuzzers.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/fuzz 10)
set_tests_properties(fuzz_parsers PROPERTIES LABELS unit TIMEOUT 900)

# The Debian package: built by CPack, unpacked into a throwaway root, run from there.
add_test(NAME packaging.deb COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/packaging/package_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(packaging.deb PROPERTIES LABELS integration TIMEOUT 600
                     PASS_REGULAR_EXPRESSION "PASS:" FAIL_REGULAR_EXPRESSION "FAIL:")
