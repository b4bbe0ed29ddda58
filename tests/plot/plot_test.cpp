// plot/: figures written as PNG (decoded back with Cairo: size, the series and bands where the data
// says), SVG (well-formed XML holding the labels as text), PDF (a PDF with one page); the tick generator
// over many ranges; file names with an unknown extension refused by name.
#include <gtest/gtest.h>

#include <cairo.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "plot/figure.h"
#include "plot/flight_figure.h"
#include "plot/ticks.h"
#include "sample_flight.h"
#include "ulog/ulog_reader.h"

using namespace nnfc::plot;

namespace {
std::string tmp(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("nnfc_plot_" + std::to_string(::getpid()) + "_" + name)).string();
}
std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
constexpr Color kRed{220, 0, 0};
constexpr Color kBand{200, 230, 255};
constexpr Color kWhite{255, 255, 255};

int px(double v) { return static_cast<int>(std::floor(v)); }
bool near(Color a, Color b, int tol = 40) {
  return std::abs(a.r - b.r) <= tol && std::abs(a.g - b.g) <= tol && std::abs(a.b - b.b) <= tol;
}
bool dark(Color c) { return c.r < 120 && c.g < 120 && c.b < 120; }

// A PNG file decoded by Cairo into an Image (RGB).
Image decode_png(const std::string& path) {
  cairo_surface_t* s = cairo_image_surface_create_from_png(path.c_str());
  Image img;
  if (cairo_surface_status(s) == CAIRO_STATUS_SUCCESS) {
    cairo_surface_flush(s);
    img.width = cairo_image_surface_get_width(s);
    img.height = cairo_image_surface_get_height(s);
    const int stride = cairo_image_surface_get_stride(s);
    const unsigned char* d = cairo_image_surface_get_data(s);
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) {
        const uint32_t p = reinterpret_cast<const uint32_t*>(d + static_cast<size_t>(y * stride))[x];
        img.rgb.push_back(static_cast<uint8_t>(p >> 16));
        img.rgb.push_back(static_cast<uint8_t>(p >> 8));
        img.rgb.push_back(static_cast<uint8_t>(p));
      }
  }
  cairo_surface_destroy(s);
  return img;
}

// Well-formed XML, as far as a figure needs: one root element, tags nested and closed in order, quoted
// attributes, no stray '<' or '&' in text. Returns "" or what is wrong.
std::string xml_problem(const std::string& s) {
  std::vector<std::string> open;
  bool root_seen = false;
  size_t i = 0;
  while (i < s.size()) {
    if (s[i] == '&') {
      const size_t semi = s.find(';', i);
      if (semi == std::string::npos || semi - i > 10) return "bare '&' at " + std::to_string(i);
      i = semi + 1;
      continue;
    }
    if (s[i] != '<') {
      if (open.empty() && !std::isspace(static_cast<unsigned char>(s[i])))
        return "text outside the root at " + std::to_string(i);
      ++i;
      continue;
    }
    if (s.compare(i, 4, "<!--") == 0) {
      const size_t e = s.find("-->", i);
      if (e == std::string::npos) return "unclosed comment";
      i = e + 3;
      continue;
    }
    if (s.compare(i, 2, "<?") == 0 || s.compare(i, 2, "<!") == 0) {
      const size_t e = s.find('>', i);
      if (e == std::string::npos) return "unclosed declaration";
      i = e + 1;
      continue;
    }
    // A tag: find its end outside quoted attribute values.
    size_t j = i + 1;
    char quote = 0;
    for (; j < s.size(); ++j) {
      if (quote) {
        if (s[j] == quote)
          quote = 0;
        else if (s[j] == '<')
          return "'<' inside an attribute at " + std::to_string(j);
      } else if (s[j] == '"' || s[j] == '\'') {
        quote = s[j];
      } else if (s[j] == '>') {
        break;
      } else if (s[j] == '<') {
        return "'<' inside a tag at " + std::to_string(j);
      }
    }
    if (j >= s.size()) return "unclosed tag at " + std::to_string(i);
    const std::string tag = s.substr(i + 1, j - i - 1);
    const bool closing = !tag.empty() && tag[0] == '/';
    const bool empty = !tag.empty() && tag.back() == '/';
    const std::string name = tag.substr(closing, tag.find_first_of(" \t\n/>", closing) - closing);
    if (name.empty()) return "tag without a name at " + std::to_string(i);
    if (closing) {
      if (open.empty() || open.back() != name)
        return "</" + name + "> closes " + (open.empty() ? "nothing" : "<" + open.back() + ">");
      open.pop_back();
    } else if (!empty) {
      if (open.empty() && root_seen) return "a second root element <" + name + ">";
      root_seen = true;
      open.push_back(name);
    }
    i = j + 1;
  }
  if (!open.empty()) return "<" + open.back() + "> never closed";
  return root_seen ? "" : "no root element";
}

