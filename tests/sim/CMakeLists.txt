nnfc_gtest(sim_tests
  SOURCES config_test.cpp dynamics_test.cpp motor_test.cpp batch_test.cpp contact_sensor_test.cpp
  LIBS nnfc_sim)

# libFuzzer target over the robot config parser (asan preset: clang, NNFC_FUZZ=ON), seeded with the
# shipped configs, run for a bounded time.
if(NNFC_FUZZ AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  add_executable(sim_fuzz_robot_config fuzz_robot_config.cpp)
  target_link_libraries(sim_fuzz_robot_config PRIVATE nnfc_sim)
  target_compile_options(sim_fuzz_robot_config PRIVATE -fsanitize=fuzzer)
  target_link_options(sim_fuzz_robot_config PRIVATE -fsanitize=fuzzer)
  set(SIM_FUZZ_CORPUS ${CMAKE_CURRENT_BINARY_DIR}/sim_fuzz_corpus)
  file(MAKE_DIRECTORY ${SIM_FUZZ_CORPUS})
  add_test(NAME sim_fuzz_robot_config
           COMMAND sim_fuzz_robot_config -max_total_time=15 -rss_limit_mb=2048 -timeout=10 -seed=1 -max_len=8192
                   ${SIM_FUZZ_CORPUS} ${PROJECT_SOURCE_DIR}/configs/robots)
endif()
