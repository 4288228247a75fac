// Helpers shared by the image diff tests: deterministic images and scratch
// file names. Kept here so that each test file shows only what it checks.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <string>

#include "tools/imagediff/image.h"

namespace mosaic::imagediff::testing {

// Pseudo-random pixels from a fixed LCG: the same image on every run.
inline Image random_image(uint32_t w, uint32_t h, uint32_t seed) {
  Image img(w, h);
  uint32_t s = seed;
  for (auto& byte : img.rgba) {
    s = s * 1664525u + 1013904223u;
    byte = static_cast<uint8_t>(s >> 24);
  }
  return img;
}

inline Image solid_image(uint32_t w, uint32_t h, uint8_t r, uint8_t g, uint8_t b, uint8_t a) {
  Image img(w, h);
  for (uint32_t y = 0; y < h; ++y)
    for (uint32_t x = 0; x < w; ++x) {
      uint8_t* p = img.pixel(x, y);
      p[0] = r;
      p[1] = g;
      p[2] = b;
      p[3] = a;
    }
  return img;
}

// A fresh directory per test (ctest runs tests in parallel processes).
inline std::filesystem::path scratch_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  auto dir = std::filesystem::temp_directory_path() /
             ("mosaic-imagediff-" + std::to_string(getpid()) + "-" + info->test_suite_name() + "-" + info->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace mosaic::imagediff::testing
