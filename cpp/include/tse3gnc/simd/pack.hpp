// A SIMD "pack" scalar: W doubles that every arithmetic operation treats lane by lane, so that the project's
// templates on the scalar type (State<S>, se3::exp<S>, rkmk4_step<S>, the gravity fields) run W independent
// problems at once in structure-of-arrays form, and the compiler vectorises across the lanes (4 doubles are
// one AVX2 register, two SSE2 registers under -march=x86-64). Each lane performs exactly the operations
// the scalar code performs on a double, in the same order, so a lane gives the scalar result (to the
// floating-point contraction the compiler chooses, docs/design.md section 6).
//
// Comparisons give a Mask; a Mask converts to bool as "every lane true", which is the right meaning for
// the guards of the step functions (`if (!(dt > 0)) fail`, `if (!isfinite(x)) fail`, `if (f.inside(r))
// fail` all fail when any lane fails). A branch that selects between two formulas must be taken per lane:
// the coefficient functions of lie/series.hpp that branch are specialized for packs below (each lane calls
// the scalar function), and the transcendental functions apply the scalar library function lane by lane.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <limits>

#include "tse3gnc/lie/series.hpp"

namespace tse3gnc::simd {

/// Lanes of the pack used for batches: 4 doubles (one AVX2 register; AVX-512 is not assumed).
inline constexpr int kLanes = 4;

template <int W>
struct Mask {
  bool m[W];
  /// True if every lane is true (so `!(a > b)` is true if any lane fails: no lane-wise operator!).
  explicit operator bool() const noexcept {
    bool all = true;
    for (int i = 0; i < W; ++i) all = all && m[i];
    return all;
  }
};

template <int W>
struct Pack {
  double v[W];

  Pack() noexcept = default;
  Pack(double x) noexcept {  // NOLINT: implicit, as a double literal converts to the scalar type
    for (int i = 0; i < W; ++i) v[i] = x;
  }
  double& operator[](int i) noexcept { return v[i]; }
  double operator[](int i) const noexcept { return v[i]; }

#define TSE3GNC_PACK_OP(op)                                        \
  friend Pack operator op(const Pack& a, const Pack& b) noexcept { \
    Pack r;                                                        \
    for (int i = 0; i < W; ++i) r.v[i] = a.v[i] op b.v[i];         \
    return r;                                                      \
  }                                                                \
  Pack& operator op##=(const Pack& b) noexcept {                   \
    for (int i = 0; i < W; ++i) v[i] = v[i] op b.v[i];             \
    return *this;                                                  \
  }
  TSE3GNC_PACK_OP(+)
  TSE3GNC_PACK_OP(-)
  TSE3GNC_PACK_OP(*)
  TSE3GNC_PACK_OP(/)
#undef TSE3GNC_PACK_OP
  friend Pack operator-(const Pack& a) noexcept {
    Pack r;
    for (int i = 0; i < W; ++i) r.v[i] = -a.v[i];
    return r;
  }
  friend Pack operator+(const Pack& a) noexcept {
    return a;
  }

#define TSE3GNC_PACK_CMP(op)                                          \
  friend Mask<W> operator op(const Pack& a, const Pack& b) noexcept { \
    Mask<W> r;                                                        \
    for (int i = 0; i < W; ++i) r.m[i] = a.v[i] op b.v[i];            \
    return r;                                                         \
  }
  TSE3GNC_PACK_CMP(<)
  TSE3GNC_PACK_CMP(<=)
  TSE3GNC_PACK_CMP(>)
  TSE3GNC_PACK_CMP(>=)
  TSE3GNC_PACK_CMP(==)
  TSE3GNC_PACK_CMP(!=)
#undef TSE3GNC_PACK_CMP

