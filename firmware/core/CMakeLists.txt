# nnfc_fw_core: the middleware (topics, work queue), clock, parameters, small math, and the message
# headers of firmware/msg. Freestanding; built for the host and the Cortex-M7.
add_library(nnfc_fw_core STATIC topic.cpp work_queue.cpp params.cpp sha256.cpp)
target_include_directories(nnfc_fw_core PUBLIC ${PROJECT_SOURCE_DIR}/firmware)
nnfc_firmware_target(nnfc_fw_core)
