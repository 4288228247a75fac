// Subgroup operations on the extended types (shaderSubgroupExtendedTypes:
// 64-, 16- and 8-bit integers, float16) and on doubles, against a model
// computed here: lanes fold in lane order from the first active one, integers
// wrap at their width, every float16 step rounds to half (as _Float16
// arithmetic does), an empty exclusive scan gives the operation's identity at
// the type's width.
#include <algorithm>
#include <cstring>

#include "harness.h"

namespace mosaic::test {
namespace {

constexpr uint32_t kWords = 32;

struct Want {
  uint32_t v = 0;
  bool defined = false;
};

_Float16 h16(float f) { return static_cast<_Float16>(f); }

std::vector<Want> model(const std::vector<uint32_t>& xs, const std::vector<bool>& on, uint32_t me) {
  std::vector<Want> w(kWords);
  std::vector<uint32_t> lanes;
  for (uint32_t l = 0; l < xs.size(); ++l)
    if (on[l]) lanes.push_back(l);
  auto set = [&](uint32_t k, uint32_t v) { w[k] = {v, true}; };
  auto set64 = [&](uint32_t k, uint64_t v) { set(k, uint32_t(v)); set(k + 1, uint32_t(v >> 32)); };
  auto fold = [&](auto init, auto val, auto op, uint32_t hi) {
    auto acc = init;
    bool any = false;
    for (uint32_t l : lanes)
      if (l < hi) { acc = any ? op(acc, val(l)) : val(l); any = true; }
    return acc;
  };
  const uint32_t all = 8;
  auto V = [&](uint32_t l) { return uint64_t(int64_t(xs[l]) * 0x100000001ll - 3000000000ll); };
  auto U = [&](uint32_t l) { return uint64_t(xs[l]) << 40 | xs[l]; };
  auto add = [](uint64_t a, uint64_t b) { return a + b; };
  auto smin = [](uint64_t a, uint64_t b) { return int64_t(b) < int64_t(a) ? b : a; };
  auto smax = [](uint64_t a, uint64_t b) { return int64_t(a) < int64_t(b) ? b : a; };
  auto umin = [](uint64_t a, uint64_t b) { return std::min(a, b); };
  set64(0, fold(uint64_t(0), V, add, all));
  set64(2, fold(uint64_t(0), V, smin, all));
  set64(4, fold(uint64_t(0), V, smax, all));
  set64(6, fold(uint64_t(0), V, add, me + 1));
  set64(8, fold(uint64_t(INT64_MAX), V, smin, me));
  set64(10, fold(~uint64_t(0), U, umin, me));
  set64(12, fold(uint64_t(1), [&](uint32_t l) { return uint64_t(xs[l] % 5u + 1u) << 20; },
                 [](uint64_t a, uint64_t b) { return a * b; }, all));
  {
    const uint32_t lo = me & ~3u;
    uint64_t acc = 0;
    for (uint32_t l : lanes)
      if (l >= lo && l < lo + 4) acc += V(l);
    set64(14, acc);
  }
  if ((me ^ 1u) < xs.size() && on[me ^ 1u]) set64(16, V(me ^ 1u));
  set(18, std::all_of(lanes.begin(), lanes.end(), [&](uint32_t l) { return U(l) >> 41 == U(lanes[0]) >> 41; }));
  auto S = [&](uint32_t l) { return int16_t(uint16_t(int32_t(xs[l]) * 700 - 30000)); };
  set(19, uint32_t(int32_t(fold(int16_t(0), S, [](int16_t a, int16_t b) { return int16_t(uint16_t(a + b)); }, all))));
  set(20, uint32_t(int32_t(fold(int16_t(0), S, [](int16_t a, int16_t b) { return std::min(a, b); }, all))));
  set(21, uint32_t(int32_t(fold(int16_t(INT16_MIN), S, [](int16_t a, int16_t b) { return std::max(a, b); }, me))));
  auto C = [&](uint32_t l) { return uint8_t(xs[l] * 37u); };
  set(22, fold(uint8_t(0), C, [](uint8_t a, uint8_t b) { return uint8_t(a + b); }, all));
  set(23, fold(uint8_t(255), C, [](uint8_t a, uint8_t b) { return std::min(a, b); }, me));
  set(24, uint32_t(int32_t(fold(int8_t(127), [&](uint32_t l) { return int8_t(C(l)); },
                                [](int8_t a, int8_t b) { return std::min(a, b); }, me))));
  auto fbits = [](float f) { uint32_t u; std::memcpy(&u, &f, 4); return u; };
  auto H = [&](uint32_t l) { return h16(float(h16(float(xs[l]))) * float(h16(0.375f))); };
  auto hadd = [](_Float16 a, _Float16 b) { return h16(float(a) + float(b)); };
  auto hmul = [](_Float16 a, _Float16 b) { return h16(float(a) * float(b)); };
  set(25, fbits(float(fold(h16(0), H, hadd, all))));
  set(26, fbits(float(fold(h16(1), [&](uint32_t l) { return h16(1.0f + float(h16(float(xs[l] % 7u))) * 0.125f); }, hmul, me + 1))));
  set(27, fbits(float(fold(h16(0), H, [](_Float16 a, _Float16 b) { return float(a) < float(b) ? b : a; }, all))));
  auto D = [&](uint32_t l) { return double(xs[l]) * 0.1 + 1e-10; };
  auto dbits = [](double d) { uint64_t u; std::memcpy(&u, &d, 8); return u; };
  set64(28, dbits(fold(0.0, D, [](double a, double b) { return a + b; }, all)));
  set64(30, dbits(fold(0.0, D, [](double a, double b) { return a + b; }, me) + D(lanes[0])));
  return w;
}

class SubgroupTypes : public testing::TestWithParam<Config> {};

TEST_P(SubgroupTypes, ExtendedTypesAndDoublesUnderDivergence) {
  const uint32_t size = 20, groups = 2, total = size * groups;  // the last subgroup of each group has 4 lanes
  std::vector<uint32_t> a(total);
  for (uint32_t i = 0; i < total; ++i) a[i] = (i * 2654435761u >> 9) % 100u;
  for (uint32_t mode = 0; mode < 2; ++mode) {
    std::vector<Buffer> bufs = {Buffer::of(a), Buffer::zeros(size_t(total) * kWords * 4)};
    RunSpec rs;
    rs.shader = "subgroup_types";
    rs.config = GetParam();
    rs.buffers = &bufs;
    rs.groups[0] = groups;
    rs.spec[0] = {size};
    rs.push.resize(4);
    std::memcpy(rs.push.data(), &mode, 4);
    ASSERT_OK(run(rs));
    std::vector<uint32_t> o = bufs[1].as<uint32_t>();
    uint32_t compared = 0;
    for (uint32_t g = 0; g < groups; ++g)
      for (uint32_t lo = 0; lo < size; lo += 8) {
        const uint32_t n = std::min(8u, size - lo);
        std::vector<uint32_t> xs(n);
        std::vector<bool> on(n);
        for (uint32_t l = 0; l < n; ++l) {
          xs[l] = a[g * size + lo + l];
          on[l] = mode == 0 || ((lo + l) & 1u);
        }
        for (uint32_t l = 0; l < n; ++l) {
          if (!on[l]) continue;
          const uint32_t gid = g * size + lo + l;
          std::vector<Want> w = model(xs, on, l);
          for (uint32_t k = 0; k < kWords; ++k) {
            if (!w[k].defined) continue;
            ++compared;
            ASSERT_EQ(o[size_t(gid) * kWords + k], w[k].v) << "mode " << mode << " invocation " << gid << " word " << k;
          }
        }
      }
    EXPECT_GT(compared, total * 10);
  }
}

INSTANTIATE_TEST_SUITE_P(Configs, SubgroupTypes, testing::ValuesIn(kConfigs), config_name);

}  // namespace
}  // namespace mosaic::test