// One axes, y = x over [0, 10] in red, a band over x in [2, 4].
Figure line_figure() {
  Figure fig;
  fig.title = "A line & a band";
  fig.xlabel = "time [s]";
  fig.width = 800;
  fig.axes_height = 300;
  fig.xlim = std::pair{0.0, 10.0};
  auto& ax = fig.add_axes("line <y = x>", "height [m]");
  ax.ylim = std::pair{0.0, 10.0};
  std::vector<double> x, y;
  for (int i = 0; i <= 100; ++i) x.push_back(i * 0.1), y.push_back(i * 0.1);
  ax.add_series("y=x", x, y, kRed).width = 3;
  ax.add_band(2, 4, kBand);
  return fig;
}
}  // namespace

TEST(Ticks, NiceValuesOverManyRanges) {
  int ranges = 0;
  for (double lo : {-1234.5, -3.0, -0.07, 0.0, 0.001, 2.5, 17.0, 999.0, 1e6})
    for (double span : {1e-5, 0.003, 0.7, 1.0, 2.1, 9.99, 55.0, 480.0, 2e4, 2e7, 3.3e9})
      for (int target : {3, 6, 10}) {
        const double hi = lo + span;
        const auto t = nice_ticks(lo, hi, target);
        SCOPED_TRACE(std::to_string(lo) + " .. " + std::to_string(hi) + ", target " + std::to_string(target));
        ASSERT_GE(t.size(), 2u);
        EXPECT_LE(t.size(), static_cast<size_t>(2 * target + 1));
        // The step is 1, 2 or 5 times a power of ten.
        const double raw = (t.back() - t.front()) / static_cast<double>(t.size() - 1);
        const double decade = std::pow(10.0, std::floor(std::log10(raw) + 1e-9));
        const double mant = std::round(raw / decade);
        EXPECT_TRUE(mant == 1 || mant == 2 || mant == 5 || mant == 10) << raw;
        const double step = mant * decade;
        EXPECT_NEAR(raw, step, step * 1e-4);
        for (size_t i = 0; i < t.size(); ++i) {
          EXPECT_GE(t[i], lo - step * 1e-6);
          EXPECT_LE(t[i], hi + step * 1e-6);
          // On multiples of the step (to the precision doubles give far from zero).
          EXPECT_NEAR(t[i] / step, std::round(t[i] / step), std::max(1e-6, std::abs(t[i] / step) * 1e-12));
          if (i) {
            EXPECT_NEAR(t[i] - t[i - 1], step, std::max(step, std::abs(t[i])) * 1e-9);
          }
        }
        // No room for another tick at either end.
        EXPECT_LT(t.front() - step, lo);
        EXPECT_GT(t.back() + step, hi);
        ++ranges;
      }
  EXPECT_EQ(ranges, 9 * 11 * 3);
  EXPECT_EQ(nice_ticks(0, 1, 5), (std::vector<double>{0, 0.2, 0.4, 0.6000000000000001, 0.8, 1}));
  EXPECT_TRUE(nice_ticks(1, 1).empty());
  EXPECT_TRUE(nice_ticks(0, NAN).empty());
}

