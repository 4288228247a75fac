#include "tools/compute/kernels.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

namespace mosaic_tools {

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

namespace {
template <class T>
std::vector<uint8_t> bytes_of(const std::vector<T>& v) {
  std::vector<uint8_t> b(v.size() * sizeof(T));
  std::memcpy(b.data(), v.data(), b.size());
  return b;
}
}  // namespace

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
  m.output = bufs.back();
  return m;
}

}  // namespace mosaic_tools
