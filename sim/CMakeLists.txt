# nnfc_sim: multirotor dynamics, motor model, sensors, batched environments (host only).
add_library(nnfc_sim
  battery.cpp
  config_file.cpp
  robot_config.cpp
  motor_model.cpp
  batch.cpp
  sensors.cpp
  detail/kernel_select.cpp)
target_include_directories(nnfc_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(nnfc_sim PUBLIC nnfc_fw_core Eigen3::Eigen yaml-cpp Threads::Threads)  # core/thrust_curve.h

# The step kernel, once per instruction set (same arithmetic: no FMA contraction, so every variant and
# every lane gives bitwise the same numbers); the widest one the CPU supports is chosen at run time.
set(NNFC_SIM_KERNEL_FLAGS -O3 -ffp-contract=off -fno-math-errno -Wno-psabi)
function(nnfc_sim_kernel ns)
  set(obj nnfc_sim_kernel_${ns})
  add_library(${obj} OBJECT detail/step_kernel.cpp)
  target_include_directories(${obj} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${obj} PRIVATE Eigen3::Eigen)
  target_compile_definitions(${obj} PRIVATE NNFC_KERNEL_NS=${ns})
  target_compile_options(${obj} PRIVATE ${NNFC_SIM_KERNEL_FLAGS} ${ARGN})
  set_target_properties(${obj} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_sources(nnfc_sim PRIVATE $<TARGET_OBJECTS:${obj}>)
endfunction()
nnfc_sim_kernel(generic -DNNFC_KERNEL_WITH_DOUBLE -DNNFC_KERNEL_VECTOR_BYTES=16)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  nnfc_sim_kernel(avx2 -mavx2 -DNNFC_KERNEL_VECTOR_BYTES=32)
  nnfc_sim_kernel(avx512 -mavx512f -mavx512vl -mavx512dq -mprefer-vector-width=512 -DNNFC_KERNEL_VECTOR_BYTES=64)
  target_compile_definitions(nnfc_sim PRIVATE NNFC_SIM_HAVE_AVX2 NNFC_SIM_HAVE_AVX512)
endif()
