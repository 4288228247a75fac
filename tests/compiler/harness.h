// Test harness: compiles a shader from the build-time shader folder and runs
// it in the interpreter on plain byte buffers (set 0, binding i = buffers[i]).
#pragma once
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "compiler/compiler.h"

namespace mosaic::test {

std::vector<uint32_t> load_spv(const std::string& name);  // name without ".spv"

// The configurations every shader test runs in: spirv-opt on/off, W = 8/16.
struct Config {
  bool optimize;
  uint32_t width;
};
inline std::string config_name(const testing::TestParamInfo<Config>& i) {
  return std::string(i.param.optimize ? "opt" : "noopt") + "_w" + std::to_string(i.param.width);
}
inline const Config kConfigs[] = {{true, 8}, {false, 8}, {true, 16}, {false, 16}};

struct Buffer {
  std::vector<uint8_t> bytes;
  template <class T> static Buffer of(const std::vector<T>& v) {
    Buffer b;
    b.bytes.resize(v.size() * sizeof(T));
    if (!v.empty()) std::memcpy(b.bytes.data(), v.data(), b.bytes.size());
    return b;
  }
  static Buffer zeros(size_t n) { Buffer b; b.bytes.assign(n, 0); return b; }
  template <class T> std::vector<T> as() const {
    std::vector<T> v(bytes.size() / sizeof(T));
    if (!v.empty()) std::memcpy(v.data(), bytes.data(), v.size() * sizeof(T));
    return v;
  }
};

struct RunSpec {
  std::string shader;
  Config config{true, 8};
  std::vector<Buffer>* buffers = nullptr;  // set 0, binding i
  std::vector<uint8_t> push;
  uint32_t groups[3] = {1, 1, 1};
  std::map<uint32_t, std::vector<uint32_t>> spec;
  uint64_t max_steps = uint64_t(1) << 30;
  std::vector<abi::AddressRange> address_ranges;  // what PhysicalStorageBuffer pointers may reach (sorted)
};

// Compiles and dispatches; returns the status of the first failing step.
Status run(const RunSpec& spec, std::unique_ptr<Shader>* keep = nullptr);
Status compile_named(const std::string& shader, const Config& cfg, std::unique_ptr<Shader>& out,
                     const std::map<uint32_t, std::vector<uint32_t>>& spec = {}, uint64_t max_steps = uint64_t(1) << 30);

inline float f32(uint32_t bits) { float f; std::memcpy(&f, &bits, 4); return f; }
inline uint32_t bits(float f) { uint32_t u; std::memcpy(&u, &f, 4); return u; }
// Distance in ULPs between two finite floats of the same sign class.
int64_t ulp_distance(float a, float b);

}  // namespace mosaic::test

#define ASSERT_OK(expr)                                                            \
  do {                                                                             \
    ::mosaic::Status st_ = (expr);                                                 \
    ASSERT_TRUE(st_.is_ok()) << ::mosaic::status_code_name(st_.code) << ": " << st_.message; \
  } while (0)
