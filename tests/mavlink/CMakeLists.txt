# The MAVLink 2 codec (firmware/modules/mavlink): GoogleTest suites, the node-mavlink cross-check in
# both directions (tests/oracles/mavlink_oracle.js), and a libFuzzer target over the parser.
if(NOT TARGET nnfc_fw_mavlink)
  return()  # not built without Node and node-mavlink (see firmware/modules/mavlink/CMakeLists.txt)
endif()
nnfc_gtest(mavlink_tests SOURCES crc_test.cpp messages_test.cpp parser_test.cpp LIBS nnfc_fw_mavlink)
nnfc_gtest(mavlink_ftp_test SOURCES ftp_test.cpp LIBS nnfc_fw_mavlink_link)
nnfc_gtest(mavlink_hil_upload_test SOURCES hil_upload_test.cpp LIBS nnfc_fw_mavlink_hil)

# Oracle: node-mavlink serializes known values that our parser must decode (and re-encode byte for
# byte); our encoder writes frames that node-mavlink's parser must accept with the same values.
add_executable(mavlink_oracle mavlink_oracle.cpp)
target_link_libraries(mavlink_oracle PRIVATE nnfc_fw_mavlink)
find_program(NNFC_NODE_EXE node)
set(mavlink_oracle_dir ${CMAKE_CURRENT_BINARY_DIR}/oracle)
file(MAKE_DIRECTORY ${mavlink_oracle_dir})
set(mavlink_oracle_js ${PROJECT_SOURCE_DIR}/tests/oracles/mavlink_oracle.js)
add_test(NAME mavlink_oracle_node_write COMMAND ${NNFC_NODE_EXE} ${mavlink_oracle_js} write ${mavlink_oracle_dir})
add_test(NAME mavlink_oracle_nnfc_write COMMAND mavlink_oracle write ${mavlink_oracle_dir})
set_tests_properties(mavlink_oracle_node_write PROPERTIES FIXTURES_SETUP mavlink_oracle_node)
set_tests_properties(mavlink_oracle_nnfc_write PROPERTIES FIXTURES_SETUP mavlink_oracle_nnfc)
add_test(NAME mavlink_oracle_nnfc_reads_node COMMAND mavlink_oracle read ${mavlink_oracle_dir})
set_tests_properties(mavlink_oracle_nnfc_reads_node PROPERTIES FIXTURES_REQUIRED mavlink_oracle_node)
add_test(NAME mavlink_oracle_node_reads_nnfc COMMAND ${NNFC_NODE_EXE} ${mavlink_oracle_js} check ${mavlink_oracle_dir})
set_tests_properties(mavlink_oracle_node_reads_nnfc PROPERTIES FIXTURES_REQUIRED mavlink_oracle_nnfc)

# libFuzzer over the parser, seeded with node-mavlink's frames. The codec's sources are compiled into
# the target (not linked from the library) so that libFuzzer's coverage instruments them.
set(mavlink_src ${PROJECT_SOURCE_DIR}/firmware/modules/mavlink)
nnfc_fuzz_test(mavlink_fuzz_parser SOURCES fuzz_mavlink.cpp ${mavlink_src}/parser.cpp ${mavlink_src}/frame.cpp
               LIBS nnfc_fw_mavlink SECONDS 20 RSS_MB 2048 TIMEOUT 10
               MAX_LEN 4096 SEEDS ${mavlink_oracle_dir})
if(TARGET mavlink_fuzz_parser)
  set_tests_properties(mavlink_fuzz_parser PROPERTIES FIXTURES_REQUIRED mavlink_oracle_node)
endif()

# The link module on the SITL board against an in-memory ground station (link_test.cpp).
if(TARGET nnfc_mavlink_udp AND TARGET nnfc_neural_sitl)
  nnfc_gtest(mavlink_link_test SOURCES link_test.cpp LIBS nnfc_mavlink_udp nnfc_neural_sitl nnfc_sitl)
  target_compile_definitions(mavlink_link_test PRIVATE NNFC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# node-mavlink as the ground station against `nnfc sitl --speed 10` over UDP on 127.0.0.1
# (tests/oracles/mavlink_gcs.js); the same flight with 200 garbage datagrams in the middle.
if(TARGET nnfc_mavlink_udp)
  set(mavlink_gcs_js ${PROJECT_SOURCE_DIR}/tests/oracles/mavlink_gcs.js)
  add_test(NAME mavlink_gcs_sitl COMMAND ${NNFC_NODE_EXE} ${mavlink_gcs_js} $<TARGET_FILE:nnfc>)
  add_test(NAME mavlink_gcs_sitl_garbage COMMAND ${NNFC_NODE_EXE} ${mavlink_gcs_js} $<TARGET_FILE:nnfc> --garbage)
  set_tests_properties(mavlink_gcs_sitl mavlink_gcs_sitl_garbage PROPERTIES TIMEOUT 120)
  # Signing with node-mavlink's signatures as the oracle, both ways (tests/oracles/mavlink_signing.js).
  add_test(NAME mavlink_signing_sitl COMMAND ${NNFC_NODE_EXE} ${PROJECT_SOURCE_DIR}/tests/oracles/mavlink_signing.js
           $<TARGET_FILE:nnfc>)
  set_tests_properties(mavlink_signing_sitl PROPERTIES TIMEOUT 60)
  # Two ground stations on one vehicle (the ground-station and API links, tests/oracles/mavlink_two_links.js).
  add_test(NAME mavlink_two_links_sitl COMMAND ${NNFC_NODE_EXE} ${PROJECT_SOURCE_DIR}/tests/oracles/mavlink_two_links.js
           $<TARGET_FILE:nnfc>)
  set_tests_properties(mavlink_two_links_sitl PROPERTIES TIMEOUT 120)
endif()
