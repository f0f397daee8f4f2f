# SPDX-License-Identifier: BSD-3-Clause
add_executable(tst_tubegeometry tst_tubegeometry.cpp)
target_link_libraries(tst_tubegeometry PRIVATE CoilPilot::ui Qt6::Test)
add_test(NAME ui.tubegeometry COMMAND tst_tubegeometry)
set_tests_properties(ui.tubegeometry PROPERTIES LABELS unit ENVIRONMENT "QT_QPA_PLATFORM=offscreen")

add_executable(tst_mainwindow tst_mainwindow.cpp)
target_link_libraries(tst_mainwindow PRIVATE coilpilot_app CoilPilot::ui Qt6::Test)
add_test(NAME ui.mainwindow COMMAND tst_mainwindow)
# Offscreen with DISPLAY set would use GLX: unset it so that this is the no-OpenGL path.
set_tests_properties(ui.mainwindow PROPERTIES LABELS gui ENVIRONMENT "QT_QPA_PLATFORM=offscreen"
                     ENVIRONMENT_MODIFICATION "DISPLAY=unset:")

add_executable(tst_guideviewer tst_guideviewer.cpp)
target_link_libraries(tst_guideviewer PRIVATE coilpilot_app CoilPilot::ui Qt6::Test)
target_compile_definitions(tst_guideviewer PRIVATE COILPILOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME ui.guideviewer COMMAND tst_guideviewer)
set_tests_properties(ui.guideviewer PROPERTIES LABELS gui ENVIRONMENT "QT_QPA_PLATFORM=offscreen"
                     ENVIRONMENT_MODIFICATION "DISPLAY=unset:")

add_executable(tst_scenerender tst_scenerender.cpp)
target_link_libraries(tst_scenerender PRIVATE coilpilot_app CoilPilot::ui Qt6::Test)
target_compile_definitions(tst_scenerender PRIVATE
    COILPILOT_ARTIFACT_DIR="${PROJECT_BINARY_DIR}/test-artifacts")
add_test(NAME ui.scenerender COMMAND tst_scenerender)
# Under the asan preset, Mesa's driver (unloaded before LeakSanitizer runs, so its frames
# cannot even be named) and Qt3D's RHI renderer leak at exit: this test checks memory
# errors but not leaks. Every other test keeps leak detection on.
set_tests_properties(ui.scenerender PROPERTIES LABELS render TIMEOUT 300
                     ENVIRONMENT "QT_QPA_PLATFORM=xcb;ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")

add_executable(tst_importdialog tst_importdialog.cpp)
target_link_libraries(tst_importdialog PRIVATE coilpilot_app CoilPilot::ui Qt6::Test)
target_compile_definitions(tst_importdialog PRIVATE COILPILOT_TEST_DATA_DIR="${COILPILOT_TEST_DATA_DIR}"
                                                    COILPILOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                    COILPILOT_ARTIFACT_DIR="${PROJECT_BINARY_DIR}/test-artifacts")
add_test(NAME ui.importdialog COMMAND tst_importdialog)
set_tests_properties(ui.importdialog PROPERTIES LABELS gui ENVIRONMENT "QT_QPA_PLATFORM=offscreen"
                     ENVIRONMENT_MODIFICATION "DISPLAY=unset:")

add_executable(tst_procedurepanel tst_procedurepanel.cpp)
target_link_libraries(tst_procedurepanel PRIVATE coilpilot_app CoilPilot::ui Qt6::Test)
target_compile_definitions(tst_procedurepanel PRIVATE COILPILOT_ARTIFACT_DIR="${PROJECT_BINARY_DIR}/test-artifacts")
add_test(NAME ui.procedurepanel COMMAND tst_procedurepanel)
set_tests_properties(ui.procedurepanel PROPERTIES LABELS gui TIMEOUT 180 ENVIRONMENT "QT_QPA_PLATFORM=offscreen"
                     ENVIRONMENT_MODIFICATION "DISPLAY=unset:")

# The README's screenshots (packaging/screenshots.sh runs it under Xvfb); not a test.
add_executable(make_screenshots make_screenshots.cpp)
target_link_libraries(make_screenshots PRIVATE coilpilot_app CoilPilot::ui Qt6::Test)

