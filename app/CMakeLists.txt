# SPDX-License-Identifier: BSD-3-Clause
# The composition root. coilpilot_app holds what main() wires together, so that the tests
# can drive the same code; the executable is main() alone.
add_library(coilpilot_app STATIC
    anchorprocedure.cpp anchorprocedure.h
    benchcalibration.cpp benchcalibration.h
    calibrateactuatorcommand.cpp calibrateactuatorcommand.h
    calibratecommand.cpp calibratecommand.h
    calibratetorquecommand.cpp calibratetorquecommand.h
    calibratetrackercommand.cpp calibratetrackercommand.h
    calibrationrun.cpp calibrationrun.h
    console.cpp console.h
    controlengine.cpp controlengine.h
    controlloop.cpp controlloop.h
    fitcommand.cpp fitcommand.h
    implantcommand.cpp implantcommand.h
    landmarkfile.cpp landmarkfile.h
    loopdata.h
    measurecommand.cpp measurecommand.h
    measurement.cpp measurement.h
    outputdevice.cpp outputdevice.h
    optiontext.h
    probe.cpp probe.h
    probecommand.cpp probecommand.h
    replaycommand.cpp replaycommand.h
    replaycontroller.cpp replaycontroller.h
    report.cpp report.h
    scriptedoperator.cpp scriptedoperator.h
    sessionjson.cpp sessionjson.h
    sessionrecorder.cpp sessionrecorder.h
    simcalibration.cpp simcalibration.h
    simrun.cpp simrun.h
    tracecommand.cpp tracecommand.h
    torquecalibrate.cpp torquecalibrate.h
    tracefigures.cpp tracefigures.h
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

qt_add_executable(coilpilot main.cpp)
target_compile_definitions(coilpilot PRIVATE COILPILOT_VERSION="${PROJECT_VERSION}")
target_link_libraries(coilpilot PRIVATE coilpilot_app CoilPilot::ui CoilPilot::devices Qt6::Widgets Qt6::Network)
install(TARGETS coilpilot RUNTIME DESTINATION bin)
