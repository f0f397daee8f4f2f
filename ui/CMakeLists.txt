# SPDX-License-Identifier: BSD-3-Clause
# Widgets and the Qt3D scene: renders core value snapshots and emits intents; knows no
# device and no thread.
add_library(coilpilot_ui STATIC
    actuatorplotview.cpp actuatorplotview.h
    actuatorwizard.cpp actuatorwizard.h
    calibrationplot.cpp calibrationplot.h
    calibrationview.h
    calibrationwizard.cpp calibrationwizard.h
    camerarig.cpp camerarig.h
    glprobe.cpp glprobe.h
    devicesetupdialog.cpp devicesetupdialog.h
    figure.cpp figure.h figurestyle.h
    landmarkimportdialog.cpp landmarkimportdialog.h
    language.cpp language.h
    measuredialog.cpp measuredialog.h
    messagelog.cpp messagelog.h
    replaybar.cpp replaybar.h
    plotaxes.h
    stripchart.cpp stripchart.h
    sweepplot.cpp sweepplot.h
    torqueplot.cpp torqueplot.h
    torquewizard.cpp torquewizard.h
    tipmap.cpp tipmap.h
    trackerwizard.cpp trackerwizard.h
    mainwindow.cpp mainwindow.h
    scenecontroller.cpp scenecontroller.h
    sceneview.cpp sceneview.h
    tubegeometry.cpp tubegeometry.h
    vertexlitmaterial.cpp vertexlitmaterial.h
    theme.cpp theme.h
)
add_library(CoilPilot::ui ALIAS coilpilot_ui)
target_include_directories(coilpilot_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(coilpilot_ui
    PUBLIC CoilPilot::core coilpilot_landmarktext Qt6::Widgets Qt6::3DCore Qt6::3DRender
    PRIVATE Qt6::3DExtras Qt6::3DLogic Qt6::Charts Qt6::Gui Qt6::Svg
)
