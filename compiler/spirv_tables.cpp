// Generic SPIR-V operand walking driven by the generated grammar tables.
#include "compiler/spirv_tables.h"

#include <algorithm>
#include <cstring>

#include "compiler/status.h"

#include "spirv_tables.inc"

namespace mosaic {
const char* status_code_name(StatusCode c) {
  switch (c) {
    case StatusCode::kOk: return "ok";
    case StatusCode::kInvalidSpirv: return "invalid SPIR-V";
    case StatusCode::kUnsupported: return "unsupported";
    case StatusCode::kInvalidArgument: return "invalid argument";
    case StatusCode::kRuntimeLimit: return "runtime limit";
  }
  return "?";
}
}  // namespace mosaic

namespace mosaic::spirv {
using namespace spirv_tables;

const OpcodeInfo* opcode_info(uint32_t opcode) {
  const OpcodeInfo* b = std::begin(kOpcodes);
  const OpcodeInfo* e = std::end(kOpcodes);
  const OpcodeInfo* it = std::lower_bound(b, e, opcode, [](const OpcodeInfo& i, uint32_t o) { return i.opcode < o; });
  return it != e && it->opcode == opcode ? it : nullptr;
}

const char* opcode_name(uint32_t opcode) {
  const OpcodeInfo* i = opcode_info(opcode);
  return i ? i->name : "Op?";
}

const char* glsl_std450_name(uint32_t ext_opcode) {
  for (const ExtInstInfo& i : kGlslStd450)
    if (i.opcode == ext_opcode) return i.name;
  return "?";
}

namespace {

struct Walker {
  std::span<const uint32_t> w;
  size_t pos = 1;
  void (*fn)(void*, uint32_t);
  void* ctx;

  bool at_end() const { return pos >= w.size(); }

  // Consumes one operand of `kind`; false when the instruction is too short.
  bool operand(uint16_t kind) {
    if (at_end()) return false;
    const OperandKindInfo& k = kOperandKinds[kind];
    const char* name = k.name;
    switch (k.category) {
      case OperandCategory::kId:
        fn(ctx, static_cast<uint32_t>(pos));
        ++pos;
        return true;
      case OperandCategory::kLiteral:
        if (!std::strcmp(name, "LiteralString")) {
          // Nul-terminated UTF-8 packed into words; the word holding the nul ends it.
          while (!at_end()) {
            uint32_t word = w[pos++];
            if ((word & 0xff000000u) == 0 || (word & 0xff0000u) == 0 || (word & 0xff00u) == 0 || (word & 0xffu) == 0)
              return true;
          }
          return false;
        }
        if (!std::strcmp(name, "LiteralContextDependentNumber")) {
          pos = w.size();  // always the last operand; its width comes from the type
          return true;
        }
        ++pos;
        return true;
      case OperandCategory::kComposite:
        for (const auto& c : kCompositeBases)
          if (c[0] == kind) return operand(c[1]) && operand(c[2]);
        return false;
      case OperandCategory::kValueEnum:
      case OperandCategory::kBitEnum: {
        uint32_t v = w[pos++];
        for (const EnumParams& p : kEnumParams) {
          if (p.kind != kind) continue;
          bool hit = k.category == OperandCategory::kValueEnum ? p.value == v : (p.value & v) != 0;
          if (!hit) continue;
          for (uint16_t i = 0; i < p.count; ++i)
            if (!operand(kEnumParamKinds[p.first + i])) return false;
        }
        return true;
      }
    }
    return false;
  }
};

}  // namespace

bool walk_ids(std::span<const uint32_t> inst, void (*fn)(void*, uint32_t), void* ctx) {
  if (inst.empty()) return false;
  const OpcodeInfo* info = opcode_info(inst[0] & 0xffffu);
  if (!info) return false;
  Walker wk{inst, 1, fn, ctx};
  for (uint16_t i = 0; i < info->operand_count; ++i) {
    const OperandSpec& s = kOperandSpecs[info->first_operand + i];
    if (!std::strcmp(kOperandKinds[s.kind].name, "LiteralSpecConstantOpInteger")) {
      // OpSpecConstantOp: the opcode word, then its operands, all <id>s.
      if (wk.at_end()) return false;
      ++wk.pos;
      while (!wk.at_end()) fn(ctx, static_cast<uint32_t>(wk.pos++));
      return true;
    }
    if (s.quantifier == Quantifier::kOne) {
      if (!wk.operand(s.kind)) return false;
    } else if (s.quantifier == Quantifier::kOptional) {
      if (!wk.at_end() && !wk.operand(s.kind)) return false;
    } else {
      while (!wk.at_end())
        if (!wk.operand(s.kind)) return false;
    }
  }
  return wk.pos == inst.size();
}

}  // namespace mosaic::spirv
