# SPDX-License-Identifier: BSD-3-Clause
# Checked reads and all-or-nothing writes: the one place that says what a path is and
# replaces files safely. Qt-free (POSIX), so anatomy, vision, devices and app all use it.
add_library(coilpilot_files STATIC
    outputbatch.cpp outputbatch.h
    pathcheck.cpp pathcheck.h
)
add_library(CoilPilot::files ALIAS coilpilot_files)
target_link_libraries(coilpilot_files PUBLIC CoilPilot::core)
