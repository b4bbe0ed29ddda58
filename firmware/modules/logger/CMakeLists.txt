# The ULog writer (freestanding; also used by host tools) and the logger module that feeds it.
add_library(nnfc_fw_logger STATIC ulog_writer.cpp logger.cpp)
target_link_libraries(nnfc_fw_logger PUBLIC nnfc_fw_core)
nnfc_firmware_target(nnfc_fw_logger)
if(TARGET nnfc_fw_modules)
  target_link_libraries(nnfc_fw_modules PUBLIC nnfc_fw_logger)
endif()
