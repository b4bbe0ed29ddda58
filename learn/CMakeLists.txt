# learn: networks with gradients, PPO, the position task, checkpoints (host only).
add_library(nnfc_learn
  thread_pool.cpp
  mlp.cpp
  ppo.cpp
  checkpoint.cpp
  task_config.cpp
)
target_include_directories(nnfc_learn PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(nnfc_learn PUBLIC Eigen3::Eigen Threads::Threads yaml-cpp)
# The position task runs on the simulator (sim/ is configured before learn/).
if(TARGET nnfc_sim)
  target_sources(nnfc_learn PRIVATE position_task.cpp evaluate.cpp)
  target_link_libraries(nnfc_learn PUBLIC nnfc_sim)
  target_compile_definitions(nnfc_learn PUBLIC NNFC_LEARN_HAVE_SIM=1)
endif()
# Training speed is the product here: vectorize for the machine we train on (opt out for portable builds).
option(NNFC_LEARN_NATIVE "Build nnfc_learn with -march=native" ON)
if(NNFC_LEARN_NATIVE AND NOT CMAKE_CROSSCOMPILING)
  # GCC 12 warns falsely inside its own AVX-512 intrinsics (_mm512_undefined_ps).
  target_compile_options(nnfc_learn PRIVATE -march=native -Wno-maybe-uninitialized)
endif()
# Same Eigen alignment and allocator in every target, whatever its instruction set, so Eigen objects may
# cross library boundaries (these are the x86-64 SSE defaults; AVX-512 would make it 64-byte handmade).
target_compile_definitions(nnfc_learn PUBLIC EIGEN_MAX_ALIGN_BYTES=16 EIGEN_MALLOC_ALREADY_ALIGNED=1)
target_compile_options(nnfc_learn PRIVATE $<$<CONFIG:Release>:-O3>)