  // Found by argument-dependent lookup from the templates' `using std::sqrt; sqrt(x)`.
  friend Pack sqrt(const Pack& a) noexcept {
    Pack r;
    for (int i = 0; i < W; ++i) r.v[i] = std::sqrt(a.v[i]);
    return r;
  }
  friend Pack abs(const Pack& a) noexcept {
    Pack r;
    for (int i = 0; i < W; ++i) r.v[i] = std::abs(a.v[i]);
    return r;
  }
  friend Pack sin(const Pack& a) noexcept {
    Pack r;
    for (int i = 0; i < W; ++i) r.v[i] = std::sin(a.v[i]);
    return r;
  }
  friend Pack cos(const Pack& a) noexcept {
    Pack r;
    for (int i = 0; i < W; ++i) r.v[i] = std::cos(a.v[i]);
    return r;
  }
  /// True if every lane is finite (the step functions' input and result checks).
  friend bool isfinite(const Pack& a) noexcept {
    bool all = true;
    for (int i = 0; i < W; ++i) all = all && std::isfinite(a.v[i]);
    return all;
  }
};

/// Lane by lane m ? a : b.
template <int W>
inline Pack<W> select(const Mask<W>& m, const Pack<W>& a, const Pack<W>& b) noexcept {
  Pack<W> r;
  for (int i = 0; i < W; ++i) r.v[i] = m.m[i] ? a.v[i] : b.v[i];
  return r;
}

/// round(x) to the nearest integer (ties to even) for |x| < 2^51, by the 1.5 * 2^52 shift: adds and
/// compares only, so it vectorises without SSE4.1's round instruction.
template <int W>
inline Pack<W> round_int(const Pack<W>& x) noexcept {
  const double shift = 6755399441055744.0;
  Pack<W> r;
  for (int i = 0; i < W; ++i) r.v[i] = (x.v[i] + shift) - shift;  // not reassociated without -ffast-math
  return r;
}

/// sin and cos of every lane, vectorisable (Cody-Waite reduction by pi/2 in three parts, then the
/// minimax polynomials of Cephes' sin.c on [-pi/4, pi/4]; within 2 ulp of the library functions). Lanes
/// beyond |x| = 2^20, where the three-part reduction loses bits, take the library functions.
template <int W>
inline void sincos(const Pack<W>& x, Pack<W>& s, Pack<W>& c) noexcept {
  bool big = false;
  for (int i = 0; i < W; ++i) big = big || !(std::abs(x.v[i]) <= 1048576.0);
  if (big) {
    for (int i = 0; i < W; ++i) s.v[i] = std::sin(x.v[i]), c.v[i] = std::cos(x.v[i]);
    return;
  }
  constexpr double two_over_pi = 0.63661977236758134308;
  constexpr double dp1 = 1.57079625129699707031, dp2 = 7.54978941586159635335e-8,
                   dp3 = 5.39030285815811905290e-15;  // pi/2 in three parts (2 x Cephes' DP1-3)
  constexpr double sc[6] = {1.58962301576546568060e-10, -2.50507477628578072866e-8,
                            2.75573136213857245213e-6,  -1.98412698295895385996e-4,
                            8.33333333332211858878e-3,  -1.66666666666666307295e-1};
  constexpr double cc[6] = {-1.13585365213876817300e-11, 2.08757008419747316778e-9,
                            -2.75573141792967388112e-7,  2.48015872888517045348e-5,
                            -1.38888888888730564116e-3,  4.16666666666665929218e-2};
  const Pack<W> k = round_int(x * Pack<W>(two_over_pi));
  const Pack<W> z = ((x - k * Pack<W>(dp1)) - k * Pack<W>(dp2)) - k * Pack<W>(dp3);
  const Pack<W> zz = z * z;
  Pack<W> ps(sc[0]), pc(cc[0]);
  for (int j = 1; j < 6; ++j) {
    ps = ps * zz + Pack<W>(sc[j]);
    pc = pc * zz + Pack<W>(cc[j]);
  }
  const Pack<W> sz = z + z * zz * ps;                                // sin z
  const Pack<W> cz = Pack<W>(1) - Pack<W>(0.5) * zz + zz * zz * pc;  // cos z
  // The quadrant q = k mod 4 (k integral): floor(k/4) = round(k/4 - 3/8).
  const Pack<W> q = k - Pack<W>(4) * round_int(k * Pack<W>(0.25) - Pack<W>(0.375));
  for (int i = 0; i < W; ++i) {
    const double qi = q.v[i], si = sz.v[i], ci = cz.v[i];
    const bool odd = qi == 1.0 || qi == 3.0;
    const double sv = odd ? ci : si, cv = odd ? si : ci;
    s.v[i] = qi >= 2.0 ? -sv : sv;                 // sin: s, c, -s, -c
    c.v[i] = (qi == 1.0 || qi == 2.0) ? -cv : cv;  // cos: c, -s, -c, s
  }
}

