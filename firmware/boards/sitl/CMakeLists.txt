# nnfc_sitl: the host board. Runs the firmware modules against the simulator in lockstep; the square
# flight and its scores (nnfc fly); per-robot parameter files; the controller registry.
add_library(nnfc_sitl STATIC sitl.cpp param_file.cpp square_flight.cpp controllers.cpp)
target_include_directories(nnfc_sitl PUBLIC ${PROJECT_SOURCE_DIR}/firmware)
target_link_libraries(nnfc_sitl PUBLIC nnfc_fw_modules nnfc_fw_core nnfc_sim nnfc_metrics yaml-cpp)
