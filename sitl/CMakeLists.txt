# Host glue that flies the firmware against sim/ (ARCHITECTURE.md): the lockstep loop around the SITL
# board (sitl.h; the board's freestanding part is firmware/boards/sitl), the square flight and its
# scores (square_flight.h, `nnfc fly`), per-robot parameter files (param_file.h), the controller registry
# (controllers.h).
add_library(nnfc_sitl STATIC sitl.cpp param_file.cpp square_flight.cpp controllers.cpp)
target_include_directories(nnfc_sitl PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/firmware)
target_link_libraries(nnfc_sitl PUBLIC nnfc_fw_sitl_board nnfc_fw_modules nnfc_fw_core nnfc_sim nnfc_metrics yaml-cpp)

# The neural controller in SITL (adds the module and its mode, registers `nnfc fly --controller neural`).
# An OBJECT library so that its static registrar is linked into whatever uses it.
add_library(nnfc_neural_sitl OBJECT neural_controller.cpp)
target_link_libraries(nnfc_neural_sitl PUBLIC nnfc_sitl nnfc_fw_neural_control nnfc_fw_neural_default_policy nnfc_export)

# The MAVLink link in SITL: a UDP socket as the link module's byte stream (mavlink_udp.h, `nnfc sitl`).
if(TARGET nnfc_fw_mavlink_link)
  add_library(nnfc_mavlink_udp STATIC mavlink_udp.cpp)
  target_link_libraries(nnfc_mavlink_udp PUBLIC nnfc_sitl nnfc_fw_mavlink_link)
endif()

# Hardware in the loop: the Cortex-M7 flight image under QEMU flies the simulator over its UART
# (hitl.h, `nnfc fly --hitl`).
if(TARGET nnfc_fw_mavlink_hil)
  add_library(nnfc_hitl STATIC hitl.cpp)
  target_link_libraries(nnfc_hitl PUBLIC nnfc_sitl nnfc_fw_mavlink_hil)
endif()
