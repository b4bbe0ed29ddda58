# Freestanding code, built for the host and for the Cortex-M7. Each subfolder defines its libraries
# and calls nnfc_firmware_target() on them.
add_subdirectory(core)
add_subdirectory(msg)
add_subdirectory(nn)
add_subdirectory(modules)
if(NOT NNFC_FIRMWARE_ONLY)
  add_subdirectory(boards/sitl)  # the SITL board's freestanding part; sitl/ drives it (host)
endif()
