# SPDX-License-Identifier: BSD-3-Clause
# Benches the loop was not tuned on (issue 35), for bench_tracking and the tests.
add_library(coilpilot_benchtrace STATIC benchtrace.cpp)
target_link_libraries(coilpilot_benchtrace PUBLIC coilpilot_app)
target_compile_definitions(coilpilot_benchtrace PRIVATE COILPILOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The devices' emulators stand in for the real bench behind `coilpilot probe`.
add_executable(tst_cli tst_cli.cpp
    ../devices/emulators/pumpfirmware.cpp ../devices/emulators/aurorafirmware.cpp ../devices/emulators/handlefirmware.cpp
    ../devices/emulators/pseudoterminal.cpp ../support/tsanvfork.cpp)
target_include_directories(tst_cli PRIVATE ${PROJECT_SOURCE_DIR}/tests/devices)
target_link_libraries(tst_cli PRIVATE CoilPilot::core CoilPilot::devices Qt6::Gui Qt6::Network Qt6::Test)
target_compile_definitions(tst_cli PRIVATE
    COILPILOT_EXECUTABLE="$<TARGET_FILE:coilpilot>"
    COILPILOT_TEST_DATA_DIR="${COILPILOT_TEST_DATA_DIR}"
    COILPILOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_definitions(tst_cli PRIVATE COILPILOT_IGTL_RECEIVE_CLIENT="$<TARGET_FILE:igtl_receive_client>"
                                           COILPILOT_IGTL_TRACKER_SERVER="$<TARGET_FILE:igtl_tracker_server>")
add_dependencies(tst_cli coilpilot igtl_receive_client igtl_tracker_server)
add_test(NAME app.cli COMMAND tst_cli)
set_tests_properties(app.cli PROPERTIES LABELS unit)

add_test(NAME app.no_qt5_loaded
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/no_qt5_loaded.sh $<TARGET_FILE:coilpilot>)
set_tests_properties(app.no_qt5_loaded PROPERTIES LABELS gui
                     ENVIRONMENT "QT_QPA_PLATFORM=offscreen" ENVIRONMENT_MODIFICATION "DISPLAY=unset:"
                     PASS_REGULAR_EXPRESSION "PASS:" FAIL_REGULAR_EXPRESSION "FAIL:")

# The same check with the real 3D view up on an X display (Mesa's GL stack loaded too).
add_test(NAME app.no_qt5_loaded_xcb
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/no_qt5_loaded.sh $<TARGET_FILE:coilpilot>)
set_tests_properties(app.no_qt5_loaded_xcb PROPERTIES LABELS render
                     ENVIRONMENT "QT_QPA_PLATFORM=xcb"
                     PASS_REGULAR_EXPRESSION "PASS:" FAIL_REGULAR_EXPRESSION "FAIL:")

add_executable(tst_controlengine tst_controlengine.cpp)
target_link_libraries(tst_controlengine PRIVATE coilpilot_app GTest::gtest_main)
target_compile_definitions(tst_controlengine PRIVATE COILPILOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(tst_controlengine DISCOVERY_MODE PRE_TEST PROPERTIES LABELS unit)

add_executable(tst_controlloop tst_controlloop.cpp)
target_link_libraries(tst_controlloop PRIVATE coilpilot_app Qt6::Test)
target_compile_definitions(tst_controlloop PRIVATE COILPILOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME app.controlloop COMMAND tst_controlloop)
set_tests_properties(app.controlloop PROPERTIES LABELS unit ENVIRONMENT "QT_QPA_PLATFORM=offscreen")

add_executable(tst_anchorprocedure tst_anchorprocedure.cpp)
target_link_libraries(tst_anchorprocedure PRIVATE coilpilot_app GTest::gtest_main)
target_compile_definitions(tst_anchorprocedure PRIVATE COILPILOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(tst_anchorprocedure DISCOVERY_MODE PRE_TEST PROPERTIES LABELS unit)

add_executable(tst_replay tst_replay.cpp)
target_link_libraries(tst_replay PRIVATE coilpilot_app Qt6::Sql GTest::gtest)
target_compile_definitions(tst_replay PRIVATE
    COILPILOT_EXECUTABLE="$<TARGET_FILE:coilpilot>"
    COILPILOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(tst_replay coilpilot)
# Serial: the kill -9 test measures how much of a real-time recording a crash loses, and a
# loop starved by a parallel test would be counted as loss.
gtest_discover_tests(tst_replay DISCOVERY_MODE PRE_TEST PROPERTIES LABELS integration RUN_SERIAL TRUE)

add_executable(tst_hostileinput tst_hostileinput.cpp ../support/tsanvfork.cpp)
target_link_libraries(tst_hostileinput PRIVATE Qt6::Gui Qt6::Test)
target_compile_definitions(tst_hostileinput PRIVATE
    COILPILOT_EXECUTABLE="$<TARGET_FILE:coilpilot>"
    COILPILOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(tst_hostileinput coilpilot)
add_test(NAME app.hostileinput COMMAND tst_hostileinput)
set_tests_properties(app.hostileinput PROPERTIES LABELS unit)

# Tracker rates 20/40/60 Hz and bench variants, traced in virtual time (a few seconds).
add_executable(tst_realtime tst_realtime.cpp)
target_link_libraries(tst_realtime PRIVATE coilpilot_app GTest::gtest_main)
gtest_discover_tests(tst_realtime DISCOVERY_MODE PRE_TEST PROPERTIES LABELS unit)

add_executable(tst_trackerrates tst_trackerrates.cpp)
target_link_libraries(tst_trackerrates PRIVATE coilpilot_benchtrace GTest::gtest_main)
target_compile_definitions(tst_trackerrates PRIVATE COILPILOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(tst_trackerrates DISCOVERY_MODE PRE_TEST PROPERTIES LABELS unit TIMEOUT 120)

# The bench calibrations on the simulator: runs, refusals and the issue's figures.
add_executable(tst_calibration tst_calibration.cpp)
target_link_libraries(tst_calibration PRIVATE coilpilot_commands coilpilot_app Qt6::Gui GTest::gtest_main)
target_compile_definitions(tst_calibration PRIVATE COILPILOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    COILPILOT_EXECUTABLE="$<TARGET_FILE:coilpilot>")
add_dependencies(tst_calibration coilpilot)
gtest_discover_tests(tst_calibration DISCOVERY_MODE PRE_TEST PROPERTIES LABELS unit TIMEOUT 300)
# calibrate torque end to end: pairs and logs from the simulated handle in its fixture.
add_executable(tst_calibratetorque tst_calibratetorque.cpp)
target_link_libraries(tst_calibratetorque PRIVATE CoilPilot::core CoilPilot::devices Qt6::Test)
target_compile_definitions(tst_calibratetorque PRIVATE
    COILPILOT_EXECUTABLE="$<TARGET_FILE:coilpilot>"
    COILPILOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(tst_calibratetorque coilpilot)
add_test(NAME app.calibratetorque COMMAND tst_calibratetorque)
set_tests_properties(app.calibratetorque PROPERTIES LABELS unit)

# coilpilot report end to end: trace, implant, calibration and measurement sessions, several
# sessions compared, the PDF, and damaged or foreign sessions refused.
add_executable(tst_report tst_report.cpp)
target_link_libraries(tst_report PRIVATE CoilPilot::devices Qt6::Gui Qt6::Svg Qt6::Sql GTest::gtest)
target_compile_definitions(tst_report PRIVATE COILPILOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    COILPILOT_EXECUTABLE="$<TARGET_FILE:coilpilot>")
add_dependencies(tst_report coilpilot)
gtest_discover_tests(tst_report DISCOVERY_MODE PRE_TEST
    PROPERTIES LABELS integration TIMEOUT 300 ENVIRONMENT "QT_QPA_PLATFORM=offscreen")

add_executable(tst_stictionband tst_stictionband.cpp)
target_link_libraries(tst_stictionband PRIVATE coilpilot_benchtrace GTest::gtest_main)
gtest_discover_tests(tst_stictionband DISCOVERY_MODE PRE_TEST PROPERTIES LABELS unit TIMEOUT 300)

add_executable(tst_sessionruns tst_sessionruns.cpp)
target_link_libraries(tst_sessionruns PRIVATE coilpilot_app Qt6::Gui GTest::gtest)
target_compile_definitions(tst_sessionruns PRIVATE COILPILOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(tst_sessionruns DISCOVERY_MODE PRE_TEST PROPERTIES LABELS integration TIMEOUT 300)

add_executable(tst_randombench tst_randombench.cpp)
target_link_libraries(tst_randombench PRIVATE coilpilot_benchtrace GTest::gtest_main)
gtest_discover_tests(tst_randombench DISCOVERY_MODE PRE_TEST PROPERTIES LABELS unit TIMEOUT 600)
