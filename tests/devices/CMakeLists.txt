# SPDX-License-Identifier: BSD-3-Clause
add_executable(tst_devices tst_benchprofile.cpp tst_simbench.cpp tst_simhandle.cpp)
target_link_libraries(tst_devices PRIVATE CoilPilot::devices GTest::gtest_main)
target_compile_definitions(tst_devices PRIVATE COILPILOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(tst_devices DISCOVERY_MODE PRE_TEST PROPERTIES LABELS unit)

add_executable(tst_sessionfile tst_sessionfile.cpp)
target_link_libraries(tst_sessionfile PRIVATE CoilPilot::devices Qt6::Sql GTest::gtest)
gtest_discover_tests(tst_sessionfile DISCOVERY_MODE PRE_TEST PROPERTIES LABELS unit)

# The real drivers against emulators of the other side (over pseudo-terminals) and, for
# OpenIGTLink, Debian's own example server built from openigtlink-examples.
set(igtl_examples /usr/share/doc/openigtlink-examples/examples)
add_executable(igtl_tracker_server ${igtl_examples}/Tracker/TrackerServer.cxx)
add_executable(igtl_receive_client ${igtl_examples}/Receiver/ReceiveClient.cxx)
add_executable(igtl_tdata_server ${igtl_examples}/TrackingData/TrackingDataServer.cxx)
add_executable(igtl_qtdata_server ${igtl_examples}/QuaternionTrackingData/QuaternionTrackingDataServer.cxx)
foreach(peer igtl_tracker_server igtl_receive_client igtl_tdata_server igtl_qtdata_server)
    target_link_libraries(${peer} PRIVATE OpenIGTLink::OpenIGTLink)
    target_compile_options(${peer} PRIVATE -w) # upstream's examples, as they are
endforeach()
add_executable(tst_drivers tst_serialpump.cpp tst_combinedapi.cpp tst_aurora.cpp tst_serialhandle.cpp tst_blehandle.cpp tst_igtl.cpp
    emulators/pumpfirmware.cpp emulators/pumpfirmware.h emulators/aurorafirmware.cpp emulators/aurorafirmware.h
    emulators/handlefirmware.cpp emulators/handlefirmware.h emulators/pseudoterminal.cpp emulators/pseudoterminal.h)
target_link_libraries(tst_drivers PRIVATE CoilPilot::devices Qt6::Core Qt6::Network Qt6::Bluetooth OpenIGTLink::OpenIGTLink GTest::gtest)
target_include_directories(tst_drivers PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(tst_drivers PRIVATE COILPILOT_IGTL_TRACKER_SERVER="$<TARGET_FILE:igtl_tracker_server>"
                                               COILPILOT_IGTL_RECEIVE_CLIENT="$<TARGET_FILE:igtl_receive_client>"
                                               COILPILOT_IGTL_TDATA_SERVER="$<TARGET_FILE:igtl_tdata_server>"
                                               COILPILOT_IGTL_QTDATA_SERVER="$<TARGET_FILE:igtl_qtdata_server>")
add_dependencies(tst_drivers igtl_tracker_server igtl_receive_client igtl_tdata_server igtl_qtdata_server)
gtest_discover_tests(tst_drivers DISCOVERY_MODE PRE_TEST PROPERTIES LABELS unit)
