// mosaic-render-bench: the rendering test scenes on Mosaic and lavapipe side by
// side in one run — median time per frame after a warm-up frame, the
// Mosaic/lavapipe ratio with its spread, and Mosaic's image error against
// lavapipe's (RMSE, PSNR, max abs difference, % of pixels differing).
//
//   mosaic-render-bench [--frames N] [--csv FILE]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "tools/imagediff/compare.h"
#include "tools/render/scenes.h"
#include "tools/vkutil/driver.h"

using namespace mosaic_tools;
namespace diff = mosaic::imagediff;

namespace {

struct Named {
  std::string name;
  Scene scene;
};

std::vector<Named> scene_set() {
  std::vector<Named> v;
  v.push_back({"flat triangle 64x64", color_scene({{{-0.8f, -0.7f, 0.5f, 1}, {1, 0, 0, 1}},
                                                   {{0.7f, -0.9f, 0.5f, 1}, {1, 0, 0, 1}},
                                                   {{0.1f, 0.8f, 0.5f, 1}, {1, 0, 0, 1}}})});
  Scene g = color_scene({{{-0.9f, -0.9f, 0.2f, 1}, {1, 0, 0, 1}},
                         {{0.9f, -0.6f, 0.4f, 1}, {0, 1, 0, 1}},
                         {{-0.2f, 0.95f, 0.6f, 1}, {0, 0, 1, 1}}});
  g.width = g.height = 512;
  v.push_back({"gouraud 512x512", g});
  v.push_back({"lit sphere 128x96", lit_sphere_scene(VK_SAMPLE_COUNT_1_BIT)});
  v.push_back({"lit sphere 4x MSAA", lit_sphere_scene(VK_SAMPLE_COUNT_4_BIT)});
  Scene big = lit_sphere_scene(VK_SAMPLE_COUNT_1_BIT);
  big.width = 640;
  big.height = 480;
  v.push_back({"lit sphere 640x480", big});
  // Full-screen layers with blending: fill rate.
  std::vector<Vertex> layers;
  for (int i = 0; i < 8; ++i) {
    float a = 0.1f + 0.1f * i;
    Vertex q[6] = {{{-1, -1, 0.5f, 1}, {a, 0.2f, 1 - a, 0.3f}}, {{1, -1, 0.5f, 1}, {a, 0.2f, 1 - a, 0.3f}},
                   {{1, 1, 0.5f, 1}, {a, 0.9f, 1 - a, 0.3f}},   {{-1, -1, 0.5f, 1}, {a, 0.2f, 1 - a, 0.3f}},
                   {{1, 1, 0.5f, 1}, {a, 0.9f, 1 - a, 0.3f}},   {{-1, 1, 0.5f, 1}, {a, 0.9f, 1 - a, 0.3f}}};
    layers.insert(layers.end(), q, q + 6);
  }
  Scene fill = color_scene(layers);
  fill.width = 512;
  fill.height = 512;
  fill.blend = true;
  v.push_back({"8 blended layers 512x512", fill});
  // Texturing: the trilinear ground plane, large (sampler cost per pixel).
  Scene plane = ground_plane_scene();
  plane.width = 480;
  plane.height = 320;
  v.push_back({"trilinear plane 480x320", plane});
  return v;
}

struct Timing {
  double median = 0, spread = 0;  // spread: interquartile range over the median
};

Timing timing(const SceneResult& r) {
  std::vector<double> t(r.frame_ms.begin() + (r.frame_ms.size() > 1 ? 1 : 0), r.frame_ms.end());
  std::sort(t.begin(), t.end());
  Timing out;
  if (t.empty()) return out;
  out.median = t[t.size() / 2];
  out.spread = (t[t.size() * 3 / 4] - t[t.size() / 4]) / std::max(out.median, 1e-9);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  uint32_t frames = 10;
  std::string csv;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--frames" && i + 1 < argc) frames = uint32_t(std::max(2, std::atoi(argv[++i])));
    else if (a == "--csv" && i + 1 < argc) csv = argv[++i];
    else {
      std::fprintf(stderr, "usage: %s [--frames N] [--csv FILE]\n", argv[0]);
      return 2;
    }
  }
  SceneRunner mosaic(mosaic_manifest()), lavapipe(lavapipe_manifest());
  if (!mosaic.ok() || !lavapipe.ok()) {
    std::fprintf(stderr, "need both drivers: Mosaic %s, lavapipe %s\n", mosaic.error().c_str(),
                 lavapipe.error().c_str());
    return 1;
  }
  std::printf("Mosaic:   %s\nlavapipe: %s\nframes: %u (median after one warm-up frame)\n\n", mosaic.device_name().c_str(),
              lavapipe.device_name().c_str(), frames);
  std::printf("%-26s %10s %11s %14s %8s %9s %6s %8s %12s %12s\n", "scene", "Mosaic ms", "lavapipe ms", "ratio M/L",
              "RMSE", "PSNR dB", "max", "%diff", "Mosaic pipe", "lvp pipe");
  FILE* out = csv.empty() ? nullptr : std::fopen(csv.c_str(), "w");
  if (out)
    std::fprintf(out, "scene,mosaic_ms,mosaic_spread,lavapipe_ms,lavapipe_spread,ratio,rmse,psnr_db,max_abs,"
                      "differing_percent,mosaic_pipeline_ms,lavapipe_pipeline_ms\n");
  for (Named& n : scene_set()) {
    n.scene.frames = frames + 1;
    SceneResult m = mosaic.render(n.scene), l = lavapipe.render(n.scene);
    if (!m.ok || !l.ok) {
      std::printf("%-26s failed: %s %s\n", n.name.c_str(), m.error.c_str(), l.error.c_str());
      continue;
    }
    Timing tm = timing(m), tl = timing(l);
    diff::RgbaView a{m.rgba.data(), n.scene.width, n.scene.height, size_t(n.scene.width) * 4};
    diff::RgbaView b{l.rgba.data(), n.scene.width, n.scene.height, size_t(n.scene.width) * 4};
    diff::CompareResult c;
    std::string err;
    diff::compare_rgba8(a, b, diff::CompareOptions{}, c, err);
    int max_abs = *std::max_element(c.max_abs_diff.begin(), c.max_abs_diff.end());
    double ratio = tm.median / tl.median, spread = std::sqrt(tm.spread * tm.spread + tl.spread * tl.spread);
    std::printf("%-26s %10.3f %11.3f %8.2f ±%3.0f%% %8.3f %9.1f %6d %7.2f%% %12.2f %12.2f\n", n.name.c_str(),
                tm.median, tl.median, ratio, spread * 100, c.rmse, c.psnr_db, max_abs, c.differing_percent,
                m.pipeline_ms, l.pipeline_ms);
    if (out)
      std::fprintf(out, "%s,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.2f,%d,%.4f,%.3f,%.3f\n", n.name.c_str(), tm.median,
                   tm.spread, tl.median, tl.spread, ratio, c.rmse, c.psnr_db, max_abs, c.differing_percent,
                   m.pipeline_ms, l.pipeline_ms);
  }
  if (out) std::fclose(out);
  std::printf("\nratio: Mosaic median over lavapipe median (< 1: Mosaic faster); ± combines both interquartile "
              "spreads.\nerror: Mosaic's image against lavapipe's, 0..255 scale.\n");
  return 0;
}
