# SPDX-License-Identifier: BSD-3-Clause
cmake_minimum_required(VERSION 3.25)
project(CoilPilot VERSION 0.1.0 DESCRIPTION "Bench console for a soft robotic catheter"
        HOMEPAGE_URL "https://coilpilot.invalid" LANGUAGES CXX)

option(COILPILOT_BUILD_TESTS "Build the test suite" ON)
option(COILPILOT_BUILD_BENCHMARKS "Build the Google Benchmark executables" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
    set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

add_compile_options(-Wall -Wextra -pedantic)
add_compile_definitions(QT_NO_CAST_FROM_ASCII QT_NO_CAST_TO_ASCII QT_USE_QSTRINGBUILDER
                        QT_NO_FOREACH)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
# Debian's OpenIGTLink 1.11 ships an old-style config (variables, no target): wrap it.
find_package(OpenIGTLink REQUIRED)
# The session reader walks long recordings through SQLite itself (the library under Qt's driver).
find_package(SQLite3 REQUIRED)
find_library(COILPILOT_OPENIGTLINK_LIBRARY OpenIGTLink HINTS ${OpenIGTLink_LIBRARY_DIRS} REQUIRED)
add_library(OpenIGTLink::OpenIGTLink UNKNOWN IMPORTED)
set_target_properties(OpenIGTLink::OpenIGTLink PROPERTIES IMPORTED_LOCATION "${COILPILOT_OPENIGTLINK_LIBRARY}"
                      INTERFACE_INCLUDE_DIRECTORIES "${OpenIGTLink_INCLUDE_DIRS}")
find_package(Qt6 6.4 REQUIRED COMPONENTS Core Concurrent Gui Network Sql SerialPort Bluetooth Widgets Charts Svg 3DCore 3DRender 3DExtras 3DLogic
             LinguistTools)
qt_standard_project_setup()

if(COILPILOT_BUILD_TESTS)
    enable_testing()
    find_package(GTest REQUIRED)
    find_package(Qt6 6.4 REQUIRED COMPONENTS Test)
endif()
if(COILPILOT_BUILD_BENCHMARKS)
    find_package(benchmark REQUIRED)
endif()

add_subdirectory(core)
add_subdirectory(devices)
add_subdirectory(ui)
add_subdirectory(app)
add_subdirectory(translations)
add_subdirectory(packaging)
if(COILPILOT_BUILD_TESTS)
    add_subdirectory(tests)
endif()
