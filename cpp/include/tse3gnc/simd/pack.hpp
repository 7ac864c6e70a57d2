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
// Only the arithmetic, sqrt and the comparisons run across the lanes.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstring>
#include <limits>
#if defined(__GNUC__) && (defined(__SSE2__) || defined(__AVX__))
#include <immintrin.h>
#endif

#include "tse3gnc/lie/series.hpp"
#include "tse3gnc/lie/so3.hpp"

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

#if defined(__GNUC__)
#define TSE3GNC_PACK_INLINE inline __attribute__((always_inline))
#else
#define TSE3GNC_PACK_INLINE inline
#endif

#if defined(__GNUC__)
/// A GCC/Clang vector of W doubles (the attribute needs a literal size, hence one specialization per W).
template <int W>
struct VectorOf;
template <>
struct VectorOf<2> {
  typedef double type __attribute__((vector_size(16)));
};
template <>
struct VectorOf<4> {
  typedef double type __attribute__((vector_size(32)));
};
template <>
struct VectorOf<8> {
  typedef double type __attribute__((vector_size(64)));
};
#endif

template <int W>
struct Pack {
#if defined(__GNUC__)
  /// A GCC/Clang vector of W doubles: one register of a target with W-wide vectors (AVX: 4), otherwise
  /// lowered by the compiler to narrower registers (two SSE2 registers under -march=x86-64) with the same
  /// lane-wise IEEE operations. Inside a struct it keeps the ordinary x86-64 calling convention (no -Wpsabi
  /// warning without AVX).
  using Vec = typename VectorOf<W>::type;
#define TSE3GNC_PACK_VEC_OP(op) r.v = a.v op b.v;
#else
  struct Vec {
    double x[W];
    double& operator[](int i) noexcept { return x[i]; }
    double operator[](int i) const noexcept { return x[i]; }
  };
#define TSE3GNC_PACK_VEC_OP(op) \
  for (int i = 0; i < W; ++i) r.v[i] = a.v[i] op b.v[i];
#endif
  Vec v;  ///< the lanes, v[i]

  Pack() noexcept = default;
  TSE3GNC_PACK_INLINE Pack(double x) noexcept {  // NOLINT: implicit, as a double literal converts to S
    for (int i = 0; i < W; ++i) v[i] = x;
  }
  double& operator[](int i) noexcept {
    return reinterpret_cast<double*>(&v)[i];
  }
  double operator[](int i) const noexcept {
    return v[i];
  }

#define TSE3GNC_PACK_OP(op)                                                            \
  friend TSE3GNC_PACK_INLINE Pack operator op(const Pack& a, const Pack& b) noexcept { \
    Pack r;                                                                            \
    TSE3GNC_PACK_VEC_OP(op)                                                            \
    return r;                                                                          \
  }                                                                                    \
  TSE3GNC_PACK_INLINE Pack& operator op##=(const Pack& b) noexcept {                   \
    *this = *this op b;                                                                \
    return *this;                                                                      \
  }
  TSE3GNC_PACK_OP(+)
  TSE3GNC_PACK_OP(-)
  TSE3GNC_PACK_OP(*)
  TSE3GNC_PACK_OP(/)
