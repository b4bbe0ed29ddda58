# nnfc_nn: the TFLite inference engine (freestanding; host and Cortex-M7).
# kernels_m7.h picks the Cortex-M7 FULLY_CONNECTED (kernels_m7.cpp) on an M7 with FPv5-D16 and the
# portable one (kernels_float.cpp) elsewhere; -DNNFC_NN_KERNELS_M7=0 forces the portable kernel.
add_library(nnfc_nn STATIC model.cpp flatbuffer.cpp text.cpp interpreter.cpp steps.cpp kernels_float.cpp kernels_m7.cpp kernels_m7_int8.cpp kernels_int8.cpp names.cpp)
target_include_directories(nnfc_nn PUBLIC ${PROJECT_SOURCE_DIR}/firmware)
nnfc_firmware_target(nnfc_nn)
# Coverage feedback for the libFuzzer target (tests/nn/fuzz_model.cpp).
if(NNFC_FUZZ AND CMAKE_CXX_COMPILER_ID MATCHES "Clang" AND NOT NNFC_FIRMWARE_ONLY)
  target_compile_options(nnfc_nn PRIVATE -fsanitize=fuzzer-no-link)
endif()