TEST(Ticks, LabelsAreShortAndConsistent) {
  // Large: SI suffixes (the training step axis read "20000000" before).
  EXPECT_EQ(tick_labels(nice_ticks(0, 2e7, 4)), (std::vector<std::string>{"0", "5M", "10M", "15M", "20M"}));
  EXPECT_EQ(tick_labels({0, 5e5, 1e6, 1.5e6}), (std::vector<std::string>{"0", "0.5M", "1.0M", "1.5M"}));
  EXPECT_EQ(tick_labels({2e4, 4e4, 6e4}), (std::vector<std::string>{"20k", "40k", "60k"}));
  EXPECT_EQ(tick_labels({0, 2e9, 4e9}), (std::vector<std::string>{"0", "2G", "4G"}));
  // Ordinary: one number of decimals per axis, enough for the step; never "-0".
  EXPECT_EQ(tick_labels({0, 0.25, 0.5, 0.75}), (std::vector<std::string>{"0.00", "0.25", "0.50", "0.75"}));
  EXPECT_EQ(tick_labels({-1, -0.5, 0, 0.5}), (std::vector<std::string>{"-1.0", "-0.5", "0.0", "0.5"}));
  EXPECT_EQ(tick_labels({0, 500, 1000, 1500}), (std::vector<std::string>{"0", "500", "1000", "1500"}));
  EXPECT_EQ(tick_labels({-1e-17, 0.1}), (std::vector<std::string>{"0.0", "0.1"}));
  // Tiny: scientific notation with one exponent.
  EXPECT_EQ(tick_labels({0, 2e-5, 4e-5}), (std::vector<std::string>{"0", "2e-5", "4e-5"}));
  EXPECT_EQ(tick_labels({1e6, 1e6 + 0.5, 1e6 + 1}), (std::vector<std::string>{"1000000.0", "1000000.5", "1000001.0"}));
  // Ranges as above: distinct labels; short ones where the range is not narrow around a large value.
  for (double lo : {-1234.5, -3.0, 0.0, 0.001, 17.0, 1e6})
    for (double span : {1e-5, 0.7, 55.0, 2e4, 2e7, 3.3e9}) {
      const auto l = tick_labels(nice_ticks(lo, lo + span, 6));
      for (size_t i = 0; i < l.size(); ++i) {
        if (span >= std::abs(lo)) {
          EXPECT_LE(l[i].size(), 7u) << l[i];
        }
        if (i) {
          EXPECT_NE(l[i], l[i - 1]) << lo << " + " << span;
        }
      }
    }
}

TEST(Png, DecodesToTheFigureWithTheLineAndBandWhereTheDataSays) {
  const Figure fig = line_figure();
  const std::string path = tmp("figure.png");
  fig.save(path);
  const Image img = decode_png(path);
  std::filesystem::remove(path);
  ASSERT_EQ(img.width, 800);
  ASSERT_EQ(img.height, fig.height());
  EXPECT_EQ(img.rgb, fig.render().rgb);  // the file holds what render() draws
  const std::vector<AxesFrame> frames = fig.layout();
  ASSERT_EQ(frames.size(), 1u);
  const AxesFrame& f = frames[0];
  EXPECT_EQ(f.plot.bottom - f.plot.top, 300);
  EXPECT_GT(f.plot.right - f.plot.left, img.width / 2);
  // On the line: the series colour, at several points along it.
  for (double v : {1.0, 3.0, 5.5, 9.0}) EXPECT_TRUE(near(img.at(px(f.px(v)), px(f.py(v))), kRed)) << v;
  // Inside the band and away from the line: the band colour; elsewhere the white background.
  EXPECT_EQ(img.at(px(f.px(3.0)), px(f.py(8.3))), kBand);
  EXPECT_EQ(img.at(px(f.px(2.1)), px(f.py(0.7))), kBand);
  EXPECT_EQ(img.at(px(f.px(5.3)), px(f.py(8.3))), kWhite);
  const int yy = px(f.py(9.1));
  EXPECT_NE(img.at(px(f.px(2.0)) - 2, yy), kBand);
  EXPECT_EQ(img.at(px(f.px(2.0)) + 2, yy), kBand);
  EXPECT_EQ(img.at(px(f.px(4.0)) - 2, yy), kBand);
  EXPECT_NE(img.at(px(f.px(4.0)) + 2, yy), kBand);
  // The series never spills out of the plotting area; text (tick labels, y label) left of it, the title
  // above it and the x label below it are drawn.
  int red_outside = 0, dark_left = 0, dark_above = 0, dark_below = 0;
  for (int yq = 0; yq < img.height; ++yq)
    for (int xq = 0; xq < img.width; ++xq) {
      const Color c = img.at(xq, yq);
      const bool inside =
          xq >= f.plot.left - 2 && xq < f.plot.right + 2 && yq >= f.plot.top - 2 && yq < f.plot.bottom + 2;
      if (!inside && near(c, kRed, 60)) ++red_outside;
      if (dark(c) && xq < f.plot.left - 4) ++dark_left;
      if (dark(c) && yq < f.plot.top - 4) ++dark_above;
      if (dark(c) && yq > f.plot.bottom + 4) ++dark_below;
    }
  EXPECT_EQ(red_outside, 0);
  EXPECT_GT(dark_left, 100);
  EXPECT_GT(dark_above, 100);
  EXPECT_GT(dark_below, 100);
}

