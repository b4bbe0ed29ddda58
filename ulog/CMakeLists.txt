# Host-side ULog: the reader nnfc's tools use (plot, fly summaries) and a file sink for the firmware writer.
# The writer itself is freestanding and lives in firmware/modules/logger (target nnfc_fw_logger).
if(NOT TARGET nnfc_fw_logger)  # until firmware/modules adds the logger folder itself
  add_subdirectory(${PROJECT_SOURCE_DIR}/firmware/modules/logger ${CMAKE_BINARY_DIR}/firmware/modules/logger)
endif()
add_library(nnfc_ulog STATIC ulog_reader.cpp file_sink.cpp px4_signals.cpp)
target_include_directories(nnfc_ulog PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(nnfc_ulog PUBLIC nnfc_fw_logger)
# FileSink derives from a firmware class compiled without RTTI (see tests/ulog/CMakeLists.txt).
target_compile_options(nnfc_ulog PUBLIC $<$<CXX_COMPILER_ID:Clang>:-fno-sanitize=vptr>)
