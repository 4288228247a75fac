#include "tools/bench/chart.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>

#include "tools/imagediff/png_io.h"

namespace mosaic_tools::chart {
namespace {

// 3x5 glyphs, rows top to bottom, 3 bits each (bit 2 = left column).
struct Glyph {
  char c;
  uint8_t rows[5];
};
constexpr Glyph kFont[] = {
    {'A', {2, 5, 7, 5, 5}}, {'B', {6, 5, 6, 5, 6}}, {'C', {3, 4, 4, 4, 3}}, {'D', {6, 5, 5, 5, 6}},
    {'E', {7, 4, 6, 4, 7}}, {'F', {7, 4, 6, 4, 4}}, {'G', {3, 4, 5, 5, 3}}, {'H', {5, 5, 7, 5, 5}},
    {'I', {7, 2, 2, 2, 7}}, {'J', {1, 1, 1, 5, 2}}, {'K', {5, 5, 6, 5, 5}}, {'L', {4, 4, 4, 4, 7}},
    {'M', {5, 7, 7, 5, 5}}, {'N', {6, 5, 5, 5, 5}}, {'O', {2, 5, 5, 5, 2}}, {'P', {6, 5, 6, 4, 4}},
    {'Q', {2, 5, 5, 6, 3}}, {'R', {6, 5, 6, 5, 5}}, {'S', {3, 4, 2, 1, 6}}, {'T', {7, 2, 2, 2, 2}},
    {'U', {5, 5, 5, 5, 7}}, {'V', {5, 5, 5, 5, 2}}, {'W', {5, 5, 7, 7, 5}}, {'X', {5, 5, 2, 5, 5}},
    {'Y', {5, 5, 2, 2, 2}}, {'Z', {7, 1, 2, 4, 7}}, {'0', {7, 5, 5, 5, 7}}, {'1', {2, 6, 2, 2, 7}},
    {'2', {6, 1, 2, 4, 7}}, {'3', {6, 1, 2, 1, 6}}, {'4', {5, 5, 7, 1, 1}}, {'5', {7, 4, 6, 1, 6}},
    {'6', {3, 4, 7, 5, 7}}, {'7', {7, 1, 2, 2, 2}}, {'8', {7, 5, 7, 5, 7}}, {'9', {7, 5, 7, 1, 6}},
    {'.', {0, 0, 0, 0, 2}}, {'-', {0, 0, 7, 0, 0}}, {'%', {5, 1, 2, 4, 5}}, {'/', {1, 1, 2, 4, 4}},
    {'(', {2, 4, 4, 4, 2}}, {')', {2, 1, 1, 1, 2}}, {':', {0, 2, 0, 2, 0}}, {'+', {0, 2, 7, 2, 0}},
    {'=', {0, 7, 0, 7, 0}}, {',', {0, 0, 0, 2, 4}},
};

struct Canvas {
  int w, h;
  std::vector<uint8_t> rgba;
  Canvas(int width, int height) : w(width), h(height), rgba(size_t(width) * height * 4, 255) {}
  void px(int x, int y, uint32_t rgb) {
    if (x < 0 || y < 0 || x >= w || y >= h) return;
    uint8_t* p = &rgba[(size_t(y) * w + x) * 4];
    p[0] = uint8_t(rgb >> 16), p[1] = uint8_t(rgb >> 8), p[2] = uint8_t(rgb), p[3] = 255;
  }
  void rect(int x0, int y0, int x1, int y1, uint32_t rgb) {
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) px(x, y, rgb);
  }
  void line(int x0, int y0, int x1, int y1, uint32_t rgb) {
    const int n = std::max(std::abs(x1 - x0), std::abs(y1 - y0));
    for (int i = 0; i <= n; ++i) {
      const double t = n ? double(i) / n : 0;
      px(int(std::lround(x0 + t * (x1 - x0))), int(std::lround(y0 + t * (y1 - y0))), rgb);
    }
  }
  // Text at scale 2: 8 pixels per character, 10 high.
  void text(int x, int y, const std::string& s, uint32_t rgb) {
    for (char ch : s) {
      const char c = char(std::toupper(static_cast<unsigned char>(ch)));
      for (const Glyph& g : kFont)
        if (g.c == c)
          for (int r = 0; r < 5; ++r)
            for (int b = 0; b < 3; ++b)
              if ((g.rows[r] >> (2 - b)) & 1) rect(x + b * 2, y + r * 2, x + b * 2 + 1, y + r * 2 + 1, rgb);
      x += 8;
    }
  }
};

std::string format_tick(double v) {
  char b[32];
  if (v != 0 && (std::fabs(v) >= 1e4 || std::fabs(v) < 1e-2)) std::snprintf(b, sizeof(b), "%.0e", v);
  else std::snprintf(b, sizeof(b), "%g", v);
  return b;
}

struct Scale {
  double lo, hi;
  bool log;
  double map(double v) const {
    const double a = log ? std::log10(lo) : lo, b = log ? std::log10(hi) : hi;
    const double x = log ? std::log10(std::max(v, 1e-300)) : v;
    return (x - a) / (b - a);
  }
  std::vector<double> ticks() const {
    std::vector<double> t;
    if (log) {
      for (double d = std::pow(10, std::floor(std::log10(lo))); d <= hi * 1.0001; d *= 10)
        if (d >= lo * 0.9999) t.push_back(d);
      return t;
    }
    const double step = std::pow(10, std::floor(std::log10((hi - lo) / 4)));
    const double s = (hi - lo) / step > 10 ? step * 2 : step;
    for (double v = std::ceil(lo / s) * s; v <= hi + s * 1e-6; v += s) t.push_back(v);
    return t;
  }
};

Scale make_scale(const std::vector<Series>& series, bool x, bool log) {
  double lo = INFINITY, hi = -INFINITY;
  for (const Series& s : series)
    for (const Point& p : s.points) {
      const double v = x ? p.x : p.y;
      if (!std::isfinite(v) || (log && v <= 0)) continue;
      lo = std::min(lo, v), hi = std::max(hi, v);
    }
  if (!std::isfinite(lo)) lo = log ? 0.1 : 0, hi = 1;
  if (log) {
    lo = std::pow(10, std::floor(std::log10(lo)));
    hi = std::pow(10, std::ceil(std::log10(hi)));
    if (hi <= lo) hi = lo * 10;
  } else {
    if (lo > 0) lo = 0;
    if (hi <= lo) hi = lo + 1;
    hi += (hi - lo) * 0.05;
  }
  return Scale{lo, hi, log};
}

}  // namespace

