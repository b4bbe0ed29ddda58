// plot/: PNG files decoded back with libpng; series, bands, ticks and text found at the pixels where
// they belong.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "plot/canvas.h"
#include "plot/figure.h"
#include "plot/flight_figure.h"
#include "plot/font.h"
#include "plot/image.h"
#include "sample_flight.h"
#include "ulog/ulog_reader.h"

using namespace nnfc::plot;

namespace {
std::string tmp(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("nnfc_plot_" + std::to_string(::getpid()) + "_" + name)).string();
}
constexpr Color kRed{220, 0, 0};
constexpr Color kBand{200, 230, 255};
constexpr Color kWhite{255, 255, 255};

int px(double v) { return static_cast<int>(std::floor(v)); }
}  // namespace

TEST(Png, WriteThenReadGivesTheSamePixels) {
  Image img(37, 11, {1, 2, 3});
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) img.set(x, y, {static_cast<uint8_t>(x * 7), static_cast<uint8_t>(y * 20), 200});
  const std::string path = tmp("roundtrip.png");
  write_png(path, img);
  const Image back = read_png(path);
  EXPECT_EQ(back.width, 37);
  EXPECT_EQ(back.height, 11);
  EXPECT_EQ(back.rgb, img.rgb);
  std::filesystem::remove(path);
}

TEST(Png, BadFilesGiveErrorsNamingThem) {
  const std::string path = tmp("not_a.png");
  std::ofstream(path) << "hello, not a png";
  try {
    read_png(path);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("not a PNG"), std::string::npos);
  }
  // A PNG cut in half: libpng's error comes back as an exception, not a crash or longjmp out of us.
  Image img(64, 64, {9, 9, 9});
  write_png(path, img);
  std::filesystem::resize_file(path, std::filesystem::file_size(path) / 2);
  EXPECT_THROW(read_png(path), std::runtime_error);
  std::filesystem::remove(path);
  EXPECT_THROW(write_png("/nonexistent_dir/x.png", img), std::runtime_error);
}

TEST(Ticks, NiceStepsAndLabels) {
  EXPECT_EQ(nice_ticks(0, 1, 5), (std::vector<double>{0, 0.2, 0.4, 0.6000000000000001, 0.8, 1}));
  EXPECT_EQ(nice_ticks(-1.05, 1.05, 4), (std::vector<double>{-1, 0, 1}));  // step 1: the first nice step >= 2.1/4
  const auto t = nice_ticks(-1.05, 1.05, 6);                                 // step 0.5
  ASSERT_EQ(t.size(), 5u);
  EXPECT_DOUBLE_EQ(t.front(), -1.0);
  EXPECT_DOUBLE_EQ(t[1], -0.5);
  EXPECT_DOUBLE_EQ(t[2], 0.0);
  EXPECT_DOUBLE_EQ(t.back(), 1.0);
  const auto big = nice_ticks(0, 3000, 6);
  EXPECT_DOUBLE_EQ(big[1] - big[0], 500);
  EXPECT_TRUE(nice_ticks(1, 1).empty());
  EXPECT_EQ(tick_label(0.5, 0.5), "0.5");
  EXPECT_EQ(tick_label(0.25, 0.05), "0.25");
  EXPECT_EQ(tick_label(1500, 500), "1500");
  EXPECT_EQ(tick_label(-1e-17, 0.1), "0.0");  // never "-0.0"
}

TEST(Font, EveryPrintableGlyphIsDistinct) {
  std::set<std::vector<uint8_t>> seen;
  for (char c = 33; c < 127; ++c) {
    const uint8_t* g = glyph(c);
    std::vector<uint8_t> rows(g, g + kGlyphHeight);
    bool any = false;
    for (uint8_t r : rows) {
      EXPECT_EQ(r & ~0x1F, 0) << c;  // five columns
      any |= r != 0;
    }
    EXPECT_TRUE(any) << "glyph '" << c << "' is blank";
    EXPECT_TRUE(seen.insert(rows).second) << "glyph '" << c << "' looks like another";
  }
}

