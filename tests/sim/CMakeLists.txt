nnfc_gtest(sim_tests
  SOURCES config_test.cpp dynamics_test.cpp motor_test.cpp batch_test.cpp contact_sensor_test.cpp
  LIBS nnfc_sim)
