# SPDX-License-Identifier: BSD-3-Clause
# The Qt-free core: models, kinematics, planner, splines. Eigen only.
add_library(coilpilot_core STATIC
    anchormedium.cpp anchormedium.h
    balloon.cpp balloon.h
    benchfit.cpp benchfit.h
    closedspline.cpp closedspline.h
    deploymentmonitor.cpp deploymentmonitor.h
    dls.cpp dls.h
    format.h
    json.cpp json.h
    kinematics.cpp kinematics.h
    landmarkcsv.cpp landmarkcsv.h
    loadingcheck.cpp loadingcheck.h
    loopstate.cpp loopstate.h
    planner.cpp planner.h
    procedure.cpp procedure.h
    registration.cpp registration.h
    torquecalibration.cpp torquecalibration.h
    csvfields.h
    torquepairs.cpp torquepairs.h
    tissue.cpp tissue.h
    torquefilter.cpp torquefilter.h
    workspace.cpp workspace.h
    result.h
)
add_library(CoilPilot::core ALIAS coilpilot_core)
target_include_directories(coilpilot_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(coilpilot_core PUBLIC Eigen3::Eigen)
target_compile_features(coilpilot_core PUBLIC cxx_std_20)

add_subdirectory(files)
add_subdirectory(anatomy)
add_subdirectory(vision)
