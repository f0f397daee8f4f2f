# SPDX-License-Identifier: BSD-3-Clause
# The console's languages besides English (the source language): built into coilpilot_ui
# as :/i18n/coilpilot_<lang>.qm. Every text the operator sees goes through tr() in ui/ and
# app/; `cmake --build --preset dev --target update_translations` refreshes the .ts files
# from those sources, and tests/translations fails on any entry missing or unfinished.
set(translated_sources "")
foreach(target coilpilot_ui coilpilot_app)
    get_target_property(dir ${target} SOURCE_DIR)
    get_target_property(files ${target} SOURCES)
    foreach(file IN LISTS files)
        if(file MATCHES "\\.(cpp|h)$")
            list(APPEND translated_sources "${dir}/${file}")
        endif()
    endforeach()
endforeach()
list(APPEND translated_sources "${PROJECT_SOURCE_DIR}/app/main.cpp")
set(COILPILOT_TRANSLATED_SOURCES "${translated_sources}" CACHE INTERNAL "Sources lupdate reads")
set(COILPILOT_TS_FILES "${CMAKE_CURRENT_SOURCE_DIR}/coilpilot_de.ts;${CMAKE_CURRENT_SOURCE_DIR}/coilpilot_es.ts"
    CACHE INTERNAL "The committed translations")

qt_add_translations(coilpilot_ui
    TS_FILES coilpilot_de.ts coilpilot_es.ts
    SOURCES ${translated_sources}
    INCLUDE_DIRECTORIES ${PROJECT_SOURCE_DIR}
    LUPDATE_OPTIONS -no-obsolete -locations none
    LRELEASE_OPTIONS -nounfinished)
