// A model as C source, the way `xxd -i` prints it (same array body, byte for byte), but declared
// `alignas(16) const` so it can live in flash and be read in place, plus a header declaring the array
// and its length. The source is valid C11 and C++ (it includes its header first, which gives the const
// array external linkage in C++).
#pragma once
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

namespace nnfc::exporter {

// xxd's symbol for a file name: every character that is not a letter or digit becomes '_', and a
// name that starts with a digit gets a "__" prefix ("models/x500.tflite" -> "models_x500_tflite").
std::string c_identifier(std::string_view file_name);

// What `xxd -i` prints between "= {\n" and "};": 12 bytes per line as "  0x.., 0x..,\n".
std::string xxd_array_body(std::span<const uint8_t> data);

struct CArray {
  std::string source;  // #include "<header>", alignas(16) const unsigned char NAME[] = {...}; NAME_len
  std::string header;  // extern declarations of NAME and NAME_len
};
CArray to_c_array(std::span<const uint8_t> data, const std::string& name, const std::string& header_file_name);

}  // namespace nnfc::exporter