TEST(Png, NaNBreaksTheLineAndDashesHaveGaps) {
  Figure fig;
  fig.width = 600;
  fig.axes_height = 200;
  fig.xlim = std::pair{0.0, 10.0};
  auto& ax = fig.add_axes();
  ax.ylim = std::pair{0.0, 10.0};
  ax.legend = false;
  ax.add_series("", {0, 4, 5, 6, 10}, {3, 3, NAN, 3, 3}, kRed).width = 3;  // off the grid lines
  Series& d = ax.add_series("", {0, 10}, {7, 7}, Color{0, 0, 200}, true);
  d.width = 3;
  Series& m = ax.add_series("", {2, 8}, {5, 5}, Color{0, 150, 0});
  m.line = false;
  m.markers = true;
  const Image img = fig.render();
  const AxesFrame f = fig.layout()[0];
  EXPECT_TRUE(near(img.at(px(f.px(2)), px(f.py(3))), kRed));
  EXPECT_TRUE(near(img.at(px(f.px(8)), px(f.py(3))), kRed));
  EXPECT_EQ(img.at(px(f.px(4.7)), px(f.py(3))), kWhite);  // the gap around the NaN (off the grid lines)
  int on = 0, off = 0;
  for (int xq = static_cast<int>(f.plot.left) + 2; xq < f.plot.right - 2; ++xq)
    (near(img.at(xq, px(f.py(7))), Color{0, 0, 200}) ? on : off)++;
  EXPECT_GT(on, 100);
  EXPECT_GT(off, 60);
  // Markers only: dots at the points, nothing between them.
  EXPECT_TRUE(near(img.at(px(f.px(2)), px(f.py(5))), Color{0, 150, 0}));
  EXPECT_EQ(img.at(px(f.px(5.3)), px(f.py(5.3))), kWhite);
}

TEST(Svg, IsWellFormedXmlWithTheLabelsAsText) {
  Figure fig = line_figure();
  fig.xticks = {{2, "two"}, {7, "seven"}};
  const std::string path = tmp("figure.svg");
  fig.save(path);
  const std::string svg = slurp(path);
  std::filesystem::remove(path);
  EXPECT_EQ(xml_problem(svg), "");
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("width=\"800"), std::string::npos);
  for (const char* label : {">A line &amp; a band</text>", ">line &lt;y = x&gt;</text>", ">time [s]</text>",
                            ">height [m]</text>", ">y=x</text>", ">two</text>", ">seven</text>", ">10</text>"})
    EXPECT_NE(svg.find(label), std::string::npos) << label;
  // The checker itself catches what it must.
  EXPECT_NE(xml_problem("<svg><g></svg>"), "");
  EXPECT_NE(xml_problem("<svg><text>a & b</text></svg>"), "");
  EXPECT_NE(xml_problem("<svg/><svg/>"), "");
}

TEST(Pdf, IsAPdfWithOnePage) {
  const std::string path = tmp("figure.pdf");
  line_figure().save(path);
  const std::string pdf = slurp(path);
  std::filesystem::remove(path);
  ASSERT_GT(pdf.size(), 1000u);
  EXPECT_EQ(pdf.substr(0, 5), "%PDF-");
  EXPECT_NE(pdf.find("/Type /Page"), std::string::npos);
  EXPECT_NE(pdf.find("/Count 1"), std::string::npos);
  EXPECT_NE(pdf.rfind("%%EOF"), std::string::npos);
  EXPECT_NE(pdf.find("/MediaBox [ 0 0 800"), std::string::npos);
}

TEST(Save, UnknownExtensionsAndUnwritableFilesAreErrorsNamingTheFile) {
  const Figure fig = line_figure();
  for (const std::string name : {"figure.bmp", "figure", "figure.png.txt"}) {
    const std::string path = tmp(name);
    try {
      fig.save(path);
      FAIL() << name;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(".png, .svg or .pdf"), std::string::npos) << e.what();
    }
    EXPECT_FALSE(std::filesystem::exists(path));
    EXPECT_NE(figure_format_error(path), "");
  }
  EXPECT_EQ(figure_format_error("a/B.PNG"), "");
  EXPECT_EQ(figure_format_error("b.Svg"), "");
  EXPECT_EQ(figure_format_error("c.pdf"), "");
  try {
    fig.save("/nonexistent_dir/x.svg");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent_dir/x.svg"), std::string::npos) << e.what();
  }
}

