// Seeds of the stress suite: MOSAIC_STRESS_SEEDS=N runs N per test (default
// `fallback`), MOSAIC_STRESS_SEED=S replays the one seed a failure printed.
#pragma once
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <random>
#include <vector>

namespace mosaic::stress {

inline std::vector<uint64_t> seeds(uint64_t salt, uint64_t fallback) {
  if (const char* one = std::getenv("MOSAIC_STRESS_SEED")) return {std::strtoull(one, nullptr, 0)};
  uint64_t n = fallback;
  if (const char* s = std::getenv("MOSAIC_STRESS_SEEDS")) n = std::strtoull(s, nullptr, 0);
  std::vector<uint64_t> out;
  for (uint64_t i = 0; i < n; ++i) out.push_back(salt * 1000003 + i);
  return out;
}

inline double uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}
inline double log_uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::exp(uniform(rng, std::log(lo), std::log(hi)));
}

}  // namespace mosaic::stress
