# nnfc_nn: the TFLite inference engine (freestanding; host and Cortex-M7).
# NNFC_NN_KERNELS_M7: use kernels_float_m7.cpp (the M7-tuned float kernels) instead of the portable ones.
option(NNFC_NN_KERNELS_M7 "Use the Cortex-M7 float kernels (kernels_float_m7.cpp)" OFF)
add_library(nnfc_nn STATIC model.cpp interpreter.cpp kernels_float.cpp kernels_int8.cpp names.cpp)
target_include_directories(nnfc_nn PUBLIC ${PROJECT_SOURCE_DIR}/firmware)
if(NNFC_NN_KERNELS_M7 AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/kernels_float_m7.cpp)
  target_sources(nnfc_nn PRIVATE kernels_float_m7.cpp)
  target_compile_definitions(nnfc_nn PUBLIC NNFC_NN_KERNELS_M7)
endif()
nnfc_firmware_target(nnfc_nn)
# Coverage feedback for the libFuzzer target (tests/nn/fuzz_model.cpp).
if(NNFC_FUZZ AND CMAKE_CXX_COMPILER_ID MATCHES "Clang" AND NOT NNFC_FIRMWARE_ONLY)
  target_compile_options(nnfc_nn PRIVATE -fsanitize=fuzzer-no-link)
endif()
