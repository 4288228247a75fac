// PNG charts for mosaic-bench: scatter (time against error) and line
// (thread scaling) plots drawn into an RGBA image with a 3x5 pixel font, so
// the benchmark needs nothing beyond libpng.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace mosaic_tools::chart {

struct Point {
  double x = 0, y = 0;
};

struct Series {
  std::string name;
  uint32_t rgb = 0x000000;
  std::vector<Point> points;
  bool lines = false;  // connect the points in order
};

struct Axes {
  std::string title, x_label, y_label;
  bool log_x = false, log_y = false;
};

// Writes a 900x560 chart; returns false with `error` set on failure.
bool plot(const std::string& png_path, const Axes& axes, const std::vector<Series>& series, std::string& error);

// A distinct colour per index.
uint32_t palette(size_t i);

}  // namespace mosaic_tools::chart
