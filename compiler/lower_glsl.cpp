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

// Determinant of the n x n matrix m[col][row] by Laplace expansion along column 0.
FVal det(FArith& f, const std::vector<std::vector<FVal>>& m);
std::vector<std::vector<FVal>> minor(const std::vector<std::vector<FVal>>& m, size_t col, size_t row) {
  std::vector<std::vector<FVal>> out;
  for (size_t cc = 0; cc < m.size(); ++cc) {
    if (cc == col) continue;
    std::vector<FVal> column;
    for (size_t r = 0; r < m.size(); ++r)
      if (r != row) column.push_back(m[cc][r]);
    out.push_back(column);
  }
  return out;
}
FVal det(FArith& f, const std::vector<std::vector<FVal>>& m) {
  size_t n = m.size();
  if (n == 1) return m[0][0];
  if (n == 2) return f.sub(f.mul(m[0][0], m[1][1]), f.mul(m[1][0], m[0][1]));
  FVal r;
  for (size_t row = 0; row < n; ++row) {
    FVal term = f.mul(m[0][row], det(f, minor(m, 0, row)));
    if (row == 0) r = term;
    else r = (row & 1) ? f.sub(r, term) : f.add(r, term);
  }
  return r;
}

std::vector<std::vector<FVal>> columns(const std::vector<FVal>& flat, uint32_t cols) {
  std::vector<std::vector<FVal>> m(cols);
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
  // Doubles come here from lower_float64.cpp for the geometric and matrix
  // functions only, which are written once over FArith for both widths.
  const bool wide = is_double(c, in.result_type);
  std::vector<Type> rt = flat_types(c, in.result_type);
  FArith f{c, wide};
  std::vector<std::vector<FVal>> v;  // the operands as float scalars
  for (const auto& x : a) v.push_back(f.split(x));
  std::vector<Reg> out;
  ir::Op simple = wide ? ir::Op::kCount_ : glsl_simple(e, rt.empty() ? Type::kF32 : rt[0]);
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
  if (wide && e != GLSLstd450Length && e != GLSLstd450Distance && e != GLSLstd450Normalize && e != GLSLstd450Cross &&
      e != GLSLstd450FaceForward && e != GLSLstd450Reflect && e != GLSLstd450Refract && e != GLSLstd450Determinant &&
      e != GLSLstd450MatrixInverse) {
    c.unsupported(std::string("GLSL.std.450 instruction ") + std::to_string(e) + " on doubles");
    return true;
  }
  switch (e) {
    case GLSLstd450Radians:
    case GLSLstd450Degrees: {
      if (!need(1)) return true;
      Reg k = c.konst(Type::kF32, math::as_bits(e == GLSLstd450Radians ? 0.017453292519943295f : 57.29577951308232f));
      for (Reg x : a[0]) out.push_back(c.emit(ir::Op::kFMul, Type::kF32, x, k));
      break;
    }
    case GLSLstd450Length:
      if (!need(1)) return true;
      out = FArith::join({v[0].size() == 1 ? f.abs(v[0][0]) : f.sqrt(f.dot(v[0], v[0]))});
      break;
    case GLSLstd450Distance: {
      if (!need(2)) return true;
      std::vector<FVal> d;
      for (size_t i = 0; i < v[0].size() && i < v[1].size(); ++i) d.push_back(f.sub(v[0][i], v[1][i]));
      if (d.empty()) return true;
      out = FArith::join({d.size() == 1 ? f.abs(d[0]) : f.sqrt(f.dot(d, d))});
      break;
    }
    case GLSLstd450Normalize: {
      if (!need(1)) return true;
      FVal inv = f.inverse_sqrt(f.dot(v[0], v[0]));
      std::vector<FVal> r;
      for (FVal x : v[0]) r.push_back(f.mul(x, inv));
      out = FArith::join(r);
      break;
    }
    case GLSLstd450Cross: {
      if (!need(2) || v[0].size() != 3 || v[1].size() != 3) return true;
      const auto &x = v[0], &y = v[1];
      out = FArith::join({f.sub(f.mul(x[1], y[2]), f.mul(y[1], x[2])), f.sub(f.mul(x[2], y[0]), f.mul(y[2], x[0])),
                          f.sub(f.mul(x[0], y[1]), f.mul(y[0], x[1]))});
      break;
    }
    case GLSLstd450FaceForward: {  // dot(Nref, I) < 0 ? N : -N
      if (!need(3)) return true;
      Reg neg = f.lt(f.dot(v[2], v[1]), f.k(0.0));
      std::vector<FVal> r;
      for (FVal n : v[0]) r.push_back(f.select(neg, n, f.neg(n)));
      out = FArith::join(r);
      break;
    }
    case GLSLstd450Reflect: {  // I - 2 * dot(N, I) * N
      if (!need(2) || v[0].size() != v[1].size()) return true;
      FVal d2 = f.mul(f.k(2.0), f.dot(v[1], v[0]));
      std::vector<FVal> r;
      for (size_t i = 0; i < v[0].size(); ++i) r.push_back(f.sub(v[0][i], f.mul(d2, v[1][i])));
      out = FArith::join(r);
      break;
    }
    case GLSLstd450Refract: {
      // k = 1 - eta^2 (1 - dot(N,I)^2); k < 0 ? 0 : eta*I - (eta*dot(N,I) + sqrt(k)) * N
      if (!need(3) || v[0].size() != v[1].size() || v[2].empty()) return true;
      FVal eta = v[2][0];
      FVal d = f.dot(v[1], v[0]);
      FVal k = f.sub(f.k(1.0), f.mul(f.mul(eta, eta), f.sub(f.k(1.0), f.mul(d, d))));
      Reg neg = f.lt(k, f.k(0.0));
      FVal s = f.add(f.mul(eta, d), f.sqrt(k));
      std::vector<FVal> r;
      for (size_t i = 0; i < v[0].size(); ++i) r.push_back(f.select(neg, f.k(0.0), f.sub(f.mul(eta, v[0][i]), f.mul(s, v[1][i]))));
      out = FArith::join(r);
      break;
    }
    case GLSLstd450Modf:
    case GLSLstd450ModfStruct: {
      if (!need(1)) return true;
      std::vector<Reg> whole, frac;
      for (Reg x : a[0]) {
        Reg w = c.emit(ir::Op::kTrunc, Type::kF32, x);
        whole.push_back(w);
        frac.push_back(c.emit(ir::Op::kFSub, Type::kF32, x, w));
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
      // The operand's type, not the result's, says whether it is a dmat.
      uint32_t mt = c.m.def_of(c.m.operand(in, 4))->result_type;
      uint32_t cols = c.type(mt).count;
      f.wide = is_double(c, mt);
      auto m = columns(f.split(a[0]), cols);
      if (m.empty() || m[0].size() != cols) return true;
      out = FArith::join({det(f, m)});
      break;
    }
    case GLSLstd450MatrixInverse: {
      if (!need(1)) return true;
      uint32_t n = c.type(in.result_type).count;
      auto m = columns(v[0], n);
      if (m.empty() || m[0].size() != n) return true;
      FVal inv_det = f.div(f.k(1.0), det(f, m));
      std::vector<FVal> r(n * n);
      // inverse[col][row] = cofactor(row, col) / det (adjugate = transposed cofactors)
      for (uint32_t col = 0; col < n; ++col)
        for (uint32_t row = 0; row < n; ++row) {
          FVal cof = n == 1 ? f.k(1.0) : det(f, minor(m, row, col));
          if ((row + col) & 1) cof = f.neg(cof);
          r[col * n + row] = f.mul(cof, inv_det);
        }
      out = FArith::join(r);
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
  FArith f{c, is_double(c, in.result_type)};
  const std::vector<FVal> a = f.split(c.val(c.m.operand(in, 2)));
  const std::vector<FVal> b = op == Op::OpTranspose ? a : f.split(c.val(c.m.operand(in, 3)));
  if (c.failed()) return true;
  if (a.empty() || b.empty()) { c.fail(StatusCode::kInvalidSpirv, "empty matrix operand"); return true; }
  auto type_of = [&](uint32_t operand) { return c.type(c.m.def_of(c.m.operand(in, operand))->result_type); };
  std::vector<FVal> out;
  switch (op) {
    case Op::OpDot: out = {f.dot(a, b)}; break;
    case Op::OpMatrixTimesVector: {  // (M * v)[r] = sum_c M[c][r] * v[c]
      uint32_t cols = type_of(2).count;
      auto m = columns(a, cols);
      for (size_t r = 0; r < m[0].size(); ++r) {
        std::vector<FVal> row;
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
          std::vector<FVal> row;
          for (auto& cola : ma) row.push_back(cola[r]);
          out.push_back(f.dot(row, colb));
        }
      break;
    }
    case Op::OpOuterProduct:  // column c = a * b[c]
      for (FVal y : b)
        for (FVal x : a) out.push_back(f.mul(x, y));
      break;
    case Op::OpTranspose: {
      auto m = columns(a, type_of(2).count);
      for (size_t r = 0; r < m[0].size(); ++r)
        for (auto& col : m) out.push_back(col[r]);
      break;
    }
    default: break;
  }
  c.vals[in.result_id] = FArith::join(out);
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