TEST(Canvas, TextPixelsFollowTheGlyph) {
  Image img(40, 20, kWhite);
  Canvas cv(img);
  cv.text(3, 2, "T", kRed, 2);  // 'T': top row full, then the middle column
  for (int col = 0; col < 5; ++col) EXPECT_EQ(img.at(3 + col * 2, 2), kRed) << col;
  EXPECT_EQ(img.at(3 + 4, 2 + 6 * 2), kRed);     // middle column, bottom row
  EXPECT_EQ(img.at(3, 2 + 6 * 2), kWhite);       // left column, bottom row
  EXPECT_EQ(Canvas::text_width("T", 2), 10);
  EXPECT_EQ(Canvas::text_width("TT", 2), 22);
  Image up(20, 40, kWhite);
  Canvas cu(up);
  cu.text_up(2, 30, "T", kRed, 1);  // rotated: the top row of 'T' becomes the left column
  for (int col = 0; col < 5; ++col) EXPECT_EQ(up.at(2, 30 - 1 - col), kRed) << col;
  EXPECT_EQ(up.at(2 + 6, 30 - 3), kRed);  // the stem, at its far end
  EXPECT_EQ(up.at(2 + 6, 30 - 1), kWhite);
}

TEST(Figure, SeriesAndBandsLandWhereTheDataSays) {
  Figure fig;
  fig.width = 800;
  fig.axes_height = 300;
  fig.xlim = std::pair{0.0, 10.0};
  auto& ax = fig.add_axes("line", "y");
  ax.ylim = std::pair{0.0, 10.0};
  ax.legend = false;
  std::vector<double> x, y;
  for (int i = 0; i <= 100; ++i) x.push_back(i * 0.1), y.push_back(i * 0.1);
  ax.add_series("y=x", x, y, kRed).width = 3;
  ax.add_band(2, 4, kBand);
  std::vector<AxesFrame> frames;
  const std::string path = tmp("figure.png");
  write_png(path, fig.render(&frames));
  const Image img = read_png(path);
  std::filesystem::remove(path);
  ASSERT_EQ(frames.size(), 1u);
  const AxesFrame& f = frames[0];
  EXPECT_EQ(img.width, 800);
  EXPECT_GT(img.height, 300);
  // The plotting area lies inside the image, leaves room for the tick labels on the left, takes most of
  // the width, has the requested height, and shows the requested limits.
  EXPECT_GT(f.plot.left, 20);
  EXPECT_LT(f.plot.right, img.width);
  EXPECT_GT(f.plot.right - f.plot.left, img.width / 2);
  EXPECT_EQ(f.plot.bottom - f.plot.top, 300);
  EXPECT_GE(f.plot.top, 0);
  EXPECT_LE(f.plot.bottom, img.height);
  EXPECT_EQ(f.x0, 0.0);
  EXPECT_EQ(f.x1, 10.0);
  EXPECT_EQ(f.y0, 0.0);
  EXPECT_EQ(f.y1, 10.0);
  // On the line: the series colour, at several points along it.
  for (double v : {1.0, 3.0, 5.5, 9.0}) EXPECT_EQ(img.at(px(f.px(v)), px(f.py(v))), kRed) << v;
  // Inside the band and away from the line: the band colour; outside both: not.
  EXPECT_EQ(img.at(px(f.px(3.0)), px(f.py(8.3))), kBand);
  EXPECT_EQ(img.at(px(f.px(2.1)), px(f.py(0.7))), kBand);
  EXPECT_NE(img.at(px(f.px(5.3)), px(f.py(8.3))), kBand);
  EXPECT_NE(img.at(px(f.px(5.3)), px(f.py(8.3))), kRed);
  // The band's edges sit at x = 2 and x = 4 (within a pixel).
  const int yy = px(f.py(9.1));
  EXPECT_NE(img.at(px(f.px(2.0)) - 2, yy), kBand);
  EXPECT_EQ(img.at(px(f.px(2.0)) + 2, yy), kBand);
  EXPECT_EQ(img.at(px(f.px(4.0)) - 2, yy), kBand);
  EXPECT_NE(img.at(px(f.px(4.0)) + 2, yy), kBand);
  // The frame: a black line just outside the plotting area.
  EXPECT_EQ(img.at(f.plot.left - 1, (f.plot.top + f.plot.bottom) / 2), (Color{0, 0, 0}));
  // Tick labels are drawn left of the plot (dark pixels there), the series never spills out of it.
  int dark_left = 0, red_outside = 0;
  for (int yq = 0; yq < img.height; ++yq)
    for (int xq = 0; xq < img.width; ++xq) {
      const Color c = img.at(xq, yq);
      const bool inside = xq >= f.plot.left && xq < f.plot.right && yq >= f.plot.top && yq < f.plot.bottom;
      if (!inside && c == kRed) ++red_outside;
      if (xq < f.plot.left - 4 && c.r < 100 && c.g < 100 && c.b < 100) ++dark_left;
    }
  EXPECT_EQ(red_outside, 0);
  EXPECT_GT(dark_left, 50);
}

