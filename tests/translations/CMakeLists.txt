# SPDX-License-Identifier: BSD-3-Clause
# The translations are complete and in step with the code: lupdate runs on the sources
# into a scratch catalogue, which must match the committed .ts files entry for entry.
file(GENERATE OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/translated-sources.lst"
     CONTENT "$<JOIN:${COILPILOT_TRANSLATED_SOURCES},\n>\n")
add_executable(tst_translations tst_translations.cpp)
target_link_libraries(tst_translations PRIVATE CoilPilot::ui Qt6::Test)
target_compile_definitions(tst_translations PRIVATE
    COILPILOT_LUPDATE="$<TARGET_FILE:Qt6::lupdate>"
    COILPILOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    COILPILOT_SOURCE_LIST="${CMAKE_CURRENT_BINARY_DIR}/translated-sources.lst")
add_test(NAME translations.complete COMMAND tst_translations)
set_tests_properties(translations.complete PROPERTIES LABELS unit ENVIRONMENT "QT_QPA_PLATFORM=offscreen")
