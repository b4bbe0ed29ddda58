# Instruction-count benchmarks for the emulated Cortex-M7 (../shared/tools/m7count); m7 preset only.
if(NOT NNFC_FIRMWARE_ONLY)
  return()
endif()
