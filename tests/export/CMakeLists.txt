# export/ tests. The oracle tests run models in the real TFLite interpreter with Node
# (tests/oracles/tflite_run.js; node_modules from `npm ci` in tests/oracles, done by scripts/setup.sh);
# the C array test compares with the real `xxd -i`. Missing tools make the tests fail with a message.
find_program(NNFC_NODE_EXE node)
find_program(NNFC_XXD_EXE xxd)
if(NOT NNFC_NODE_EXE)
  set(NNFC_NODE_EXE "")
endif()
if(NOT NNFC_XXD_EXE)
  set(NNFC_XXD_EXE "")
endif()

# A C array generated at build time by export/'s writer from nnfc's own policy, compiled as C into the test.
add_executable(export_c_array_gen export_c_array_gen.cpp)
target_link_libraries(export_c_array_gen PRIVATE nnfc_export)
set(GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_custom_command(
  OUTPUT ${GEN_DIR}/generated_model_c_array.c ${GEN_DIR}/generated_model_c_array.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${GEN_DIR}
  COMMAND export_c_array_gen ${PROJECT_SOURCE_DIR}/models/x500_ppo.tflite ${GEN_DIR}/generated_model_c_array.c
          ${GEN_DIR}/generated_model_c_array.h x500_ppo_tflite
  DEPENDS export_c_array_gen ${PROJECT_SOURCE_DIR}/models/x500_ppo.tflite
  VERBATIM)
set_source_files_properties(${GEN_DIR}/generated_model_c_array.c PROPERTIES LANGUAGE C)

nnfc_gtest(export_tests
  SOURCES tflite_oracle_test.cpp c_array_test.cpp weights_and_metadata_test.cpp px4_export_test.cpp tflite_file_test.cpp
          oracle.cpp
          ${GEN_DIR}/generated_model_c_array.c
  TESTDATA_SOURCES x500_int8_test.cpp
  TESTDATA_TESTS TfliteOracle.HelloWorld* TfliteOracle.Px4* Metadata.ReadsTheConverterWrittenEntriesOfThePx4Policy
  LIBS nnfc_export yaml-cpp)
target_include_directories(export_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${GEN_DIR})
target_compile_definitions(export_tests PRIVATE NNFC_NODE="${NNFC_NODE_EXE}" NNFC_XXD="${NNFC_XXD_EXE}")
set_target_properties(export_tests PROPERTIES C_STANDARD 11)
# Our own engine joins the comparisons once it is part of the build.
if(TARGET nnfc_nn)
  target_link_libraries(export_tests PRIVATE nnfc_nn)
  target_compile_definitions(export_tests PRIVATE NNFC_TEST_HAVE_NN=1)
endif()

# `nnfc export` end to end (the nnfc binary is built by cli/, configured after tests/).
if(NNFC_HAVE_TESTDATA)
  add_test(NAME export_cli
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/export_cli_test.sh $<TARGET_FILE:nnfc> "${NNFC_NODE_EXE}"
                   ${PROJECT_SOURCE_DIR} ${NNFC_TESTDATA})
else()
  nnfc_skip_without_testdata(export_cli)
endif()

# The int8 export of the shipped policies flies (eval -> export --int8 -> fly), as a user would run it.
add_test(NAME export_int8_flight
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/int8_flight_test.sh $<TARGET_FILE:nnfc> ${PROJECT_SOURCE_DIR})
