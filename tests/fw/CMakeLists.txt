# Flight stack tests: middleware and math (core), modules in isolation (allocation, commander, square
# timeline), and closed loop against the simulator (cascade stages, whole square flights).
nnfc_gtest(test_fw_core SOURCES topics_test.cpp params_test.cpp math_test.cpp thrust_curve_test.cpp text_builder_test.cpp LIBS nnfc_fw_core)
nnfc_gtest(test_fw_modules SOURCES allocation_test.cpp commander_test.cpp setpoint_square_test.cpp vehicle_params_test.cpp
                                  disarmed_motors_test.cpp
           LIBS nnfc_fw_modules nnfc_sitl)
nnfc_gtest(test_sitl SOURCES cascade_test.cpp flights_test.cpp LIBS nnfc_sitl)

# `nnfc fly` from another folder and installed, twice byte for byte, a robot file alone, a contradiction.
add_test(NAME nnfc_fly_cli COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/fly_cli_test.sh $<TARGET_FILE:nnfc> ${CMAKE_COMMAND}
                                   ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(nnfc_fly_cli PROPERTIES PASS_REGULAR_EXPRESSION "fly_cli_test: ok" TIMEOUT 300)
