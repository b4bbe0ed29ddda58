# Every cli/cmd_*.cpp registers one subcommand (see command.h); they are compiled straight into the
# executable so their static registrars are never dropped by the linker.
file(GLOB NNFC_CLI_COMMANDS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(nnfc main.cpp square_run.cpp tflite_policy.cpp ${NNFC_CLI_COMMANDS})
set_target_properties(nnfc PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})  # build/<preset>/nnfc
target_include_directories(nnfc PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nnfc PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json Threads::Threads)
# CLI11 is header-only and the heaviest include of every command file (~6 s of parsing each): parse it once.
target_precompile_headers(nnfc PRIVATE $<$<COMPILE_LANGUAGE:CXX>:<CLI/CLI.hpp$<ANGLE-R>>)
# The host libraries each folder defines; a folder that has none yet is simply skipped. OBJECT libraries
# (nnfc_neural_sitl) carry static registrars, linked in whole.
foreach(lib IN ITEMS nnfc_sim nnfc_nn nnfc_export nnfc_learn nnfc_fw_core nnfc_fw_modules nnfc_sitl nnfc_neural_sitl nnfc_ulog nnfc_plot nnfc_sysid nnfc_m7_insn_count nnfc_mavlink_udp nnfc_hitl)
  if(TARGET ${lib})
    target_link_libraries(nnfc PRIVATE ${lib})
  endif()
endforeach()
target_compile_definitions(nnfc PRIVATE NNFC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(TARGET nnfc_hitl)
  target_compile_definitions(nnfc PRIVATE NNFC_HAVE_HITL=1)  # `nnfc fly --hitl` (sitl/hitl.h)
endif()
if(TARGET nnfc_mavlink_udp)
  target_compile_definitions(nnfc PRIVATE NNFC_HAVE_MAVLINK_LINK=1)  # `nnfc sitl` (cmd_sitl.cpp)
endif()

# `cmake --install build/release --prefix P`: P/bin/nnfc, and the files its defaults name (configs/, models/)
# in P/share/nnfc, where cli/data_files.h looks first (relative to the executable).
install(TARGETS nnfc RUNTIME DESTINATION bin)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/configs ${PROJECT_SOURCE_DIR}/models DESTINATION share/nnfc)
