# nnfc_fw_mavlink: the MAVLink 2 codec (framing, CRC, parser) and its message header modules/mavlink/messages.h,
# which the build host generates from node-mavlink's registry (cmake/nnfc_mavlink_messages.cmake: the target
# nnfc_mavlink_messages, its include directory). Freestanding; built for the host and the Cortex-M7.
if(NOT TARGET nnfc_mavlink_messages)
  # No Node or registry (that file warned): the rest of the firmware still builds; code using the codec
  # checks if(TARGET nnfc_fw_mavlink).
  return()
endif()
add_library(nnfc_fw_mavlink STATIC frame.cpp parser.cpp signing.cpp)
target_include_directories(nnfc_fw_mavlink PUBLIC ${PROJECT_SOURCE_DIR}/firmware)
target_link_libraries(nnfc_fw_mavlink PUBLIC nnfc_mavlink_messages nnfc_fw_core)  # nnfc_fw_core: SHA-256 for signing
nnfc_firmware_target(nnfc_fw_mavlink)

# nnfc_fw_mavlink_upload: policy uploads (ftp.h: the FTP server; policy_upload.h: FTP into the board's slot and
# the switch command), served by both the link module and the HIL module. Freestanding; host and Cortex-M7.
add_library(nnfc_fw_mavlink_upload STATIC ftp.cpp policy_upload.cpp)
target_include_directories(nnfc_fw_mavlink_upload PUBLIC ${PROJECT_SOURCE_DIR}/firmware)
target_link_libraries(nnfc_fw_mavlink_upload PUBLIC nnfc_mavlink_messages nnfc_fw_core)  # enums:: values
nnfc_firmware_target(nnfc_fw_mavlink_upload)

# nnfc_fw_mavlink_link: the link module (telemetry, commands, parameters, setpoints, policy uploads) over a
# byte stream the board provides (link.h). Freestanding; built for the host and the Cortex-M7.
add_library(nnfc_fw_mavlink_link STATIC link.cpp)
target_link_libraries(nnfc_fw_mavlink_link PUBLIC nnfc_fw_mavlink nnfc_fw_mavlink_upload nnfc_fw_core)
nnfc_firmware_target(nnfc_fw_mavlink_link)

# nnfc_fw_mavlink_hil: the firmware side of hardware in the loop (hil.h: HIL_SENSOR, ODOMETRY, commands
# and parameters in, HIL_ACTUATOR_CONTROLS out; policy uploads as the link's). Freestanding; host and Cortex-M7.
add_library(nnfc_fw_mavlink_hil STATIC hil.cpp)
target_link_libraries(nnfc_fw_mavlink_hil PUBLIC nnfc_fw_mavlink nnfc_fw_mavlink_upload nnfc_fw_core)
nnfc_firmware_target(nnfc_fw_mavlink_hil)
