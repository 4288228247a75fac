#include "harness.h"

#include <fstream>

namespace mosaic::test {

std::vector<uint32_t> load_spv(const std::string& name) {
  std::ifstream f(std::string(MOSAIC_TEST_SHADER_DIR) + "/" + name + ".spv", std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  std::vector<uint32_t> words(bytes.size() / 4);
  if (!words.empty()) std::memcpy(words.data(), bytes.data(), words.size() * 4);
  return words;
}

Status compile_named(const std::string& shader, const Config& cfg, std::unique_ptr<Shader>& out,
                     const std::map<uint32_t, std::vector<uint32_t>>& spec, uint64_t max_steps) {
  std::vector<uint32_t> words = load_spv(shader);
  if (words.empty()) return Status::error(StatusCode::kInvalidArgument, "missing shader " + shader);
  std::unique_ptr<Module> mod;
  Status st = Module::create(words, mod);
  if (!st) return st;
  CompileOptions opt;
  opt.optimize = cfg.optimize;
  opt.simd_width = cfg.width;
  opt.spec_constants = spec;
  opt.max_steps = max_steps;
  return compile(*mod, opt, out);
}

Status run(const RunSpec& spec, std::unique_ptr<Shader>* keep) {
  std::unique_ptr<Shader> sh;
  Status st = compile_named(spec.shader, spec.config, sh, spec.spec, spec.max_steps);
  if (!st) return st;
  std::vector<abi::Descriptor> descs;
  if (spec.buffers)
    for (Buffer& b : *spec.buffers) {
      abi::Descriptor d;
      d.buffer.data = b.bytes.data();
      d.buffer.size = b.bytes.size();
      descs.push_back(d);
    }
  std::vector<abi::DescriptorBinding> bindings;
  for (abi::Descriptor& d : descs) bindings.push_back({&d, 1});
  abi::DescriptorSet set{bindings.data(), static_cast<uint32_t>(bindings.size())};
  abi::Resources res;
  res.sets = &set;
  res.set_count = 1;
  res.push_constants = spec.push.data();
  res.push_constant_size = static_cast<uint32_t>(spec.push.size());
  res.address_ranges = spec.address_ranges.data();
  res.address_range_count = static_cast<uint32_t>(spec.address_ranges.size());
  st = dispatch(*sh, res, spec.groups);
  if (keep) *keep = std::move(sh);
  return st;
}

int64_t ulp_distance(float a, float b) {
  auto key = [](float f) {
    int32_t i;
    std::memcpy(&i, &f, 4);
    return i < 0 ? int64_t(INT32_MIN) - i : int64_t(i);
  };
  int64_t d = key(a) - key(b);
  return d < 0 ? -d : d;
}

}  // namespace mosaic::test
