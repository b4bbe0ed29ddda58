# neural_control: the neural controller module (freestanding; host and Cortex-M7; its flight mode is an
# external mode of the commander, fed by the module's mode_status),
# and the default policy compiled in as a C array generated at build time (never committed).
add_library(nnfc_fw_neural_control STATIC neural_control.cpp neural_control_setup.cpp envelope.cpp policy_model.cpp)
target_link_libraries(nnfc_fw_neural_control PUBLIC nnfc_fw_core nnfc_nn)
nnfc_firmware_target(nnfc_fw_neural_control)
# The envelope's square roots never see a negative argument: no errno path (a compare and a branch per
# call on the Cortex-M7, against its 300-instruction budget). On the microcontroller -Os: with the
# firmware's -ffp-contract=off (cmake/nnfc_firmware.cmake) -O2 made it 168 B larger and the neural flash
# went over its 32 KiB bar; -Os is smaller and, here, also fewer instructions per step.
if(NNFC_FIRMWARE_ONLY)
  set_source_files_properties(envelope.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-Os")
  # The step too since NN_EXTF_TILT: at -O2 its tilt took the neural flash 376 B over the bar; -Os gives back
  # 570 B for 164 more instructions per step (6,485 of the 7,000 bar now). Its square roots are of sums of squares.
  set_source_files_properties(neural_control.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-Os")
  # What runs once per start, policy or parameter change (the policy checks, the module's setup half):
  # size over speed, as in nn/ (204 B and 260 B smaller than at -O2).
  set_source_files_properties(policy_model.cpp neural_control_setup.cpp PROPERTIES COMPILE_OPTIONS -Os)
else()
  set_source_files_properties(envelope.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)
endif()
if(NOT NNFC_FIRMWARE_ONLY)
  target_compile_definitions(nnfc_fw_neural_control PUBLIC NNFC_NEURAL_ARENA_BYTES=65536 NNFC_NEURAL_MAX_TENSORS=64
                             NNFC_NEURAL_MAX_OPERATORS=32)
endif()

# Default policy: NNFC_DEFAULT_POLICY if given, else nnfc's shipped x500 policy (models/x500_ppo.tflite,
# trained by `nnfc train`).
set(NNFC_DEFAULT_POLICY "" CACHE FILEPATH "Policy (.tflite) compiled into the firmware as the default")
set(_policy "${NNFC_DEFAULT_POLICY}")
if(NOT _policy)
  if(EXISTS ${PROJECT_SOURCE_DIR}/models/x500_ppo.tflite)
    set(_policy ${PROJECT_SOURCE_DIR}/models/x500_ppo.tflite)
  endif()
endif()
if(_policy AND NOT EXISTS ${_policy})
  message(FATAL_ERROR "NNFC_DEFAULT_POLICY: no such file: ${_policy}")
endif()
if(NOT _policy)
  message(WARNING "neural_control: no default policy file found; the firmware gets none (load one at start)")
endif()
set(_generated ${CMAKE_CURRENT_BINARY_DIR}/generated/default_policy.cpp)
add_custom_command(
  OUTPUT ${_generated}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${_policy} -DOUTPUT=${_generated} -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_policy.cmake
  DEPENDS ${_policy} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_policy.cmake
  COMMENT "neural_control: default policy from ${_policy}"
  VERBATIM)
add_library(nnfc_fw_neural_default_policy STATIC ${_generated})
target_include_directories(nnfc_fw_neural_default_policy PUBLIC ${PROJECT_SOURCE_DIR}/firmware)
# The file, for firmware images that prepare the same policy at build time (nn/prepare).
set_property(TARGET nnfc_fw_neural_default_policy PROPERTY NNFC_POLICY_FILE "${_policy}")
nnfc_firmware_target(nnfc_fw_neural_default_policy)

target_link_libraries(nnfc_fw_modules PUBLIC nnfc_fw_neural_control nnfc_fw_neural_default_policy)
