nnfc_gtest(nn_test
  SOURCES test_real_models.cpp test_kernels.cpp test_ops.cpp test_bad_input.cpp
  LIBS nnfc_nn yaml-cpp)
target_include_directories(nn_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

# libFuzzer target over Model::open + invoke (asan preset: clang, NNFC_FUZZ=ON), run for a bounded time.
if(NNFC_FUZZ AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  add_executable(nn_fuzz_model fuzz_model.cpp)
  target_link_libraries(nn_fuzz_model PRIVATE nnfc_nn)
  target_compile_options(nn_fuzz_model PRIVATE -fsanitize=fuzzer)
  target_link_options(nn_fuzz_model PRIVATE -fsanitize=fuzzer)
  set(NN_FUZZ_CORPUS ${CMAKE_CURRENT_BINARY_DIR}/nn_fuzz_corpus)
  file(MAKE_DIRECTORY ${NN_FUZZ_CORPUS})
  # First directory is the (writable) working corpus; the test data models are read-only seeds.
  add_test(NAME nn_fuzz_model
           COMMAND nn_fuzz_model -max_total_time=20 -rss_limit_mb=1024 -timeout=5 -seed=1
                   ${NN_FUZZ_CORPUS} ${NNFC_TESTDATA}/tflite)
endif()
