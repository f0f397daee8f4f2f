# SPDX-License-Identifier: BSD-3-Clause
# Benchmarks: built with COILPILOT_BUILD_BENCHMARKS (dev and release presets), never run by
# ctest; their figures go into resources/guide/performance.md.
add_executable(bench_core bench_core.cpp)
target_link_libraries(bench_core PRIVATE CoilPilot::core benchmark::benchmark)

# The accuracy tests' scenes, so that the benchmark measures what the tests check.
add_executable(bench_vision bench_vision.cpp ../vision/scenes.cpp)
target_include_directories(bench_vision PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(bench_vision PRIVATE CoilPilot::vision benchmark::benchmark)

add_executable(bench_control bench_control.cpp)
target_link_libraries(bench_control PRIVATE coilpilot_app benchmark::benchmark)
target_compile_definitions(bench_control PRIVATE COILPILOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore CommonDataModel IOXML IOGeometry FiltersCore FiltersSources)
add_executable(bench_console bench_console.cpp)
target_link_libraries(bench_console PRIVATE coilpilot_app CoilPilot::ui CoilPilot::devices Qt6::Widgets
    VTK::IOGeometry VTK::FiltersSources)
vtk_module_autoinit(TARGETS bench_console MODULES VTK::IOGeometry VTK::FiltersSources)

add_executable(bench_anatomy bench_anatomy.cpp)
target_link_libraries(bench_anatomy PRIVATE CoilPilot::anatomy benchmark::benchmark
    VTK::CommonCore VTK::CommonDataModel VTK::IOXML VTK::FiltersCore VTK::FiltersSources)
vtk_module_autoinit(TARGETS bench_anatomy MODULES VTK::IOXML VTK::FiltersSources)

add_executable(bench_session bench_session.cpp)
target_link_libraries(bench_session PRIVATE coilpilot_app CoilPilot::devices benchmark::benchmark)

add_executable(bench_report bench_report.cpp)
target_link_libraries(bench_report PRIVATE coilpilot_commands coilpilot_app CoilPilot::devices Qt6::Gui benchmark::benchmark)
target_compile_definitions(bench_report PRIVATE COILPILOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Issue 35's matrix of benches, on the tests' own bench harness (tests/app/benchtrace.h).
add_executable(bench_tracking bench_tracking.cpp)
target_link_libraries(bench_tracking PRIVATE coilpilot_benchtrace)
