// Drawing on an Image: filled rectangles, anti-aliased thick polylines (solid or dashed, broken at NaN),
// and text in the built-in font (horizontal, or rotated to read upwards). Everything clips to the image
// or to a given rectangle.
#pragma once
#include <span>
#include <string_view>

#include "image.h"

namespace nnfc::plot {

struct Rect {
  int left, top, right, bottom;  // right and bottom exclusive
};

class Canvas {
 public:
  explicit Canvas(Image& image) : img_(image) {}

  void blend(int x, int y, Color c, double alpha);
  void fill_rect(Rect r, Color c);
  // Points in pixel coordinates (may be fractional); a NaN coordinate breaks the line. dash = {on, off}
  // lengths in pixels, {0, 0} for a solid line. Each pixel is blended once per call (no dark joints).
  void polyline(std::span<const double> xs, std::span<const double> ys, Color c, double width, Rect clip,
                double dash_on = 0, double dash_off = 0);
  void line(double x0, double y0, double x1, double y1, Color c, double width, Rect clip);

  // (x, y): top-left corner. Each font pixel becomes a scale x scale block.
  void text(int x, int y, std::string_view s, Color c, int scale);
  // Rotated 90 degrees counter-clockwise, reading upwards; (x, y): the bottom-left corner of the run.
  void text_up(int x, int y, std::string_view s, Color c, int scale);
  static int text_width(std::string_view s, int scale);
  static int text_height(int scale);

 private:
  Image& img_;
};

}  // namespace nnfc::plot
