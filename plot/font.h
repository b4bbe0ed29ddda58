// A small built-in bitmap font (5x7 pixels per glyph, ASCII), so figures need nothing but libpng.
#pragma once
#include <cstdint>

namespace nnfc::plot {

inline constexpr int kGlyphWidth = 5;
inline constexpr int kGlyphHeight = 7;
inline constexpr int kGlyphAdvance = 6;  // one column of spacing

// Seven rows; in each, bit 4 is the leftmost of the five columns. Unknown characters get a box.
const uint8_t* glyph(char c);

}  // namespace nnfc::plot
