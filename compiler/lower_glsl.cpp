// Lowering of GLSL.std.450 extended instructions and of the vector/matrix
// products. Geometric functions expand into scalar IR in a fixed order
// (dot = ((x0*y0 + x1*y1) + x2*y2) + ...), so every backend gets the same bits.
#include <spirv/unified1/GLSL.std.450.h>

#include <spirv/unified1/spirv.hpp11>

#include "compiler/glsl_math.h"
#include "compiler/lower.h"

namespace mosaic::lower {
using spv::Op;
using ir::Type;

namespace {

struct F {
  Ctx& c;
  Reg add(Reg a, Reg b) { return c.emit(ir::Op::kFAdd, Type::kF32, a, b); }
  Reg sub(Reg a, Reg b) { return c.emit(ir::Op::kFSub, Type::kF32, a, b); }
  Reg mul(Reg a, Reg b) { return c.emit(ir::Op::kFMul, Type::kF32, a, b); }
  Reg div(Reg a, Reg b) { return c.emit(ir::Op::kFDiv, Type::kF32, a, b); }
  Reg k(float v) { return c.konst(Type::kF32, math::as_bits(v)); }
  Reg dot(const std::vector<Reg>& a, const std::vector<Reg>& b) {
    Reg r = mul(a[0], b[0]);
    for (size_t i = 1; i < a.size() && i < b.size(); ++i) r = add(r, mul(a[i], b[i]));
    return r;
  }
  // Determinant of the n x n matrix m[col][row] by Laplace expansion along column 0.
  Reg det(const std::vector<std::vector<Reg>>& m) {
    size_t n = m.size();
    if (n == 1) return m[0][0];
    if (n == 2) return sub(mul(m[0][0], m[1][1]), mul(m[1][0], m[0][1]));
    Reg r = ir::kNoReg;
    for (size_t row = 0; row < n; ++row) {
      Reg term = mul(m[0][row], det(minor(m, 0, row)));
      if (r == ir::kNoReg) r = term;
      else r = (row & 1) ? sub(r, term) : add(r, term);
    }
    return r;
  }
  static std::vector<std::vector<Reg>> minor(const std::vector<std::vector<Reg>>& m, size_t col, size_t row) {
    std::vector<std::vector<Reg>> out;
    for (size_t cc = 0; cc < m.size(); ++cc) {
      if (cc == col) continue;
      std::vector<Reg> column;
      for (size_t r = 0; r < m.size(); ++r)
        if (r != row) column.push_back(m[cc][r]);
      out.push_back(column);
    }
    return out;
  }
};

std::vector<std::vector<Reg>> columns(const std::vector<Reg>& flat, uint32_t cols) {
  std::vector<std::vector<Reg>> m(cols);
  uint32_t rows = cols ? static_cast<uint32_t>(flat.size()) / cols : 0;
  for (uint32_t cc = 0; cc < cols; ++cc)
    for (uint32_t r = 0; r < rows; ++r) m[cc].push_back(flat[cc * rows + r]);
  return m;
}

ir::Op glsl_simple(uint32_t e, Type t) {
  switch (e) {
    case GLSLstd450Round: return ir::Op::kRound;
    case GLSLstd450RoundEven: return ir::Op::kRoundEven;
    case GLSLstd450Trunc: return ir::Op::kTrunc;
    case GLSLstd450FAbs: return ir::Op::kFAbs;
    case GLSLstd450SAbs: return ir::Op::kSAbs;
    case GLSLstd450FSign: return ir::Op::kFSign;
    case GLSLstd450SSign: return ir::Op::kSSign;
    case GLSLstd450Floor: return ir::Op::kFloor;
    case GLSLstd450Ceil: return ir::Op::kCeil;
    case GLSLstd450Fract: return ir::Op::kFract;
    case GLSLstd450Sin: return ir::Op::kSin;
    case GLSLstd450Cos: return ir::Op::kCos;
    case GLSLstd450Tan: return ir::Op::kTan;
    case GLSLstd450Asin: return ir::Op::kAsin;
    case GLSLstd450Acos: return ir::Op::kAcos;
    case GLSLstd450Atan: return ir::Op::kAtan;
    case GLSLstd450Sinh: return ir::Op::kSinh;
    case GLSLstd450Cosh: return ir::Op::kCosh;
    case GLSLstd450Tanh: return ir::Op::kTanh;
    case GLSLstd450Asinh: return ir::Op::kAsinh;
    case GLSLstd450Acosh: return ir::Op::kAcosh;
    case GLSLstd450Atanh: return ir::Op::kAtanh;
    case GLSLstd450Atan2: return ir::Op::kAtan2;
    case GLSLstd450Pow: return ir::Op::kPow;
    case GLSLstd450Exp: return ir::Op::kExp;
    case GLSLstd450Log: return ir::Op::kLog;
    case GLSLstd450Exp2: return ir::Op::kExp2;
    case GLSLstd450Log2: return ir::Op::kLog2;
    case GLSLstd450Sqrt: return ir::Op::kSqrt;
    case GLSLstd450InverseSqrt: return ir::Op::kInverseSqrt;
    case GLSLstd450FMin: case GLSLstd450NMin: return ir::Op::kFMin;
    case GLSLstd450FMax: case GLSLstd450NMax: return ir::Op::kFMax;
    case GLSLstd450UMin: return ir::Op::kUMin;
    case GLSLstd450SMin: return ir::Op::kSMin;
    case GLSLstd450UMax: return ir::Op::kUMax;
    case GLSLstd450SMax: return ir::Op::kSMax;
    case GLSLstd450FClamp: case GLSLstd450NClamp: return ir::Op::kFClamp;
    case GLSLstd450UClamp: return ir::Op::kUClamp;
    case GLSLstd450SClamp: return ir::Op::kSClamp;
    case GLSLstd450FMix: return ir::Op::kFMix;
    case GLSLstd450IMix: return t == Type::kF32 ? ir::Op::kFMix : ir::Op::kCount_;
    case GLSLstd450Step: return ir::Op::kStep;
    case GLSLstd450SmoothStep: return ir::Op::kSmoothStep;
    case GLSLstd450Fma: return ir::Op::kFma;
    case GLSLstd450Ldexp: return ir::Op::kLdexp;
    case GLSLstd450FindILsb: return ir::Op::kFindILsb;
    case GLSLstd450FindSMsb: return ir::Op::kFindSMsb;
    case GLSLstd450FindUMsb: return ir::Op::kFindUMsb;
    default: return ir::Op::kCount_;
  }
}

void store_to(Ctx& c, uint32_t ptr_id, const std::vector<Reg>& v);

}  // namespace

bool lower_glsl_inst(Ctx& c, const spirv::Instruction& in) {
  if (static_cast<Op>(in.opcode) != Op::OpExtInst) return false;
  if (c.m.operand(in, 2) != c.glsl_set) { c.unsupported("extended instruction set"); return true; }
  uint32_t e = c.m.operand(in, 3);
  uint32_t nargs = c.m.operand_count(in) - 4;
  std::vector<std::vector<Reg>> a;
  for (uint32_t i = 0; i < nargs; ++i) {
    uint32_t id = c.m.operand(in, 4 + i);
    if (c.ptrs.count(id)) a.emplace_back();
    else a.push_back(c.val(id));
  }
  if (c.failed()) return true;
  std::vector<Type> rt = flat_types(c, in.result_type);
  F f{c};
  std::vector<Reg> out;
  ir::Op simple = glsl_simple(e, rt.empty() ? Type::kF32 : rt[0]);
  if (simple != ir::Op::kCount_) {
    for (size_t k = 0; k < rt.size(); ++k) {
      Reg r[4] = {ir::kNoReg, ir::kNoReg, ir::kNoReg, ir::kNoReg};
      for (uint32_t i = 0; i < nargs && i < 4; ++i) {
        if (a[i].empty()) { c.fail(StatusCode::kInvalidSpirv, "bad GLSL.std.450 operand"); return true; }
        r[i] = a[i].size() == 1 ? a[i][0] : a[i][k < a[i].size() ? k : 0];
      }
      out.push_back(c.emit(simple, rt[k], r[0], r[1], r[2], r[3]));
    }
    c.vals[in.result_id] = std::move(out);
    return true;
  }
  auto need = [&](uint32_t n) {
    for (uint32_t i = 0; i < n; ++i)
      if (i >= a.size() || a[i].empty()) { c.fail(StatusCode::kInvalidSpirv, "bad GLSL.std.450 operands"); return false; }
    return true;
  };
  switch (e) {
    case GLSLstd450Radians:
    case GLSLstd450Degrees: {
      if (!need(1)) return true;
      Reg k = f.k(e == GLSLstd450Radians ? 0.017453292519943295f : 57.29577951308232f);
      for (Reg x : a[0]) out.push_back(f.mul(x, k));
      break;
    }
    case GLSLstd450Length:
      if (!need(1)) return true;
      out = {a[0].size() == 1 ? c.emit(ir::Op::kFAbs, Type::kF32, a[0][0]) : c.emit(ir::Op::kSqrt, Type::kF32, f.dot(a[0], a[0]))};
      break;
    case GLSLstd450Distance: {
      if (!need(2)) return true;
      std::vector<Reg> d;
      for (size_t i = 0; i < a[0].size(); ++i) d.push_back(f.sub(a[0][i], a[1][i]));
      out = {d.size() == 1 ? c.emit(ir::Op::kFAbs, Type::kF32, d[0]) : c.emit(ir::Op::kSqrt, Type::kF32, f.dot(d, d))};
      break;
    }
    case GLSLstd450Normalize: {
      if (!need(1)) return true;
      Reg inv = c.emit(ir::Op::kInverseSqrt, Type::kF32, f.dot(a[0], a[0]));
      for (Reg x : a[0]) out.push_back(f.mul(x, inv));
      break;
    }
    case GLSLstd450Cross: {
      if (!need(2) || a[0].size() != 3 || a[1].size() != 3) return true;
      const auto &x = a[0], &y = a[1];
      out = {f.sub(f.mul(x[1], y[2]), f.mul(y[1], x[2])), f.sub(f.mul(x[2], y[0]), f.mul(y[2], x[0])),
             f.sub(f.mul(x[0], y[1]), f.mul(y[0], x[1]))};
      break;
    }
    case GLSLstd450FaceForward: {  // dot(Nref, I) < 0 ? N : -N
      if (!need(3)) return true;
      Reg neg = c.emit(ir::Op::kFOrdLt, Type::kBool, f.dot(a[2], a[1]), f.k(0.0f));
      for (Reg n : a[0]) out.push_back(c.emit(ir::Op::kSelect, Type::kF32, neg, n, c.emit(ir::Op::kFNegate, Type::kF32, n)));
      break;
    }
    case GLSLstd450Reflect: {  // I - 2 * dot(N, I) * N
      if (!need(2)) return true;
      Reg d2 = f.mul(f.k(2.0f), f.dot(a[1], a[0]));
      for (size_t i = 0; i < a[0].size(); ++i) out.push_back(f.sub(a[0][i], f.mul(d2, a[1][i])));
      break;
    }
    case GLSLstd450Refract: {
      // k = 1 - eta^2 (1 - dot(N,I)^2); k < 0 ? 0 : eta*I - (eta*dot(N,I) + sqrt(k)) * N
      if (!need(3)) return true;
      Reg eta = a[2][0];
      Reg d = f.dot(a[1], a[0]);
      Reg k = f.sub(f.k(1.0f), f.mul(f.mul(eta, eta), f.sub(f.k(1.0f), f.mul(d, d))));
      Reg neg = c.emit(ir::Op::kFOrdLt, Type::kBool, k, f.k(0.0f));
      Reg s = f.add(f.mul(eta, d), c.emit(ir::Op::kSqrt, Type::kF32, k));
      for (size_t i = 0; i < a[0].size(); ++i) {
        Reg v = f.sub(f.mul(eta, a[0][i]), f.mul(s, a[1][i]));
        out.push_back(c.emit(ir::Op::kSelect, Type::kF32, neg, f.k(0.0f), v));
      }
      break;
    }
    case GLSLstd450Modf:
    case GLSLstd450ModfStruct: {
      if (!need(1)) return true;
      std::vector<Reg> whole, frac;
      for (Reg x : a[0]) {
        Reg w = c.emit(ir::Op::kTrunc, Type::kF32, x);
        whole.push_back(w);
        frac.push_back(f.sub(x, w));
      }
      if (e == GLSLstd450Modf) { store_to(c, c.m.operand(in, 5), whole); out = frac; }
      else { out = frac; out.insert(out.end(), whole.begin(), whole.end()); }
      break;
    }
    case GLSLstd450Frexp:
    case GLSLstd450FrexpStruct: {
      if (!need(1)) return true;
      std::vector<Reg> mant, ex;
      for (Reg x : a[0]) {
        mant.push_back(c.emit(ir::Op::kFrexpMant, Type::kF32, x));
        ex.push_back(c.emit(ir::Op::kFrexpExp, Type::kI32, x));
      }
      if (e == GLSLstd450Frexp) { store_to(c, c.m.operand(in, 5), ex); out = mant; }
      else { out = mant; out.insert(out.end(), ex.begin(), ex.end()); }
      break;
    }
    case GLSLstd450PackSnorm4x8:
    case GLSLstd450PackUnorm4x8:
    case GLSLstd450PackSnorm2x16:
    case GLSLstd450PackUnorm2x16:
    case GLSLstd450PackHalf2x16: {
      if (!need(1)) return true;
      ir::Op op = e == GLSLstd450PackSnorm4x8 ? ir::Op::kPackSnorm4x8 : e == GLSLstd450PackUnorm4x8 ? ir::Op::kPackUnorm4x8
                : e == GLSLstd450PackSnorm2x16 ? ir::Op::kPackSnorm2x16 : e == GLSLstd450PackUnorm2x16 ? ir::Op::kPackUnorm2x16
                : ir::Op::kPackHalf2x16;
      const auto& v = a[0];
      out = {c.emit(op, Type::kI32, v[0], v.size() > 1 ? v[1] : v[0], v.size() > 2 ? v[2] : v[0], v.size() > 3 ? v[3] : v[0])};
      break;
    }
    case GLSLstd450UnpackSnorm4x8:
    case GLSLstd450UnpackUnorm4x8:
    case GLSLstd450UnpackSnorm2x16:
    case GLSLstd450UnpackUnorm2x16:
    case GLSLstd450UnpackHalf2x16: {
      if (!need(1)) return true;
      ir::Op op = e == GLSLstd450UnpackSnorm4x8 ? ir::Op::kUnpackSnorm4x8 : e == GLSLstd450UnpackUnorm4x8 ? ir::Op::kUnpackUnorm4x8
                : e == GLSLstd450UnpackSnorm2x16 ? ir::Op::kUnpackSnorm2x16 : e == GLSLstd450UnpackUnorm2x16 ? ir::Op::kUnpackUnorm2x16
                : ir::Op::kUnpackHalf2x16;
      for (uint32_t k = 0; k < rt.size(); ++k) out.push_back(c.emit(op, Type::kF32, a[0][0], c.konst(Type::kI32, k)));
      break;
    }
    case GLSLstd450Determinant: {
      if (!need(1)) return true;
      uint32_t cols = c.type(c.m.def_of(c.m.operand(in, 4))->result_type).count;
      out = {f.det(columns(a[0], cols))};
      break;
    }
    case GLSLstd450MatrixInverse: {
      if (!need(1)) return true;
      uint32_t n = c.type(in.result_type).count;
      auto m = columns(a[0], n);
      Reg inv_det = f.div(f.k(1.0f), f.det(m));
      out.resize(n * n);
      // inverse[col][row] = cofactor(row, col) / det (adjugate = transposed cofactors)
      for (uint32_t col = 0; col < n; ++col)
        for (uint32_t row = 0; row < n; ++row) {
          Reg cof = n == 1 ? f.k(1.0f) : f.det(F::minor(m, row, col));
          if ((row + col) & 1) cof = c.emit(ir::Op::kFNegate, Type::kF32, cof);
          out[col * n + row] = f.mul(cof, inv_det);
        }
      break;
    }
    default:
      c.unsupported(std::string("GLSL.std.450 instruction ") + std::to_string(e));
      return true;
  }
  c.vals[in.result_id] = std::move(out);
  return true;
}

bool lower_matrix_inst(Ctx& c, const spirv::Instruction& in) {
  auto op = static_cast<Op>(in.opcode);
  if (op != Op::OpDot && op != Op::OpMatrixTimesVector && op != Op::OpVectorTimesMatrix &&
      op != Op::OpMatrixTimesMatrix && op != Op::OpOuterProduct && op != Op::OpTranspose)
    return false;
  F f{c};
  const auto& a = c.val(c.m.operand(in, 2));
  const std::vector<Reg>& b = op == Op::OpTranspose ? a : c.val(c.m.operand(in, 3));
  if (c.failed()) return true;
  auto type_of = [&](uint32_t operand) { return c.type(c.m.def_of(c.m.operand(in, operand))->result_type); };
  std::vector<Reg> out;
  switch (op) {
    case Op::OpDot: out = {f.dot(a, b)}; break;
    case Op::OpMatrixTimesVector: {  // (M * v)[r] = sum_c M[c][r] * v[c]
      uint32_t cols = type_of(2).count;
      auto m = columns(a, cols);
      for (size_t r = 0; r < m[0].size(); ++r) {
        std::vector<Reg> row;
        for (uint32_t cc = 0; cc < cols; ++cc) row.push_back(m[cc][r]);
        out.push_back(f.dot(row, b));
      }
      break;
    }
    case Op::OpVectorTimesMatrix: {  // (v * M)[c] = dot(v, M[c])
      auto m = columns(b, type_of(3).count);
      for (auto& col : m) out.push_back(f.dot(a, col));
      break;
    }
    case Op::OpMatrixTimesMatrix: {
      auto ma = columns(a, type_of(2).count);
      auto mb = columns(b, type_of(3).count);
      for (auto& colb : mb)
        for (size_t r = 0; r < ma[0].size(); ++r) {
          std::vector<Reg> row;
          for (auto& cola : ma) row.push_back(cola[r]);
          out.push_back(f.dot(row, colb));
        }
      break;
    }
    case Op::OpOuterProduct:  // column c = a * b[c]
      for (Reg y : b)
        for (Reg x : a) out.push_back(f.mul(x, y));
      break;
    case Op::OpTranspose: {
      auto m = columns(a, type_of(2).count);
      for (size_t r = 0; r < m[0].size(); ++r)
        for (auto& col : m) out.push_back(col[r]);
      break;
    }
    default: break;
  }
  c.vals[in.result_id] = std::move(out);
  return true;
}

namespace {
void store_to(Ctx& c, uint32_t ptr_id, const std::vector<Reg>& v) {
  auto it = c.ptrs.find(ptr_id);
  if (it == c.ptrs.end()) { c.unsupported("modf/frexp output pointer"); return; }
  store_ptr(c, it->second, v);
}
}  // namespace

}  // namespace mosaic::lower
