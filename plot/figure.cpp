#include "figure.h"

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <stdexcept>
#include <tuple>

namespace nnfc::plot {

namespace {
constexpr Color kWhite{255, 255, 255};
constexpr Color kFrame{60, 60, 60};
constexpr Color kGrid{228, 228, 228};
constexpr Color kText{30, 30, 30};
constexpr Color kLegendEdge{170, 170, 170};
constexpr const char* kFont = "DejaVu Sans";

// Layout, pixels (points in SVG and PDF).
constexpr double kTitleSize = 20, kAxesTitleSize = 14, kLabelSize = 13, kTickSize = 12, kLegendSize = 12;
constexpr int kMarginLeft = 96;
constexpr int kMarginRight = 28;
constexpr int kAxesTitleSpace = 30;  // above each axes
constexpr int kBottomSpace = 56;     // x tick labels and the x label

std::pair<double, double> padded_range(double lo, double hi) {
  if (!(lo <= hi)) return {0, 1};  // no finite data
  if (hi - lo < 1e-12 * std::max(1.0, std::abs(hi))) {
    const double d = std::max(1.0, std::abs(hi) * 0.1);
    return {lo - d, hi + d};
  }
  const double m = (hi - lo) * 0.06;
  return {lo - m, hi + m};
}

std::string lower_extension(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

std::string xml_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&':
        o += "&amp;";
        break;
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '"':
        o += "&quot;";
        break;
      default:
        o += c;
    }
  }
  return o;
}

// Draws on a Cairo context. For SVG, text is kept as <text> elements (searchable, editable) and added to
// the document after Cairo has written it, instead of Cairo's glyph outlines.
class Painter {
 public:
  Painter(cairo_t* cr, bool svg_text) : cr_(cr), svg_text_(svg_text) {}

  void color(Color c, double alpha = 1) { cairo_set_source_rgba(cr_, c.r / 255.0, c.g / 255.0, c.b / 255.0, alpha); }
  void fill_rect(Rect r, Color c, double alpha = 1) {
    color(c, alpha);
    cairo_rectangle(cr_, r.left, r.top, r.right - r.left, r.bottom - r.top);
    cairo_fill(cr_);
  }
  void stroke_rect(Rect r, Color c, double width) {
    color(c);
    cairo_set_line_width(cr_, width);
    cairo_set_dash(cr_, nullptr, 0, 0);
    cairo_rectangle(cr_, r.left, r.top, r.right - r.left, r.bottom - r.top);
    cairo_stroke(cr_);
  }
  void line(double x0, double y0, double x1, double y1, Color c, double width, bool dashed = false) {
    const double xs[2] = {x0, x1}, ys[2] = {y0, y1};
    polyline(xs, ys, 2, c, width, dashed);
  }
  // A NaN coordinate breaks the line.
  void polyline(const double* xs, const double* ys, size_t n, Color c, double width, bool dashed) {
    color(c);
    cairo_set_line_width(cr_, width);
    cairo_set_line_join(cr_, CAIRO_LINE_JOIN_ROUND);
    cairo_set_line_cap(cr_, dashed ? CAIRO_LINE_CAP_BUTT : CAIRO_LINE_CAP_ROUND);
    const double dash[2] = {3 * width + 2, 2 * width + 1};
    cairo_set_dash(cr_, dash, dashed ? 2 : 0, 0);
    bool pen = false;
    for (size_t i = 0; i < n; ++i) {
      if (!std::isfinite(xs[i]) || !std::isfinite(ys[i])) {
        pen = false;
        continue;
      }
      if (pen) {
        cairo_line_to(cr_, xs[i], ys[i]);
      } else {
        cairo_move_to(cr_, xs[i], ys[i]);
        // A lone point between gaps still shows (as a dot, with the round cap).
        cairo_line_to(cr_, xs[i], ys[i]);
      }
      pen = true;
    }
    cairo_stroke(cr_);
  }
  void dot(double x, double y, double r, Color c) {
    cairo_new_sub_path(cr_);
    cairo_arc(cr_, x, y, r, 0, 2 * M_PI);
    color(c);
    cairo_fill_preserve(cr_);
    color(kWhite);
    cairo_set_line_width(cr_, 1);
    cairo_set_dash(cr_, nullptr, 0, 0);
    cairo_stroke(cr_);
  }
  void clip(Rect r) {
    cairo_save(cr_);
    cairo_rectangle(cr_, r.left, r.top, r.right - r.left, r.bottom - r.top);
    cairo_clip(cr_);
  }
  void unclip() { cairo_restore(cr_); }

