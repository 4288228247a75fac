// Status: how the compiler reports failure. Nothing in compiler/ throws across
// its API or aborts on bad input; the ICD maps codes to VkResult
// (kInvalidSpirv -> VK_ERROR_INVALID_SHADER_NV, the rest -> VK_ERROR_UNKNOWN).
#pragma once
#include <string>
#include <utility>

namespace mosaic {

enum class StatusCode {
  kOk = 0,
  kInvalidSpirv,     // rejected by the validator or malformed
  kUnsupported,      // valid SPIR-V that Mosaic does not implement (yet)
  kInvalidArgument,  // API misuse: unknown entry point, bad bindings, ...
  kRuntimeLimit,     // the interpreter's instruction budget was exhausted
};

struct Status {
  StatusCode code = StatusCode::kOk;
  std::string message;

  static Status ok() { return {}; }
  static Status error(StatusCode c, std::string m) { return {c, std::move(m)}; }
  bool is_ok() const { return code == StatusCode::kOk; }
  explicit operator bool() const { return is_ok(); }
};

const char* status_code_name(StatusCode c);

}  // namespace mosaic
