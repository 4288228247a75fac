// Texel layout measurement (Textures issue, deliverable 4): the real sampler
// (raster/sampler.cpp, through image_callbacks() in SIMD groups of two 2x2
// quads, tile by tile like the renderer) on a 2048^2 RGBA8 texture with all
// mips, and stores of 64x64 tile buffers into it. Built twice: linear (the
// engine's layout) and with MOSAIC_LAYOUT_TILED (sampler.cpp compiled with
// tiled_address.h). Both print a checksum of the sampled values, which must
// agree: the same texels, only their addresses differ.
//
//   mosaic-layout-bench-linear --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
//   mosaic-layout-bench-tiled  --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include "raster/format_ids.h"
#include "raster/sampler.h"
#include "tools/layout_bench/tiled_address.h"

using namespace mosaic;
using namespace mosaic::raster;

namespace {

constexpr uint32_t kSize = 2048, kLevels = 12, kScreen = 512, kTileSize = 64, kLanes = 8;

#ifdef MOSAIC_LAYOUT_TILED
constexpr bool kTiled = true;
#else
constexpr bool kTiled = false;
#endif

uint8_t* address(const Surface& s, uint32_t x, uint32_t y) {
  return kTiled ? layout_bench::tiled_texel_address(s, 4, 1, 1, x, y, 0, 0) : texel_address(s, 4, 1, 1, x, y, 0, 0);
}

// The texture: a mip chain in one allocation, each level in the layout under
// test, with the same texel values in both builds.
struct Texture {
  std::vector<uint8_t> memory;
  SampledImage img;
  Texture() {
    std::vector<uint64_t> offsets;
    uint64_t total = 0;
    for (uint32_t l = 0; l < kLevels; ++l) {
      const uint32_t w = std::max(kSize >> l, 1u), padded = (w + 3) / 4 * 4;
      offsets.push_back(total);
      total += uint64_t(padded) * padded * 4;
    }
    memory.assign(total, 0);
    img.format = format_info(fmt::R8G8B8A8_UNORM);
    img.levels = kLevels;
    for (uint32_t l = 0; l < kLevels; ++l) {
      const uint32_t w = std::max(kSize >> l, 1u), padded = (w + 3) / 4 * 4;
      Surface& s = img.level[l];
      s.base = memory.data() + offsets[l];
      s.format = fmt::R8G8B8A8_UNORM;
      s.width = s.height = w;
      s.row_pitch = kTiled ? uint64_t(padded) * 4 * 4 : uint64_t(padded) * 4;  // tiled: a row of 4x4 tiles
      s.slice_pitch = s.layer_pitch = uint64_t(padded) * padded * 4;
      for (uint32_t y = 0; y < w; ++y)
        for (uint32_t x = 0; x < w; ++x) {
          const uint32_t v = (x * 2654435761u) ^ (y * 40503u) ^ (l * 977u);
          std::memcpy(address(s, x, y), &v, 4);
        }
    }
  }
};

Texture& texture() {
  static Texture t;
  return t;
}

uint32_t fbits(float f) { uint32_t u; std::memcpy(&u, &f, 4); return u; }

// Screen pixel -> texture coordinate of the two footprints.
struct Mapping {
  virtual ~Mapping() = default;
  virtual void uv(float x, float y, float& u, float& v) const = 0;
};
// Rotated by 30 degrees and minified 3x (LOD ~1.6).
struct Rotated : Mapping {
  void uv(float x, float y, float& u, float& v) const override {
    const float c = 0.8660254f, s = 0.5f, k = 3.0f / kSize;
    u = 0.1f + k * (c * x - s * y);
    v = 0.2f + k * (s * x + c * y);
  }
};
// A ground plane under perspective: v recedes to the horizon at the top.
struct Grazing : Mapping {
  void uv(float x, float y, float& u, float& v) const override {
    const float depth = 1.0f + 40.0f * (1.0f - y / kScreen);  // 1 at the bottom, 41 at the top
    u = (x - kScreen / 2) / kScreen * depth * 0.5f;
    v = depth * 0.25f;
  }
};

// Samples the whole screen tile by tile (64x64), two quads per SIMD group,
// implicit LOD, trilinear; returns a checksum of the results.
uint64_t sample_screen(const Mapping& m, const SamplerState& smp) {
  Texture& t = texture();
  const abi::ImageCallbacks& cb = image_callbacks();
  abi::ImageDescriptor d{&t.img, &smp};
  uint32_t cu[kLanes], cv[kLanes], zero[kLanes] = {}, res[4][kLanes];
  abi::ImageOperands op;
  op.lane_count = kLanes;
  op.mask = (1u << kLanes) - 1;
  op.flags = abi::kImageImplicitLod;
  op.coord[0] = cu;
  op.coord[1] = cv;
  op.coord[2] = op.coord[3] = zero;
  op.lod = op.dref = zero;
  for (int k = 0; k < 3; ++k) op.grad_x[k] = op.grad_y[k] = op.offset[k] = zero;
  for (int k = 0; k < 4; ++k) op.result[k] = res[k];
  uint64_t sum = 0;
  for (uint32_t ty = 0; ty < kScreen; ty += kTileSize)
    for (uint32_t tx = 0; tx < kScreen; tx += kTileSize)
      for (uint32_t qy = ty; qy < ty + kTileSize; qy += 2)
        for (uint32_t qx = tx; qx < tx + kTileSize; qx += 4) {
          for (uint32_t l = 0; l < kLanes; ++l) {
            float u, v;
            m.uv(float(qx + (l >> 2) * 2 + (l & 1)) + 0.5f, float(qy + ((l >> 1) & 1)) + 0.5f, u, v);
            cu[l] = fbits(u);
            cv[l] = fbits(v);
          }
          cb.sample(&d, &op);
          for (uint32_t l = 0; l < kLanes; ++l) sum += res[0][l] ^ (res[1][l] << 1);
        }
  return sum;
}

SamplerState trilinear(float aniso) {
  SamplerState s;
  s.mag_filter = s.min_filter = FilterMode::kLinear;
  s.mipmap_mode = MipmapMode::kLinear;
  s.max_anisotropy = aniso;
  return s;
}

void run_sampling(benchmark::State& state, const Mapping& m, float aniso) {
  const SamplerState s = trilinear(aniso);
  uint64_t sum = 0;
  for (auto _ : state) {
    sum = sample_screen(m, s);
    benchmark::DoNotOptimize(sum);
  }
  state.counters["checksum"] = double(sum % 1000000007ull);
  state.SetItemsProcessed(int64_t(state.iterations()) * kScreen * kScreen);
}

void BM_SampleRotatedMinified(benchmark::State& state) { run_sampling(state, Rotated(), 1.0f); }
void BM_SampleGrazing(benchmark::State& state) { run_sampling(state, Grazing(), 1.0f); }
void BM_SampleGrazingAniso16(benchmark::State& state) { run_sampling(state, Grazing(), 16.0f); }

// Stores of a 64x64 RGBA8 tile buffer ([y][x], the renderer's) into level 0
// at every tile position: rows of 256 bytes (linear) or 4x4 tiles of 64 bytes
// assembled from 4 rows of 16 (tiled).
void BM_TileStore(benchmark::State& state) {
  Texture& t = texture();
  const Surface& s = t.img.level[0];
  std::vector<uint8_t> tile(kTileSize * kTileSize * 4);
  for (size_t i = 0; i < tile.size(); ++i) tile[i] = uint8_t(i * 7);
  for (auto _ : state) {
    for (uint32_t ty = 0; ty < kSize; ty += kTileSize)
      for (uint32_t tx = 0; tx < kSize; tx += kTileSize) {
        if (!kTiled) {
          for (uint32_t y = 0; y < kTileSize; ++y)
            std::memcpy(address(s, tx, ty + y), tile.data() + y * kTileSize * 4, kTileSize * 4);
        } else {
          for (uint32_t by = 0; by < kTileSize; by += 4)
            for (uint32_t bx = 0; bx < kTileSize; bx += 4) {
              uint8_t* dst = address(s, tx + bx, ty + by);
              for (uint32_t r = 0; r < 4; ++r) std::memcpy(dst + r * 16, tile.data() + ((by + r) * kTileSize + bx) * 4, 16);
            }
        }
      }
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(int64_t(state.iterations()) * kSize * kSize * 4);
}

}  // namespace

BENCHMARK(BM_SampleRotatedMinified)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SampleGrazing)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SampleGrazingAniso16)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TileStore)->Unit(benchmark::kMillisecond);

int main(int argc, char** argv) {
  std::printf("texel layout: %s\n", kTiled ? "4x4 tiled" : "linear");
  texture();  // built before timing
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