  double text_width(const std::string& s, double size, bool bold = false) {
    font(size, bold);
    cairo_text_extents_t e;
    cairo_text_extents(cr_, s.c_str(), &e);
    return e.x_advance;
  }
  // (x, y): the anchor; halign 0 left, 0.5 centre, 1 right of x; y is the vertical middle of capitals.
  // up: rotated to read upwards (halign then runs along the rotated baseline).
  void text(double x, double y, const std::string& s, double size, double halign = 0, bool bold = false,
            bool up = false, Color c = kText) {
    if (s.empty()) return;
    const double w = text_width(s, size, bold);
    const double mid = 0.36 * size;  // half of DejaVu Sans' cap height
    if (svg_text_) {
      const char* anchor = halign == 0 ? "start" : halign == 1 ? "end" : "middle";
      char head[320];
      const double bx = up ? x + mid : x, by = up ? y : y + mid;
      std::snprintf(head, sizeof head,
                    "<text x=\"%.2f\" y=\"%.2f\" font-size=\"%.1f\"%s text-anchor=\"%s\" fill=\"#%02x%02x%02x\"", bx,
                    by, size, bold ? " font-weight=\"bold\"" : "", anchor, c.r, c.g, c.b);
      svg_ += head;
      if (up) {
        char rot[96];
        std::snprintf(rot, sizeof rot, " transform=\"rotate(-90 %.2f %.2f)\"", bx, by);
        svg_ += rot;
      }
      svg_ += '>';
      svg_ += xml_escape(s);
      svg_ += "</text>\n";
      return;
    }
    color(c);
    cairo_save(cr_);
    cairo_translate(cr_, x, y);
    if (up) cairo_rotate(cr_, -M_PI / 2);
    cairo_move_to(cr_, -halign * w, mid);
    cairo_show_text(cr_, s.c_str());
    cairo_restore(cr_);
  }
  const std::string& svg_text() const { return svg_; }

 private:
  void font(double size, bool bold) {
    cairo_select_font_face(cr_, kFont, CAIRO_FONT_SLANT_NORMAL,
                           bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr_, size);
  }
  cairo_t* cr_;
  bool svg_text_;
  std::string svg_;
};

// The x ticks and their labels: as many as fit without their labels touching.
struct XTicks {
  std::vector<double> at;
  std::vector<std::string> labels;
  bool staggered = false;  // named ticks too wide for one row: every other one a row lower
};

XTicks x_ticks(const Figure& f, Painter& p, double x0, double x1, double plot_width) {
  XTicks t;
  if (!f.xticks.empty()) {
    double need = 0;
    for (const auto& [x, l] : f.xticks)
      if (x >= x0 && x <= x1) t.at.push_back(x), t.labels.push_back(l), need += p.text_width(l, kTickSize) + 12;
    t.staggered = need > plot_width;
    return t;
  }
  for (int target = std::max(2, static_cast<int>(plot_width / 110)); target >= 2; --target) {
    t.at = nice_ticks(x0, x1, target);
    t.labels = tick_labels(t.at);
    double widest = 0;
    for (const auto& l : t.labels) widest = std::max(widest, p.text_width(l, kTickSize));
    const double spacing = t.at.size() > 1 ? (t.at[1] - t.at[0]) / (x1 - x0) * plot_width : plot_width;
    if (widest + 14 <= spacing) break;
  }
  return t;
}

