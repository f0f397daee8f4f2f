# SPDX-License-Identifier: BSD-3-Clause
# Widgets and the Qt3D scene: renders core value snapshots and emits intents; knows no
# device and no thread.
add_library(coilpilot_ui STATIC
    figures/calibrationplot.cpp figures/calibrationplot.h
    figures/figure.cpp figures/figure.h figures/figurestyle.h
    figures/plotaxes.h
    language.cpp language.h
    panels/devicesetupdialog.cpp panels/devicesetupdialog.h
    panels/emergencystopkeys.cpp panels/emergencystopkeys.h
    panels/guideviewer.cpp panels/guideviewer.h
    panels/landmarkimportdialog.cpp panels/landmarkimportdialog.h
    panels/mainwindow.cpp panels/mainwindow.h
    panels/measuredialog.cpp panels/measuredialog.h
    panels/sessionsdialog.cpp panels/sessionsdialog.h
    panels/messagelog.cpp panels/messagelog.h
    panels/replaybar.cpp panels/replaybar.h
    panels/stripchart.cpp panels/stripchart.h
    scene/camerarig.cpp scene/camerarig.h
    scene/glprobe.cpp scene/glprobe.h
    scene/scenecontroller.cpp scene/scenecontroller.h
    scene/sceneview.cpp scene/sceneview.h
    scene/tubegeometry.cpp scene/tubegeometry.h
    scene/vertexlitmaterial.cpp scene/vertexlitmaterial.h
    theme.cpp theme.h
    wizards/actuatorplotview.cpp wizards/actuatorplotview.h
    wizards/actuatorwizard.cpp wizards/actuatorwizard.h
    wizards/calibrationview.h
    wizards/calibrationwizard.cpp wizards/calibrationwizard.h
    wizards/sweepplot.cpp wizards/sweepplot.h
    wizards/tipmap.cpp wizards/tipmap.h
    wizards/torqueplot.cpp wizards/torqueplot.h
    wizards/torquewizard.cpp wizards/torquewizard.h
    wizards/trackerwizard.cpp wizards/trackerwizard.h
)
add_library(CoilPilot::ui ALIAS coilpilot_ui)
# The user guide, the same pages the repository and the .deb carry, built in for Help → User guide.
file(GLOB guide_pages CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/resources/guide/*.md"
                                         "${PROJECT_SOURCE_DIR}/resources/screenshots/*.png")
qt_add_resources(coilpilot_ui "coilpilot_guide"
    PREFIX "/"
    BASE "${PROJECT_SOURCE_DIR}/resources"
    FILES ${guide_pages})
target_include_directories(coilpilot_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(coilpilot_ui
    PUBLIC CoilPilot::core coilpilot_landmarktext Qt6::Widgets Qt6::3DCore Qt6::3DRender
    PRIVATE Qt6::3DExtras Qt6::3DLogic Qt6::Charts Qt6::Gui Qt6::Svg
)
