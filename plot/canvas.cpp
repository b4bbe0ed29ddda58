#include "canvas.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "font.h"

namespace nnfc::plot {

void Canvas::blend(int x, int y, Color c, double a) {
  if (x < 0 || y < 0 || x >= img_.width || y >= img_.height || a <= 0) return;
  if (a >= 1) {
    img_.set(x, y, c);
    return;
  }
  const Color o = img_.at(x, y);
  auto mix = [a](uint8_t from, uint8_t to) { return static_cast<uint8_t>(std::lround(from + (to - from) * a)); };
  img_.set(x, y, {mix(o.r, c.r), mix(o.g, c.g), mix(o.b, c.b)});
}

void Canvas::fill_rect(Rect r, Color c) {
  const int x0 = std::max(r.left, 0), x1 = std::min(r.right, img_.width);
  const int y0 = std::max(r.top, 0), y1 = std::min(r.bottom, img_.height);
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) img_.set(x, y, c);
}

namespace {

// Coverage of the pixels near one segment, kept as the maximum per pixel over the whole polyline.
struct Coverage {
  Rect clip;
  int w, h;
  std::vector<float> a;
  Coverage(Rect c) : clip(c), w(std::max(0, c.right - c.left)), h(std::max(0, c.bottom - c.top)), a(static_cast<size_t>(w) * h, 0.f) {}

  void segment(double x0, double y0, double x1, double y1, double width) {
    const double r = width / 2;
    const int px0 = std::max(clip.left, static_cast<int>(std::floor(std::min(x0, x1) - r - 1)));
    const int px1 = std::min(clip.right - 1, static_cast<int>(std::ceil(std::max(x0, x1) + r + 1)));
    const int py0 = std::max(clip.top, static_cast<int>(std::floor(std::min(y0, y1) - r - 1)));
    const int py1 = std::min(clip.bottom - 1, static_cast<int>(std::ceil(std::max(y0, y1) + r + 1)));
    const double dx = x1 - x0, dy = y1 - y0;
    const double len2 = dx * dx + dy * dy;
    for (int py = py0; py <= py1; ++py) {
      for (int px = px0; px <= px1; ++px) {
        const double cx = px + 0.5, cy = py + 0.5;  // pixel centre
        double t = len2 > 0 ? ((cx - x0) * dx + (cy - y0) * dy) / len2 : 0;
        t = std::clamp(t, 0.0, 1.0);
        const double ex = x0 + t * dx - cx, ey = y0 + t * dy - cy;
        const double d = std::sqrt(ex * ex + ey * ey);
        const double cov = std::clamp(r + 0.5 - d, 0.0, 1.0);
        float& slot = a[static_cast<size_t>(py - clip.top) * w + (px - clip.left)];
        slot = std::max(slot, static_cast<float>(cov));
      }
    }
  }
};

}  // namespace

void Canvas::polyline(std::span<const double> xs, std::span<const double> ys, Color c, double width, Rect clip,
                      double dash_on, double dash_off) {
  clip.left = std::max(clip.left, 0);
  clip.top = std::max(clip.top, 0);
  clip.right = std::min(clip.right, img_.width);
  clip.bottom = std::min(clip.bottom, img_.height);
  const size_t n = std::min(xs.size(), ys.size());
  if (n == 0 || clip.right <= clip.left || clip.bottom <= clip.top) return;
  Coverage cov(clip);
  const bool dashed = dash_on > 0 && dash_off > 0;
  const double period = dash_on + dash_off;
  double along = 0;  // arc length so far, for the dash pattern
  // Segments far outside the clip rectangle are skipped; coordinates are clamped so huge values stay finite.
  const double lim = 1e6;
  auto ok = [&](size_t i) { return std::isfinite(xs[i]) && std::isfinite(ys[i]); };
  for (size_t i = 0; i < n; ++i) {
    if (!ok(i)) continue;
    const bool has_next = i + 1 < n && ok(i + 1);
    if (!has_next) {
      if (i == 0 || !ok(i - 1)) cov.segment(xs[i], ys[i], xs[i], ys[i], width);  // an isolated point: a dot
      continue;
    }
    const double x0 = std::clamp(xs[i], -lim, lim), y0 = std::clamp(ys[i], -lim, lim);
    const double x1 = std::clamp(xs[i + 1], -lim, lim), y1 = std::clamp(ys[i + 1], -lim, lim);
    const double len = std::hypot(x1 - x0, y1 - y0);
    const bool outside = std::max(x0, x1) < clip.left - width || std::min(x0, x1) > clip.right + width ||
                         std::max(y0, y1) < clip.top - width || std::min(y0, y1) > clip.bottom + width;
    if (!outside) {
      if (!dashed || len == 0) {
        cov.segment(x0, y0, x1, y1, width);
      } else {
        // Walk the dash pattern along this segment.
        double s = 0;
        while (s < len) {
          const double phase = std::fmod(along + s, period);
          const bool on = phase < dash_on;
          const double step = std::min(len - s, on ? dash_on - phase : period - phase);
          if (on) {
            const double t0 = s / len, t1 = (s + step) / len;
            cov.segment(x0 + (x1 - x0) * t0, y0 + (y1 - y0) * t0, x0 + (x1 - x0) * t1, y0 + (y1 - y0) * t1, width);
          }
          s += std::max(step, 1e-9);
        }
      }
    }
    along += len;
  }
  for (int y = 0; y < cov.h; ++y)
    for (int x = 0; x < cov.w; ++x) {
      const float a = cov.a[static_cast<size_t>(y) * cov.w + x];
      if (a > 0) blend(clip.left + x, clip.top + y, c, a);
    }
}

void Canvas::line(double x0, double y0, double x1, double y1, Color c, double width, Rect clip) {
  const double xs[2] = {x0, x1}, ys[2] = {y0, y1};
  polyline(xs, ys, c, width, clip);
}

int Canvas::text_width(std::string_view s, int scale) {
  return s.empty() ? 0 : static_cast<int>(s.size()) * kGlyphAdvance * scale - scale;
}

int Canvas::text_height(int scale) { return kGlyphHeight * scale; }

void Canvas::text(int x, int y, std::string_view s, Color c, int scale) {
  for (size_t i = 0; i < s.size(); ++i) {
    const uint8_t* g = glyph(s[i]);
    const int gx = x + static_cast<int>(i) * kGlyphAdvance * scale;
    for (int row = 0; row < kGlyphHeight; ++row)
      for (int col = 0; col < kGlyphWidth; ++col)
        if (g[row] & (0x10 >> col)) fill_rect({gx + col * scale, y + row * scale, gx + (col + 1) * scale, y + (row + 1) * scale}, c);
  }
}

void Canvas::text_up(int x, int y, std::string_view s, Color c, int scale) {
  // Glyph column `col` runs upwards; glyph row `row` maps to screen x (top row on the left).
  for (size_t i = 0; i < s.size(); ++i) {
    const uint8_t* g = glyph(s[i]);
    const int gy = y - static_cast<int>(i) * kGlyphAdvance * scale;  // bottom of this glyph
    for (int row = 0; row < kGlyphHeight; ++row)
      for (int col = 0; col < kGlyphWidth; ++col)
        if (g[row] & (0x10 >> col))
          fill_rect({x + row * scale, gy - (col + 1) * scale, x + (row + 1) * scale, gy - col * scale}, c);
  }
}

}  // namespace nnfc::plot