add_executable(tst_replaywindow tst_replaywindow.cpp ../support/tsanvfork.cpp)
target_link_libraries(tst_replaywindow PRIVATE coilpilot_app CoilPilot::ui CoilPilot::devices Qt6::Test)
target_compile_definitions(tst_replaywindow PRIVATE COILPILOT_EXECUTABLE="$<TARGET_FILE:coilpilot>"
                                                    COILPILOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(tst_replaywindow coilpilot)
add_test(NAME ui.replaywindow COMMAND tst_replaywindow)
set_tests_properties(ui.replaywindow PROPERTIES LABELS gui TIMEOUT 180 ENVIRONMENT "QT_QPA_PLATFORM=offscreen"
                     ENVIRONMENT_MODIFICATION "DISPLAY=unset:")

add_executable(tst_language tst_language.cpp)
target_link_libraries(tst_language PRIVATE coilpilot_app CoilPilot::ui Qt6::Charts Qt6::Test)
target_include_directories(tst_language PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(tst_language PRIVATE COILPILOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                COILPILOT_ARTIFACT_DIR="${PROJECT_BINARY_DIR}/test-artifacts")
add_test(NAME ui.language COMMAND tst_language)
set_tests_properties(ui.language PROPERTIES LABELS gui TIMEOUT 180 ENVIRONMENT "QT_QPA_PLATFORM=offscreen"
                     ENVIRONMENT_MODIFICATION "DISPLAY=unset:")

add_executable(tst_devicesetup tst_devicesetup.cpp)
target_link_libraries(tst_devicesetup PRIVATE coilpilot_app CoilPilot::ui CoilPilot::devices Qt6::Test)
target_compile_definitions(tst_devicesetup PRIVATE COILPILOT_ARTIFACT_DIR="${PROJECT_BINARY_DIR}/test-artifacts")
add_test(NAME ui.devicesetup COMMAND tst_devicesetup)
set_tests_properties(ui.devicesetup PROPERTIES LABELS gui TIMEOUT 120 ENVIRONMENT "QT_QPA_PLATFORM=offscreen"
                     ENVIRONMENT_MODIFICATION "DISPLAY=unset:")

add_executable(tst_tissueview tst_tissueview.cpp)
target_link_libraries(tst_tissueview PRIVATE coilpilot_app CoilPilot::ui Qt6::Test)
target_compile_definitions(tst_tissueview PRIVATE COILPILOT_TEST_DATA_DIR="${COILPILOT_TEST_DATA_DIR}")
add_test(NAME ui.tissueview COMMAND tst_tissueview)
set_tests_properties(ui.tissueview PROPERTIES LABELS gui TIMEOUT 180 ENVIRONMENT "QT_QPA_PLATFORM=offscreen"
                     ENVIRONMENT_MODIFICATION "DISPLAY=unset:")

add_executable(tst_calibrationwizard tst_calibrationwizard.cpp)
target_link_libraries(tst_calibrationwizard PRIVATE coilpilot_app CoilPilot::ui CoilPilot::devices Qt6::Test)
add_test(NAME ui.calibrationwizard COMMAND tst_calibrationwizard)
# The wizards run the calibration in real time on the control thread: until the holds are
# judged by their frames rather than the clock (issue 31), this test runs alone, never
# beside another that takes the second core.
set_tests_properties(ui.calibrationwizard PROPERTIES LABELS gui TIMEOUT 480 RUN_SERIAL ON ENVIRONMENT "QT_QPA_PLATFORM=offscreen"
                     ENVIRONMENT_MODIFICATION "DISPLAY=unset:")

add_executable(tst_torquewizard tst_torquewizard.cpp)
target_link_libraries(tst_torquewizard PRIVATE coilpilot_app CoilPilot::ui CoilPilot::devices Qt6::Test)
add_test(NAME ui.torquewizard COMMAND tst_torquewizard)
set_tests_properties(ui.torquewizard PROPERTIES LABELS gui TIMEOUT 120 ENVIRONMENT "QT_QPA_PLATFORM=offscreen"
                     ENVIRONMENT_MODIFICATION "DISPLAY=unset:")

add_executable(tst_figure tst_figure.cpp)
target_link_libraries(tst_figure PRIVATE CoilPilot::ui Qt6::Svg Qt6::Test)
add_test(NAME ui.figure COMMAND tst_figure)
set_tests_properties(ui.figure PROPERTIES LABELS unit TIMEOUT 120 ENVIRONMENT "QT_QPA_PLATFORM=offscreen")

# A random operator at the real console, its invariants checked on every tick recorded.
add_executable(tst_randomoperator tst_randomoperator.cpp)
target_link_libraries(tst_randomoperator PRIVATE coilpilot_app CoilPilot::ui CoilPilot::devices Qt6::Test)
add_test(NAME ui.randomoperator COMMAND tst_randomoperator)
set_tests_properties(ui.randomoperator PROPERTIES LABELS gui TIMEOUT 600 ENVIRONMENT "QT_QPA_PLATFORM=offscreen"
                     ENVIRONMENT_MODIFICATION "DISPLAY=unset:")

add_executable(tst_layout tst_layout.cpp)
target_link_libraries(tst_layout PRIVATE coilpilot_app CoilPilot::ui Qt6::Test)
add_test(NAME ui.layout COMMAND tst_layout)
set_tests_properties(ui.layout PROPERTIES LABELS gui TIMEOUT 300 ENVIRONMENT "QT_QPA_PLATFORM=offscreen"
                     ENVIRONMENT_MODIFICATION "DISPLAY=unset:")

add_executable(tst_sessions tst_sessions.cpp)
target_link_libraries(tst_sessions PRIVATE coilpilot_app CoilPilot::ui CoilPilot::devices Qt6::Test)
add_test(NAME ui.sessions COMMAND tst_sessions)
set_tests_properties(ui.sessions PROPERTIES LABELS gui TIMEOUT 120 ENVIRONMENT "QT_QPA_PLATFORM=offscreen"
                     ENVIRONMENT_MODIFICATION "DISPLAY=unset:")
