#include "figure.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <tuple>

namespace nnfc::plot {

namespace {
constexpr Color kWhite{255, 255, 255};
constexpr Color kBlack{0, 0, 0};
constexpr Color kGrid{225, 225, 225};
constexpr Color kText{30, 30, 30};
constexpr Color kLegendEdge{180, 180, 180};

// Layout in pixels (the font is 5x7, drawn at scale 2 for labels and 3 for the title).
constexpr int kLabelScale = 2;
constexpr int kTitleScale = 3;
constexpr int kMarginLeft = 110;
constexpr int kMarginRight = 40;
constexpr int kAxesTitleSpace = 36;  // above each axes
constexpr int kBottomSpace = 70;     // x tick labels and x label

std::pair<double, double> padded_range(double lo, double hi) {
  if (!(lo <= hi)) return {0, 1};  // no finite data
  if (hi - lo < 1e-12 * std::max(1.0, std::abs(hi))) {
    const double d = std::max(1.0, std::abs(hi) * 0.1);
    return {lo - d, hi + d};
  }
  const double m = (hi - lo) * 0.06;
  return {lo - m, hi + m};
}
}  // namespace

Color palette(size_t i) {
  static constexpr Color kColors[] = {{31, 119, 180}, {255, 127, 14}, {44, 160, 44},  {214, 39, 40},  {148, 103, 189},
                                      {140, 86, 75},  {227, 119, 194}, {127, 127, 127}, {188, 189, 34}, {23, 190, 207}};
  return kColors[i % 10];
}

Series& Axes::add_series(std::string label, std::vector<double> x, std::vector<double> y, std::optional<Color> color,
                         bool dashed) {
  if (x.size() != y.size())
    throw std::invalid_argument("plot: series '" + label + "' has " + std::to_string(x.size()) + " x values and " +
                                std::to_string(y.size()) + " y values");
  Series s;
  s.color = color.value_or(palette(series.size()));
  s.label = std::move(label);
  s.x = std::move(x);
  s.y = std::move(y);
  s.dashed = dashed;
  series.push_back(std::move(s));
  return series.back();
}

Axes& Figure::add_axes(std::string t, std::string ylabel) {
  axes.push_back({});
  axes.back().title = std::move(t);
  axes.back().ylabel = std::move(ylabel);
  return axes.back();
}

std::vector<double> nice_ticks(double lo, double hi, int target) {
  std::vector<double> out;
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return out;
  const double raw = (hi - lo) / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  const double first = std::ceil(lo / step - 1e-9) * step;
  for (double v = first; v <= hi + step * 1e-9; v += step) out.push_back(std::abs(v) < step * 1e-9 ? 0.0 : v);
  return out;
}

std::string tick_label(double value, double step) {
  int decimals = 0;
  if (step > 0 && step < 1) decimals = static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  decimals = std::clamp(decimals, 0, 6);
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  std::string s = buf;
  if (s.find_first_not_of("-0.") == std::string::npos && s[0] == '-') s.erase(0, 1);  // no "-0"
  return s;
}

Image Figure::render(std::vector<AxesFrame>* frames) const {
  if (axes.empty()) throw std::invalid_argument("plot: a figure needs at least one axes");
  if (width < kMarginLeft + kMarginRight + 50 || axes_height < 40) throw std::invalid_argument("plot: figure too small");
  const int title_space = title.empty() ? 12 : Canvas::text_height(kTitleScale) + 24;
  const int height = title_space + static_cast<int>(axes.size()) * (kAxesTitleSpace + axes_height) + kBottomSpace;
  Image img(width, height, kWhite);
  Canvas cv(img);
  if (!title.empty())
    cv.text((width - Canvas::text_width(title, kTitleScale)) / 2, 12, title, kText, kTitleScale);

  // Shared x range.
  double xlo = std::numeric_limits<double>::infinity(), xhi = -xlo;
  for (const auto& ax : axes)
    for (const auto& s : ax.series)
      for (double v : s.x)
        if (std::isfinite(v)) xlo = std::min(xlo, v), xhi = std::max(xhi, v);
  double x0, x1;
  if (xlim) {
    std::tie(x0, x1) = *xlim;
  } else if (xlo <= xhi) {
    x0 = xlo, x1 = xhi;
    if (x1 - x0 < 1e-12) std::tie(x0, x1) = padded_range(xlo, xhi);
  } else {
    x0 = 0, x1 = 1;
  }
  if (!(x1 > x0)) throw std::invalid_argument("plot: empty x range");
  const std::vector<double> xticks = nice_ticks(x0, x1, std::max(4, (width - kMarginLeft) / 130));
  const double xstep = xticks.size() > 1 ? xticks[1] - xticks[0] : 1;

  if (frames) frames->clear();
  int top = title_space;
  for (size_t ai = 0; ai < axes.size(); ++ai) {
    const Axes& ax = axes[ai];
    top += kAxesTitleSpace;
    const Rect plot{kMarginLeft, top, width - kMarginRight, top + axes_height};
    top += axes_height;

    // y range from the data inside the x range.
    double ylo = std::numeric_limits<double>::infinity(), yhi = -ylo;
    for (const auto& s : ax.series)
      for (size_t i = 0; i < s.y.size(); ++i)
        if (std::isfinite(s.y[i]) && std::isfinite(s.x[i]) && s.x[i] >= x0 && s.x[i] <= x1)
          ylo = std::min(ylo, s.y[i]), yhi = std::max(yhi, s.y[i]);
    auto [y0, y1] = ax.ylim ? *ax.ylim : padded_range(ylo, yhi);
    if (!(y1 > y0)) throw std::invalid_argument("plot: axes '" + ax.title + "' has an empty y range");
    const AxesFrame fr{plot, x0, x1, y0, y1};
    if (frames) frames->push_back(fr);

    if (!ax.title.empty()) cv.text(plot.left, plot.top - kAxesTitleSpace + 4, ax.title, kText, kLabelScale);
    for (const Band& b : ax.bands) {
      const double bx0 = std::max(b.x0, x0), bx1 = std::min(b.x1, x1);
      if (bx1 <= bx0) continue;
      const Rect r{static_cast<int>(std::lround(fr.px(bx0))), plot.top, static_cast<int>(std::lround(fr.px(bx1))), plot.bottom};
      if (b.alpha >= 1) {
        cv.fill_rect(r, b.color);
      } else {
        for (int y = r.top; y < r.bottom; ++y)
          for (int x = r.left; x < r.right; ++x) cv.blend(x, y, b.color, b.alpha);
      }
    }
    // Grid and tick labels.
    const std::vector<double> yticks = nice_ticks(y0, y1, std::max(3, axes_height / 50));
    const double ystep = yticks.size() > 1 ? yticks[1] - yticks[0] : 1;
    for (double t : xticks) {
      const double px = std::round(fr.px(t)) + 0.5;
      cv.line(px, plot.top, px, plot.bottom, kGrid, 1, plot);
      if (ai + 1 == axes.size()) {
        const std::string l = tick_label(t, xstep);
        cv.text(static_cast<int>(px) - Canvas::text_width(l, kLabelScale) / 2, plot.bottom + 8, l, kText, kLabelScale);
      }
    }
    for (double t : yticks) {
      const double py = std::round(fr.py(t)) + 0.5;
      cv.line(plot.left, py, plot.right, py, kGrid, 1, plot);
      const std::string l = tick_label(t, ystep);
      cv.text(plot.left - 8 - Canvas::text_width(l, kLabelScale), static_cast<int>(py) - Canvas::text_height(kLabelScale) / 2,
              l, kText, kLabelScale);
    }
    if (!ax.ylabel.empty()) {
      const int w = Canvas::text_width(ax.ylabel, kLabelScale);
      cv.text_up(8, (plot.top + plot.bottom) / 2 + w / 2, ax.ylabel, kText, kLabelScale);
    }
    // Series.
    for (const Series& s : ax.series) {
      std::vector<double> px, py;
      px.reserve(s.x.size() * (s.steps ? 2 : 1));
      py.reserve(px.capacity());
      for (size_t i = 0; i < s.x.size(); ++i) {
        if (s.steps && i > 0 && std::isfinite(s.y[i - 1]) && std::isfinite(s.y[i])) {
          px.push_back(fr.px(s.x[i]));
          py.push_back(fr.py(s.y[i - 1]));
        }
        px.push_back(fr.px(s.x[i]));
        py.push_back(fr.py(s.y[i]));
      }
      cv.polyline(px, py, s.color, s.width, plot, s.dashed ? 8 : 0, s.dashed ? 5 : 0);
    }
    // Frame.
    cv.fill_rect({plot.left - 1, plot.top - 1, plot.right + 1, plot.top}, kBlack);
    cv.fill_rect({plot.left - 1, plot.bottom, plot.right + 1, plot.bottom + 1}, kBlack);
    cv.fill_rect({plot.left - 1, plot.top - 1, plot.left, plot.bottom + 1}, kBlack);
    cv.fill_rect({plot.right, plot.top - 1, plot.right + 1, plot.bottom + 1}, kBlack);
    // Legend, top right inside the axes.
    if (ax.legend) {
      int n = 0, tw = 0;
      for (const Series& s : ax.series)
        if (!s.label.empty()) ++n, tw = std::max(tw, Canvas::text_width(s.label, kLabelScale));
      if (n > 0) {
        const int row = Canvas::text_height(kLabelScale) + 8;
        const int w = 12 + 28 + 8 + tw + 12, h = n * row + 10;
        // The corner that hides the fewest data points.
        const Rect corners[4] = {{plot.right - 10 - w, plot.top + 10, plot.right - 10, plot.top + 10 + h},
                                 {plot.left + 10, plot.top + 10, plot.left + 10 + w, plot.top + 10 + h},
                                 {plot.right - 10 - w, plot.bottom - 10 - h, plot.right - 10, plot.bottom - 10},
                                 {plot.left + 10, plot.bottom - 10 - h, plot.left + 10 + w, plot.bottom - 10}};
        size_t hidden[4] = {0, 0, 0, 0};
        for (const Series& s : ax.series)
          for (size_t i = 0; i < s.x.size(); ++i) {
            const double qx = fr.px(s.x[i]), qy = fr.py(s.y[i]);
            for (int c = 0; c < 4; ++c)
              hidden[c] += qx >= corners[c].left && qx < corners[c].right && qy >= corners[c].top && qy < corners[c].bottom;
          }
        int best = 0;
        for (int c = 1; c < 4; ++c)
          if (hidden[c] < hidden[best]) best = c;
        const Rect box = corners[best];
        cv.fill_rect({box.left - 1, box.top - 1, box.right + 1, box.bottom + 1}, kLegendEdge);
        cv.fill_rect(box, kWhite);
        int y = box.top + 9;
        for (const Series& s : ax.series) {
          if (s.label.empty()) continue;
          const double ly = y + Canvas::text_height(kLabelScale) / 2.0;
          cv.polyline(std::vector<double>{box.left + 12.0, box.left + 40.0}, std::vector<double>{ly, ly}, s.color,
                      std::max(2.0, s.width), box, s.dashed ? 6 : 0, s.dashed ? 4 : 0);
          cv.text(box.left + 48, y, s.label, kText, kLabelScale);
          y += row;
        }
      }
    }
  }
  if (!xlabel.empty())
    cv.text((kMarginLeft + width - kMarginRight - Canvas::text_width(xlabel, kLabelScale)) / 2, height - 26, xlabel, kText,
            kLabelScale);
  return img;
}

void Figure::save_png(const std::string& path) const { write_png(path, render()); }

}  // namespace nnfc::plot