#undef TSE3GNC_PACK_OP
#undef TSE3GNC_PACK_VEC_OP
  friend TSE3GNC_PACK_INLINE Pack operator-(const Pack& a) noexcept {
    Pack r;
#if defined(__GNUC__)
    r.v = -a.v;
#else
    for (int i = 0; i < W; ++i) r.v[i] = -a.v[i];
#endif
    return r;
  }
  friend TSE3GNC_PACK_INLINE Pack operator+(const Pack& a) noexcept {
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
  friend TSE3GNC_PACK_INLINE Pack sqrt(const Pack& a) noexcept {
    Pack r;
#if defined(__GNUC__) && defined(__AVX__)
    if constexpr (W == 4) {  // correctly rounded, as std::sqrt
      r.v = reinterpret_cast<Vec>(_mm256_sqrt_pd(reinterpret_cast<__m256d>(a.v)));
      return r;
    }
#elif defined(__GNUC__) && defined(__SSE2__)
    if constexpr (W % 2 == 0) {  // two lanes per SSE2 register
      for (int i = 0; i < W / 2; ++i) {
        __m128d x;
        std::memcpy(&x, reinterpret_cast<const char*>(&a.v) + 16 * i, 16);
        x = _mm_sqrt_pd(x);
        std::memcpy(reinterpret_cast<char*>(&r.v) + 16 * i, &x, 16);
      }
      return r;
    }
#endif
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

/// Each lane calls the scalar function: the branch its own angle takes and the library's sin and cos (as
/// the scalar path), so every lane gives the scalar result exactly. (A vectorised sincos within 1 ulp of
/// the library moved the filter's P by 1e-9 relative over 1000 steps, test_ukf_batch.cpp: the UKF's small
/// spread amplifies round-off, so the batched path keeps the scalar functions.)
template <>
inline void sinc_cosc<simd::Pack<simd::kLanes>>(simd::Pack<simd::kLanes> t2, simd::Pack<simd::kLanes>& a,
                                                simd::Pack<simd::kLanes>& b) noexcept {
  using P = simd::Pack<simd::kLanes>;
  constexpr double lo = tol::series_switch<double>::exp * tol::series_switch<double>::exp;
  constexpr double hi = 4 * kSinCosMax * kSinCosMax;  // h = t/2 <= kSinCosMax
  bool closed = true;
  for (int i = 0; i < simd::kLanes; ++i) closed = closed && !(t2.v[i] < lo) && t2.v[i] <= hi;
  if (!closed) {  // a lane in the series range or beyond the reduction's: each lane as the scalar
    for (int i = 0; i < simd::kLanes; ++i) sinc_cosc<double>(t2.v[i], a.v[i], b.v[i]);
    return;
  }
  // The double closed form of sinc_cosc and sin_cos, across the lanes.
  const P t = sqrt(t2);
  const P h = t / 2;
  P k;
  const P y = reduce_pio2(h, k);
  P sy, cy, sh, ch;
  sin_cos_kernel(y, sy, cy);
  bool first = true;  // every lane in the first quadrant (k = 0: the angles below pi/2, the usual case)
  for (int i = 0; i < simd::kLanes; ++i) first = first && k.v[i] == 0.0;
  if (first) {
    sh = sy;
    ch = cy;
  } else {
    for (int i = 0; i < simd::kLanes; ++i)
      sin_cos_quadrant(static_cast<int>(k.v[i]) & 3, sy.v[i], cy.v[i], sh.v[i], ch.v[i]);
  }
  const P sinch = sh / h;
  a = sinch * ch;
  b = sinch * sinch / 2;
}

template <>
inline simd::Pack<simd::kLanes> coeff_c1<simd::Pack<simd::kLanes>>(simd::Pack<simd::kLanes> t2,
                                                                   simd::Pack<simd::kLanes> a) noexcept {
  simd::Pack<simd::kLanes> c;
  for (int i = 0; i < simd::kLanes; ++i) c.v[i] = coeff_c1<double>(t2.v[i], a.v[i]);
  return c;
}

}  // namespace tse3gnc::lie_detail

// The SO(3) log's quaternion selection and small-angle branch, lane by lane (each lane calls the double
// function, so every lane gives the scalar result exactly).
namespace tse3gnc::so3::detail {
template <>
inline void log_parts<simd::Pack<simd::kLanes>, false>(const Mat3<simd::Pack<simd::kLanes>>& R,
                                                       Vec3<simd::Pack<simd::kLanes>>& v,
                                                       simd::Pack<simd::kLanes>& s,
                                                       simd::Pack<simd::kLanes>& e) noexcept {
  for (int i = 0; i < simd::kLanes; ++i) {
    Vec3<double> vi;
    log_parts<double, false>(simd::lane(R, i), vi, s.v[i], e.v[i]);
    simd::set_lane(v, i, vi);
  }
}
template <>
inline void log_parts<simd::Pack<simd::kLanes>, true>(const Mat3<simd::Pack<simd::kLanes>>& R,
                                                      Vec3<simd::Pack<simd::kLanes>>& v,
                                                      simd::Pack<simd::kLanes>& s,
                                                      simd::Pack<simd::kLanes>& e) noexcept {
  for (int i = 0; i < simd::kLanes; ++i) {
    Vec3<double> vi;
    log_parts<double, true>(simd::lane(R, i), vi, s.v[i], e.v[i]);
    simd::set_lane(v, i, vi);
  }
}
}  // namespace tse3gnc::so3::detail
