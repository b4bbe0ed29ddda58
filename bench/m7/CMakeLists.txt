# Instruction-count benchmarks for the emulated Cortex-M7 (../shared/tools/m7count); m7 preset only.
if(NOT NNFC_FIRMWARE_ONLY)
  return()
endif()

set(NNFC_M7COUNT ${PROJECT_SOURCE_DIR}/../shared/tools/m7count/m7count CACHE FILEPATH "m7count script")

# The X500 layer shapes through the M7 kernel alone, against a plain loop.
nnfc_m7_executable(m7_fc_layers_bench SOURCES fc_layers_bench.cpp ${PROJECT_SOURCE_DIR}/firmware/nn/kernels_m7.cpp)
