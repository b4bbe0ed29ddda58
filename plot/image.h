// An RGB image in memory and its PNG file form (libpng).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace nnfc::plot {

struct Color {
  uint8_t r = 0, g = 0, b = 0;
  friend bool operator==(const Color&, const Color&) = default;
};

struct Image {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgb;  // row-major, 3 bytes per pixel

  Image() = default;
  Image(int w, int h, Color fill);
  Color at(int x, int y) const {
    const size_t i = (static_cast<size_t>(y) * width + x) * 3;
    return {rgb[i], rgb[i + 1], rgb[i + 2]};
  }
  void set(int x, int y, Color c) {
    const size_t i = (static_cast<size_t>(y) * width + x) * 3;
    rgb[i] = c.r, rgb[i + 1] = c.g, rgb[i + 2] = c.b;
  }
};

// Both throw std::runtime_error naming the file and what went wrong.
void write_png(const std::string& path, const Image& image);
Image read_png(const std::string& path);  // any PNG libpng reads, converted to 8-bit RGB

}  // namespace nnfc::plot
