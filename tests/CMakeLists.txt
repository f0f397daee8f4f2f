# SPDX-License-Identifier: BSD-3-Clause
# One folder per layer, mirroring the source tree; data/ holds the fixtures.
# Labels: unit (Qt-free and headless), gui (widgets, offscreen), render (Qt3D under Xvfb).
include(GoogleTest)
set(COILPILOT_TEST_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data")

add_subdirectory(core)
add_subdirectory(anatomy)
add_subdirectory(devices)
add_subdirectory(app)
add_subdirectory(ui)
if(COILPILOT_BUILD_BENCHMARKS)
    add_subdirectory(benchmarks)
endif()
