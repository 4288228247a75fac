// The JIT's inlined math (compiler/lane_math.h instantiated as vector code,
// LLVM rounding and square-root intrinsics) against the interpreter's scalar
// instantiation, bit for bit, on special values, every binade and the ranges
// shaders use, at SIMD widths 8 and 16. NaN results must be the canonical NaN
// on both (ir_eval.h), so the comparison is exact with no NaN exception.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "compiler/glsl_math.h"
#include "compiler/interp.h"
#include "compiler/jit/jit.h"

namespace mosaic::test {
namespace {
using namespace ir;

constexpr uint32_t kLanes = 256;  // invocations per run: 32 SIMD groups of 8, 16 of 16
const Op kOps[] = {Op::kExp,   Op::kExp2,  Op::kLog,  Op::kLog2,  Op::kPow,   Op::kSin,   Op::kCos,
                   Op::kTan,   Op::kAsin,  Op::kAcos, Op::kAtan,  Op::kAtan2, Op::kSinh,  Op::kCosh,
                   Op::kTanh,  Op::kAsinh, Op::kAcosh, Op::kAtanh, Op::kFloor, Op::kCeil, Op::kTrunc,
                   Op::kRound, Op::kRoundEven, Op::kFract, Op::kSqrt, Op::kInverseSqrt};
constexpr uint32_t kOpCount = sizeof(kOps) / sizeof(kOps[0]);

Reg constant(Program& p, uint32_t v) {
  Reg r = p.new_reg(Type::kI32);
  p.regs[r].is_const = true;
  p.regs[r].value = v;
  return r;
}
Reg emit(Program& p, Op o, Reg a, Reg b = kNoReg) {
  Inst in;
  in.op = o;
  in.dst = p.new_reg(Type::kI32);
  in.src[0] = a;
  in.src[1] = b;
  p.body.push_back(Stmt{static_cast<uint32_t>(p.insts.size()), 0});
  p.insts.push_back(in);
  return in.dst;
}

// out[op * kLanes + i] = op(x[i], y[i]) with x = in[i], y = in[kLanes + i].
Program math_program() {
  Program p;
  p.stage = abi::Stage::kCompute;
  p.entry_name = "math";
  p.local_size[0] = kLanes;
  p.has_side_effects = true;
  Binding in, out;
  in.space = out.space = Space::kStorageBuffer;
  out.binding = 1;
  out.written = true;
  p.bindings = {in, out};
  Inst bi;
  bi.op = Op::kBuiltin;
  bi.imm = static_cast<uint32_t>(Builtin::kGlobalInvocationId);
  bi.dst = p.new_reg(Type::kI32);
  p.body.push_back(Stmt{0, 0});
  p.insts.push_back(bi);
  Reg offset = emit(p, Op::kShl, bi.dst, constant(p, 2));
  Reg xy[2];
  for (int k = 0; k < 2; ++k) {
    Inst ld;
    ld.op = Op::kLoad;
    ld.space = Space::kStorageBuffer;
    ld.src[0] = k ? emit(p, Op::kIAdd, offset, constant(p, kLanes * 4)) : offset;
    ld.dst = p.new_reg(Type::kI32);
    p.body.push_back(Stmt{static_cast<uint32_t>(p.insts.size()), 0});
    p.insts.push_back(ld);
    xy[k] = ld.dst;
  }
  for (uint32_t o = 0; o < kOpCount; ++o) {
    Reg r = emit(p, kOps[o], xy[0], op_arity(kOps[o]) > 1 ? xy[1] : kNoReg);
    Inst st;
    st.op = Op::kStore;
    st.space = Space::kStorageBuffer;
    st.imm = 1;
    st.src[0] = offset;
    st.imm2 = o * kLanes * 4;
    st.src[2] = r;
    p.body.push_back(Stmt{static_cast<uint32_t>(p.insts.size()), 0});
    p.insts.push_back(st);
  }
  return p;
}

// Inputs of batch `b`: special values, then every binade of both signs, then
// the ranges GLSL programs use, then random bit patterns.
std::vector<uint32_t> inputs(uint32_t batch) {
  std::mt19937 rng(batch * 7919u + 1);
  std::vector<uint32_t> w(2 * kLanes);
  const float special[] = {0.0f,   -0.0f,  1.0f,    -1.0f, 0.5f,    -0.5f,   INFINITY, -INFINITY, NAN,   -NAN,
                           88.8f,  88.9f,  -104.0f, -104.1f, 128.0f, -150.0f, -150.5f, 1.0e9f,  1.5e9f, -1.0e9f,
                           1e-45f, -1e-45f, 1.17e-38f, 3.4e38f, 2.414213562373095f, 0.4142135623730950f,
                           1.41421356f, 1.5707963f, 3.1415927f, 10.0f, 10.5f, -10.5f};
  for (uint32_t i = 0; i < 2 * kLanes; ++i) {
    float f;
    const uint32_t kind = batch == 0 ? 0 : (batch + i) % 4;
    if (kind == 0) {
      f = special[(i * 5 + i / 32) % (sizeof(special) / sizeof(special[0]))];
    } else if (kind == 1) {  // any binade, any mantissa
      f = math::as_float((rng() & 0x807fffffu) | ((rng() % 254 + 1) << 23));
    } else if (kind == 2) {  // shader ranges
      f = float(int32_t(rng() % 40001) - 20000) / 1000.0f;
    } else {
      f = math::as_float(rng());
    }
    std::memcpy(&w[i], &f, 4);
  }
  return w;
}

struct Buffers {
  std::vector<uint32_t> in, out;
  abi::Descriptor d[2];
  abi::DescriptorBinding b[2];
  abi::DescriptorSet set;
  abi::Resources res;
  explicit Buffers(std::vector<uint32_t> words) : in(std::move(words)), out(size_t(kOpCount) * kLanes, 0xdeadbeefu) {
    d[0].buffer = {reinterpret_cast<uint8_t*>(in.data()), in.size() * 4};
    d[1].buffer = {reinterpret_cast<uint8_t*>(out.data()), out.size() * 4};
    b[0] = {&d[0], 1};
    b[1] = {&d[1], 1};
    set = {b, 2};
    res.sets = &set;
    res.set_count = 1;
  }
};

TEST(JitMath, InlinedMathMatchesTheInterpreterBitForBit) {
  const Program p = math_program();
  ASSERT_EQ(verify(p), "");
  for (uint32_t width : {8u, 16u}) {
    std::shared_ptr<const jit::Code> code;
    ASSERT_TRUE(jit::compile(p, width, code).is_ok());
    for (uint32_t batch = 0; batch < 24; ++batch) {
      Buffers ref(inputs(batch)), got(inputs(batch));
      abi::ComputeWorkgroup wg;
      ASSERT_TRUE(interp::run_workgroup(p, 8, ref.res, wg).is_ok());
      ASSERT_TRUE(jit::run_workgroup(*code, p, got.res, wg, uint64_t(1) << 30).is_ok());
      for (uint32_t o = 0; o < kOpCount; ++o)
        for (uint32_t i = 0; i < kLanes; ++i) {
          const uint32_t r = ref.out[o * kLanes + i], g = got.out[o * kLanes + i];
          ASSERT_EQ(r, g) << "op " << op_name(kOps[o]) << " W=" << width << " x=" << std::hexfloat
                          << math::as_float(ref.in[i]) << " y=" << math::as_float(ref.in[kLanes + i]);
          if ((r & 0x7fffffffu) > 0x7f800000u) {
            ASSERT_EQ(r, 0x7fc00000u) << "NaN results are canonical";
          }
        }
    }
  }
}

// The interpreter's values are the library's (glsl_math.h): a few exact and
// accurate expectations, so a shared mistake in both backends shows too.
TEST(JitMath, ValuesAreAccurate) {
  Buffers ref(inputs(2));
  abi::ComputeWorkgroup wg;
  ASSERT_TRUE(interp::run_workgroup(math_program(), 8, ref.res, wg).is_ok());
  auto at = [&](Op o, uint32_t i) {
    for (uint32_t k = 0; k < kOpCount; ++k)
      if (kOps[k] == o) return math::as_float(ref.out[k * kLanes + i]);
    return NAN;
  };
  for (uint32_t i = 0; i < kLanes; ++i) {
    const double x = math::as_float(ref.in[i]);
    if (!(std::fabs(x) <= 3.14159265)) continue;
    EXPECT_NEAR(at(Op::kSin, i), std::sin(x), 1.0 / 2048) << x;  // the spec's 2^-11 absolute
    EXPECT_NEAR(at(Op::kCos, i), std::cos(x), 1.0 / 2048) << x;
    EXPECT_NEAR(at(Op::kExp, i), std::exp(x), std::exp(x) * 1e-6) << x;
    EXPECT_EQ(at(Op::kFloor, i), std::floor(float(x))) << x;
    if (x >= 0) {
      EXPECT_EQ(at(Op::kSqrt, i), std::sqrt(float(x))) << x;
    }
  }
}

}  // namespace
}  // namespace mosaic::test
