nnfc_gtest(sim_tests
  SOURCES config_test.cpp dynamics_test.cpp motor_test.cpp batch_test.cpp contact_sensor_test.cpp cpu_dispatch_test.cpp battery_test.cpp
  LIBS nnfc_sim)

# libFuzzer target over the robot config parser, seeded with the shipped configs.
nnfc_fuzz_test(sim_fuzz_robot_config SOURCES fuzz_robot_config.cpp LIBS nnfc_sim SECONDS 15 RSS_MB 2048 TIMEOUT 10
               MAX_LEN 8192 SEEDS ${PROJECT_SOURCE_DIR}/configs/robots)
