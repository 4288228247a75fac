// PhysicalStorageBuffer pointers in every configuration (spirv-opt on/off:
// pointers in phis or in function variables; W = 8/16; both backends through
// MOSAIC_BACKEND): linked lists walked through node pointers, 64-bit members,
// a cycle, a list ending in a bogus address, and bogus writes and atomics. The
// expected values come from walking the same nodes here, with the harness's
// address ranges as the only reachable memory.
#include <random>

#include "harness.h"

namespace mosaic::test {
namespace {

class Physical : public testing::TestWithParam<Config> {};

constexpr uint32_t kNodes = 40, kNodeBytes = 32, kInvocations = 16;
constexpr uint64_t kBogusNext = 0xdead0000ull;

struct Walk {
  uint32_t sum = 0, steps = 0;
  uint64_t mix = 0;
  bool reached_bogus = false;  // read a node at kBogusNext
};

TEST_P(Physical, ListsThroughPointersAndBogusAddresses) {
  alignas(16) static uint8_t nodes[kNodes * kNodeBytes];
  std::vector<uint32_t> results(kInvocations * 5, 0xcdcdcdcdu);
  std::memset(nodes, 0, sizeof(nodes));
  const uint64_t base = reinterpret_cast<uintptr_t>(nodes);
  std::mt19937_64 rng(7);
  auto node_addr = [&](uint32_t k) { return base + uint64_t(k) * kNodeBytes; };
  for (uint32_t k = 0; k < kNodes; ++k) {
    uint8_t* n = nodes + k * kNodeBytes;
    uint64_t pair[2] = {rng(), rng()};
    uint64_t next = 0;
    if (k % 10 != 9) next = node_addr((k * 7 + 3) % kNodes);  // a permutation: some chains cycle
    if (k == 19) next = kBogusNext;
    uint32_t value = uint32_t(rng() % 1000);
    std::memcpy(n, pair, 16);
    std::memcpy(n + 16, &next, 8);
    std::memcpy(n + 24, &value, 4);
  }
  std::vector<uint64_t> heads(kInvocations);
  for (uint32_t i = 0; i < kInvocations; ++i) heads[i] = i == 3 ? 0 : node_addr((i * 5) % kNodes);

  // The reference: reads outside the nodes give 0, as the shader's must.
  auto read = [&](uint64_t addr, void* out, size_t bytes) {
    if (addr >= base && addr + bytes <= base + sizeof(nodes)) std::memcpy(out, nodes + (addr - base), bytes);
    else std::memset(out, 0, bytes);
  };
  auto walk = [&](uint64_t n) {
    Walk w;
    while (n != 0 && w.steps < 64) {
      uint64_t pair[2], next;
      uint32_t value;
      read(n, pair, 16);
      read(n + 16, &next, 8);
      read(n + 24, &value, 4);
      w.reached_bogus |= n == kBogusNext;
      w.sum += value;
      w.mix = w.mix * 3 + (pair[0] ^ pair[1]);
      ++w.steps;
      n = next;
    }
    return w;
  };

  std::vector<Buffer> bufs = {Buffer::of(heads)};
  RunSpec rs;
  rs.shader = "physical";
  rs.config = GetParam();
  rs.buffers = &bufs;
  rs.groups[0] = kInvocations / 8;
  const uint64_t push[2] = {reinterpret_cast<uintptr_t>(results.data()), 0x10};
  rs.push.resize(16);
  std::memcpy(rs.push.data(), push, 16);
  abi::AddressRange a{base, base + sizeof(nodes)};
  abi::AddressRange r{push[0], push[0] + results.size() * 4};
  rs.address_ranges = a.begin < r.begin ? std::vector<abi::AddressRange>{a, r} : std::vector<abi::AddressRange>{r, a};
  std::vector<uint8_t> before(nodes, nodes + sizeof(nodes));
  ASSERT_OK(run(rs));
  bool saw_cycle = false, saw_bogus_end = false;
  for (uint32_t i = 0; i < kInvocations; ++i) {
    Walk w = walk(heads[i]);
    saw_cycle |= w.steps == 64;
    saw_bogus_end |= w.reached_bogus;
    EXPECT_EQ(results[i * 5 + 0], w.sum) << "invocation " << i;
    EXPECT_EQ(results[i * 5 + 1], w.steps) << "invocation " << i;
    EXPECT_EQ(results[i * 5 + 2], uint32_t(w.mix)) << "invocation " << i;
    EXPECT_EQ(results[i * 5 + 3], uint32_t(w.mix >> 32)) << "invocation " << i;
    EXPECT_EQ(results[i * 5 + 4], 0u) << "bogus reads and atomics give 0, invocation " << i;
  }
  EXPECT_TRUE(saw_cycle);  // the inputs do cover these cases
  EXPECT_TRUE(saw_bogus_end);
  EXPECT_EQ(0, std::memcmp(before.data(), nodes, sizeof(nodes))) << "the shader only reads the nodes";
}

INSTANTIATE_TEST_SUITE_P(All, Physical, testing::ValuesIn(kConfigs), config_name);

}  // namespace
}  // namespace mosaic::test
