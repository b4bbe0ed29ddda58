# Flight stack tests: middleware and math (core), modules in isolation (allocation, commander, square
# timeline), and closed loop against the simulator (cascade stages, whole square flights).
nnfc_gtest(test_fw_core SOURCES test_topics.cpp test_params.cpp test_math.cpp LIBS nnfc_fw_core)
nnfc_gtest(test_fw_modules SOURCES test_allocation.cpp test_commander.cpp test_setpoint_square.cpp LIBS nnfc_fw_modules nnfc_sitl)
nnfc_gtest(test_sitl SOURCES test_cascade.cpp test_flights.cpp LIBS nnfc_sitl)