TEST(Figure, NaNBreaksTheLineAndDashesHaveGaps) {
  Figure fig;
  fig.width = 600;
  fig.axes_height = 200;
  fig.xlim = std::pair{0.0, 10.0};
  auto& ax = fig.add_axes();
  ax.ylim = std::pair{0.0, 10.0};
  ax.legend = false;
  ax.add_series("", {0, 4, 5, 6, 10}, {2, 2, NAN, 2, 2}, kRed).width = 3;
  Series& d = ax.add_series("", {0, 10}, {7, 7}, Color{0, 0, 200}, true);
  d.width = 3;
  std::vector<AxesFrame> frames;
  const Image img = fig.render(&frames);
  const AxesFrame& f = frames[0];
  EXPECT_EQ(img.at(px(f.px(2)), px(f.py(2))), kRed);
  EXPECT_EQ(img.at(px(f.px(8)), px(f.py(2))), kRed);
  EXPECT_NE(img.at(px(f.px(5)), px(f.py(2))), kRed);  // the gap around the NaN
  int on = 0, off = 0;
  for (int xq = f.plot.left + 2; xq < f.plot.right - 2; ++xq) (img.at(xq, px(f.py(7))) == Color{0, 0, 200} ? on : off)++;
  EXPECT_GT(on, 100);
  EXPECT_GT(off, 60);
}

TEST(Figure, StackedAxesShareTheXAxis) {
  Figure fig;
  fig.width = 700;
  for (int i = 0; i < 3; ++i) fig.add_axes("a" + std::to_string(i)).add_series("s", {1, 2, 3}, {0, i + 1.0, 0});
  std::vector<AxesFrame> frames;
  const Image img = fig.render(&frames);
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
  EXPECT_GT(img.height, frames[2].plot.bottom);
  Figure bad;
  EXPECT_THROW(bad.render(), std::invalid_argument);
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
  ASSERT_EQ(fig.axes.size(), 7u);  // x, y, z, velocity, motors, attitude, rates
  EXPECT_EQ(fig.axes[0].series.size(), 2u);  // x and its setpoint
  EXPECT_EQ(fig.axes[3].series.size(), 3u);  // vx vy vz
  EXPECT_EQ(fig.axes[4].series.size(), 4u);  // four motors used of eight slots
  std::vector<AxesFrame> frames;
  const Image img = fig.render(&frames);
  const Color tint = fig.axes[0].bands.at(0).color;
  for (const AxesFrame& f : frames) {
    const int yb = f.plot.bottom - 3;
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
  EXPECT_EQ(two.render().width, fig.width);
  nnfc::ulog::Log empty = nnfc::ulog::Log::parse(std::vector<uint8_t>(flight.bytes.begin(), flight.bytes.begin() + 16), "empty.ulg");
  try {
    flight_figure({{"empty.ulg", &empty}});
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("empty.ulg"), std::string::npos);
  }
}
