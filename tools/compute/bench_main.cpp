// mosaic-compute-bench: compute kernels on Mosaic and lavapipe side by side in
// one run: median time per dispatch, the Mosaic/lavapipe ratio with its spread,
// and each driver's error against an exact reference computed here.
//
//   mosaic-compute-bench [--quick] [--repeats N] [--csv FILE] [--scaling]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <random>
#include <string>
#include <thread>

#include "tools/compute/compute_runner.h"

using namespace mosaic_tools;

namespace {

struct Kernel {
  std::string name;
  std::string shader;
  std::vector<std::vector<uint8_t>> buffers;  // inputs; the last one is the output
  std::vector<uint8_t> push;
  uint32_t groups[3] = {1, 1, 1};
  std::vector<double> reference;  // expected output values
};

struct Errors {
  double max_abs = 0, max_rel = 0;  // max_rel: max |error| / max |reference|, so near-zero outputs don't dominate
};

Errors errors_of(const Kernel& k, const std::vector<uint8_t>& out) {
  Errors e;
  double scale = 1e-30;
  for (size_t i = 0; i < k.reference.size(); ++i) {
    float got;
    std::memcpy(&got, out.data() + i * 4, 4);
    double d = std::fabs(double(got) - k.reference[i]);
    if (std::isnan(got)) d = INFINITY;
    e.max_abs = std::max(e.max_abs, d);
    scale = std::max(scale, std::fabs(k.reference[i]));
  }
  e.max_rel = e.max_abs / scale;
  return e;
}

template <class T>
std::vector<uint8_t> bytes_of(const std::vector<T>& v) {
  std::vector<uint8_t> b(v.size() * sizeof(T));
  std::memcpy(b.data(), v.data(), b.size());
  return b;
}

Kernel saxpy(uint32_t n) {
  Kernel k{"saxpy " + std::to_string(n >> 20) + "M", "saxpy"};
  std::vector<float> x(n), y(n);
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> d(-1, 1);
  for (uint32_t i = 0; i < n; ++i) x[i] = d(rng), y[i] = d(rng);
  k.reference.resize(n);
  for (uint32_t i = 0; i < n; ++i) k.reference[i] = double(1.5f * x[i]) + double(y[i]);
  k.buffers = {bytes_of(x), bytes_of(y)};
  struct {
    float a;
    uint32_t n;
  } p{1.5f, n};
  k.push.resize(8);
  std::memcpy(k.push.data(), &p, 8);
  k.groups[0] = (n + 255) / 256;
  return k;
}

Kernel reduce(uint32_t n) {
  Kernel k{"shared reduction " + std::to_string(n >> 20) + "M", "reduce"};
  std::vector<float> v(n);
  std::mt19937 rng(2);
  std::uniform_real_distribution<float> d(0, 1);
  for (auto& e : v) e = d(rng);
  uint32_t groups = n / 256;
  k.reference.assign(groups, 0.0);
  for (uint32_t i = 0; i < n; ++i) k.reference[i / 256] += v[i];
  k.buffers = {bytes_of(v), std::vector<uint8_t>(groups * 4, 0)};
  k.groups[0] = groups;
  return k;
}

Kernel matmul(uint32_t n) {
  Kernel k{"matmul " + std::to_string(n) + "x" + std::to_string(n), "matmul"};
  std::vector<float> a(n * n), b(n * n);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> d(-1, 1);
  for (auto& e : a) e = d(rng);
  for (auto& e : b) e = d(rng);
  k.reference.assign(size_t(n) * n, 0.0);
  for (uint32_t r = 0; r < n; ++r)
    for (uint32_t kk = 0; kk < n; ++kk) {
      double av = a[r * n + kk];
      for (uint32_t c = 0; c < n; ++c) k.reference[r * n + c] += av * b[kk * n + c];
    }
  k.buffers = {bytes_of(a), bytes_of(b), std::vector<uint8_t>(size_t(n) * n * 4, 0)};
  k.push.resize(4);
  std::memcpy(k.push.data(), &n, 4);
  k.groups[0] = n / 16;
  k.groups[1] = n / 16;
  return k;
}

Kernel mathheavy(uint32_t n) {
  Kernel k{"math-heavy " + std::to_string(n >> 10) + "K", "mathheavy"};
  std::vector<float> x(n);
  for (uint32_t i = 0; i < n; ++i) x[i] = -4.0f + 8.0f * float(i) / float(n);
  k.reference.resize(n);
  for (uint32_t i = 0; i < n; ++i) {
    double v = x[i];
    for (int r = 0; r < 32; ++r) v = std::sin(v) * 0.5 + std::sqrt(std::exp(-std::fabs(v)) + 0.25) + std::pow(std::fabs(v) + 1.0, 0.3) * 0.1;
    k.reference[i] = v;
  }
  k.buffers = {bytes_of(x), std::vector<uint8_t>(size_t(n) * 4, 0)};
  k.groups[0] = n / 64;
  return k;
}

struct Measured {
  bool ok = false;
  double median_ms = 0, spread = 0;  // spread: (p75 - p25) / median
  Errors err;
};

Measured measure(ComputeRunner& r, const Kernel& k, uint32_t repeats, const std::string& shader_dir) {
  auto bufs = k.buffers;
  ComputeJob job;
  job.spirv = load_spirv_file(shader_dir + "/" + k.shader + ".spv");
  job.buffers = &bufs;
  job.push_constants = k.push;
  std::memcpy(job.groups, k.groups, sizeof(job.groups));
  job.repeats = repeats + 1;  // the first is warm-up
  ComputeResult res = r.run(job);
  Measured m;
  if (!res.ok) return m;
  std::vector<double> t(res.dispatch_ms.begin() + 1, res.dispatch_ms.end());
  std::sort(t.begin(), t.end());
  m.ok = true;
  m.median_ms = t[t.size() / 2];
  m.spread = (t[t.size() * 3 / 4] - t[t.size() / 4]) / std::max(m.median_ms, 1e-9);
  m.err = errors_of(k, bufs.back());
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false, scaling = false;
  uint32_t repeats = 5;
  std::string csv;
  std::string shader_dir = MOSAIC_BENCH_SHADER_DIR;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--quick") quick = true;
    else if (a == "--scaling") scaling = true;
    else if (a == "--repeats" && i + 1 < argc) repeats = uint32_t(std::max(1, std::atoi(argv[++i])));
    else if (a == "--csv" && i + 1 < argc) csv = argv[++i];
    else {
      std::fprintf(stderr, "usage: %s [--quick] [--repeats N] [--csv FILE] [--scaling]\n", argv[0]);
      return 2;
    }
  }
  if (quick) repeats = std::min(repeats, 3u);
  std::vector<Kernel> kernels;
  kernels.push_back(saxpy(quick ? 1u << 20 : 16u << 20));
  kernels.push_back(reduce(quick ? 1u << 20 : 16u << 20));
  kernels.push_back(matmul(quick ? 128 : 512));
  kernels.push_back(mathheavy(quick ? 1u << 14 : 1u << 18));

