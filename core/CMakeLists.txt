# SPDX-License-Identifier: BSD-3-Clause
# The Qt-free core: models, kinematics, planner, splines. Eigen only.
add_library(coilpilot_core STATIC
    csvfields.h
    format.h
    json.cpp json.h
    loopstate.cpp loopstate.h
    model/balloon.cpp model/balloon.h
    model/benchfit.cpp model/benchfit.h
    model/dls.cpp model/dls.h
    model/kinematics.cpp model/kinematics.h
    model/planner.cpp model/planner.h
    model/adaptation.cpp model/adaptation.h
    model/workspace.cpp model/workspace.h
    path/closedspline.cpp path/closedspline.h
    path/landmarkcsv.cpp path/landmarkcsv.h
    path/registration.cpp path/registration.h
    path/tissue.cpp path/tissue.h
    procedure/anchormedium.cpp procedure/anchormedium.h
    procedure/deploymentmonitor.cpp procedure/deploymentmonitor.h
    procedure/loadingcheck.cpp procedure/loadingcheck.h
    procedure/procedure.cpp procedure/procedure.h
    procedure/torquecalibration.cpp procedure/torquecalibration.h
    procedure/torquefilter.cpp procedure/torquefilter.h
    procedure/torquepairs.cpp procedure/torquepairs.h
    result.h
    textencoding.h
)
add_library(CoilPilot::core ALIAS coilpilot_core)
target_include_directories(coilpilot_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(coilpilot_core PUBLIC Eigen3::Eigen)
target_compile_features(coilpilot_core PUBLIC cxx_std_20)

add_subdirectory(files)
add_subdirectory(anatomy)
add_subdirectory(vision)
