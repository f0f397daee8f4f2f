# SPDX-License-Identifier: BSD-3-Clause
# The composition root. coilpilot_app holds the runtime main() wires together (the engine
# and its thread, the recorder, the procedure, the replay, the console), so that the tests
# can drive the same code; commands/ holds the command line, one file per command; the
# executable is main() alone.
add_library(coilpilot_app STATIC
    calibration/benchcalibration.cpp calibration/benchcalibration.h
    calibration/calibrationrun.cpp calibration/calibrationrun.h
    calibration/torquecalibrate.cpp calibration/torquecalibrate.h
    console.cpp console.h
    replaycontroller.cpp replaycontroller.h
    reports/experimentreport.cpp reports/experimentreport.h
    reports/outputdevice.cpp reports/outputdevice.h
    reports/reporttext.cpp reports/reporttext.h
    reports/report.cpp reports/report.h
    reports/reportfigures.cpp reports/reportfigures.h
    reports/sessionlist.cpp reports/sessionlist.h
    reports/sessionreport.cpp reports/sessionreport.h
    reports/sessionruns.cpp reports/sessionruns.h
    reports/tracefigures.cpp reports/tracefigures.h
    runtime/anchorprocedure.cpp runtime/anchorprocedure.h
    runtime/controlengine.cpp runtime/controlengine.h
    runtime/controlloop.cpp runtime/controlloop.h
    runtime/landmarkfile.cpp runtime/landmarkfile.h
    runtime/loopdata.h
    runtime/measurement.cpp runtime/measurement.h
    runtime/probe.cpp runtime/probe.h
    runtime/realtime.cpp runtime/realtime.h
    runtime/scriptedoperator.cpp runtime/scriptedoperator.h
    runtime/sessionjson.cpp runtime/sessionjson.h
    runtime/sessionrecorder.cpp runtime/sessionrecorder.h
)
target_include_directories(coilpilot_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(coilpilot_app
    PUBLIC CoilPilot::core CoilPilot::files CoilPilot::anatomy CoilPilot::vision CoilPilot::devices Qt6::Core
    PRIVATE CoilPilot::ui Qt6::Widgets Qt6::Concurrent
)
qt_add_resources(coilpilot_app "coilpilot_look"
    PREFIX "/"
    BASE "${PROJECT_SOURCE_DIR}/resources"
    FILES "${PROJECT_SOURCE_DIR}/resources/style/console.qss"
          "${PROJECT_SOURCE_DIR}/resources/icons/coilpilot.svg"
          "${PROJECT_SOURCE_DIR}/resources/icons/estop.svg"
          "${PROJECT_SOURCE_DIR}/resources/icons/manual.svg"
          "${PROJECT_SOURCE_DIR}/resources/icons/pause.svg"
          "${PROJECT_SOURCE_DIR}/resources/icons/reset.svg"
          "${PROJECT_SOURCE_DIR}/resources/icons/resume.svg"
          "${PROJECT_SOURCE_DIR}/resources/icons/start.svg"
          "${PROJECT_SOURCE_DIR}/resources/icons/target.svg"
          "${PROJECT_SOURCE_DIR}/resources/icons/view-front.svg"
          "${PROJECT_SOURCE_DIR}/resources/icons/view-tool.svg"
          "${PROJECT_SOURCE_DIR}/resources/icons/view-top.svg"
)
qt_add_resources(coilpilot_app "coilpilot_data"
    PREFIX "/"
    BASE "${PROJECT_SOURCE_DIR}/resources"
    FILES "${PROJECT_SOURCE_DIR}/resources/landmarks/sample-annulus.csv"
          "${PROJECT_SOURCE_DIR}/resources/profiles/sim.json"
)

add_subdirectory(commands)

qt_add_executable(coilpilot main.cpp)
target_compile_definitions(coilpilot PRIVATE COILPILOT_VERSION="${PROJECT_VERSION}")
target_link_libraries(coilpilot PRIVATE coilpilot_commands coilpilot_app CoilPilot::ui CoilPilot::devices Qt6::Widgets Qt6::Network)
install(TARGETS coilpilot RUNTIME DESTINATION bin)