uint32_t palette(size_t i) {
  static const uint32_t kColours[] = {0x1f77b4, 0xd62728, 0x2ca02c, 0xff7f0e, 0x9467bd, 0x8c564b,
                                      0xe377c2, 0x17becf, 0xbcbd22, 0x7f7f7f, 0x000080, 0x808000};
  return kColours[i % (sizeof(kColours) / sizeof(kColours[0]))];
}

bool plot(const std::string& path, const Axes& axes, const std::vector<Series>& series, std::string& error) {
  Canvas c(900, 560);
  const int left = 80, right = 560, top = 40, bottom = 480;  // plot area; legend to the right
  const Scale sx = make_scale(series, true, axes.log_x), sy = make_scale(series, false, axes.log_y);
  auto X = [&](double v) { return left + int(std::lround(sx.map(v) * (right - left))); };
  auto Y = [&](double v) { return bottom - int(std::lround(sy.map(v) * (bottom - top))); };
  c.text(left, 4, axes.title, 0x000000);
  for (double t : sx.ticks()) {
    c.line(X(t), top, X(t), bottom, 0xe0e0e0);
    const std::string s = format_tick(t);
    c.text(X(t) - int(s.size()) * 4, bottom + 8, s, 0x404040);
  }
  for (double t : sy.ticks()) {
    c.line(left, Y(t), right, Y(t), 0xe0e0e0);
    const std::string s = format_tick(t);
    c.text(left - 8 - int(s.size()) * 8, Y(t) - 5, s, 0x404040);
  }
  c.line(left, bottom, right, bottom, 0x000000);
  c.line(left, top, left, bottom, 0x000000);
  c.text((left + right) / 2 - int(axes.x_label.size()) * 4, bottom + 28, axes.x_label, 0x000000);
  c.text(8, top - 16, axes.y_label, 0x000000);
  int ly = top;
  for (const Series& s : series) {
    for (size_t i = 0; i < s.points.size(); ++i) {
      const Point& p = s.points[i];
      if (!std::isfinite(p.x) || !std::isfinite(p.y)) continue;
      if (s.lines && i > 0) c.line(X(s.points[i - 1].x), Y(s.points[i - 1].y), X(p.x), Y(p.y), s.rgb);
      c.rect(X(p.x) - 3, Y(p.y) - 3, X(p.x) + 3, Y(p.y) + 3, s.rgb);
    }
    c.rect(right + 20, ly, right + 30, ly + 9, s.rgb);
    c.text(right + 38, ly, s.name.substr(0, 38), 0x000000);
    ly += 16;
  }
  mosaic::imagediff::Image img(uint32_t(c.w), uint32_t(c.h));
  img.rgba = c.rgba;
  return mosaic::imagediff::save_png(path, img, error);
}

}  // namespace mosaic_tools::chart
