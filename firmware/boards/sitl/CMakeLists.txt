# The SITL board's freestanding part (sitl_board.h, header-only); the host glue that drives it against
# the simulator is the top-level sitl/.
add_library(nnfc_fw_sitl_board INTERFACE)
target_include_directories(nnfc_fw_sitl_board INTERFACE ${PROJECT_SOURCE_DIR}/firmware)
target_link_libraries(nnfc_fw_sitl_board INTERFACE nnfc_fw_modules nnfc_fw_core)
