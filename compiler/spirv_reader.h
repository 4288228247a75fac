// SPIR-V reader: validation (SPIRV-Tools, Vulkan 1.3 environment),
// specialization and the spirv-opt legalisation/simplification pipeline, and
// a parsed instruction list with id -> definition lookup for lowering.
#pragma once
#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "compiler/status.h"

namespace mosaic::spirv {

struct Instruction {
  uint32_t offset = 0;  // word index of the opcode word in SpirvModule::words
  uint16_t opcode = 0;
  uint16_t word_count = 0;
  uint32_t result_id = 0;    // 0 when none
  uint32_t result_type = 0;  // 0 when none
};

struct SpirvModule {
  std::vector<uint32_t> words;
  std::vector<Instruction> insts;
  std::vector<int32_t> def;  // id -> index into insts, -1 when undefined
  uint32_t bound = 0;

  // Operand word `i` (0 = first word after the opcode word) of instruction `n`.
  uint32_t operand(const Instruction& in, uint32_t i) const { return words[in.offset + 1 + i]; }
  uint32_t operand_count(const Instruction& in) const { return in.word_count - 1u; }
  std::span<const uint32_t> inst_words(const Instruction& in) const { return {words.data() + in.offset, in.word_count}; }
  const Instruction* def_of(uint32_t id) const {
    return id < def.size() && def[id] >= 0 ? &insts[static_cast<size_t>(def[id])] : nullptr;
  }
  // Reads a literal string starting at operand `i`; `next` receives the operand after it.
  std::string string_at(const Instruction& in, uint32_t i, uint32_t* next = nullptr) const;
};

// Rejects anything the Vulkan 1.3 validator rejects (and malformed headers).
Status validate(std::span<const uint32_t> words);

// Applies specialization constants (SpecId -> value bits, 1 word for 32-bit
// types) and runs spirv-opt: always spec-constant freezing, merge-return,
// exhaustive inlining (the IR has no calls); with `optimize` also SSA
// rewriting, constant propagation and dead-code elimination.
Status prepare(std::span<const uint32_t> words, const std::map<uint32_t, std::vector<uint32_t>>& spec_constants,
               bool optimize, std::vector<uint32_t>& out);

// Splits a (validated) binary into instructions and indexes definitions.
Status parse(std::vector<uint32_t> words, SpirvModule& out);

}  // namespace mosaic::spirv
