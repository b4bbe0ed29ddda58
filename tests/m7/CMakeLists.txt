# Firmware tests that run on the emulated Cortex-M7 (QEMU mps2-an500); built by the m7 preset only
# (the top-level CMakeLists.txt adds this folder after firmware/boards/cortex_m7). The host build's tests/ glob also finds this folder: there it
# builds the host tests (the size parser; the SITL flight recording the M7 replay uses).
if(NOT NNFC_FIRMWARE_ONLY)
  # Host side: the map-file parser of `nnfc bench m7`.
  nnfc_gtest(m7_map_sizes_test SOURCES map_sizes_test.cpp)
  target_include_directories(m7_map_sizes_test PRIVATE ${PROJECT_SOURCE_DIR}/bench/m7)
  # Host side: the instruction counter of `nnfc bench m7` on execution logs.
  nnfc_gtest(m7_insn_count_test SOURCES insn_count_test.cpp LIBS nnfc_m7_insn_count)
  # The SITL flight recorder (replay/) and its tests: the committed recording must equal a fresh one,
  # and replaying it into the same firmware on the host must give that flight's motor commands.
  if(TARGET nnfc_sitl AND TARGET nnfc_neural_sitl AND TARGET nnfc_fw_logger)
    add_library(m7_sitl_recorder STATIC replay/record_sitl_flight.cpp)
    target_link_libraries(m7_sitl_recorder PUBLIC nnfc_sitl nnfc_neural_sitl nnfc_fw_neural_control)
    target_include_directories(m7_sitl_recorder PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/replay)
    add_executable(m7_record_sitl_flight replay/record_main.cpp)
    target_link_libraries(m7_record_sitl_flight PRIVATE m7_sitl_recorder)
    target_compile_definitions(m7_record_sitl_flight PRIVATE NNFC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    # The Cortex-M7 board's flight firmware built for the host (nnfc_m7_flight), fed by the replay.
    include(${PROJECT_SOURCE_DIR}/firmware/boards/cortex_m7/flight/flight.cmake)
    nnfc_gtest(m7_recording_test SOURCES replay/recording_test.cpp flight/flight_replay.cpp
               LIBS m7_sitl_recorder nnfc_m7_flight)
    target_include_directories(m7_recording_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/flight)
    # Byte-exact only where the committed file was made: GCC, Release (other compilers and flags may
    # round the simulator's doubles differently; the replay test above holds everywhere).
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_BUILD_TYPE STREQUAL "Release")
      target_compile_definitions(m7_recording_test PRIVATE NNFC_RECORDING_BYTE_EXACT=1)
    endif()
  endif()
  # Hardware in the loop (sitl/hitl.h) against the image: built here, run by the m7 preset's CTest
  # (m7.hitl_flight below), which names the image it built.
  # nnfc_export: the upload test's int8 policy, quantized as `nnfc export --int8` does.
  if(TARGET nnfc_hitl AND TARGET nnfc_neural_sitl AND TARGET nnfc_ulog AND TARGET nnfc_export)
    add_executable(m7_hitl_test hitl/hitl_test.cpp)
    target_link_libraries(m7_hitl_test PRIVATE nnfc_hitl nnfc_neural_sitl nnfc_ulog nnfc_export
                          nlohmann_json::nlohmann_json GTest::gtest_main Threads::Threads)
    target_compile_definitions(m7_hitl_test PRIVATE NNFC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endif()
  return()
endif()

# Board self-test: startup (.data, .bss, constructors), FPU, console formatting, the clock.
nnfc_m7_executable(m7_selftest SOURCES selftest.cpp QEMU_TEST)
# The same checks with one made to fail: the image must exit with status 1 (a failing check fails).
nnfc_m7_executable(m7_selftest_failing SOURCES selftest.cpp DEFINES NNFC_M7_INJECT_FAILURE QEMU_TEST EXPECT_STATUS 1)
# A fault is reported and ends the run with status 3 instead of hanging QEMU.
nnfc_m7_executable(m7_fault SOURCES fault.cpp QEMU_TEST EXPECT_STATUS 3)
# The link check must reject an image that uses malloc, and one with operator new/delete.
nnfc_m7_executable(m7_links_heap SOURCES links_heap.cpp NO_LINK_CHECK)
nnfc_m7_link_check(m7_links_heap EXPECT_FAILURE)
nnfc_m7_executable(m7_links_new SOURCES links_new.cpp NO_LINK_CHECK)
nnfc_m7_link_check(m7_links_new EXPECT_FAILURE)

# The M7 FULLY_CONNECTED kernel against a reference, every remainder and clamp.
nnfc_m7_executable(m7_fc_kernel_test SOURCES fc_kernel_test.cpp LIBS nnfc_nn QEMU_TEST TIMEOUT 120)
# The M7 int8 FULLY_CONNECTED against the portable one, bit for bit.
nnfc_m7_executable(m7_fc_int8_kernel_test SOURCES fc_int8_kernel_test.cpp ${PROJECT_SOURCE_DIR}/firmware/nn/kernels_m7_int8.cpp
                   LIBS nnfc_nn QEMU_TEST TIMEOUT 120)

# Host C++ compiler: references computed at build time by the same sources built for the build machine.
# NNFC_HOST_CXX (the build machine's C++ compiler) comes from firmware/nn/prepare/nn_prepare.cmake.

# nnfc_m7_host_sources(<out_var> <targets...>): the absolute .c/.cpp sources of firmware targets.
function(nnfc_m7_host_sources out)
  set(all "")
  foreach(t IN LISTS ARGN)
    get_target_property(srcs ${t} SOURCES)
    get_target_property(dir ${t} SOURCE_DIR)
    get_target_property(bdir ${t} BINARY_DIR)
    foreach(s IN LISTS srcs)
      if(NOT s MATCHES "\\.(cpp|c)$")
        continue()
      endif()
      if(NOT IS_ABSOLUTE ${s})
        if(EXISTS ${dir}/${s})
          set(s ${dir}/${s})
        else()
          set(s ${bdir}/${s})
        endif()
      endif()
      list(APPEND all ${s})
    endforeach()
  endforeach()
  list(REMOVE_DUPLICATES all)
  set(${out} ${all} PARENT_SCOPE)
endfunction()
file(GLOB_RECURSE firmware_headers ${PROJECT_SOURCE_DIR}/firmware/*.h)

# PX4's policies and TFLM's models (../shared/testdata): only where the data is.
if(NOT NNFC_HAVE_TESTDATA)
  nnfc_skip_without_testdata(m7.m7_policy_test m7.m7_policy_test_portable m7.m7_hello_world_test)
endif()
if(TARGET nnfc_nn AND NNFC_HAVE_TESTDATA)
  # The host engine's outputs on 100 random observations per policy.
  nnfc_m7_host_sources(nn_host_sources nnfc_nn)
  set(policy_gen ${CMAKE_CURRENT_BINARY_DIR}/policy/policy_expected_gen)
  set(policy_expected ${CMAKE_CURRENT_BINARY_DIR}/policy/policy_expected.cpp)
  add_custom_command(OUTPUT ${policy_expected}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/policy
    COMMAND ${NNFC_HOST_CXX} -std=c++17 -O2 -I${PROJECT_SOURCE_DIR}/firmware -I${CMAKE_CURRENT_SOURCE_DIR}
            ${CMAKE_CURRENT_SOURCE_DIR}/policy_expected_gen.cpp ${nn_host_sources} -o ${policy_gen}
    COMMAND ${policy_gen} ${policy_expected} X500=${NNFC_TESTDATA}/tflite/px4_x500_e2e_15088.tflite
            ForkTanh=${NNFC_TESTDATA}/tflite/px4_fork_e2e_tanh_15248.tflite
    DEPENDS ${nn_host_sources} ${firmware_headers} ${CMAKE_CURRENT_SOURCE_DIR}/policy_expected_gen.cpp
            ${CMAKE_CURRENT_SOURCE_DIR}/policy_expected.h ${NNFC_TESTDATA}/tflite/px4_x500_e2e_15088.tflite
            ${NNFC_TESTDATA}/tflite/px4_fork_e2e_tanh_15248.tflite
    COMMENT "Policy test: host build of nn computes the expected outputs" VERBATIM)
  add_custom_target(m7_policy_expected DEPENDS ${policy_expected})

  include(${CMAKE_CURRENT_SOURCE_DIR}/golden_header.cmake)
  nnfc_m7_golden_header(${NNFC_TESTDATA}/tflite/policy_golden.json ${CMAKE_CURRENT_BINARY_DIR}/golden/golden.h)
  # The PX4 policies on the M7 engine against policy_golden.json (1e-5).
  nnfc_m7_executable(m7_policy_test SOURCES policy_test.cpp ${policy_expected} LIBS nnfc_nn QEMU_TEST)
  target_include_directories(m7_policy_test PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/golden ${CMAKE_CURRENT_SOURCE_DIR})
  nnfc_m7_embed_file(m7_policy_test ${NNFC_TESTDATA}/tflite/px4_x500_e2e_15088.tflite px4_x500_tflite)
  nnfc_m7_embed_file(m7_policy_test ${NNFC_TESTDATA}/tflite/px4_fork_e2e_tanh_15248.tflite px4_fork_tanh_tflite)
endif()

# The neural module's capacities on the microcontroller: load_model refuses (no tables), the prepared
# default policy binds; the engine's per-object capacities accept and refuse the policy file.
if(TARGET nnfc_fw_neural_control AND TARGET nnfc_fw_neural_default_policy)
  nnfc_m7_executable(m7_neural_capacity_test SOURCES neural_capacity_test.cpp LIBS nnfc_fw_neural_control QEMU_TEST)
  get_target_property(policy_file nnfc_fw_neural_default_policy NNFC_POLICY_FILE)
  nnfc_nn_prepared_model(m7_neural_capacity_test ${policy_file} nnfc_prepared_policy)
endif()

# The same with the portable float kernel.
if(TARGET nnfc_nn AND NNFC_HAVE_TESTDATA)
  # TFLM's hello_world models, int8 (exact) and float, on the M7 engine.
  nnfc_m7_executable(m7_hello_world_test SOURCES hello_world_test.cpp LIBS nnfc_nn QEMU_TEST)
  nnfc_m7_embed_file(m7_hello_world_test ${NNFC_TESTDATA}/tflite/hello_world_int8.tflite hello_int8_tflite)
  nnfc_m7_embed_file(m7_hello_world_test ${NNFC_TESTDATA}/tflite/hello_world_float.tflite hello_float_tflite)
endif()

if(TARGET nnfc_nn_portable AND NNFC_HAVE_TESTDATA)
  nnfc_m7_executable(m7_policy_test_portable SOURCES policy_test.cpp ${policy_expected} LIBS nnfc_nn_portable QEMU_TEST)
  target_include_directories(m7_policy_test_portable PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/golden ${CMAKE_CURRENT_SOURCE_DIR})
  nnfc_m7_embed_file(m7_policy_test_portable ${NNFC_TESTDATA}/tflite/px4_x500_e2e_15088.tflite px4_x500_tflite)
  nnfc_m7_embed_file(m7_policy_test_portable ${NNFC_TESTDATA}/tflite/px4_fork_e2e_tanh_15248.tflite px4_fork_tanh_tflite)
endif()

# The board's flight firmware (firmware/boards/cortex_m7/flight: all modules, the neural mode with the
# compiled-in policy, a ULog writer into RAM, the airframe from the robot config; target nnfc_m7_flight)
# fed the inputs of a recorded SITL flight (data/, made by replay/record_main.cpp) by flight/flight_replay,
# the input source (flight_replay_test.cpp) the board's main runs:
# every motor command published on the M7 must match the host build's for the same inputs. The host
# reference is computed at build time by the same sources compiled with the build machine's compiler
# (flight/flight_expected_gen.cpp).
set(sitl_sequence ${CMAKE_CURRENT_SOURCE_DIR}/data/sitl_x500_neural_square.nnfcseq)
set(flight_libs nnfc_fw_core nnfc_nn nnfc_fw_modules nnfc_fw_neural_control nnfc_fw_neural_default_policy nnfc_fw_logger)
set(flight_ok TRUE)
foreach(t IN LISTS flight_libs)
  if(NOT TARGET ${t})
    set(flight_ok FALSE)
  endif()
endforeach()
if(flight_ok)
  nnfc_m7_host_sources(host_sources ${flight_libs})
  list(APPEND host_sources ${NNFC_M7_FLIGHT_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/flight/flight_replay.cpp
       ${CMAKE_CURRENT_SOURCE_DIR}/flight/flight_expected_gen.cpp)
  list(TRANSFORM NNFC_M7_FLIGHT_INCLUDE_DIRS PREPEND -I OUTPUT_VARIABLE flight_includes)
  set(gen_exe ${CMAKE_CURRENT_BINARY_DIR}/flight/flight_expected_gen)
  set(expected ${CMAKE_CURRENT_BINARY_DIR}/flight/flight_expected.cpp)
  add_custom_command(OUTPUT ${expected}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/flight
    COMMAND ${NNFC_HOST_CXX} -std=c++17 -O2 -I${PROJECT_SOURCE_DIR}/firmware -I${CMAKE_CURRENT_SOURCE_DIR}/flight
            -I${CMAKE_CURRENT_SOURCE_DIR}/replay ${flight_includes}
            -DNNFC_NEURAL_MAX_TENSORS=64 -DNNFC_NEURAL_MAX_OPERATORS=32  # the host opens the file at run time
            ${host_sources} -o ${gen_exe}
    COMMAND ${gen_exe} ${sitl_sequence} ${expected}
    DEPENDS ${host_sources} ${firmware_headers} ${CMAKE_CURRENT_SOURCE_DIR}/flight/flight_replay.h
            ${NNFC_M7_FLIGHT_GENERATED}/robot_airframe.h
            ${CMAKE_CURRENT_SOURCE_DIR}/replay/sensor_sequence.h ${sitl_sequence}
            nnfc_fw_neural_default_policy  # target: its generated policy source exists first
            ${CMAKE_CURRENT_SOURCE_DIR}/flight/flight_expected.h
    COMMENT "Flight replay: host build of the firmware computes the expected motor commands" VERBATIM)
  foreach(board IN ITEMS qemu stm32h743)
    set(name m7_flight_replay)
    set(extra QEMU_TEST TIMEOUT 180)
    if(board STREQUAL "stm32h743")
      set(name m7_flight_image_h743)  # the same image on the real target's memory map: sizes only
      set(extra "")
    endif()
    nnfc_m7_executable(${name} BOARD ${board} ${extra}
      SOURCES flight/flight_replay_test.cpp flight/flight_replay.cpp ${expected}
      LIBS nnfc_m7_flight_image DEFINES NNFC_M7_PREPARED_POLICY)
    target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/flight ${CMAKE_CURRENT_SOURCE_DIR}/replay)
    nnfc_m7_embed_file(${name} ${sitl_sequence} sitl_sequence)
    # The M7 runs the default policy as prepared at build time; the host reference opens the file.
    get_target_property(policy_file nnfc_fw_neural_default_policy NNFC_POLICY_FILE)
    nnfc_nn_prepared_model(${name} ${policy_file} nnfc_prepared_policy)
  endforeach()
endif()

# The MAVLink codec on the M7 (tests/mavlink/): round trips, resync, loss counting; links no heap.
if(TARGET nnfc_fw_mavlink)
  nnfc_m7_executable(m7_mavlink_test SOURCES ${PROJECT_SOURCE_DIR}/tests/mavlink/m7_mavlink_test.cpp
                     LIBS nnfc_fw_mavlink QEMU_TEST)
endif()
# The link module on the M7 (tests/mavlink/m7_link_test.cpp): heartbeat, a refusal, a parameter list; links no heap.
if(TARGET nnfc_fw_mavlink_link)
  nnfc_m7_executable(m7_link_test SOURCES ${PROJECT_SOURCE_DIR}/tests/mavlink/m7_link_test.cpp
                     LIBS nnfc_fw_mavlink_link QEMU_TEST)
endif()

# Hardware in the loop: the host build's m7_hitl_test (NNFC_HOST_BUILD, default build/release) flies the
# HITL image in lockstep: motor commands equal SITL's step by step, link faults end in the stale-input
# failsafe, a silent image is an error. Skipped (77) when the host build has no test binary.
if(TARGET nnfc_m7_hitl)
  set(NNFC_HOST_BUILD ${PROJECT_SOURCE_DIR}/build/release CACHE PATH "The host build whose m7_hitl_test runs the HITL image")
  add_test(NAME m7.hitl_flight COMMAND sh -c "test -x \"$1\" || { echo \"$1 not built: skipped\"; exit 77; }; exec \"$1\""
           hitl ${NNFC_HOST_BUILD}/tests/m7/m7_hitl_test)
  set_tests_properties(m7.hitl_flight PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600
                       ENVIRONMENT "NNFC_HITL_IMAGE=$<TARGET_FILE:nnfc_m7_hitl>")
endif()
