# nnfc_nn: the TFLite inference engine (freestanding; host and Cortex-M7).
# kernels_m7.h picks the Cortex-M7 FULLY_CONNECTED (kernels_m7.cpp) on an M7 with FPv5-D16 and the
# portable one (kernels_float.cpp) elsewhere; -DNNFC_NN_KERNELS_M7=0 forces the portable kernel.
add_library(nnfc_nn STATIC model.cpp model_read.cpp model_steps.cpp model_plan.cpp flatbuffer.cpp text.cpp interpreter.cpp
                           steps.cpp kernels_float.cpp kernels_m7.cpp kernels_m7_int8.cpp kernels_int8.cpp names.cpp)
target_include_directories(nnfc_nn PUBLIC ${PROJECT_SOURCE_DIR}/firmware)
nnfc_firmware_target(nnfc_nn)
# On the microcontroller the verifier, planner, names and messages run once at start: size over speed.
# (Interpreter, step functions and kernels, the per-inference code, keep the build's -O2.)
if(NNFC_FIRMWARE_ONLY)
  set_source_files_properties(model.cpp model_read.cpp model_steps.cpp model_plan.cpp flatbuffer.cpp text.cpp names.cpp
                              PROPERTIES COMPILE_OPTIONS -Os)
endif()
# Coverage feedback for the libFuzzer target (tests/nn/fuzz_model.cpp).
if(NNFC_FUZZ AND CMAKE_CXX_COMPILER_ID MATCHES "Clang" AND NOT NNFC_FIRMWARE_ONLY)
  target_compile_options(nnfc_nn PRIVATE -fsanitize=fuzzer-no-link)
endif()

# Host builds: the build-time model preparation tool (prepare/nn_prepare.cpp) as a target of its own, for
# the tests that check a prepared plan against Model::open. Firmware builds compile it with the build
# machine's compiler instead (prepare/nn_prepare.cmake).
if(NOT NNFC_FIRMWARE_ONLY)
  add_executable(nn_prepare prepare/nn_prepare.cpp)
  target_link_libraries(nn_prepare PRIVATE nnfc_nn)
endif()