void draw_legend(Painter& p, const Axes& ax, const AxesFrame& fr) {
  int n = 0;
  double tw = 0;
  for (const Series& s : ax.series)
    if (!s.label.empty()) ++n, tw = std::max(tw, p.text_width(s.label, kLegendSize));
  if (n == 0) return;
  const Rect& plot = fr.plot;
  const double row = kLegendSize + 7, w = 10 + 30 + 8 + tw + 10, h = n * row + 8;
  const Rect corners[4] = {{plot.right - 8 - w, plot.top + 8, plot.right - 8, plot.top + 8 + h},
                           {plot.left + 8, plot.top + 8, plot.left + 8 + w, plot.top + 8 + h},
                           {plot.right - 8 - w, plot.bottom - 8 - h, plot.right - 8, plot.bottom - 8},
                           {plot.left + 8, plot.bottom - 8 - h, plot.left + 8 + w, plot.bottom - 8}};
  // The corner that hides the least of the lines: points sampled every few pixels along each segment,
  // so a two-point line across the plot counts as much as a dense one.
  size_t hidden[4] = {0, 0, 0, 0};
  auto count = [&](double qx, double qy) {
    for (int c = 0; c < 4; ++c)
      hidden[c] += qx >= corners[c].left && qx < corners[c].right && qy >= corners[c].top && qy < corners[c].bottom;
  };
  for (const Series& s : ax.series)
    for (size_t i = 0; i < s.x.size(); ++i) {
      const double qx = fr.px(s.x[i]), qy = fr.py(s.y[i]);
      count(qx, qy);
      if (i == 0 || !s.line) continue;
      const double ox = fr.px(s.x[i - 1]), oy = fr.py(s.y[i - 1]);
      const double len = std::hypot(qx - ox, qy - oy);
      if (!std::isfinite(len)) continue;
      const int n = std::clamp(static_cast<int>(len / 4), 0, 400);
      for (int k = 1; k < n; ++k) count(ox + (qx - ox) * k / n, oy + (qy - oy) * k / n);
    }
  int best = 0;
  for (int c = 1; c < 4; ++c)
    if (hidden[c] < hidden[best]) best = c;
  const Rect box = corners[best];
  p.fill_rect(box, kWhite, 0.92);
  p.stroke_rect(box, kLegendEdge, 1);
  double y = box.top + 4 + row / 2;
  for (const Series& s : ax.series) {
    if (s.label.empty()) continue;
    if (s.line) p.line(box.left + 10, y, box.left + 40, y, s.color, std::max(2.0, s.width), s.dashed);
    if (s.markers) p.dot(box.left + 25, y, 3.5, s.color);
    p.text(box.left + 48, y, s.label, kLegendSize);
    y += row;
  }
}

void draw(const Figure& f, Painter& p, int height) {
  const std::vector<AxesFrame> frames = f.layout();
  p.fill_rect({0, 0, static_cast<double>(f.width), static_cast<double>(height)}, kWhite);
  if (!f.title.empty()) {
    double size = kTitleSize;  // shrunk to fit the width rather than cut off
    while (size > 10 && p.text_width(f.title, size, true) > f.width - 20) size -= 1;
    p.text(f.width / 2.0, 22, f.title, size, 0.5, true);
  }
  const double x0 = frames[0].x0, x1 = frames[0].x1;
  const double plot_w = frames[0].plot.right - frames[0].plot.left;
  const XTicks xt = x_ticks(f, p, x0, x1, plot_w);

  for (size_t ai = 0; ai < f.axes.size(); ++ai) {
    const Axes& ax = f.axes[ai];
    const AxesFrame& fr = frames[ai];
    const Rect& plot = fr.plot;
    if (!ax.title.empty()) {
      double size = kAxesTitleSize;
      while (size > 9 && p.text_width(ax.title, size) > plot_w) size -= 0.5;
      p.text(plot.left, plot.top - kAxesTitleSpace / 2.0, ax.title, size);
    }
    p.clip(plot);
    for (const Band& b : ax.bands) {
      const double bx0 = std::max(b.x0, x0), bx1 = std::min(b.x1, x1);
      if (bx1 > bx0) p.fill_rect({fr.px(bx0), plot.top, fr.px(bx1), plot.bottom}, b.color, b.alpha);
    }
    // Grid.
    for (double t : xt.at) {
      const double px = std::round(fr.px(t)) + 0.5;
      p.line(px, plot.top, px, plot.bottom, kGrid, 1);
    }
    const std::vector<double> yticks = nice_ticks(fr.y0, fr.y1, std::max(3, f.axes_height / 40));
    for (double t : yticks) {
      const double py = std::round(fr.py(t)) + 0.5;
      p.line(plot.left, py, plot.right, py, kGrid, 1);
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
      if (s.line) p.polyline(px.data(), py.data(), px.size(), s.color, s.width, s.dashed);
      if (s.markers)
        for (size_t i = 0; i < s.x.size(); ++i)
          if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) p.dot(fr.px(s.x[i]), fr.py(s.y[i]), s.width + 2, s.color);
    }
    p.unclip();
    p.stroke_rect({plot.left - 0.5, plot.top - 0.5, plot.right + 0.5, plot.bottom + 0.5}, kFrame, 1);
    // Tick labels: y on every axes, x under the last one.
    const std::vector<std::string> ylabels = tick_labels(yticks);
    for (size_t i = 0; i < yticks.size(); ++i) p.text(plot.left - 7, fr.py(yticks[i]), ylabels[i], kTickSize, 1);
    if (ai + 1 == f.axes.size())
      for (size_t i = 0; i < xt.at.size(); ++i)
        p.text(fr.px(xt.at[i]), plot.bottom + 14 + (xt.staggered && i % 2 ? kTickSize + 4 : 0), xt.labels[i], kTickSize,
               0.5);
    if (!ax.ylabel.empty()) p.text(18, (plot.top + plot.bottom) / 2, ax.ylabel, kLabelSize, 0.5, false, true);
    if (ax.legend) draw_legend(p, ax, fr);
  }
  if (!f.xlabel.empty()) {
    const Rect& last = frames.back().plot;
    p.text((last.left + last.right) / 2, height - 14, f.xlabel, kLabelSize, 0.5);
  }
}

