# Test data from other projects (PX4's policies and logs, TFLM's models) lives outside the tree, in
# ../shared/testdata beside the clone (as in CI), never copied in. Tests that need it are registered only
# where it exists; elsewhere nnfc_skip_without_testdata() records what was left out, and the configure
# step writes the list to <build>/skipped_tests.txt, which scripts/test.sh prints as one line at the end.
get_filename_component(NNFC_TESTDATA "${PROJECT_SOURCE_DIR}/../shared/testdata" ABSOLUTE)
if(EXISTS ${NNFC_TESTDATA}/tflite/px4_x500_e2e_15088.tflite AND EXISTS ${NNFC_TESTDATA}/ulog/sample.ulg)
  set(NNFC_HAVE_TESTDATA ON)
else()
  set(NNFC_HAVE_TESTDATA OFF)
  message(STATUS "No ${NNFC_TESTDATA}: the tests that need PX4's and TFLM's files are not registered")
endif()

# nnfc_skip_without_testdata(<what>...): names tests (or gtest patterns) left out for want of the data.
function(nnfc_skip_without_testdata)
  set_property(GLOBAL APPEND PROPERTY NNFC_SKIPPED_TESTS ${ARGN})
endfunction()

# Called once at the end of the top-level CMakeLists.txt.
function(nnfc_write_skipped_tests)
  get_property(skipped GLOBAL PROPERTY NNFC_SKIPPED_TESTS)
  list(JOIN skipped " " line)
  file(WRITE ${CMAKE_BINARY_DIR}/skipped_tests.txt "${line}")
endfunction()