  ComputeRunner mosaic(mosaic_manifest()), lavapipe(lavapipe_manifest());
  if (!mosaic.ok()) {
    std::fprintf(stderr, "Mosaic: %s\n", mosaic.error().c_str());
    return 1;
  }
  std::printf("Mosaic:   %s\nlavapipe: %s\nrepeats: %u (median after one warm-up)\n\n", mosaic.device_name().c_str(),
              lavapipe.ok() ? lavapipe.device_name().c_str() : "not available", repeats);
  std::printf("%-24s %12s %12s %14s %12s %12s\n", "kernel", "Mosaic ms", "lavapipe ms", "ratio M/L", "Mosaic err",
              "lvp err");
  FILE* out = csv.empty() ? nullptr : std::fopen(csv.c_str(), "w");
  if (out) std::fprintf(out, "kernel,mosaic_ms,mosaic_spread,lavapipe_ms,lavapipe_spread,ratio,mosaic_max_rel_err,lavapipe_max_rel_err\n");
  for (const Kernel& k : kernels) {
    Measured m = measure(mosaic, k, repeats, shader_dir);
    Measured l = lavapipe.ok() ? measure(lavapipe, k, repeats, shader_dir) : Measured{};
    double ratio = (m.ok && l.ok) ? m.median_ms / l.median_ms : NAN;
    // The ratio's spread combines both drivers' relative interquartile spreads.
    double ratio_spread = std::sqrt(m.spread * m.spread + l.spread * l.spread);
    std::printf("%-24s %12.3f %12.3f %8.2f ±%4.0f%% %12.2e %12.2e\n", k.name.c_str(), m.median_ms, l.median_ms, ratio,
                ratio_spread * 100, m.err.max_rel, l.err.max_rel);
    if (out)
      std::fprintf(out, "%s,%.4f,%.4f,%.4f,%.4f,%.4f,%.3e,%.3e\n", k.name.c_str(), m.median_ms, m.spread, l.median_ms,
                   l.spread, ratio, m.err.max_rel, l.err.max_rel);
  }
  if (out) std::fclose(out);
  std::printf("\nerr: largest |error| against the double-precision reference, over the largest |reference|.\nratio: median over median; ± combines both drivers' interquartile spread.\n");
  if (scaling) {
    std::printf("\nThread scaling of Mosaic (%s):\n", kernels[0].name.c_str());
    unsigned maxt = std::max(1u, std::thread::hardware_concurrency());
    for (unsigned t = 1; t <= maxt; t = t < 4 ? t + 1 : t * 2) {
      setenv("MOSAIC_THREADS", std::to_string(t).c_str(), 1);
      ComputeRunner r(mosaic_manifest());
      Measured m = measure(r, kernels[0], repeats, shader_dir);
      std::printf("  %2u threads: %10.3f ms\n", t, m.median_ms);
    }
  }
  return 0;
}
