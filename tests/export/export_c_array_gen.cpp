// Build-time helper for the tests: writes FILE as C source + header with export/'s C array writer.
// usage: export_c_array_gen FILE OUT.c OUT.h SYMBOL
#include <cstdio>
#include <exception>
#include <filesystem>

#include "export/c_array.h"
#include "export/tflite_reader.h"

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: %s FILE OUT.c OUT.h SYMBOL\n", argv[0]);
    return 2;
  }
  try {
    const auto data = nnfc::exporter::read_file(argv[1]);
    const auto arr = nnfc::exporter::to_c_array(data, argv[4], std::filesystem::path(argv[3]).filename().string());
    nnfc::exporter::write_file(argv[2], arr.source);
    nnfc::exporter::write_file(argv[3], arr.header);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "export_c_array_gen: %s\n", e.what());
    return 1;
  }
  return 0;
}