cairo_status_t append(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

using Surface = std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)>;
using Context = std::unique_ptr<cairo_t, decltype(&cairo_destroy)>;

void check(cairo_status_t st, const std::string& what) {
  if (st != CAIRO_STATUS_SUCCESS) throw std::runtime_error(what + ": " + cairo_status_to_string(st));
}

// Draws on `surface` and finishes it; returns the SVG text elements when svg_text.
std::string draw_on(const Figure& f, cairo_surface_t* surface, bool svg_text, const std::string& what) {
  check(cairo_surface_status(surface), what);
  Context cr(cairo_create(surface), cairo_destroy);
  Painter p(cr.get(), svg_text);
  draw(f, p, f.height());
  check(cairo_status(cr.get()), what);
  cairo_surface_flush(surface);
  return p.svg_text();
}
}  // namespace

Color palette(size_t i) {
  static constexpr Color kColors[] = {{31, 119, 180}, {255, 127, 14},  {44, 160, 44},   {214, 39, 40},  {148, 103, 189},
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

int Figure::height() const {
  const int title_space = title.empty() ? 10 : 44;
  return title_space + static_cast<int>(axes.size()) * (kAxesTitleSpace + axes_height) + kBottomSpace +
         (xlabel.empty() ? -18 : 0);
}

std::vector<AxesFrame> Figure::layout() const {
  if (axes.empty()) throw std::invalid_argument("plot: a figure needs at least one axes");
  if (width < kMarginLeft + kMarginRight + 50 || axes_height < 40)
    throw std::invalid_argument("plot: figure too small");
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
    if (x1 - x0 < 1e-12) {
      std::tie(x0, x1) = padded_range(xlo, xhi);
    } else {
      // Room for whole markers at the ends.
      bool markers = false;
      for (const auto& ax : axes)
        for (const auto& s : ax.series) markers |= s.markers;
      if (markers) x0 -= 0.015 * (xhi - xlo), x1 += 0.015 * (xhi - xlo);
    }
  } else {
    x0 = 0, x1 = 1;
  }
  if (!(x1 > x0)) throw std::invalid_argument("plot: empty x range");

  std::vector<AxesFrame> frames;
  double top = title.empty() ? 10 : 44;
  for (const Axes& ax : axes) {
    top += kAxesTitleSpace;
    const Rect plot{static_cast<double>(kMarginLeft), top, static_cast<double>(width - kMarginRight),
                    top + axes_height};
    top += axes_height;
    // y range from the data inside the x range.
    double ylo = std::numeric_limits<double>::infinity(), yhi = -ylo;
    for (const auto& s : ax.series)
      for (size_t i = 0; i < s.y.size(); ++i)
        if (std::isfinite(s.y[i]) && std::isfinite(s.x[i]) && s.x[i] >= x0 && s.x[i] <= x1)
          ylo = std::min(ylo, s.y[i]), yhi = std::max(yhi, s.y[i]);
    auto [y0, y1] = ax.ylim ? *ax.ylim : padded_range(ylo, yhi);
    if (!(y1 > y0)) throw std::invalid_argument("plot: axes '" + ax.title + "' has an empty y range");
    frames.push_back({plot, x0, x1, y0, y1});
  }
  return frames;
}

Image Figure::render() const {
  layout();  // throws before any surface exists
  const int h = height();
  Surface s(cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, h), cairo_surface_destroy);
  draw_on(*this, s.get(), false, "plot: render");
  Image img;
  img.width = width;
  img.height = h;
  img.rgb.resize(static_cast<size_t>(width) * static_cast<size_t>(h) * 3);
  const unsigned char* data = cairo_image_surface_get_data(s.get());
  const int stride = cairo_image_surface_get_stride(s.get());
  for (int y = 0; y < h; ++y) {
    const auto* row = reinterpret_cast<const uint32_t*>(data + static_cast<size_t>(y) * static_cast<size_t>(stride));
    for (int x = 0; x < width; ++x) {
      const uint32_t px = row[x];  // native-endian 0x00RRGGBB
      uint8_t* o = &img.rgb[(static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x)) * 3];
      o[0] = static_cast<uint8_t>(px >> 16), o[1] = static_cast<uint8_t>(px >> 8), o[2] = static_cast<uint8_t>(px);
    }
  }
  return img;
}

