# learn: networks with gradients, PPO, the position task, checkpoints (host only).
add_library(nnfc_learn
  thread_pool.cpp
  mlp.cpp
  gemm.cpp
  ppo.cpp
  checkpoint.cpp
  task_config.cpp
)
target_include_directories(nnfc_learn PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(nnfc_learn PUBLIC Eigen3::Eigen Threads::Threads yaml-cpp)
# The position task runs on the simulator (sim/ is configured before learn/).
if(TARGET nnfc_sim)
  target_sources(nnfc_learn PRIVATE position_task.cpp evaluate.cpp)
  target_link_libraries(nnfc_learn PUBLIC nnfc_sim nnfc_sitl nnfc_metrics)
  target_compile_definitions(nnfc_learn PUBLIC NNFC_LEARN_HAVE_SIM=1)
endif()
# The GEMM kernels, once per instruction set (learn/gemm_kernel.cpp sees raw pointers only, no Eigen);
# gemm.cpp picks the widest one the CPU runs.
function(nnfc_learn_gemm_kernel ns isa)
  set(obj nnfc_learn_gemm_${ns})
  add_library(${obj} OBJECT gemm_kernel.cpp)
  target_include_directories(${obj} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${obj} PRIVATE NNFC_GEMM_NS=${ns} NNFC_GEMM_ISA=${isa})
  target_compile_options(${obj} PRIVATE -O3 -Wno-psabi ${ARGN})
  set_target_properties(${obj} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_sources(nnfc_learn PRIVATE $<TARGET_OBJECTS:${obj}>)
endfunction()
nnfc_learn_gemm_kernel(generic 0)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  nnfc_learn_gemm_kernel(avx2 256 -mavx2 -mfma)
  nnfc_learn_gemm_kernel(avx512 512 -mavx512f)
  set_source_files_properties(gemm.cpp PROPERTIES COMPILE_DEFINITIONS "NNFC_LEARN_HAVE_AVX2;NNFC_LEARN_HAVE_AVX512")
endif()
# No -march=native for the rest: Eigen's internal GEMM buffers assume the allocator's alignment matches the
# widest packet (64 bytes with AVX-512), which breaks when objects cross targets built for plain x86-64;
# the wide-ISA code lives only in the Eigen-free gemm_kernel variants above.
target_compile_options(nnfc_learn PRIVATE $<$<CONFIG:Release>:-O3>)
