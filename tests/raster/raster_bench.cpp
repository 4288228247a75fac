// Timings of the tiled renderer on simple scenes, at several thread counts.
// Not a test: run by hand (build target raster_bench).
//   raster_bench [triangles] [width] [height]
//   raster_bench huge      10 million small triangles in one draw (bounded bin memory)
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>

#include "draw_harness.h"

using namespace mosaic::raster;
using namespace mosaic::raster::test;

static double run(unsigned threads, TestDraw& d, uint32_t w, uint32_t h, uint32_t samples, RenderStats* st, int reps) {
  ThreadPool pool(threads);
  TestTarget t(fmt::R8G8B8A8_UNORM, w, h, fmt::D32_SFLOAT, false, samples);
  t.rt.color[0].load = LoadOp::Clear;
  double best = 1e30;
  for (int rep = 0; rep < reps; ++rep) {
    auto t0 = std::chrono::steady_clock::now();
    RenderStats s = render(pool, t, {&d});
    double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (ms < best) {
      best = ms;
      *st = s;
    }
  }
  return best;
}

int main(int argc, char** argv) {
  bool huge = argc > 1 && std::strcmp(argv[1], "huge") == 0;
  // huge: 1000 triangles x 10000 instances = 10 million triangles in one draw.
  uint32_t n = huge ? 1000 : argc > 1 ? uint32_t(std::atoi(argv[1])) : 20000;
  uint32_t w = argc > 2 ? uint32_t(std::atoi(argv[2])) : 1024, h = argc > 3 ? uint32_t(std::atoi(argv[3])) : 768;
  TestDraw d(w, h);
  std::mt19937 rng(1);
  auto U = [&](float lo, float hi) { return std::uniform_real_distribution<float>(lo, hi)(rng); };
  float size = huge ? 1.5f : 24.0f;
  d.verts.reserve(size_t(n) * 3);
  for (uint32_t i = 0; i < n; ++i) {
    float cx = U(0, float(w)), cy = U(0, float(h)), z = U(0, 1);
    for (int k = 0; k < 3; ++k) d.add(cx + U(-size, size), cy + U(-size, size), z, 1, U(0, 1), U(0, 1), U(0, 1), 1);
  }
  d.state.depth_test = d.state.depth_write = true;
  if (huge) {
    d.finish().instance_count = 10000;
    d.state.depth_compare = CompareOp::LessOrEqual;
  }
  for (unsigned threads : {1u, 2u}) {
    for (uint32_t samples : {1u, 4u}) {
      if (huge && samples == 4) continue;
      RenderStats st;
      double ms = run(threads, d, w, h, samples, &st, huge ? 1 : 3);
      struct rusage ru;
      getrusage(RUSAGE_SELF, &ru);
      if (huge) n = 10000000;
      std::printf("%u triangles %ux%u %ux, %u thread(s): %.1f ms (front %.1f, back %.1f) | quads shaded %llu, "
                  "early-killed %llu | peak RSS %ld MiB\n",
                  n, w, h, samples, threads, ms, st.front_end_ms, st.back_end_ms,
                  (unsigned long long)st.quads_shaded, (unsigned long long)st.quads_early_killed, ru.ru_maxrss / 1024);
    }
  }
  return 0;
}
