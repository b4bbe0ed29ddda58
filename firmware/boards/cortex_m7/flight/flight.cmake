# The Cortex-M7 board's flight firmware (flight_firmware.h) as the INTERFACE target nnfc_m7_flight: its
# source, include directories and the airframe header generated from the robot config
# (NNFC_M7_FLIGHT_ROBOT, default configs/robots/x500.yaml; ../cmake/airframe_header.cmake). Host builds
# of the same firmware use it (the replay's expected commands, the recording test). In the m7 build,
# nnfc_m7_flight_image adds the image's main (main.cpp), which runs the firmware on the input source
# the image links (flight_input.h; tests/m7: the replay test and the STM32H743 sizing image). The header is written at
# configure time; a change of the robot file or the script configures again.
include_guard(GLOBAL)
set(NNFC_M7_FLIGHT_ROBOT ${PROJECT_SOURCE_DIR}/configs/robots/x500.yaml CACHE FILEPATH
    "Robot config the Cortex-M7 flight image's airframe is generated from")
set(NNFC_M7_FLIGHT_SOURCES ${CMAKE_CURRENT_LIST_DIR}/flight_firmware.cpp)
set(NNFC_M7_FLIGHT_HEADERS ${CMAKE_CURRENT_LIST_DIR}/flight_firmware.h)
set(NNFC_M7_FLIGHT_GENERATED ${CMAKE_BINARY_DIR}/m7_flight)
set(NNFC_M7_FLIGHT_INCLUDE_DIRS ${CMAKE_CURRENT_LIST_DIR}/.. ${NNFC_M7_FLIGHT_GENERATED} ${PROJECT_SOURCE_DIR}/firmware)
set(_airframe_script ${CMAKE_CURRENT_LIST_DIR}/../cmake/airframe_header.cmake)
execute_process(COMMAND ${CMAKE_COMMAND} -DROBOT=${NNFC_M7_FLIGHT_ROBOT}
                        -DOUTPUT=${NNFC_M7_FLIGHT_GENERATED}/robot_airframe.h -P ${_airframe_script}
                RESULT_VARIABLE _rc)
if(_rc)
  message(FATAL_ERROR "Cortex-M7 flight image: no airframe from ${NNFC_M7_FLIGHT_ROBOT}")
endif()
set_property(DIRECTORY ${PROJECT_SOURCE_DIR} APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${NNFC_M7_FLIGHT_ROBOT} ${_airframe_script})

add_library(nnfc_m7_flight INTERFACE)
target_sources(nnfc_m7_flight INTERFACE ${NNFC_M7_FLIGHT_SOURCES})
target_include_directories(nnfc_m7_flight INTERFACE ${NNFC_M7_FLIGHT_INCLUDE_DIRS})
target_link_libraries(nnfc_m7_flight INTERFACE nnfc_fw_modules nnfc_fw_logger)
if(NNFC_FIRMWARE_ONLY)
  add_library(nnfc_m7_flight_image INTERFACE)
  target_sources(nnfc_m7_flight_image INTERFACE ${CMAKE_CURRENT_LIST_DIR}/main.cpp)
  target_link_libraries(nnfc_m7_flight_image INTERFACE nnfc_m7_flight)
endif()
