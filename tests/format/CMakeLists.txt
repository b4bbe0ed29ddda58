# The source style as a test: every C/C++ file under the project's folders is as clang-format (with the
# repository's .clang-format) would write it. Host release build only (one run is enough).
find_program(NNFC_CLANG_FORMAT NAMES clang-format-14 clang-format)
if(NNFC_FUZZ)
  return()
endif()
if(NOT NNFC_CLANG_FORMAT)
  message(WARNING "clang-format not found (scripts/setup.sh installs it): the format test is not registered")
  return()
endif()
set(_check ${CMAKE_CURRENT_SOURCE_DIR}/check_format.cmake)
# Test fixtures that must stay as they are: this folder's unformatted example, the boundary check's bad tree.
set(_fixtures "${CMAKE_CURRENT_SOURCE_DIR}/unformatted\;${PROJECT_SOURCE_DIR}/tests/boundary/bad_firmware")
add_test(NAME format
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -DCLANG_FORMAT=${NNFC_CLANG_FORMAT}
                 -DEXCLUDE=${_fixtures} -P ${_check})
set_tests_properties(format PROPERTIES PASS_REGULAR_EXPRESSION "format: ok")
# The check fails on a file clang-format would change, naming it.
add_test(NAME format_catches_unformatted
         COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/unformatted -DCLANG_FORMAT=${NNFC_CLANG_FORMAT}
                 -P ${_check})
set_tests_properties(format_catches_unformatted PROPERTIES PASS_REGULAR_EXPRESSION
  "tests/example.cpp: not formatted.*format: 1 file\\(s\\) of 1 not formatted")
