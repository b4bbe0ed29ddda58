nnfc_gtest(nn_test
  SOURCES kernels_test.cpp ops_test.cpp bad_input_test.cpp
  TESTDATA_SOURCES real_models_test.cpp
  TESTDATA_TESTS NnBadInput.EveryTruncationOfThePx4ModelIsAnError NnBadInput.TenThousandMutationsNeverCrash
  LIBS nnfc_nn yaml-cpp)
target_include_directories(nn_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

# libFuzzer target over Model::open + invoke, seeded with the test data models (nnfc's own policies
# where ../shared/testdata is absent).
set(nn_fuzz_seeds ${NNFC_TESTDATA}/tflite)
if(NOT NNFC_HAVE_TESTDATA)
  set(nn_fuzz_seeds ${CMAKE_CURRENT_BINARY_DIR}/nn_fuzz_seeds)
  file(MAKE_DIRECTORY ${nn_fuzz_seeds})
  foreach(m x500_ppo lmf_ppo)
    configure_file(${PROJECT_SOURCE_DIR}/models/${m}.tflite ${nn_fuzz_seeds}/${m}.tflite COPYONLY)
  endforeach()
endif()
nnfc_fuzz_test(nn_fuzz_model SOURCES fuzz_model.cpp LIBS nnfc_nn SECONDS 20 RSS_MB 1024 TIMEOUT 5
               SEEDS ${nn_fuzz_seeds})

# The nnfc infer / inspect commands on the real models (outputs as in policy_golden.json / PROVENANCE.md).
set(NN_TFLITE ${NNFC_TESTDATA}/tflite)
set(NN_OWN_POLICY ${PROJECT_SOURCE_DIR}/models/x500_ppo.tflite)
set(NN_NOT_TFLITE ${PROJECT_SOURCE_DIR}/models/README.md)
add_test(NAME nn_cli_infer_wrong_count COMMAND nnfc infer ${NN_OWN_POLICY} --input 1,2)
set_tests_properties(nn_cli_infer_wrong_count PROPERTIES WILL_FAIL TRUE)
add_test(NAME nn_cli_inspect_own_policy COMMAND nnfc inspect ${NN_OWN_POLICY})
set_tests_properties(nn_cli_inspect_own_policy PROPERTIES
  PASS_REGULAR_EXPRESSION "MACs per inference: 3136\nparameters: 3236\n.*min_runtime_version.*nnfc_policy")
add_test(NAME nn_cli_infer_not_tflite COMMAND nnfc infer ${NN_NOT_TFLITE} --input 0)
set_tests_properties(nn_cli_infer_not_tflite PROPERTIES PASS_REGULAR_EXPRESSION "README.md: file identifier")
# A model that does not verify fails the preparation (and so the firmware build) with the verifier's message.
add_test(NAME nn_prepare_rejects_bad_model COMMAND nn_prepare ${NN_NOT_TFLITE} ${CMAKE_CURRENT_BINARY_DIR}/bad.cpp bad)
set_tests_properties(nn_prepare_rejects_bad_model PROPERTIES WILL_FAIL TRUE)
add_test(NAME nn_prepare_bad_model_message COMMAND nn_prepare ${NN_NOT_TFLITE} ${CMAKE_CURRENT_BINARY_DIR}/bad.cpp bad)
set_tests_properties(nn_prepare_bad_model_message PROPERTIES PASS_REGULAR_EXPRESSION "README.md: file identifier")
if(NOT NNFC_HAVE_TESTDATA)
  nnfc_skip_without_testdata(nn_cli_infer_int8 nn_cli_infer_x500_json nn_cli_inspect_x500 nn_prepared_test)
else()
  add_test(NAME nn_cli_infer_int8 COMMAND nnfc infer ${NN_TFLITE}/hello_world_int8.tflite --input -96)
  set_tests_properties(nn_cli_infer_int8 PROPERTIES PASS_REGULAR_EXPRESSION "^89\n$")
  add_test(NAME nn_cli_infer_x500_json COMMAND nnfc infer ${NN_TFLITE}/px4_x500_e2e_15088.tflite --json
           --input 0,0.1,0.2,0.3,0.4,0.5,0.6,0.7,0.8,0.9,1,1.1,1.2,1.3,1.4)
  set_tests_properties(nn_cli_infer_x500_json PROPERTIES
    PASS_REGULAR_EXPRESSION "^\\{\"outputs\": ?\\[\\[0\\.56576[0-9]*, ?-1\\.02538[0-9]*, ?0\\.44990[0-9]*, ?-3\\.88212[0-9]*\\]\\]\\}\n$")
  add_test(NAME nn_cli_inspect_x500 COMMAND nnfc inspect ${NN_TFLITE}/px4_x500_e2e_15088.tflite)
  set_tests_properties(nn_cli_inspect_x500 PROPERTIES
    PASS_REGULAR_EXPRESSION "MACs per inference: 3136\nparameters: 3236\n.*min_runtime_version")
endif()

# int8 binary ops and tables against the real TFLite interpreter (Node, tests/oracles).
find_program(NNFC_NN_NODE node)
add_executable(nn_oracle_models oracle_models.cpp)
if(NNFC_NN_NODE AND EXISTS ${PROJECT_SOURCE_DIR}/tests/oracles/node_modules)
  add_test(NAME nn_oracle_int8_ops
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/nn_oracle_test.sh $<TARGET_FILE:nnfc> $<TARGET_FILE:nn_oracle_models>
                   ${NNFC_NN_NODE} ${PROJECT_SOURCE_DIR}/tests/oracles/tflite_run.js ${CMAKE_CURRENT_BINARY_DIR}/oracle_models)
endif()

# Per-object capacities and plans prepared at build time (firmware/nn/prepare): each model below is
# prepared by nn_prepare and compiled in; the test compares it with Model::open of the same file.
set(nn_prepared "")
if(NNFC_HAVE_TESTDATA)
  foreach(pair IN ITEMS "px4_x500_e2e_15088.tflite=prepared_px4_x500" "px4_fork_e2e_tanh_15248.tflite=prepared_px4_fork_tanh"
                        "hello_world_int8.tflite=prepared_hello_int8" "hello_world_float.tflite=prepared_hello_float")
    string(REPLACE "=" ";" pair "${pair}")
    list(GET pair 0 file)
    list(GET pair 1 symbol)
    set(out ${CMAKE_CURRENT_BINARY_DIR}/prepared/${symbol}.cpp)
    add_custom_command(OUTPUT ${out}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/prepared
      COMMAND nn_prepare ${NN_TFLITE}/${file} ${out} ${symbol}
      DEPENDS nn_prepare ${NN_TFLITE}/${file} VERBATIM)
    list(APPEND nn_prepared ${out})
  endforeach()
  nnfc_gtest(nn_prepared_test SOURCES capacity_prepared_test.cpp ${nn_prepared} LIBS nnfc_nn)
  target_include_directories(nn_prepared_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endif()
