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
# No -march=native here: Eigen's internal GEMM buffers assume the allocator's alignment matches the
# widest packet (64 bytes with AVX-512), which breaks when objects cross targets built for plain x86-64.
target_compile_options(nnfc_learn PRIVATE $<$<CONFIG:Release>:-O3>)
