# SPDX-License-Identifier: BSD-3-Clause
# Implant error measurement from a top-view photo of the simulator plate (OpenCV).
# Only the OpenCV modules below are linked: Debian's highgui and videoio pull Qt5, which must
# never be loaded into the process (DESIGN.md, "Never link a Qt5 library").
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d aruco features2d)

add_library(coilpilot_vision STATIC
    anchormatching.cpp anchormatching.h
    assignment.cpp assignment.h
    bilinear.h
    blobcandidates.cpp blobcandidates.h
    blobrefine.cpp blobrefine.h
    calibrationfile.cpp calibrationfile.h
    cameracalibration.cpp cameracalibration.h
    circlefit.cpp circlefit.h
    imageheader.cpp imageheader.h
    implantmeasurement.h
    jsonfile.cpp jsonfile.h
    lightlevel.h
    markerframe.cpp markerframe.h
    measurediagnostics.cpp measurediagnostics.h
    measureoptions.h
    overlay.cpp overlay.h
    platephoto.cpp platephoto.h
    syntheticplatephoto.cpp syntheticplatephoto.h
    targetsfile.cpp targetsfile.h
    topview.cpp topview.h
)
add_library(CoilPilot::vision ALIAS coilpilot_vision)
target_link_libraries(coilpilot_vision PUBLIC CoilPilot::core ${OpenCV_LIBS} PRIVATE CoilPilot::files)
target_compile_features(coilpilot_vision PUBLIC cxx_std_20)

# OpenCV single-threaded under ThreadSanitizer (opencvthreads.cpp says why; empty otherwise).
# An object on every consumer's link line, not a member of the archive: a linker takes from
# an archive only the members that resolve a symbol, and nothing calls this one.
add_library(coilpilot_vision_threads OBJECT opencvthreads.cpp)
target_link_libraries(coilpilot_vision_threads PRIVATE opencv_core)
target_link_libraries(coilpilot_vision INTERFACE $<TARGET_OBJECTS:coilpilot_vision_threads>)
