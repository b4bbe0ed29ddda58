# nnfc_fw_modules: the flight-stack modules, one folder each. A folder adds its sources to
# nnfc_fw_modules with target_sources() in its own CMakeLists.txt (or defines its own library and links
# it into nnfc_fw_modules). Adding a module = one add_subdirectory line below.
add_library(nnfc_fw_modules STATIC)
target_link_libraries(nnfc_fw_modules PUBLIC nnfc_fw_core)
nnfc_firmware_target(nnfc_fw_modules)

add_subdirectory(estimator)
add_subdirectory(mc_control)
add_subdirectory(commander)
add_subdirectory(setpoint_square)
add_subdirectory(logger)
add_subdirectory(neural_control)
add_subdirectory(mavlink)
