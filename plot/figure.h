// Figures of line plots drawn with Cairo: one or more axes stacked vertically and sharing the x axis,
// each with several series (lines, optionally with markers), a grid with nice ticks, an optional legend
// and shaded x intervals (e.g. where the neural mode was active). Written as PNG, SVG or PDF, chosen by
// the file's extension; text in DejaVu Sans (through fontconfig).
//
//   plot::Figure fig;
//   fig.title = "Learning curve";
//   fig.xlabel = "env steps";
//   auto& ax = fig.add_axes("mean return", "return");
//   ax.add_series("PPO", steps, returns);
//   fig.save("curve.svg");
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ticks.h"

namespace nnfc::plot {

struct Color {
  uint8_t r = 0, g = 0, b = 0;
  friend bool operator==(const Color&, const Color&) = default;
};

// A qualitative palette (blue, orange, green, red, purple, brown, pink, grey, olive, cyan).
Color palette(size_t i);

struct Series {
  std::string label;  // empty: not in the legend
  std::vector<double> x, y;
  Color color;
  double width = 2.0;  // line width, pixels (points in SVG and PDF)
  bool dashed = false;
  bool steps = false;    // hold each value until the next x (setpoints), instead of a straight line
  bool markers = false;  // a dot at each finite point (few points: evaluations, conditions)
  bool line = true;      // false: markers only
};

struct Band {  // a shaded x interval over the axes' full height, drawn beneath everything else
  double x0, x1;
  Color color;
  double alpha = 1;  // below 1, overlapping bands of different flights mix
};

struct Axes {
  std::string title;   // above the axes
  std::string ylabel;  // along the left edge, with its unit ("altitude [m]")
  std::vector<Series> series;
  std::vector<Band> bands;
  std::optional<std::pair<double, double>> ylim;  // default: the data's range plus a margin
  bool legend = true;

  // Color defaults to the palette entry of the series' index.
  Series& add_series(std::string label, std::vector<double> x, std::vector<double> y,
                     std::optional<Color> color = std::nullopt, bool dashed = false);
  void add_band(double x0, double x1, Color color, double alpha = 1) { bands.push_back({x0, x1, color, alpha}); }
};

struct Rect {
  double left, top, right, bottom;
};

// Where an axes ended up in the figure and how data maps to its coordinates (pixels in a PNG).
struct AxesFrame {
  Rect plot;              // the plotting area inside the frame
  double x0, x1, y0, y1;  // data range shown
  double px(double x) const { return plot.left + (x - x0) / (x1 - x0) * (plot.right - plot.left); }
  double py(double y) const { return plot.bottom - (y - y0) / (y1 - y0) * (plot.bottom - plot.top); }
};

// An RGB raster of a figure (what the PNG holds).
struct Image {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgb;  // row-major, 3 bytes per pixel
  Color at(int x, int y) const {
    const size_t i = (static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x)) * 3;
    return {rgb[i], rgb[i + 1], rgb[i + 2]};
  }
};

struct Figure {
  std::string title;
  std::string xlabel;  // with its unit ("time [s]")
  int width = 1400;
  int axes_height = 220;                          // plotting area height of each axes, pixels
  std::optional<std::pair<double, double>> xlim;  // default: all series' x range
  // Named x ticks (e.g. conditions at 0, 1, 2 ...) instead of numbers.
  std::vector<std::pair<double, std::string>> xticks;
  std::vector<Axes> axes;

  Axes& add_axes(std::string title = {}, std::string ylabel = {});
  // Where each axes goes; throws std::invalid_argument for a figure that cannot be drawn.
  std::vector<AxesFrame> layout() const;
  int height() const;
  Image render() const;
  // PNG, SVG or PDF by the extension of `path` (any case). Throws std::invalid_argument for another
  // extension and std::runtime_error where the file cannot be written, both naming the file.
  void save(const std::string& path) const;
};

// "" if save() can write `path`'s format, else the error it would throw (for checking options early).
std::string figure_format_error(const std::string& path);

}  // namespace nnfc::plot
