// Access to the opcode/operand tables generated from the SPIR-V grammar, and a
// generic operand walker built on them.
#pragma once
#include <cstdint>
#include <span>

namespace mosaic::spirv_tables {

enum class OperandCategory : uint8_t { kBitEnum, kValueEnum, kId, kLiteral, kComposite };
enum class Quantifier : uint8_t { kOne, kOptional, kStar };
struct OperandKindInfo { const char* name; OperandCategory category; };
struct OperandSpec { uint16_t kind; Quantifier quantifier; };
struct EnumParams { uint16_t kind; uint32_t value; uint16_t first; uint16_t count; };
struct OpcodeInfo {
  uint16_t opcode;
  const char* name;
  bool has_type;
  bool has_result;
  uint16_t first_operand;
  uint16_t operand_count;
};
struct ExtInstInfo { uint16_t opcode; const char* name; uint16_t operand_count; };

}  // namespace mosaic::spirv_tables

namespace mosaic::spirv {

// nullptr when the opcode is not in the grammar.
const spirv_tables::OpcodeInfo* opcode_info(uint32_t opcode);
const char* opcode_name(uint32_t opcode);
const char* glsl_std450_name(uint32_t ext_opcode);

// Calls fn(word_index) for every operand word of `inst` (words[0] is the
// opcode/word-count word) that is an <id>, including the result type and
// result id. Returns false when the operands do not fit the grammar.
template <class Fn> bool for_each_id(std::span<const uint32_t> inst, Fn&& fn);
bool walk_ids(std::span<const uint32_t> inst, void (*fn)(void*, uint32_t), void* ctx);

}  // namespace mosaic::spirv

template <class Fn>
bool mosaic::spirv::for_each_id(std::span<const uint32_t> inst, Fn&& fn) {
  return walk_ids(inst, [](void* c, uint32_t w) { (*static_cast<Fn*>(c))(w); }, &fn);
}
