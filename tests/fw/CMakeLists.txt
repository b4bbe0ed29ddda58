# Flight stack tests: middleware and math (core), modules in isolation (allocation, commander, square
# timeline), and closed loop against the simulator (cascade stages, whole square flights).
nnfc_gtest(test_fw_core SOURCES topics_test.cpp params_test.cpp math_test.cpp thrust_curve_test.cpp text_builder_test.cpp LIBS nnfc_fw_core)
nnfc_gtest(test_fw_modules SOURCES allocation_test.cpp commander_test.cpp setpoint_square_test.cpp vehicle_params_test.cpp
                                  disarmed_motors_test.cpp hover_thrust_estimator_test.cpp external_force_estimator_test.cpp
           LIBS nnfc_fw_modules nnfc_sitl)
nnfc_gtest(test_sitl SOURCES cascade_test.cpp flights_test.cpp LIBS nnfc_sitl)

# `nnfc fly` from another folder and installed, twice byte for byte, a robot file alone, a contradiction.
add_test(NAME nnfc_fly_cli COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/fly_cli_test.sh $<TARGET_FILE:nnfc> ${CMAKE_COMMAND}
                                   ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(nnfc_fly_cli PROPERTIES PASS_REGULAR_EXPRESSION "fly_cli_test: ok" TIMEOUT 300)

# core/sha256 against Node's crypto (an independent implementation) on deterministic inputs.
add_executable(sha256_vectors sha256_vectors.cpp)
target_link_libraries(sha256_vectors PRIVATE nnfc_fw_core)
find_program(NNFC_NODE_EXE node)
if(NNFC_NODE_EXE)
  set(sha256_vectors_file ${CMAKE_CURRENT_BINARY_DIR}/sha256_vectors.txt)
  add_test(NAME sha256_nnfc_write COMMAND sha256_vectors ${sha256_vectors_file})
  set_tests_properties(sha256_nnfc_write PROPERTIES FIXTURES_SETUP sha256_vectors)
  add_test(NAME sha256_node_check COMMAND ${NNFC_NODE_EXE} ${PROJECT_SOURCE_DIR}/tests/oracles/sha256_check.js
                                          ${sha256_vectors_file})
  set_tests_properties(sha256_node_check PROPERTIES FIXTURES_REQUIRED sha256_vectors)
endif()