/// Lane i of a pack-valued Eigen matrix, as a double matrix (and back).
template <int W, int R, int C>
inline Eigen::Matrix<double, R, C> lane(const Eigen::Matrix<Pack<W>, R, C>& A, int i) noexcept {
  Eigen::Matrix<double, R, C> out;
  for (int k = 0; k < R * C; ++k) out.data()[k] = A.data()[k].v[i];
  return out;
}
template <int W, int R, int C>
inline void set_lane(Eigen::Matrix<Pack<W>, R, C>& A, int i, const Eigen::Matrix<double, R, C>& a) noexcept {
  for (int k = 0; k < R * C; ++k) A.data()[k].v[i] = a.data()[k];
}

}  // namespace tse3gnc::simd

namespace Eigen {
template <int W>
struct NumTraits<tse3gnc::simd::Pack<W>> : NumTraits<double> {
  using Real = tse3gnc::simd::Pack<W>;
  using NonInteger = tse3gnc::simd::Pack<W>;
  using Nested = tse3gnc::simd::Pack<W>;
  using Literal = tse3gnc::simd::Pack<W>;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 0,
    ReadCost = 1,
    AddCost = 1,
    MulCost = 1
  };
  static Real epsilon() { return Real(std::numeric_limits<double>::epsilon()); }
  static Real dummy_precision() { return Real(1e-12); }
  static Real highest() { return Real(std::numeric_limits<double>::max()); }
  static Real lowest() { return Real(std::numeric_limits<double>::lowest()); }
  static Real infinity() { return Real(std::numeric_limits<double>::infinity()); }
  static Real quiet_NaN() { return Real(std::numeric_limits<double>::quiet_NaN()); }
};
}  // namespace Eigen

// The coefficient functions of lie/series.hpp that branch on the angle, lane by lane: each lane takes the
// branch its own angle takes.
namespace tse3gnc::lie_detail {

/// sin t / t and (1 - cos t)/t^2 as the scalar sinc_cosc, with the pack sincos: the series lanes give
/// the scalar result exactly, the closed-form lanes agree with it to a few ulp of sin and cos.
template <>
inline void sinc_cosc<simd::Pack<simd::kLanes>>(simd::Pack<simd::kLanes> t2, simd::Pack<simd::kLanes>& a,
                                                simd::Pack<simd::kLanes>& b) noexcept {
  using P = simd::Pack<simd::kLanes>;
  const simd::Mask<simd::kLanes> small = t2 < P(tol::exp_series * tol::exp_series);
  const P h = sqrt(t2) / P(2);
  P sh, ch;
  simd::sincos(h, sh, ch);
  const P sinch = sh / h;
  a = simd::select(small, horner(t2, kSinc.c), sinch * ch);
  b = simd::select(small, horner(t2, kCosc.c), sinch * sinch / P(2));
}

template <>
inline simd::Pack<simd::kLanes> coeff_c1<simd::Pack<simd::kLanes>>(simd::Pack<simd::kLanes> t2,
                                                                   simd::Pack<simd::kLanes> a) noexcept {
  simd::Pack<simd::kLanes> c;
  for (int i = 0; i < simd::kLanes; ++i) c.v[i] = coeff_c1<double>(t2.v[i], a.v[i]);
  return c;
}

}  // namespace tse3gnc::lie_detail
