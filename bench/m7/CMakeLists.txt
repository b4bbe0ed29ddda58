# Instruction-count benchmarks for the emulated Cortex-M7 (counted by bench/m7/insn_count.h on the host,
# `nnfc bench m7`); m7 preset only.
if(NOT NNFC_FIRMWARE_ONLY)
  return()
endif()

# The X500 layer shapes through the M7 kernel alone, against a plain loop.
nnfc_m7_executable(m7_fc_layers_bench SOURCES fc_layers_bench.cpp ${PROJECT_SOURCE_DIR}/firmware/nn/kernels_m7_int8.cpp
                   LIBS nnfc_nn)

# One X500 policy inference (nnfc's, models/x500_ppo.tflite) through the nn engine: M7 kernel, portable
# kernel, and the M7 kernel linked for the STM32H743 memory map (sizes from its map file; not run).
if(TARGET nnfc_nn AND TARGET nnfc_nn_portable)
  foreach(variant IN ITEMS m7 portable h743)
    set(lib nnfc_nn)
    set(board qemu)
    if(variant STREQUAL "portable")
      set(lib nnfc_nn_portable)
    elseif(variant STREQUAL "h743")
      set(board stm32h743)
    endif()
    nnfc_m7_executable(m7_policy_bench_${variant} SOURCES policy_bench.cpp LIBS ${lib} BOARD ${board})
    nnfc_m7_embed_file(m7_policy_bench_${variant} ${PROJECT_SOURCE_DIR}/models/x500_ppo.tflite x500_tflite)
  endforeach()
endif()

# One whole neural control step (neural_control module, default policy), for QEMU and for the STM32H743
# map (module and policy sizes).
# The policy is the default one, prepared at build time as the flight image has it.
if(TARGET nnfc_fw_neural_control AND TARGET nnfc_fw_neural_default_policy)
  get_target_property(policy_file nnfc_fw_neural_default_policy NNFC_POLICY_FILE)
  foreach(board IN ITEMS qemu stm32h743)
    nnfc_m7_executable(m7_neural_step_bench_${board} SOURCES neural_step_bench.cpp BOARD ${board}
                       LIBS nnfc_fw_neural_control)
    nnfc_nn_prepared_model(m7_neural_step_bench_${board} ${policy_file} nnfc_prepared_policy)
  endforeach()
endif()

# The neural mode's safety envelope alone (its checks per control step).
if(TARGET nnfc_fw_neural_control)
  nnfc_m7_executable(m7_envelope_bench SOURCES envelope_bench.cpp LIBS nnfc_fw_neural_control)
endif()

# Any .tflite read at run time from the host (semihosting): `nnfc bench m7` measures the models it
# makes (int8 X500) with it.
if(TARGET nnfc_nn)
  nnfc_m7_executable(m7_model_file_bench SOURCES model_file_bench.cpp LIBS nnfc_nn)
endif()
