# bench: targets are defined as the folder's code lands.
# nn: engine vs plain loop on the PX4 X500 policy (host ns per inference)
add_executable(nn_bench nn_bench.cpp)
target_link_libraries(nn_bench PRIVATE nnfc_nn benchmark::benchmark)
target_include_directories(nn_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(nn_bench PRIVATE NNFC_TESTDATA="${NNFC_TESTDATA}")
