# The ULog writer: freestanding, used by the logger module on the board and by host tools (nnfc fly).
add_library(nnfc_fw_logger STATIC ulog_writer.cpp)
target_include_directories(nnfc_fw_logger PUBLIC ${PROJECT_SOURCE_DIR}/firmware)
nnfc_firmware_target(nnfc_fw_logger)
