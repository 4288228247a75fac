// Subgroup operations (GL_KHR_shader_subgroup_*): every operation of
// subgroup.comp under four divergence patterns and local sizes that are not
// multiples of 8, against a model of the spec computed here: a subgroup is 8
// consecutive local invocations, operations see its active lanes only, and
// results the spec leaves undefined (reads of inactive lanes, FindLSB of an
// empty ballot) are not compared.
#include <algorithm>
#include <bit>
#include <cmath>
#include <functional>
#include <limits>

#include "harness.h"

namespace mosaic::test {
namespace {

constexpr uint32_t kOut = 80;

struct Expect {
  uint32_t value = 0;
  bool defined = false;
};

bool lane_on(uint32_t mode, uint32_t lid, uint32_t x) {
  switch (mode) {
    case 0: return true;
    case 1: return (lid & 1u) == 1u;
    case 2: return x % 3u != 0u;
    default: return (lid & 7u) < 5u;
  }
}

// The expected words of one active invocation (lane `me` of a subgroup whose
// lanes hold `xs`, `on` marking the active ones).
std::vector<Expect> model(const std::vector<uint32_t>& xs, const std::vector<bool>& on, uint32_t me, uint32_t lid,
                          uint32_t local_size, uint32_t a0) {
  const uint32_t n = static_cast<uint32_t>(xs.size());
  std::vector<Expect> e(kOut);
  auto set = [&](uint32_t k, uint32_t v) { e[k] = {v, true}; };
  auto setf = [&](uint32_t k, float f) { set(k, bits(f)); };
  auto act = [&](uint32_t l) { return l < n && on[l]; };
  auto from = [&](uint32_t k, uint32_t l, const std::function<uint32_t(uint32_t)>& v) {
    if (act(l)) set(k, v(l));
  };
  std::vector<uint32_t> lanes;  // active lanes in order
  for (uint32_t l = 0; l < n; ++l)
    if (on[l]) lanes.push_back(l);
  const uint32_t first = lanes.front();
  auto X = [&](uint32_t l) { return xs[l]; };
  auto S = [&](uint32_t l) { return int32_t(xs[l]) - 50; };
  auto FV = [&](uint32_t l) { return float(xs[l] % 17u) - 4.0f; };
  auto FM = [&](uint32_t l) { return float(xs[l] % 3u) + 0.5f; };
  auto P = [&](uint32_t l) { return xs[l] > 40u; };
  // Folds f over the active lanes in [lo, hi) in lane order.
  auto fold = [&](uint32_t lo, uint32_t hi, auto init, auto val, auto op) {
    auto acc = init;
    bool any = false;
    for (uint32_t l : lanes)
      if (l >= lo && l < hi) { acc = any ? op(acc, val(l)) : val(l); any = true; }
    return acc;
  };
  auto all_lanes = [&](auto pred) { return std::all_of(lanes.begin(), lanes.end(), pred); };
  auto any_lane = [&](auto pred) { return std::any_of(lanes.begin(), lanes.end(), pred); };
  using u = uint32_t;
  auto add = [](auto a, auto b) { return a + b; };
  auto mul = [](auto a, auto b) { return a * b; };
  auto mn = [](auto a, auto b) { return std::min(a, b); };
  auto mx = [](auto a, auto b) { return std::max(a, b); };

  set(0, me == first);
  set(1, all_lanes([&](u l) { return X(l) > 10u; }));
  set(2, any_lane([&](u l) { return X(l) > 90u; }));
  set(3, all_lanes([&](u l) { return X(l) / 64u == X(first) / 64u; }));
  from(4, 3, X);
  set(5, X(first));
  u ballot = 0;
  for (u l : lanes)
    if (X(l) % 2u == 0u) ballot |= 1u << l;
  set(6, ballot); set(7, 0); set(8, 0); set(9, 0);
  set(10, (0x5au >> me) & 1u);
  set(11, (ballot >> (me ^ 1u)) & 1u);
  set(12, u(std::popcount(ballot)));
  set(13, u(std::popcount(ballot & ((2u << me) - 1u))));
  set(14, u(std::popcount(ballot & ((1u << me) - 1u))));
  if (ballot) { set(15, u(std::countr_zero(ballot))); set(16, 31u - u(std::countl_zero(ballot))); }
  from(17, (me + 3u) & 7u, X);
  from(18, me ^ 1u, X);
  if (me >= 2) from(19, me - 2u, X);
  from(20, me + 1u, X);
  set(21, fold(0, 8, u(0), X, add));
  set(22, fold(0, 8, u(1), [&](u l) { return X(l) % 3u + 1u; }, mul));
  set(23, u(fold(0, 8, 0, S, mn)));
  set(24, fold(0, 8, u(0), X, mn));
  set(25, u(fold(0, 8, 0, S, mx)));
  set(26, fold(0, 8, u(0), X, mx));
  set(27, fold(0, 8, u(0), [&](u l) { return X(l) | 0x100u; }, [](u a, u b) { return a & b; }));
  set(28, fold(0, 8, u(0), X, [](u a, u b) { return a | b; }));
  set(29, fold(0, 8, u(0), X, [](u a, u b) { return a ^ b; }));
  set(30, fold(0, 8, false, P, [](bool a, bool b) { return a && b; }));
  set(31, fold(0, 8, false, P, [](bool a, bool b) { return a || b; }));
  set(32, fold(0, 8, false, P, [](bool a, bool b) { return a != b; }));
  setf(33, fold(0, 8, 0.0f, FV, add));
  setf(34, fold(0, 8, 1.0f, FM, mul));
  setf(35, fold(0, 8, 0.0f, FV, mn));
  setf(36, fold(0, 8, 0.0f, FV, mx));
  set(37, fold(0, me + 1, u(0), X, add));
  set(38, fold(0, me, u(0), X, add));  // identity 0 for the first lane
  set(39, u(fold(0, me + 1, 0, S, mn)));
  set(40, fold(0, me, u(0), X, mx));
  setf(41, fold(0, me, std::numeric_limits<float>::infinity(), FV, mn));
  setf(42, fold(0, me + 1, 1.0f, FM, mul));
  set(43, fold(0, me, false, P, [](bool a, bool b) { return a != b; }));
  auto cluster = [&](u size) { return me & ~(size - 1u); };
  set(44, fold(cluster(2), cluster(2) + 2, u(0), X, add));
  set(45, fold(cluster(4), cluster(4) + 4, u(0), X, add));
  set(46, u(fold(cluster(4), cluster(4) + 4, 0, S, mx)));
  set(47, fold(0, 8, u(0), X, [](u a, u b) { return a | b; }));
  set(48, X(me));
  from(49, (me & ~3u) | 2u, X);
  from(50, me ^ 1u, X);
  from(51, me ^ 2u, X);
  from(52, me ^ 3u, X);
  set(53, 8);
  set(54, me);
  set(55, 1u << me);
  set(56, (0xffu << me) & 0xffu);
  set(57, (0xfeu << me) & 0xffu);
  set(58, (2u << me) - 1u);
  set(59, (1u << me) - 1u);
  set(60, 0);
  set(61, lid / 8u);
  set(62, (local_size + 7u) / 8u);
  set(63, fold(0, 8, u(0), X, add));
  set(64, fold(0, 8, u(0), [&](u l) { return X(l) * 2u; }, add));
  set(65, fold(0, 8, u(0), [&](u l) { return X(l) + 1u; }, add));
  set(66, 7u * u(lanes.size()));
  if (act(me ^ 2u)) { setf(67, FV(me ^ 2u)); setf(68, FV(me ^ 2u) * 2.0f); }
  set(69, all_lanes([&](u l) { return S(l) / 100 == S(first) / 100; }));
  from(70, a0 & 7u, X);
  set(71, all_lanes([&](u l) { return FV(l) == FV(first); }));
  set(72, u(fold(0, me + 1, 0, S, add)));
  set(73, u(fold(0, me + 1, 0, [&](u l) { return -S(l); }, add)));
  set(74, fold(0, me + 1, u(0), [](u) { return 1u; }, add));
  if (act(me ^ 1u)) { set(75, P(me ^ 1u)); set(76, !P(me ^ 1u)); }
  set(77, fold(0, me, ~u(0), X, [](u a, u b) { return a & b; }));
  set(78, X(me));
  set(79, 79);
  return e;
}

class Subgroup : public testing::TestWithParam<Config> {};

TEST_P(Subgroup, EveryOperationUnderDivergence) {
  const uint32_t groups = 2;
  for (uint32_t size : {20u, 64u}) {
    const uint32_t total = size * groups;
    std::vector<uint32_t> a(total);
    for (uint32_t i = 0; i < total; ++i) a[i] = (i * 2654435761u >> 7) % 100u;
    std::unique_ptr<Shader> held;  // keeps the JIT's code cached across the modes
    for (uint32_t mode = 0; mode < 4; ++mode) {
      std::vector<Buffer> bufs = {Buffer::of(a), Buffer::zeros(size_t(total) * kOut * 4)};
      RunSpec rs;
      rs.shader = "subgroup";
      rs.config = GetParam();
      rs.buffers = &bufs;
      rs.groups[0] = groups;
      rs.spec[0] = {size};
      rs.push.resize(4);
      std::memcpy(rs.push.data(), &mode, 4);
      std::unique_ptr<Shader> sh;
      ASSERT_OK(run(rs, &sh));
      held = std::move(sh);
      std::vector<uint32_t> o = bufs[1].as<uint32_t>();
      uint32_t compared = 0;
      for (uint32_t g = 0; g < groups; ++g)
        for (uint32_t sg = 0; sg * 8 < size; ++sg) {
          const uint32_t lo = sg * 8, n = std::min(8u, size - lo);
          std::vector<uint32_t> xs(n);
          std::vector<bool> on(n);
          for (uint32_t l = 0; l < n; ++l) {
            xs[l] = a[g * size + lo + l];
            on[l] = lane_on(mode, lo + l, xs[l]);
          }
          for (uint32_t l = 0; l < n; ++l) {
            const uint32_t gid = g * size + lo + l;
            const uint32_t* got = &o[size_t(gid) * kOut];
            if (!on[l]) {
              for (uint32_t k = 0; k < kOut; ++k) ASSERT_EQ(got[k], 0u) << "inactive invocation " << gid << " wrote";
              continue;
            }
            std::vector<Expect> e = model(xs, on, l, lo + l, size, a[0]);
            for (uint32_t k = 0; k < kOut; ++k) {
              if (!e[k].defined) continue;
              ++compared;
              ASSERT_EQ(got[k], e[k].value)
                  << "size " << size << " mode " << mode << " invocation " << gid << " word " << k;
            }
          }
        }
      EXPECT_GT(compared, total / 4);
    }
  }
}

TEST_P(Subgroup, NonSubgroupScopeIsRejected) {
  std::unique_ptr<Shader> sh;
  Status st = compile_named("subgroup_bad_scope", GetParam(), sh);
  EXPECT_FALSE(st.is_ok());
  EXPECT_FALSE(st.message.empty());
}

TEST_P(Subgroup, UnsupportedGroupOperationIsRejected) {
  std::unique_ptr<Shader> sh;
  Status st = compile_named("subgroup_rotate", GetParam(), sh);
  EXPECT_EQ(st.code, StatusCode::kUnsupported) << st.message;
}

INSTANTIATE_TEST_SUITE_P(Configs, Subgroup, testing::ValuesIn(kConfigs), config_name);

}  // namespace
}  // namespace mosaic::test
