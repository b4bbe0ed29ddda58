# nnfc_fw_mavlink: the MAVLink 2 codec (framing, CRC, parser) and its message header, generated at build
# time from node-mavlink's registry (tests/oracles/node_modules, from `npm ci` in scripts/setup.sh) by
# generate_messages.js. Freestanding; built for the host and the Cortex-M7.
find_program(NNFC_NODE_EXE node)
set(NNFC_MAVLINK_NODE_MODULES ${PROJECT_SOURCE_DIR}/tests/oracles/node_modules)
if(NOT NNFC_NODE_EXE OR NOT EXISTS ${NNFC_MAVLINK_NODE_MODULES}/node-mavlink/package.json)
  # Without them the rest of the firmware still builds; code using the codec checks if(TARGET nnfc_fw_mavlink).
  message(WARNING "MAVLink codec not built: its messages are generated with Node and node-mavlink; "
                  "run scripts/setup.sh (or `npm ci` in tests/oracles)")
  return()
endif()

set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(gen_header ${gen_dir}/modules/mavlink/messages.h)
add_custom_command(
  OUTPUT ${gen_header}
  COMMAND ${NNFC_NODE_EXE} ${CMAKE_CURRENT_SOURCE_DIR}/generate_messages.js ${NNFC_MAVLINK_NODE_MODULES} ${gen_header}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/generate_messages.js ${NNFC_MAVLINK_NODE_MODULES}/node-mavlink/package.json
          ${NNFC_MAVLINK_NODE_MODULES}/mavlink-mappings/package.json
  COMMENT "Generating MAVLink message header from node-mavlink" VERBATIM)
add_custom_target(nnfc_fw_mavlink_messages DEPENDS ${gen_header})

add_library(nnfc_fw_mavlink STATIC frame.cpp parser.cpp signing.cpp ${gen_header})
add_dependencies(nnfc_fw_mavlink nnfc_fw_mavlink_messages)
target_include_directories(nnfc_fw_mavlink PUBLIC ${PROJECT_SOURCE_DIR}/firmware ${gen_dir})
target_link_libraries(nnfc_fw_mavlink PUBLIC nnfc_fw_core)  # SHA-256 for signing
nnfc_firmware_target(nnfc_fw_mavlink)

# nnfc_fw_mavlink_upload: policy uploads (ftp.h: the FTP server; policy_upload.h: FTP into the board's slot and
# the switch command), served by both the link module and the HIL module. Freestanding; host and Cortex-M7.
add_library(nnfc_fw_mavlink_upload STATIC ftp.cpp policy_upload.cpp)
target_include_directories(nnfc_fw_mavlink_upload PUBLIC ${PROJECT_SOURCE_DIR}/firmware)
target_link_libraries(nnfc_fw_mavlink_upload PUBLIC nnfc_fw_core)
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
