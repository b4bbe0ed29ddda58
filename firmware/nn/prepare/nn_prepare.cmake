# nnfc_nn_prepared_model(<target> <model.tflite> <symbol>)
#   Adds to <target> a source with `extern const nnfc::nn::ModelBase <symbol>`: the model verified at
#   build time by the host build of nn (nn_prepare.cpp, the full checks; a bad model fails the build)
#   and its plan as constants. Firmware builds only: the generator is compiled with the build
#   machine's C++ compiler from the engine's own sources.
find_program(NNFC_HOST_CXX NAMES c++ g++ clang++ REQUIRED DOC "Host C++ compiler for build-time generators")
set(NNFC_NN_PREPARE_DIR ${CMAKE_CURRENT_LIST_DIR})

function(nnfc_nn_prepared_model target model symbol)
  set(gen ${CMAKE_BINARY_DIR}/nn_prepare/nn_prepare)
  if(NOT TARGET nnfc_nn_prepare_tool)
    get_target_property(srcs nnfc_nn SOURCES)
    get_target_property(dir nnfc_nn SOURCE_DIR)
    list(TRANSFORM srcs PREPEND ${dir}/)
    file(GLOB nn_headers ${dir}/*.h)
    add_custom_command(OUTPUT ${gen}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/nn_prepare
      COMMAND ${NNFC_HOST_CXX} -std=c++17 -O2 -I${PROJECT_SOURCE_DIR}/firmware ${NNFC_NN_PREPARE_DIR}/nn_prepare.cpp
              ${srcs} -o ${gen}
      DEPENDS ${NNFC_NN_PREPARE_DIR}/nn_prepare.cpp ${srcs} ${nn_headers}
      COMMENT "nn_prepare: host build of the model preparation tool" VERBATIM)
    add_custom_target(nnfc_nn_prepare_tool DEPENDS ${gen})
  endif()
  set(out ${CMAKE_CURRENT_BINARY_DIR}/prepared/${target}_${symbol}.cpp)  # one per image: no shared outputs
  add_custom_command(OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/prepared
    COMMAND ${gen} ${model} ${out} ${symbol}
    DEPENDS ${gen} ${model}
    COMMENT "nn_prepare: ${model} verified and planned as ${symbol}" VERBATIM)
  target_sources(${target} PRIVATE ${out})
endfunction()
