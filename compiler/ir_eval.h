// Semantics of the pure IR operations on one lane's 32-bit words. Shared by
// the interpreter (inside its lane loops) and by constant folding, so a folded
// constant has exactly the bits the interpreter would compute. SPIR-V leaves
// some results undefined (division by zero, out-of-range conversions, shifts
// >= 32); Mosaic defines them here so that no input can trap.
#pragma once
#include <atomic>
#include <cstdint>
#include <cstring>

#include "compiler/glsl_math.h"
#include "compiler/ir.h"

namespace mosaic::ir::eval {

using u32 = uint32_t;
inline float F(u32 a) { return math::as_float(a); }
inline u32 U(float f) { return math::as_bits(f); }
inline int32_t S(u32 a) { return static_cast<int32_t>(a); }
inline u32 B(bool b) { return b ? 1u : 0u; }

inline u32 sdiv(u32 a, u32 b) {
  if (b == 0) return 0;
  if (a == 0x80000000u && b == 0xffffffffu) return a;
  return static_cast<u32>(S(a) / S(b));
}
inline u32 srem(u32 a, u32 b) {
  if (b == 0 || (a == 0x80000000u && b == 0xffffffffu)) return 0;
  return static_cast<u32>(S(a) % S(b));
}
inline u32 smod(u32 a, u32 b) {  // sign of b
  u32 r = srem(a, b);
  if (r != 0 && ((r ^ b) & 0x80000000u)) r += b;
  return r;
}
inline u32 ftos(u32 a) {
  float f = F(a);
  if (math::is_nan(f)) return 0;
  if (f >= 2147483647.0f) return 0x7fffffffu;
  if (f <= -2147483648.0f) return 0x80000000u;
  return static_cast<u32>(static_cast<int32_t>(f));
}
inline u32 ftou(u32 a) {
  float f = F(a);
  if (!(f > 0.0f)) return 0;
  if (f >= 4294967295.0f) return 0xffffffffu;
  return static_cast<u32>(f);
}
inline u32 bitreverse(u32 v) {
  u32 r = 0;
  for (int i = 0; i < 32; ++i) r |= ((v >> i) & 1u) << (31 - i);
  return r;
}
inline u32 bfmask(u32 count) { return count >= 32 ? 0xffffffffu : ((1u << count) - 1u); }
inline u32 bfinsert(u32 base, u32 ins, u32 off, u32 cnt) {
  if (off >= 32 || cnt == 0) return base;
  u32 m = bfmask(cnt) << off;
  return (base & ~m) | ((ins << off) & m);
}
inline u32 bfuextract(u32 v, u32 off, u32 cnt) {
  if (off >= 32 || cnt == 0) return 0;
  return (v >> off) & bfmask(cnt);
}
inline u32 bfsextract(u32 v, u32 off, u32 cnt) {
  if (off >= 32 || cnt == 0) return 0;
  if (cnt > 32 - off) cnt = 32 - off;
  u32 x = (v >> off) & bfmask(cnt);
  u32 sign = 1u << (cnt - 1);
  return (x ^ sign) - sign;
}
inline u32 find_lsb(u32 v) { return v ? static_cast<u32>(__builtin_ctz(v)) : 0xffffffffu; }
inline u32 find_umsb(u32 v) { return v ? 31u - static_cast<u32>(__builtin_clz(v)) : 0xffffffffu; }
inline u32 find_smsb(u32 v) { return find_umsb(S(v) < 0 ? ~v : v); }
inline float fmin(float x, float y) { return y < x ? y : x; }
inline float fmax(float x, float y) { return x < y ? y : x; }
inline float fsign(float x) { return x > 0.0f ? 1.0f : (x < 0.0f ? -1.0f : x); }
inline float smoothstep(float e0, float e1, float x) {
  float t = fmin(fmax((x - e0) / (e1 - e0), 0.0f), 1.0f);
  return t * t * (3.0f - 2.0f * t);
}
inline u32 pack_half(u32 lo, u32 hi) { return u32(math::float_to_half(F(lo))) | (u32(math::float_to_half(F(hi))) << 16); }
inline u32 unpack_half(u32 v, u32 comp) { return U(math::half_to_float(static_cast<uint16_t>(v >> (16 * (comp & 1))))); }
inline u32 quantize_f16(u32 v) {
  float f = math::half_to_float(math::float_to_half(F(v)));
  if ((math::as_bits(f) & 0x7f800000u) == 0) f = math::as_float(math::as_bits(f) & 0x80000000u);  // denorm -> 0
  return U(f);
}
inline u32 pack_norm(float v, bool snorm, int bits) {
  float scale = static_cast<float>((1 << (snorm ? bits - 1 : bits)) - 1);
  float c = snorm ? fmin(fmax(v, -1.0f), 1.0f) : fmin(fmax(v, 0.0f), 1.0f);
  int32_t q = static_cast<int32_t>(math::round_even(c * scale));
  return static_cast<u32>(q) & ((1u << bits) - 1u);
}
inline u32 unpack_norm(u32 v, u32 comp, bool snorm, int bits) {
  u32 x = (v >> (comp * bits)) & ((1u << bits) - 1u);
  if (!snorm) return U(static_cast<float>(x) / static_cast<float>((1u << bits) - 1u));
  int32_t s = static_cast<int32_t>(x << (32 - bits)) >> (32 - bits);
  float scale = static_cast<float>((1 << (bits - 1)) - 1);
  return U(fmax(static_cast<float>(s) / scale, -1.0f));
}
// 64-bit integers as (lo, hi) words; out-of-range cases defined as for 32 bits.
using u64 = uint64_t;
inline u64 W64(u32 lo, u32 hi) { return u64(lo) | (u64(hi) << 32); }
inline int64_t S64(u32 lo, u32 hi) { return static_cast<int64_t>(W64(lo, hi)); }
inline u64 sdiv64(u64 a, u64 b) {
  if (b == 0) return 0;
  if (a == (u64(1) << 63) && b == ~u64(0)) return a;
  return static_cast<u64>(static_cast<int64_t>(a) / static_cast<int64_t>(b));
}
inline u64 srem64(u64 a, u64 b) {
  if (b == 0 || (a == (u64(1) << 63) && b == ~u64(0))) return 0;
  return static_cast<u64>(static_cast<int64_t>(a) % static_cast<int64_t>(b));
}
inline u64 smod64(u64 a, u64 b) {  // sign of b
  u64 r = srem64(a, b);
  if (r != 0 && ((r ^ b) >> 63)) r += b;
  return r;
}
inline u64 ftou64(u32 a) {
  float f = F(a);
  if (!(f > 0.0f)) return 0;
  if (f >= 18446744073709551616.0f) return ~u64(0);
  return static_cast<u64>(f);
}
inline u64 ftos64(u32 a) {
  float f = F(a);
  if (math::is_nan(f)) return 0;
  if (f >= 9223372036854775808.0f) return (u64(1) << 63) - 1;
  if (f <= -9223372036854775808.0f) return u64(1) << 63;
  return static_cast<u64>(static_cast<int64_t>(f));
}
inline u32 lo32(u64 v) { return static_cast<u32>(v); }
inline u32 hi32(u64 v) { return static_cast<u32>(v >> 32); }

inline bool unord(float a, float b) { return math::is_nan(a) || math::is_nan(b); }

// One function per pure op, all with the same signature; arity says how many
// operands are meaningful.
#define E(name) inline u32 ev_##name([[maybe_unused]] u32 a, [[maybe_unused]] u32 b, [[maybe_unused]] u32 c, [[maybe_unused]] u32 d)
E(Copy) { return a; }
E(Select) { return a ? b : c; }
E(IAdd) { return a + b; }
E(ISub) { return a - b; }
E(IMul) { return a * b; }
E(SDiv) { return sdiv(a, b); }
E(UDiv) { return b ? a / b : 0; }
E(SRem) { return srem(a, b); }
E(SMod) { return smod(a, b); }
E(UMod) { return b ? a % b : 0; }
E(SNegate) { return 0u - a; }
E(Not) { return ~a; }
E(BitAnd) { return a & b; }
E(BitOr) { return a | b; }
E(BitXor) { return a ^ b; }
E(Shl) { return b < 32 ? a << b : 0; }
E(ShrL) { return b < 32 ? a >> b : 0; }
E(ShrA) { return static_cast<u32>(S(a) >> (b < 32 ? b : 31)); }
E(UMulHi) { return static_cast<u32>((uint64_t(a) * uint64_t(b)) >> 32); }
E(SMulHi) { return static_cast<u32>(static_cast<uint64_t>(int64_t(S(a)) * int64_t(S(b))) >> 32); }
E(UAddCarry) { return B(a + b < a); }
E(USubBorrow) { return B(a < b); }
E(BitReverse) { return bitreverse(a); }
E(BitCount) { return static_cast<u32>(__builtin_popcount(a)); }
E(BfInsert) { return bfinsert(a, b, c, d); }
E(BfSExtract) { return bfsextract(a, b, c); }
E(BfUExtract) { return bfuextract(a, b, c); }
E(FindILsb) { return find_lsb(a); }
E(FindSMsb) { return find_smsb(a); }
E(FindUMsb) { return find_umsb(a); }
E(IEq) { return B(a == b); }
E(INe) { return B(a != b); }
E(SLt) { return B(S(a) < S(b)); }
E(SLe) { return B(S(a) <= S(b)); }
E(SGt) { return B(S(a) > S(b)); }
E(SGe) { return B(S(a) >= S(b)); }
E(ULt) { return B(a < b); }
E(ULe) { return B(a <= b); }
E(UGt) { return B(a > b); }
E(UGe) { return B(a >= b); }
E(SAbs) { return S(a) < 0 ? 0u - a : a; }
E(SSign) { return S(a) > 0 ? 1u : (S(a) < 0 ? 0xffffffffu : 0u); }
E(SMin) { return S(b) < S(a) ? b : a; }
E(SMax) { return S(a) < S(b) ? b : a; }
E(UMin) { return b < a ? b : a; }
E(UMax) { return a < b ? b : a; }
E(SClamp) { return ev_SMin(ev_SMax(a, b, 0, 0), c, 0, 0); }
E(UClamp) { return ev_UMin(ev_UMax(a, b, 0, 0), c, 0, 0); }
// A NaN result is the canonical quiet NaN: with two NaN operands IEEE 754
// leaves the payload open and compilers may commute the operands, so the
// backends could disagree on bits that floatBitsToInt makes visible.
inline uint32_t canonical_nan(uint32_t r) { return (r & 0x7fffffffu) > 0x7f800000u ? 0x7fc00000u : r; }
E(FAdd) { return canonical_nan(U(F(a) + F(b))); }
E(FSub) { return canonical_nan(U(F(a) - F(b))); }
E(FMul) { return canonical_nan(U(F(a) * F(b))); }
E(FDiv) { return canonical_nan(U(F(a) / F(b))); }
E(FRem) { return U(math::frem(F(a), F(b))); }
E(FMod) { return U(math::fmod_glsl(F(a), F(b))); }
E(FNegate) { return a ^ 0x80000000u; }
E(FOrdEq) { return B(F(a) == F(b)); }
E(FOrdNe) { return B(!unord(F(a), F(b)) && F(a) != F(b)); }
E(FOrdLt) { return B(F(a) < F(b)); }
E(FOrdLe) { return B(F(a) <= F(b)); }
E(FOrdGt) { return B(F(a) > F(b)); }
E(FOrdGe) { return B(F(a) >= F(b)); }
E(FUnordEq) { return B(unord(F(a), F(b)) || F(a) == F(b)); }
E(FUnordNe) { return B(F(a) != F(b)); }
E(FUnordLt) { return B(unord(F(a), F(b)) || F(a) < F(b)); }
E(FUnordLe) { return B(unord(F(a), F(b)) || F(a) <= F(b)); }
E(FUnordGt) { return B(unord(F(a), F(b)) || F(a) > F(b)); }
E(FUnordGe) { return B(unord(F(a), F(b)) || F(a) >= F(b)); }
E(IsNan) { return B(math::is_nan(F(a))); }
E(IsInf) { return B(math::is_inf(F(a))); }
E(FToS) { return ftos(a); }
E(FToU) { return ftou(a); }
E(SToF) { return U(static_cast<float>(S(a))); }
E(UToF) { return U(static_cast<float>(a)); }
E(QuantizeF16) { return quantize_f16(a); }
E(LNot) { return B(!a); }
E(LAnd) { return B(a && b); }
E(LOr) { return B(a || b); }
E(LEq) { return B((a != 0) == (b != 0)); }
E(LNe) { return B((a != 0) != (b != 0)); }
E(FAbs) { return a & 0x7fffffffu; }
E(FSign) { return U(fsign(F(a))); }
// Rounding, square roots and the transcendentals give the canonical NaN, like
// arithmetic: the JIT inlines them (LLVM intrinsics, compiler/lane_math.h as
// vector code), and LLVM does not promise NaN payloads.
E(Floor) { return canonical_nan(U(math::floor(F(a)))); }
E(Ceil) { return canonical_nan(U(math::ceil(F(a)))); }
E(Trunc) { return canonical_nan(U(math::trunc(F(a)))); }
E(Round) { return canonical_nan(U(math::round_away(F(a)))); }
E(RoundEven) { return canonical_nan(U(math::round_even(F(a)))); }
E(Fract) { return canonical_nan(U(math::fract(F(a)))); }
E(FMin) { return U(fmin(F(a), F(b))); }
E(FMax) { return U(fmax(F(a), F(b))); }
E(FClamp) { return U(fmin(fmax(F(a), F(b)), F(c))); }
E(FMix) { return canonical_nan(U(F(a) * (1.0f - F(c)) + F(b) * F(c))); }
E(Step) { return U(F(b) < F(a) ? 0.0f : 1.0f); }  // step(edge=a, x=b)
E(SmoothStep) { return U(smoothstep(F(a), F(b), F(c))); }
E(Fma) { return canonical_nan(U(F(a) * F(b) + F(c))); }  // never fused: same bits with or without FMA hardware
E(Sqrt) { return canonical_nan(U(math::sqrt(F(a)))); }
E(InverseSqrt) { return canonical_nan(U(math::inverse_sqrt(F(a)))); }
E(Exp) { return canonical_nan(U(math::exp(F(a)))); }
E(Exp2) { return canonical_nan(U(math::exp2(F(a)))); }
E(Log) { return canonical_nan(U(math::log(F(a)))); }
E(Log2) { return canonical_nan(U(math::log2(F(a)))); }
E(Pow) { return canonical_nan(U(math::pow(F(a), F(b)))); }
E(Sin) { return canonical_nan(U(math::sin(F(a)))); }
E(Cos) { return canonical_nan(U(math::cos(F(a)))); }
E(Tan) { return canonical_nan(U(math::tan(F(a)))); }
E(Asin) { return canonical_nan(U(math::asin(F(a)))); }
E(Acos) { return canonical_nan(U(math::acos(F(a)))); }
E(Atan) { return canonical_nan(U(math::atan(F(a)))); }
E(Atan2) { return canonical_nan(U(math::atan2(F(a), F(b)))); }
E(Sinh) { return canonical_nan(U(math::sinh(F(a)))); }
E(Cosh) { return canonical_nan(U(math::cosh(F(a)))); }
E(Tanh) { return canonical_nan(U(math::tanh(F(a)))); }
E(Asinh) { return canonical_nan(U(math::asinh(F(a)))); }
E(Acosh) { return canonical_nan(U(math::acosh(F(a)))); }
E(Atanh) { return canonical_nan(U(math::atanh(F(a)))); }
E(Ldexp) { return U(math::ldexp(F(a), S(b))); }
E(FrexpMant) { return U(math::frexp_mantissa(F(a))); }
E(FrexpExp) { return static_cast<u32>(math::frexp_exponent(F(a))); }
E(PackHalf2x16) { return pack_half(a, b); }
E(UnpackHalf2x16) { return unpack_half(a, b); }
E(PackSnorm2x16) { return pack_norm(F(a), true, 16) | (pack_norm(F(b), true, 16) << 16); }
E(PackUnorm2x16) { return pack_norm(F(a), false, 16) | (pack_norm(F(b), false, 16) << 16); }
E(UnpackSnorm2x16) { return unpack_norm(a, b & 1, true, 16); }
E(UnpackUnorm2x16) { return unpack_norm(a, b & 1, false, 16); }
E(PackSnorm4x8) {
  return pack_norm(F(a), true, 8) | (pack_norm(F(b), true, 8) << 8) | (pack_norm(F(c), true, 8) << 16) | (pack_norm(F(d), true, 8) << 24);
}
E(PackUnorm4x8) {
  return pack_norm(F(a), false, 8) | (pack_norm(F(b), false, 8) << 8) | (pack_norm(F(c), false, 8) << 16) | (pack_norm(F(d), false, 8) << 24);
}
E(UnpackSnorm4x8) { return unpack_norm(a, b & 3, true, 8); }
E(UnpackUnorm4x8) { return unpack_norm(a, b & 3, false, 8); }
E(UDiv64Lo) { u64 y = W64(c, d); return y ? lo32(W64(a, b) / y) : 0; }
E(UDiv64Hi) { u64 y = W64(c, d); return y ? hi32(W64(a, b) / y) : 0; }
E(SDiv64Lo) { return lo32(sdiv64(W64(a, b), W64(c, d))); }
E(SDiv64Hi) { return hi32(sdiv64(W64(a, b), W64(c, d))); }
E(UMod64Lo) { u64 y = W64(c, d); return y ? lo32(W64(a, b) % y) : 0; }
E(UMod64Hi) { u64 y = W64(c, d); return y ? hi32(W64(a, b) % y) : 0; }
E(SRem64Lo) { return lo32(srem64(W64(a, b), W64(c, d))); }
E(SRem64Hi) { return hi32(srem64(W64(a, b), W64(c, d))); }
E(SMod64Lo) { return lo32(smod64(W64(a, b), W64(c, d))); }
E(SMod64Hi) { return hi32(smod64(W64(a, b), W64(c, d))); }
E(U64ToF) { return U(static_cast<float>(W64(a, b))); }  // round to nearest even (the C++ conversion)
E(S64ToF) { return U(static_cast<float>(S64(a, b))); }
E(FToU64Lo) { return lo32(ftou64(a)); }
E(FToU64Hi) { return hi32(ftou64(a)); }
E(FToS64Lo) { return lo32(ftos64(a)); }
E(FToS64Hi) { return hi32(ftos64(a)); }
// float16 arithmetic: float32 results rounded to half (NaN canonical as for float32).
E(RoundF16) { return canonical_nan(U(math::half_to_float(math::float_to_half(F(a))))); }
#undef E
}  // namespace mosaic::ir::eval

