# SPDX-License-Identifier: BSD-3-Clause
# The command line: one file per command, and what they share (commandline: messages and
# options; simrun and simcalibration: a headless run on the simulated bench). The runtime
# they drive is coilpilot_app's; nothing there includes a command.
add_library(coilpilot_commands STATIC
    calibrateactuatorcommand.cpp calibrateactuatorcommand.h
    calibratecommand.cpp calibratecommand.h
    calibratetorquecommand.cpp calibratetorquecommand.h
    calibratetrackercommand.cpp calibratetrackercommand.h
    commandhelp.cpp commandhelp.h
    commandline.cpp commandline.h
    fitcommand.cpp fitcommand.h
    implantcommand.cpp implantcommand.h
    measurecommand.cpp measurecommand.h
    probecommand.cpp probecommand.h
    replaycommand.cpp replaycommand.h
    reportcommand.cpp reportcommand.h
    simcalibration.cpp simcalibration.h
    simrun.cpp simrun.h
    tracecommand.cpp tracecommand.h
)
target_include_directories(coilpilot_commands PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(coilpilot_commands PRIVATE COILPILOT_VERSION="${PROJECT_VERSION}")
target_link_libraries(coilpilot_commands
    PUBLIC coilpilot_app
    PRIVATE CoilPilot::ui Qt6::Gui
)
