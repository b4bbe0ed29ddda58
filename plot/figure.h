// Figures of line plots: one or more axes stacked vertically and sharing the x axis, each with several
// series, tick labels, an optional legend and shaded x intervals (e.g. where the neural mode was active).
// Rendered to an Image or straight to a PNG file.
//
//   plot::Figure fig;
//   fig.title = "Learning curve";
//   auto& ax = fig.add_axes("mean return");
//   ax.add_series("PPO", steps, returns);
//   fig.save_png("curve.png");
#pragma once
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "canvas.h"
#include "image.h"

namespace nnfc::plot {

// A qualitative palette (blue, orange, green, red, purple, brown, pink, grey, olive, cyan).
Color palette(size_t i);

struct Series {
  std::string label;  // empty: not in the legend
  std::vector<double> x, y;
  Color color;
  double width = 2.0;  // pixels
  bool dashed = false;
  bool steps = false;  // hold each value until the next x (setpoints), instead of a straight line
};

struct Band {  // a shaded x interval over the axes' full height, drawn beneath everything else
  double x0, x1;
  Color color;
  double alpha = 1;  // below 1, overlapping bands of different flights mix
};

struct Axes {
  std::string title;   // above the axes
  std::string ylabel;  // along the left edge
  std::vector<Series> series;
  std::vector<Band> bands;
  std::optional<std::pair<double, double>> ylim;  // default: the data's range plus a margin
  bool legend = true;

  // Color defaults to the palette entry of the series' index.
  Series& add_series(std::string label, std::vector<double> x, std::vector<double> y,
                     std::optional<Color> color = std::nullopt, bool dashed = false);
  void add_band(double x0, double x1, Color color, double alpha = 1) { bands.push_back({x0, x1, color, alpha}); }
};

// Where an axes ended up in the image and how data maps to pixels (for callers and tests).
struct AxesFrame {
  Rect plot;  // the plotting area inside the frame
  double x0, x1, y0, y1;  // data range shown
  double px(double x) const { return plot.left + (x - x0) / (x1 - x0) * (plot.right - plot.left); }
  double py(double y) const { return plot.bottom - (y - y0) / (y1 - y0) * (plot.bottom - plot.top); }
};

struct Figure {
  std::string title;
  std::string xlabel;
  int width = 1400;
  int axes_height = 220;  // plotting area height of each axes, pixels
  std::optional<std::pair<double, double>> xlim;  // default: all series' x range
  std::vector<Axes> axes;

  Axes& add_axes(std::string title = {}, std::string ylabel = {});
  Image render(std::vector<AxesFrame>* frames = nullptr) const;
  void save_png(const std::string& path) const;  // throws std::runtime_error
};

// "Nice" tick positions covering [lo, hi]: steps of 1, 2 or 5 times a power of ten, about `target` of them.
std::vector<double> nice_ticks(double lo, double hi, int target = 6);
// A tick label with as many decimals as the step needs ("0.5", "10", "-0.25").
std::string tick_label(double value, double step);

}  // namespace nnfc::plot
