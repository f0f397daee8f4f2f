# SPDX-License-Identifier: BSD-3-Clause
# Device interfaces, the bench profile, the registry, the simulated bench, the real
# drivers (serial/), the session file and the replay devices that play it.
add_library(coilpilot_devices STATIC
    benchprofile.cpp benchprofile.h
    device.cpp device.h
    deviceregistry.cpp deviceregistry.h
    devicetypes.cpp devicetypes.h
    settingtext.cpp settingtext.h
    wirebytes.h
    motionstage.h
    replay/replaydevices.cpp replay/replaydevices.h
    session/sessiondata.h
    session/sessionfile.cpp session/sessionfile.h
    session/sessionpoints.cpp session/sessionpoints.h
    posetracker.h
    pressurecontroller.h
    torquehandle.h
    handle/bletorquehandle.cpp handle/bletorquehandle.h
    handle/handlepayload.cpp handle/handlepayload.h
    handle/serialtorquehandle.cpp handle/serialtorquehandle.h
    igtl/igtlframe.cpp igtl/igtlframe.h
    igtl/igtlserver.cpp igtl/igtlserver.h
    igtl/igtltracker.cpp igtl/igtltracker.h
    ndi/auroratracker.cpp ndi/auroratracker.h
    ndi/combinedapi.cpp ndi/combinedapi.h
    serial/pumpprotocol.cpp serial/pumpprotocol.h
    serial/serialport.cpp serial/serialport.h
    serial/serialpumpcontroller.cpp serial/serialpumpcontroller.h
    sim/simbench.cpp sim/simbench.h
    sim/simdevices.cpp sim/simdevices.h
    sim/simhandle.cpp sim/simhandle.h
)
add_library(CoilPilot::devices ALIAS coilpilot_devices)
target_include_directories(coilpilot_devices PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(coilpilot_devices PUBLIC CoilPilot::core Qt6::Core PRIVATE CoilPilot::files Qt6::Sql SQLite::SQLite3 Qt6::SerialPort Qt6::Network Qt6::Bluetooth OpenIGTLink::OpenIGTLink)
