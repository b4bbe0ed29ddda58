# The ULog writer: freestanding, used by the logger module on the board and by host tools (nnfc fly).
add_library(nnfc_fw_logger STATIC ulog_writer.cpp)
target_link_libraries(nnfc_fw_logger PUBLIC nnfc_fw_core)
nnfc_firmware_target(nnfc_fw_logger)
