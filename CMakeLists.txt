cmake_minimum_required(VERSION 3.25)
project(nnfc LANGUAGES C CXX ASM)

# Two worlds share this project (see ARCHITECTURE.md):
#  - firmware/: freestanding C++17, built for the host (SITL, tests) and for the Cortex-M7;
#  - host side: sim/, sitl/, learn/, export/, cli/, tests/, bench/ (modern C++, Eigen, STL, threads).
# NNFC_FIRMWARE_ONLY is set by the Cortex-M7 toolchain: only firmware/ is built then.
option(NNFC_FIRMWARE_ONLY "Build only firmware/ (cross builds)" OFF)
option(NNFC_FUZZ "Build libFuzzer targets (needs clang)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

add_compile_options(-Wall -Wextra -Werror)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(nnfc_firmware)   # nnfc_firmware_library(): the freestanding flags for firmware targets
include(nnfc_mavlink_messages)  # the MAVLink message header, generated on the host for firmware/

include(nnfc_testdata)   # NNFC_TESTDATA (../shared/testdata), NNFC_HAVE_TESTDATA, nnfc_skip_without_testdata()

add_subdirectory(firmware)
if(NOT NNFC_FIRMWARE_ONLY)
  enable_testing()
  find_package(Eigen3 3.4 REQUIRED NO_MODULE)
  find_package(GTest REQUIRED)
  find_package(benchmark REQUIRED)
  find_package(CLI11 REQUIRED)
  find_package(yaml-cpp REQUIRED)
  find_package(nlohmann_json 3.10 REQUIRED)
  find_package(Threads REQUIRED)
  add_subdirectory(metrics)
  add_subdirectory(sim)
  add_subdirectory(sitl)       # the firmware against sim/ (learn/ and tests/ use it)
  add_subdirectory(export)
  add_subdirectory(learn)
  add_subdirectory(ulog)
  add_subdirectory(plot)
  add_subdirectory(sysid)       # system identification from flight logs (issue 15)
  add_subdirectory(tests)
  add_subdirectory(bench)
  add_subdirectory(cli)        # last: links whatever libraries the folders above define
else()
  enable_testing()
  # The Cortex-M7 board and its image helpers (nnfc_m7_executable(), nnfc_nn_prepared_model()), then what
  # runs on it: the firmware tests under QEMU and the instruction-count benchmarks. They use the board;
  # the board pulls in neither.
  include(firmware/boards/cortex_m7/cmake/nnfc_m7.cmake)
  include(firmware/nn/prepare/nn_prepare.cmake)
  include(firmware/boards/cortex_m7/flight/flight.cmake)  # the flight firmware: target nnfc_m7_flight
  add_subdirectory(firmware/boards/cortex_m7)
  add_subdirectory(tests/m7)
  add_subdirectory(bench/m7)
endif()
nnfc_write_skipped_tests()