std::string figure_format_error(const std::string& path) {
  const std::string e = lower_extension(path);
  if (e == ".png" || e == ".svg" || e == ".pdf") return "";
  if (e.empty()) return path + ": no file extension; name the figure .png, .svg or .pdf";
  return path + ": unknown figure format '" + std::filesystem::path(path).extension().string() +
         "' (use .png, .svg or .pdf)";
}

void Figure::save(const std::string& path) const {
  if (const std::string err = figure_format_error(path); !err.empty()) throw std::invalid_argument(err);
  layout();
  const std::string ext = lower_extension(path);
  const int h = height();
  const std::string what = path + ": cannot draw the figure";
  std::string bytes;
  if (ext == ".png") {
    Surface s(cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, h), cairo_surface_destroy);
    draw_on(*this, s.get(), false, what);
    check(cairo_surface_write_to_png_stream(s.get(), append, &bytes), what);
  } else if (ext == ".svg") {
    std::string texts;
    {
      Surface s(cairo_svg_surface_create_for_stream(append, &bytes, width, h), cairo_surface_destroy);
      texts = draw_on(*this, s.get(), true, what);
      cairo_surface_finish(s.get());
      check(cairo_surface_status(s.get()), what);
    }
    const size_t end = bytes.rfind("</svg>");
    if (end == std::string::npos) throw std::runtime_error(what + ": Cairo wrote no </svg>");
    bytes.insert(end, "<g font-family=\"DejaVu Sans, Verdana, sans-serif\">\n" + texts + "</g>\n");
  } else {
    Surface s(cairo_pdf_surface_create_for_stream(append, &bytes, width, h), cairo_surface_destroy);
    cairo_pdf_surface_set_metadata(s.get(), CAIRO_PDF_METADATA_TITLE, title.c_str());
    cairo_pdf_surface_set_metadata(s.get(), CAIRO_PDF_METADATA_CREATOR, "nnfc");
    draw_on(*this, s.get(), false, what);
    cairo_surface_finish(s.get());
    check(cairo_surface_status(s.get()), what);
  }
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error(path + ": cannot open for writing: " + std::strerror(errno));
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) throw std::runtime_error(path + ": write failed: " + std::strerror(errno));
}

}  // namespace nnfc::plot