TEST(Figure, StackedAxesShareTheXAxis) {
  Figure fig;
  fig.width = 700;
  for (int i = 0; i < 3; ++i) fig.add_axes("a" + std::to_string(i)).add_series("s", {1, 2, 3}, {0, i + 1.0, 0});
  const std::vector<AxesFrame> frames = fig.layout();
  ASSERT_EQ(frames.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(frames[i].plot.left, frames[0].plot.left);
    EXPECT_EQ(frames[i].plot.right, frames[0].plot.right);
    EXPECT_DOUBLE_EQ(frames[i].x0, 1);
    EXPECT_DOUBLE_EQ(frames[i].x1, 3);
    EXPECT_LT(frames[i].y1, 2.0 * (i + 1.0));  // own y range, a little above the peak
    EXPECT_GT(frames[i].y1, i + 1.0);
    if (i) {
      EXPECT_GT(frames[i].plot.top, frames[i - 1].plot.bottom);
    }
  }
  EXPECT_GT(fig.height(), frames[2].plot.bottom);
  Figure bad;
  EXPECT_THROW(bad.render(), std::invalid_argument);
  EXPECT_THROW(bad.save(tmp("none.png")), std::invalid_argument);
  EXPECT_THROW(bad.add_axes().add_series("x", {1, 2}, {1}), std::invalid_argument);
}

TEST(FlightFigure, ShadesTheNeuralSegmentOfALog) {
  const auto flight = nnfc::test::write_sample_flight(3.0);
  const auto log = nnfc::ulog::Log::parse(flight.bytes, "flight.ulg");
  // The sample flight switches to "neural" at step 400 and back at 800 of 1200 (2.5 ms steps after 10 ms).
  const auto iv = mode_intervals(log, "neural");
  ASSERT_EQ(iv.size(), 1u);
  EXPECT_NEAR(iv[0].first, 0.010 + 400 * 0.0025, 1e-9);
  EXPECT_NEAR(iv[0].second, 0.010 + 800 * 0.0025, 1e-9);
  EXPECT_TRUE(mode_intervals(log, "offboard").empty());

  Figure fig = flight_figure({{"a", &log}});
  ASSERT_EQ(fig.axes.size(), 7u);            // x, y, z, velocity, motors, attitude, rates
  EXPECT_EQ(fig.axes[0].series.size(), 2u);  // x and its setpoint
  EXPECT_EQ(fig.axes[3].series.size(), 3u);  // vx vy vz
  EXPECT_EQ(fig.axes[4].series.size(), 4u);  // four motors used of eight slots
  const Image img = fig.render();
  const std::vector<AxesFrame> frames = fig.layout();
  const Color tint = fig.axes[0].bands.at(0).color;
  for (const AxesFrame& f : frames) {
    const int yb = px(f.plot.bottom) - 3;
    EXPECT_EQ(img.at(px(f.px(1.25)), yb), tint);
    EXPECT_NE(img.at(px(f.px(0.6)), yb), tint);
    EXPECT_NE(img.at(px(f.px(2.6)), yb), tint);
  }
  // Two flights overlay; a log without positions is refused by name.
  Figure two = flight_figure({{"a", &log}, {"b", &log}});
  ASSERT_EQ(two.axes[0].series.size(), 4u);  // a, its setpoint, b, its setpoint (in the legend once)
  EXPECT_EQ(two.axes[0].series[0].label, "a");
  EXPECT_EQ(two.axes[0].series[1].label, "setpoint");
  EXPECT_EQ(two.axes[0].series[2].label, "b");
  EXPECT_EQ(two.axes[0].series[3].label, "");
  EXPECT_TRUE(two.axes[0].series[2].dashed);
  nnfc::ulog::Log empty =
      nnfc::ulog::Log::parse(std::vector<uint8_t>(flight.bytes.begin(), flight.bytes.begin() + 16), "empty.ulg");
  try {
    flight_figure({{"empty.ulg", &empty}});
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("empty.ulg"), std::string::npos);
  }
}
