# SPDX-License-Identifier: BSD-3-Clause
# libFuzzer targets for the text parsers, the guards in front of VTK and OpenCV and the
# OpenIGTLink frame parser, a project of its own because libFuzzer needs clang while the
# console builds with GCC:
#   cmake -S tests/fuzz -B build/fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ && cmake --build build/fuzz
#   build/fuzz/fuzz_markups corpus/ -max_total_time=60
# The test suite runs each one briefly (run_fuzzers.sh). The parsers are VTK-free; all but
# the bench profile's are Qt-free too. The profile's target links Debian's Qt6Core (built by
# GCC, not instrumented): what the fuzzer sees and sanitizes is our code and Qt's inline
# code in it, which is the part of the profile reader that can be wrong. The frame parser
# takes its CRC-64 from Debian's libOpenIGTLink (not instrumented either).
cmake_minimum_required(VERSION 3.25)
project(CoilPilotFuzz LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "libFuzzer targets need clang: -DCMAKE_CXX_COMPILER=clang++")
endif()
find_package(Eigen3 3.4 REQUIRED NO_MODULE)

set(root "${CMAKE_CURRENT_SOURCE_DIR}/../..")
add_compile_options(-g -O1 -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined)
add_link_options(-fsanitize=fuzzer,address,undefined)

add_library(parsers STATIC
    ${root}/core/json.cpp
    ${root}/core/path/landmarkcsv.cpp
    ${root}/core/anatomy/coordinatesystem.cpp
    ${root}/core/anatomy/csvlandmarkreader.cpp
    ${root}/core/anatomy/declaredsizes.cpp
    ${root}/core/anatomy/fcsvreader.cpp
    ${root}/core/anatomy/filebytes.cpp
    ${root}/core/anatomy/landmarkset.cpp
    ${root}/core/files/pathcheck.cpp
    ${root}/core/anatomy/markupsjsonreader.cpp
    ${root}/core/vision/imageheader.cpp
)
target_include_directories(parsers PUBLIC ${root})
target_link_libraries(parsers PUBLIC Eigen3::Eigen)

foreach(name json markups fcsv csv declaredsizes imageheader)
    add_executable(fuzz_${name} fuzz_${name}.cpp)
    target_link_libraries(fuzz_${name} PRIVATE parsers)
endforeach()

# Debian's OpenIGTLink 1.11 ships an old-style config (variables, no target).
find_package(OpenIGTLink REQUIRED)
find_library(FUZZ_OPENIGTLINK_LIBRARY OpenIGTLink HINTS ${OpenIGTLink_LIBRARY_DIRS} REQUIRED)
add_library(igtlframe STATIC ${root}/devices/igtl/igtlframe.cpp)
target_include_directories(igtlframe PUBLIC ${root} ${OpenIGTLink_INCLUDE_DIRS})
target_link_libraries(igtlframe PUBLIC Eigen3::Eigen ${FUZZ_OPENIGTLINK_LIBRARY})
add_executable(fuzz_igtl fuzz_igtl.cpp)
target_link_libraries(fuzz_igtl PRIVATE igtlframe)

# The wire codecs of the pump controller and of the Aurora (NDI Combined API), and the
# session file's point lists.
add_library(wire STATIC
    ${root}/core/loopstate.cpp
    ${root}/devices/devicetypes.cpp
    ${root}/devices/serial/pumpprotocol.cpp
    ${root}/devices/ndi/combinedapi.cpp
    ${root}/devices/session/sessionpoints.cpp
)
target_include_directories(wire PUBLIC ${root})
target_link_libraries(wire PUBLIC Eigen3::Eigen)
foreach(name pump combinedapi sessionrows)
    add_executable(fuzz_${name} fuzz_${name}.cpp)
    target_link_libraries(fuzz_${name} PRIVATE wire)
endforeach()

# The bench profile: the strict JSON reader, then the profile's fields.
find_package(Qt6 6.4 REQUIRED COMPONENTS Core)
add_library(profile STATIC
    ${root}/core/model/balloon.cpp
    ${root}/core/model/dls.cpp
    ${root}/core/json.cpp
    ${root}/core/model/kinematics.cpp
    ${root}/core/model/planner.cpp
    ${root}/core/model/adaptation.cpp
    ${root}/core/procedure/torquecalibration.cpp
    ${root}/devices/benchprofile.cpp
    ${root}/devices/settingtext.cpp
    ${root}/core/files/pathcheck.cpp
)
target_include_directories(profile PUBLIC ${root})
target_link_libraries(profile PUBLIC Eigen3::Eigen Qt6::Core)
target_compile_definitions(profile PUBLIC QT_NO_CAST_FROM_ASCII QT_NO_CAST_TO_ASCII QT_USE_QSTRINGBUILDER)
add_executable(fuzz_profile fuzz_profile.cpp)
target_link_libraries(fuzz_profile PRIVATE profile)
