// 64-bit integer atomics (shaderBufferInt64Atomics, shaderSharedInt64Atomics)
// under contention: one compiled shader dispatched from 4 threads at once on
// the same buffers, so the storage-buffer atomics race for real. Expected
// values are computed here with uint64_t / int64_t: the sum of values that
// crosses 2^32, signed and unsigned min/max of values that differ only in the
// high word, and/or/xor, a compare-exchange loop, exchange, atomic load/store;
// the old values returned must form one chain (each invocation saw a distinct
// state), also for the workgroup-memory counter.
#include <algorithm>
#include <thread>

#include "harness.h"

namespace mosaic::test {
namespace {

class Atomic64 : public testing::TestWithParam<Config> {};

struct Acc {
  uint64_t sum;
  int64_t smin, smax;
  uint64_t umin, umax, and_bits, or_bits, xor_bits, counter, xchg, stored;
};

constexpr uint32_t kThreads = 4, kGroups = 16, kLocal = 32, kPerThread = kGroups * kLocal;
constexpr uint32_t kTotal = kThreads * kPerThread;
constexpr uint64_t kXchgStart = 0xabcdef0012345678ull, kStored = 0x123456789abcdef0ull;

uint64_t value(uint32_t g) { return 0xf0000001ull + uint64_t(g) * 0x10001ull; }

// Multiset equality of {start} + {old[i] + step[i]} and {old[i]} + {final}:
// the olds are the states of one sequence of atomic updates.
bool one_chain(std::vector<uint64_t> old, const std::vector<uint64_t>& step, uint64_t start, uint64_t final_value) {
  std::vector<uint64_t> after{start};
  for (size_t i = 0; i < old.size(); ++i) after.push_back(old[i] + step[i]);
  old.push_back(final_value);
  std::sort(old.begin(), old.end());
  std::sort(after.begin(), after.end());
  return old == after;
}

TEST_P(Atomic64, BufferAndWorkgroupAtomicsFromFourThreads) {
  std::unique_ptr<Shader> sh;
  ASSERT_OK(compile_named("atomic64", GetParam(), sh));
  Acc start{};
  start.smin = INT64_MAX;
  start.smax = INT64_MIN;
  start.umin = ~0ull;
  start.and_bits = ~0ull;
  start.xchg = kXchgStart;
  std::vector<Buffer> bufs = {Buffer::of(std::vector<Acc>{start}), Buffer::zeros(size_t(kTotal) * 4 * 8)};
  abi::Descriptor descs[2];
  for (int i = 0; i < 2; ++i) {
    descs[i].buffer.data = bufs[size_t(i)].bytes.data();
    descs[i].buffer.size = bufs[size_t(i)].bytes.size();
  }
  abi::DescriptorBinding bindings[2] = {{&descs[0], 1}, {&descs[1], 1}};
  abi::DescriptorSet set{bindings, 2};
  // Compile (JIT) before the threads start, on a copy of the buffers.
  {
    std::vector<Buffer> scratch = bufs;
    abi::Descriptor sd[2];
    for (int i = 0; i < 2; ++i) {
      sd[i].buffer.data = scratch[size_t(i)].bytes.data();
      sd[i].buffer.size = scratch[size_t(i)].bytes.size();
    }
    abi::DescriptorBinding sb[2] = {{&sd[0], 1}, {&sd[1], 1}};
    abi::DescriptorSet ss{sb, 2};
    uint32_t push[2] = {0, kPerThread};
    abi::Resources res;
    res.sets = &ss;
    res.set_count = 1;
    res.push_constants = reinterpret_cast<const uint8_t*>(push);
    res.push_constant_size = 8;
    const uint32_t one[3] = {1, 1, 1};
    ASSERT_OK(dispatch(*sh, res, one));
  }
  std::vector<Status> status(kThreads);
  std::vector<std::thread> threads;
  uint32_t push[kThreads][2];
  for (uint32_t t = 0; t < kThreads; ++t) {
    push[t][0] = t;
    push[t][1] = kPerThread;
    threads.emplace_back([&, t] {
      abi::Resources res;
      res.sets = &set;
      res.set_count = 1;
      res.push_constants = reinterpret_cast<const uint8_t*>(push[t]);
      res.push_constant_size = 8;
      const uint32_t groups[3] = {kGroups, 1, 1};
      status[t] = dispatch(*sh, res, groups);
    });
  }
  for (std::thread& th : threads) th.join();
  for (const Status& st : status) ASSERT_OK(st);

  const Acc got = bufs[0].as<Acc>()[0];
  const std::vector<uint64_t> old = bufs[1].as<uint64_t>();
  Acc want = start;
  std::vector<uint64_t> steps, add_old, xchg_old, xchg_new;
  for (uint32_t g = 0; g < kTotal; ++g) {
    want.sum += value(g);
    const int64_t s = (int64_t(g) - 2000) * 0x100000000ll + 5;
    want.smin = std::min(want.smin, s);
    want.smax = std::max(want.smax, s);
    const uint64_t u = (uint64_t(uint32_t(g * 2654435761u)) << 32) | 0xffffffffull;
    want.umin = std::min(want.umin, u);
    want.umax = std::max(want.umax, u);
    want.and_bits &= ~(1ull << (g % 61));
    want.or_bits |= 1ull << ((g * 7) % 64);
    want.xor_bits ^= (uint64_t(g) << 32) | uint64_t(g * 3u);
    want.counter += 0x100000001ull;
    steps.push_back(value(g));
    add_old.push_back(old[g * 4]);
    xchg_old.push_back(old[g * 4 + 1]);
    xchg_new.push_back(uint64_t(g) + 0x500000000ull);
    EXPECT_EQ(old[g * 4 + 3], kStored) << g;
  }
  EXPECT_EQ(got.sum, want.sum);
  EXPECT_GT(want.sum, 0xffffffffull);
  EXPECT_EQ(got.smin, want.smin);
  EXPECT_EQ(got.smax, want.smax);
  EXPECT_EQ(got.umin, want.umin);
  EXPECT_EQ(got.umax, want.umax);
  EXPECT_EQ(got.and_bits, want.and_bits);
  EXPECT_EQ(got.or_bits, want.or_bits);
  EXPECT_EQ(got.xor_bits, want.xor_bits);
  EXPECT_EQ(got.counter, want.counter);
  EXPECT_EQ(got.stored, kStored);
  EXPECT_TRUE(one_chain(add_old, steps, 0, got.sum)) << "atomicAdd old values";
  // Exchange: the olds are the start value and every value but the last one stored.
  {
    std::vector<uint64_t> a = xchg_old, b = xchg_new;
    a.push_back(got.xchg);
    b.push_back(kXchgStart);
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    EXPECT_TRUE(a == b) << "atomicExchange old values";
  }
  // Workgroup memory: per workgroup, the olds are one chain from an unknown start.
  for (uint32_t wg = 0; wg < kTotal / kLocal; ++wg) {
    std::vector<uint64_t> o, st, after;
    for (uint32_t k = 0; k < kLocal; ++k) {
      uint32_t g = wg * kLocal + k;
      o.push_back(old[g * 4 + 2]);
      after.push_back(old[g * 4 + 2] + value(g));
    }
    std::sort(o.begin(), o.end());
    std::sort(after.begin(), after.end());
    std::vector<uint64_t> only_old, only_after;  // the start, the final value
    std::set_difference(o.begin(), o.end(), after.begin(), after.end(), std::back_inserter(only_old));
    std::set_difference(after.begin(), after.end(), o.begin(), o.end(), std::back_inserter(only_after));
    EXPECT_EQ(only_old.size(), 1u) << "workgroup " << wg;
    EXPECT_EQ(only_after.size(), 1u) << "workgroup " << wg;
  }
}

TEST_P(Atomic64, PhysicalStorageBufferPointers) {
  constexpr uint32_t kN = 64;
  struct Cells {
    uint64_t sum;
    int64_t smax;
    uint64_t cas;
  };
  std::vector<Cells> cells(1, Cells{5, INT64_MIN, 0});
  std::vector<Buffer> bufs = {Buffer::zeros(kN * 2 * 8)};
  RunSpec rs;
  rs.shader = "atomic64_physical";
  rs.config = GetParam();
  rs.buffers = &bufs;
  const uint64_t base = reinterpret_cast<uintptr_t>(cells.data());
  const uint64_t push[2] = {base, 0x10};  // the second: no device buffer there
  rs.push.resize(16);
  std::memcpy(rs.push.data(), push, 16);
  rs.address_ranges = {abi::AddressRange{base, base + sizeof(Cells)}};
  rs.groups[0] = kN / 8;
  ASSERT_OK(run(rs));
  const std::vector<uint64_t> old = bufs[0].as<uint64_t>();
  uint64_t sum = 5;
  std::vector<uint64_t> olds, steps;
  for (uint32_t g = 0; g < kN; ++g) {
    sum += 0x100000003ull * (g + 1);
    olds.push_back(old[2 * g]);
    steps.push_back(0x100000003ull * (g + 1));
    EXPECT_EQ(old[2 * g + 1], 0u) << g;  // the bogus address reads 0
  }
  EXPECT_EQ(cells[0].sum, sum);
  EXPECT_TRUE(one_chain(olds, steps, 5, sum));
  EXPECT_EQ(cells[0].smax, int64_t(kN - 1) * 0x100000000ll - 0x700000000ll);
  // In invocation order each compare-exchange finds the previous one's value.
  EXPECT_EQ(cells[0].cas, uint64_t(kN) * 0x100000000ull);
}

INSTANTIATE_TEST_SUITE_P(All, Atomic64, testing::ValuesIn(kConfigs), config_name);

}  // namespace
}  // namespace mosaic::test
