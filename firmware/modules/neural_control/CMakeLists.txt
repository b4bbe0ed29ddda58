# neural_control: the neural controller module and its flight mode (freestanding; host and Cortex-M7),
# and the default policy compiled in as a C array generated at build time (never committed).
add_library(nnfc_fw_neural_control STATIC neural_control.cpp envelope.cpp neural_mode.cpp policy_model.cpp)
target_link_libraries(nnfc_fw_neural_control PUBLIC nnfc_fw_core nnfc_nn)
nnfc_firmware_target(nnfc_fw_neural_control)
# The envelope's square roots never see a negative argument: no errno path (a compare and a branch per
# call on the Cortex-M7, against its 300-instruction budget).
set_source_files_properties(envelope.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)
if(NOT NNFC_FIRMWARE_ONLY)
  target_compile_definitions(nnfc_fw_neural_control PUBLIC NNFC_NEURAL_ARENA_BYTES=65536 NNFC_NEURAL_MAX_TENSORS=64
                             NNFC_NEURAL_MAX_OPERATORS=32)
endif()

# Default policy: NNFC_DEFAULT_POLICY if given, else nnfc's shipped x500 policy (models/x500_ppo.tflite,
# trained by `nnfc train`), else PX4's X500 policy from the shared test data.
set(NNFC_DEFAULT_POLICY "" CACHE FILEPATH "Policy (.tflite) compiled into the firmware as the default")
set(_policy "${NNFC_DEFAULT_POLICY}")
if(NOT _policy)
  foreach(candidate ${PROJECT_SOURCE_DIR}/models/x500_ppo.tflite ${NNFC_TESTDATA}/tflite/px4_x500_e2e_15088.tflite)
    if(EXISTS ${candidate})
      set(_policy ${candidate})
      break()
    endif()
  endforeach()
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

# Host-only: the SITL glue (adds the module and mode to a Sitl, registers `nnfc fly --controller neural`).
# An OBJECT library so that its static registrar is linked into whatever uses it.
if(NOT NNFC_FIRMWARE_ONLY)
  add_library(nnfc_neural_sitl OBJECT sitl/neural_controller.cpp)
  target_link_libraries(nnfc_neural_sitl PUBLIC nnfc_sitl nnfc_fw_neural_control nnfc_fw_neural_default_policy nnfc_export)
endif()