#include "compiler/ir_eval_f64.h"

namespace mosaic::ir::eval {

// Scalar evaluation for folding.
inline u32 pure(Op op, u32 a, u32 b, u32 c, u32 d) {
  switch (op) {
#define MOSAIC_X(n, ar) case Op::k##n: return ev_##n(a, b, c, d);
    MOSAIC_IR_PURE_OPS(MOSAIC_X)
#undef MOSAIC_X
    default: return 0;
  }
}

// Atomic*: the new value from the old one, the operand `v` and the comparator.
inline u32 atomic_apply(Op op, u32 old, u32 v, u32 cmp) {
  switch (op) {
    case Op::kAtomicAdd: return old + v;
    case Op::kAtomicSub: return old - v;
    case Op::kAtomicSMin: return S(v) < S(old) ? v : old;
    case Op::kAtomicSMax: return S(v) > S(old) ? v : old;
    case Op::kAtomicUMin: return v < old ? v : old;
    case Op::kAtomicUMax: return v > old ? v : old;
    case Op::kAtomicAnd: return old & v;
    case Op::kAtomicOr: return old | v;
    case Op::kAtomicXor: return old ^ v;
    case Op::kAtomicExchange: return v;
    case Op::kAtomicCompareExchange: return old == cmp ? v : old;
    default: return old;
  }
}

// An atomic on a 4-byte-aligned buffer word; returns the old value.
// Workgroups of one dispatch run on several workers at once, so a
// read-modify-write of buffer memory is a real atomic. It is sequentially
// consistent: with a workgroup's instructions executed in program order by
// one worker, this is what meets the Vulkan memory model at every scope
// (availability, visibility, release/acquire): a seq_cst RMW orders the plain
// accesses around it as a release and an acquire. Every backend uses it.
inline u32 atomic_buffer_word(Op op, u32* word, u32 v, u32 cmp) {
  std::atomic_ref<u32> cell(*word);
  u32 old = cell.load();
  while (!cell.compare_exchange_weak(old, atomic_apply(op, old, v, cmp))) {
  }
  return old;
}

// Load, Store or Atomic* on an in-range buffer word at `at` (bounds and
// helper-lane checks done by the caller); sets `d` to the loaded or old value
// (not for Store). Storage-buffer atomics on aligned words are real atomics.
inline void buffer_word(Op op, Space space, uint8_t* at, u32 v, u32 cmp, u32& d) {
  if (op != Op::kLoad && op != Op::kStore && (space == Space::kStorageBuffer || space == Space::kPhysical) && (reinterpret_cast<uintptr_t>(at) & 3) == 0) {
    d = atomic_buffer_word(op, reinterpret_cast<u32*>(at), v, cmp);
    return;
  }
  u32 cur;
  std::memcpy(&cur, at, 4);
  if (op == Op::kLoad) {
    d = cur;
    return;
  }
  const u32 nv = op == Op::kStore ? v : atomic_apply(op, cur, v, cmp);
  std::memcpy(at, &nv, 4);
  if (op != Op::kStore) d = cur;
}

// Load8/16 or Store8/16 on in-range bytes at `at`: exactly access_bytes(op)
// bytes are read or written (neighbouring bytes are never rewritten, so lanes
// and threads storing adjacent bytes do not race); loads zero-extend.
inline void buffer_narrow(Op op, uint8_t* at, u32 v, u32& d) {
  const u32 n = access_bytes(op);
  if (is_load(op)) {
    uint16_t h = 0;
    if (n == 1) d = at[0];
    else { std::memcpy(&h, at, 2); d = h; }
    return;
  }
  if (n == 1) at[0] = static_cast<uint8_t>(v);
  else { uint16_t h = static_cast<uint16_t>(v); std::memcpy(at, &h, 2); }
}

// A physical access's address: the pointer's words plus the signed static offset.
inline u64 physical_address(u32 lo, u32 hi, u32 imm) { return W64(lo, hi) + static_cast<u64>(int64_t(S(imm))); }

// The word at a PhysicalStorageBuffer address, or nullptr when [addr, addr + 4)
// is not inside one of the device's device-address buffers (res.address_ranges,
// sorted by begin and disjoint): such loads give 0 and stores are dropped, so a
// bogus address never touches memory. One binary search per lane and access.
inline uint8_t* physical_word(const abi::Resources& res, u64 addr, u32 bytes = 4) {
  const abi::AddressRange* r = res.address_ranges;
  uint32_t lo = 0, hi = res.address_range_count;  // first range with begin > addr
  while (lo < hi) {
    uint32_t mid = (lo + hi) / 2;
    if (r[mid].begin <= addr) lo = mid + 1;
    else hi = mid;
  }
  if (lo == 0 || addr > ~u64(0) - bytes) return nullptr;
  const abi::AddressRange& in = r[lo - 1];
  return addr + bytes <= in.end ? reinterpret_cast<uint8_t*>(static_cast<uintptr_t>(addr)) : nullptr;
}

}  // namespace mosaic::ir::eval
