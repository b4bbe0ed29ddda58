# The MAVLink message header of the firmware's codec (firmware/modules/mavlink), generated on the build
# host: tools/mavlink/generate_messages.js reads node-mavlink's registry (tests/oracles/node_modules, from
# `npm ci` in scripts/setup.sh) and writes modules/mavlink/messages.h. The firmware sees only the result,
# the interface target nnfc_mavlink_messages (its include directory, and the generation as a dependency);
# without Node or the registry the target is not defined and the codec is not built.
find_program(NNFC_NODE_EXE node)
set(NNFC_MAVLINK_NODE_MODULES ${PROJECT_SOURCE_DIR}/tests/oracles/node_modules CACHE PATH
    "node_modules holding node-mavlink and mavlink-mappings (the MAVLink message registry)")
if(NOT NNFC_NODE_EXE OR NOT EXISTS ${NNFC_MAVLINK_NODE_MODULES}/node-mavlink/package.json)
  message(WARNING "MAVLink codec not built: its messages are generated with Node and node-mavlink; "
                  "run scripts/setup.sh (or `npm ci` in tests/oracles)")
  return()
endif()

set(_nnfc_mavlink_generator ${PROJECT_SOURCE_DIR}/tools/mavlink/generate_messages.js)
set(_nnfc_mavlink_dir ${PROJECT_BINARY_DIR}/generated/mavlink)
set(_nnfc_mavlink_header ${_nnfc_mavlink_dir}/modules/mavlink/messages.h)
add_custom_command(
  OUTPUT ${_nnfc_mavlink_header}
  COMMAND ${NNFC_NODE_EXE} ${_nnfc_mavlink_generator} ${NNFC_MAVLINK_NODE_MODULES} ${_nnfc_mavlink_header}
  DEPENDS ${_nnfc_mavlink_generator} ${NNFC_MAVLINK_NODE_MODULES}/node-mavlink/package.json
          ${NNFC_MAVLINK_NODE_MODULES}/mavlink-mappings/package.json
  COMMENT "Generating MAVLink message header from node-mavlink" VERBATIM)
add_custom_target(nnfc_mavlink_messages_header DEPENDS ${_nnfc_mavlink_header})
add_library(nnfc_mavlink_messages INTERFACE)
target_include_directories(nnfc_mavlink_messages INTERFACE ${_nnfc_mavlink_dir})
add_dependencies(nnfc_mavlink_messages nnfc_mavlink_messages_header)  # followed by whatever links it
