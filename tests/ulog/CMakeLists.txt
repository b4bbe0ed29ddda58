add_library(nnfc_test_sample_flight STATIC sample_flight.cpp)
target_link_libraries(nnfc_test_sample_flight PUBLIC nnfc_fw_logger)
# Firmware classes with virtual functions are compiled without RTTI, so UBSan's vptr check (asan preset)
# finds no typeinfo for them in host code that uses them: that one check is off where they are used.
target_compile_options(nnfc_test_sample_flight PUBLIC $<$<CXX_COMPILER_ID:Clang>:-fno-sanitize=vptr>)
nnfc_gtest(test_ulog SOURCES ulog_writer_test.cpp ulog_roundtrip_test.cpp logger_module_test.cpp logger_sitl_test.cpp
           TESTDATA_SOURCES ulog_reader_test.cpp  # PX4's logs
           LIBS nnfc_ulog nnfc_test_sample_flight nnfc_sitl)
target_compile_options(test_ulog PRIVATE $<$<CXX_COMPILER_ID:Clang>:-fno-sanitize=vptr>)

# Oracle: a log written by our writer, opened by @foxglove/ulog (tests/oracles/ulog_check.js). The
# writer program runs first (fixture), then Node checks topics, counts and values against its JSON.
add_executable(ulog_oracle_log ulog_oracle_log.cpp)
target_link_libraries(ulog_oracle_log PRIVATE nnfc_test_sample_flight)
find_program(NNFC_NODE_EXE node)
if(NOT NNFC_NODE_EXE)
  set(NNFC_NODE_EXE node)  # the test then fails, saying node is missing
endif()
set(ulog_oracle_dir ${CMAKE_CURRENT_BINARY_DIR}/oracle)
file(MAKE_DIRECTORY ${ulog_oracle_dir})
add_test(NAME ulog_oracle_write COMMAND ulog_oracle_log ${ulog_oracle_dir})
set_tests_properties(ulog_oracle_write PROPERTIES FIXTURES_SETUP ulog_oracle)
add_test(NAME ulog_oracle_foxglove COMMAND ${NNFC_NODE_EXE} ${PROJECT_SOURCE_DIR}/tests/oracles/ulog_check.js
                                           ${ulog_oracle_dir}/flight.json)
set_tests_properties(ulog_oracle_foxglove PROPERTIES FIXTURES_REQUIRED ulog_oracle)
add_test(NAME ulog_oracle_foxglove_logger COMMAND ${NNFC_NODE_EXE} ${PROJECT_SOURCE_DIR}/tests/oracles/ulog_check.js
                                                  ${ulog_oracle_dir}/logger.json)
set_tests_properties(ulog_oracle_foxglove_logger PROPERTIES FIXTURES_REQUIRED ulog_oracle)

# libFuzzer target over the reader, seeded with the oracle test's logs.
nnfc_fuzz_test(ulog_fuzz_reader SOURCES fuzz_ulog.cpp LIBS nnfc_ulog SECONDS 20 RSS_MB 2048 TIMEOUT 10
               MAX_LEN 65536 SEEDS ${ulog_oracle_dir})
if(TARGET ulog_fuzz_reader)
  set_tests_properties(ulog_fuzz_reader PROPERTIES FIXTURES_REQUIRED ulog_oracle)
endif()
