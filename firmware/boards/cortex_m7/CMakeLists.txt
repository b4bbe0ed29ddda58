# Cortex-M7 board: startup, linker scripts (QEMU mps2-an500 to run, STM32H743 to size), semihosting
# console, SysTick clock, newlib stubs. Built only by the m7 preset (cmake/arm-none-eabi.cmake), whose
# top-level CMakeLists.txt includes cmake/nnfc_m7.cmake (the image helpers) and flight/flight.cmake (the
# flight firmware, target nnfc_m7_flight) before this folder and adds tests/m7 and bench/m7 after it.

# An OBJECT library: the vector table and handlers are linked into every image, never dropped as
# unreferenced archive members.
add_library(nnfc_m7_board OBJECT startup.cpp semihosting.cpp console.cpp clock.cpp bench.cpp syscalls.c)
nnfc_firmware_target(nnfc_m7_board)
target_include_directories(nnfc_m7_board PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/firmware)
# The .data/.bss loops must stay loops: memcpy/memset are not callable before they have run.
set_source_files_properties(startup.cpp PROPERTIES COMPILE_OPTIONS -fno-tree-loop-distribute-patterns)

# The nn engine with the portable float kernel for the M7 (the "before" of the benchmark): nnfc_nn's
# own sources compiled again with NNFC_NN_KERNELS_M7=0. nnfc_nn itself uses kernels_m7.cpp here.
if(TARGET nnfc_nn AND NOT TARGET nnfc_nn_portable)
  get_target_property(nn_sources nnfc_nn SOURCES)
  get_target_property(nn_dir nnfc_nn SOURCE_DIR)
  list(TRANSFORM nn_sources PREPEND ${nn_dir}/)
  add_library(nnfc_nn_portable STATIC ${nn_sources})
  target_include_directories(nnfc_nn_portable PUBLIC ${PROJECT_SOURCE_DIR}/firmware)
  target_compile_definitions(nnfc_nn_portable PUBLIC NNFC_NN_KERNELS_M7=0)
  nnfc_firmware_target(nnfc_nn_portable)
endif()

# The hardware-in-the-loop image (`nnfc fly --hitl`, sitl/hitl.h): the flight firmware fed over the
# CMSDK UART by the HIL module (flight/hitl_input.cpp), the default policy prepared at build time, and
# policy uploads (`nnfc fly --hitl --policy F`): two 64 KiB RAM slots and the neural module compiled into
# the image with tables to open an uploaded file (NNFC_NEURAL_MAX_TENSORS / _OPERATORS, as objects of the
# image, so that they and not the table-less archive member are linked: a clash is a link error). The
# STM32H743 images keep the prepared policy alone (no verifier, no slots).
if(TARGET nnfc_m7_flight_image AND TARGET nnfc_fw_mavlink_hil AND TARGET nnfc_fw_neural_default_policy)
  set(_nc ${PROJECT_SOURCE_DIR}/firmware/modules/neural_control)
  nnfc_m7_executable(nnfc_m7_hitl SOURCES flight/hitl_input.cpp uart.cpp
                     ${_nc}/neural_control.cpp ${_nc}/neural_control_setup.cpp ${_nc}/envelope.cpp ${_nc}/policy_model.cpp
                     LIBS nnfc_m7_flight_image nnfc_fw_mavlink_hil
                     DEFINES NNFC_M7_PREPARED_POLICY NNFC_M7_FLIGHT_LOG_KB=2048  # QEMU's 4 MB: ~75 s of log
                             NNFC_M7_POLICY_UPLOAD_BYTES=65536 NNFC_NEURAL_MAX_TENSORS=32 NNFC_NEURAL_MAX_OPERATORS=16
                             NNFC_NEURAL_ARENA_BYTES=1024)  # int8 exports of the x500 need 608 B
  # As the module's own (../../modules/neural_control/CMakeLists.txt). Every source of the module is
  # listed above: one left to the archive would be compiled without these tables, a class of another layout.
  set_source_files_properties(${_nc}/envelope.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-Os")
  set_source_files_properties(${_nc}/policy_model.cpp ${_nc}/neural_control_setup.cpp PROPERTIES COMPILE_OPTIONS -Os)
  get_target_property(policy_file nnfc_fw_neural_default_policy NNFC_POLICY_FILE)
  nnfc_nn_prepared_model(nnfc_m7_hitl ${policy_file} nnfc_prepared_policy)
endif()
