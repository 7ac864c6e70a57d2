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
// the coefficient functions of lie/series.hpp that branch and the SO(3) log's selection are specialized for
// packs below (across the lanes with per-lane selects where every lane takes the closed form, else each
// lane calls the scalar function), and std::sin/cos/abs apply the scalar library function lane by lane.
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

/// Lanes of the packs used for batches: 4 doubles (one AVX2 register, two SSE2 registers under
/// -march=x86-64; AVX-512 is not assumed). The pack templates take any W, and the UKF's model takes it as a
/// parameter (tse3_model.hpp; 4 and 8 tested, test_ukf_batch.cpp): 8 lanes, one AVX-512 register, were
/// measured no faster than 4 on the Intel Xeon (docs/benchmarks.md, 2026-12-18), so 4 is the default.
inline constexpr int kLanes = 4;

#if defined(__GNUC__)
#define TSE3GNC_PACK_INLINE inline __attribute__((always_inline))
#else
#define TSE3GNC_PACK_INLINE inline
#endif

#if defined(__GNUC__)
/// GCC/Clang vectors of W doubles and of W 64-bit integers (the lanes of a comparison's mask); the
/// attribute needs a literal size, hence one specialization per W. A vector wider than the target's
/// registers gets the alignment of one register, so a pack passed by value keeps the ABI (no note).
template <int W>
struct VectorOf;
template <>
struct VectorOf<2> {
  typedef double type __attribute__((vector_size(16)));
  typedef long long mask __attribute__((vector_size(16)));
};
template <>
struct VectorOf<4> {
#if defined(__AVX__)
  typedef double type __attribute__((vector_size(32)));
  typedef long long mask __attribute__((vector_size(32)));
#else  // two SSE2 registers
  typedef double type __attribute__((vector_size(32), aligned(16)));
  typedef long long mask __attribute__((vector_size(32), aligned(16)));
#endif
};
template <>
struct VectorOf<8> {
#if defined(__AVX512F__)
  typedef double type __attribute__((vector_size(64)));
  typedef long long mask __attribute__((vector_size(64)));
#elif defined(__AVX__)  // two AVX registers
  typedef double type __attribute__((vector_size(64), aligned(32)));
  typedef long long mask __attribute__((vector_size(64), aligned(32)));
#else                   // four SSE2 registers
  typedef double type __attribute__((vector_size(64), aligned(16)));
  typedef long long mask __attribute__((vector_size(64), aligned(16)));
#endif
};
#endif

/// The lanes of a comparison: with GCC/Clang a vector of W integers, all ones (true) or zero (false), as
/// the vector compare instructions give it, so that select() is a bitwise blend (not W scalar moves).
template <int W>
struct Mask {
#if defined(__GNUC__)
  typename VectorOf<W>::mask m;
#else
  bool m[W];
#endif
  /// True if every lane is true (so `!(a > b)` is true if any lane fails: no lane-wise operator!).
  explicit operator bool() const noexcept {
    bool all = true;
    for (int i = 0; i < W; ++i) all = all && m[i] != 0;
    return all;
  }
};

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

#if defined(__GNUC__)
#define TSE3GNC_PACK_CMP(op)                                                              \
  friend TSE3GNC_PACK_INLINE Mask<W> operator op(const Pack& a, const Pack& b) noexcept { \
    Mask<W> r;                                                                            \
    r.m = (typename VectorOf<W>::mask)(a.v op b.v);                                       \
    return r;                                                                             \
  }
#else
#define TSE3GNC_PACK_CMP(op)                                          \
  friend Mask<W> operator op(const Pack& a, const Pack& b) noexcept { \
    Mask<W> r;                                                        \
    for (int i = 0; i < W; ++i) r.m[i] = a.v[i] op b.v[i];            \
    return r;                                                         \
  }
#endif
  TSE3GNC_PACK_CMP(<)
  TSE3GNC_PACK_CMP(<=)
  TSE3GNC_PACK_CMP(>)
  TSE3GNC_PACK_CMP(>=)
  TSE3GNC_PACK_CMP(==)
  TSE3GNC_PACK_CMP(!=)
#undef TSE3GNC_PACK_CMP

  // Found by argument-dependent lookup from the templates' `using std::sqrt; sqrt(x)`.
  friend TSE3GNC_PACK_INLINE Pack sqrt(const Pack& a) noexcept {
    Pack r;  // the vector instructions are correctly rounded, as std::sqrt
#if defined(__GNUC__) && defined(__AVX512F__)
    if constexpr (W == 8) {
      r.v = reinterpret_cast<Vec>(_mm512_sqrt_pd(reinterpret_cast<__m512d>(a.v)));
      return r;
    }
#endif
#if defined(__GNUC__) && defined(__AVX__)
    if constexpr (W == 4) {
      r.v = reinterpret_cast<Vec>(_mm256_sqrt_pd(reinterpret_cast<__m256d>(a.v)));
      return r;
    }
    if constexpr (W % 4 == 0) {  // four lanes per AVX register
      for (int i = 0; i < W / 4; ++i) {
        __m256d x;
        std::memcpy(&x, reinterpret_cast<const char*>(&a.v) + 32 * i, 32);
        x = _mm256_sqrt_pd(x);
        std::memcpy(reinterpret_cast<char*>(&r.v) + 32 * i, &x, 32);
      }
      return r;
    }
#endif
#if defined(__GNUC__) && defined(__SSE2__)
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
  friend TSE3GNC_PACK_INLINE Pack abs(const Pack& a) noexcept {
    Pack r;
#if defined(__GNUC__)  // the sign bit cleared, as std::abs does
    using I = typename VectorOf<W>::mask;
    r.v = (Vec)((I)a.v & ~(I)Pack(-0.0).v);
#else
    for (int i = 0; i < W; ++i) r.v[i] = std::abs(a.v[i]);
#endif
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

/// Lane by lane m ? a : b (a bitwise blend of the lanes with GCC/Clang vectors: exact).
template <int W>
TSE3GNC_PACK_INLINE Pack<W> select(const Mask<W>& m, const Pack<W>& a, const Pack<W>& b) noexcept {
  Pack<W> r;
#if defined(__GNUC__)
  using I = typename VectorOf<W>::mask;
  using V = typename Pack<W>::Vec;
  r.v = (V)((m.m & (I)a.v) | (~m.m & (I)b.v));
#else
  for (int i = 0; i < W; ++i) r.v[i] = m.m[i] ? a.v[i] : b.v[i];
#endif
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
template <int W>
inline void pack_sinc_cosc(simd::Pack<W> t2, simd::Pack<W>& a, simd::Pack<W>& b) noexcept {
  using P = simd::Pack<W>;
  constexpr double lo = tol::series_switch<double>::exp * tol::series_switch<double>::exp;
  constexpr double hi = 4 * kSinCosMax * kSinCosMax;  // h = t/2 <= kSinCosMax
  bool closed = true;
  for (int i = 0; i < W; ++i) closed = closed && !(t2.v[i] < lo) && t2.v[i] <= hi;
  if (!closed) {  // a lane in the series range or beyond the reduction's: each lane as the scalar
    for (int i = 0; i < W; ++i) sinc_cosc<double>(t2.v[i], a[i], b[i]);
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
  for (int i = 0; i < W; ++i) first = first && k.v[i] == 0.0;
  if (first) {
    sh = sy;
    ch = cy;
  } else {
    for (int i = 0; i < W; ++i)
      sin_cos_quadrant(static_cast<int>(k.v[i]) & 3, sy.v[i], cy.v[i], sh[i], ch[i]);
  }
  const P sinch = sh / h;
  a = sinch * ch;
  b = sinch * sinch / 2;
}

template <int W>
inline simd::Pack<W> pack_coeff_c1(simd::Pack<W> t2, simd::Pack<W> a) noexcept {
  simd::Pack<W> c;
  for (int i = 0; i < W; ++i) c.v[i] = coeff_c1<double>(t2.v[i], a.v[i]);
  return c;
}

// The specializations, at the widths the batches use (4, simd::kLanes, and 8).
#define TSE3GNC_PACK_SERIES(W)                                                                            \
  template <>                                                                                             \
  inline void sinc_cosc<simd::Pack<W>>(simd::Pack<W> t2, simd::Pack<W> & a, simd::Pack<W> & b) noexcept { \
    pack_sinc_cosc<W>(t2, a, b);                                                                          \
  }                                                                                                       \
  template <>                                                                                             \
  inline simd::Pack<W> coeff_c1<simd::Pack<W>>(simd::Pack<W> t2, simd::Pack<W> a) noexcept {              \
    return pack_coeff_c1<W>(t2, a);                                                                       \
  }
TSE3GNC_PACK_SERIES(4)
TSE3GNC_PACK_SERIES(8)
#undef TSE3GNC_PACK_SERIES

}  // namespace tse3gnc::lie_detail

// The SO(3) log across the lanes: the double log_parts (so3.hpp) with every branch a per-lane select, the
// same operations in the same order, so every lane gives the scalar result exactly (tested in
// test_ukf_batch.cpp). A lane in the small-angle series range sends the whole pack to the double function
// lane by lane.
namespace tse3gnc::so3::detail {
template <int W, bool kSe3>
inline void pack_log_parts(const Mat3<simd::Pack<W>>& R, Vec3<simd::Pack<W>>& v, simd::Pack<W>& s,
                           simd::Pack<W>& e) noexcept {
  using P = simd::Pack<W>;
  using simd::select;
  // scaled_quaternion: the column with the largest diagonal entry of 4 q q^T (the first on ties).
  const P r00 = R(0, 0), r11 = R(1, 1), r22 = R(2, 2);
  const P d0 = 1 + r00 + r11 + r22, d1 = 1 + r00 - r11 - r22, d2 = 1 - r00 + r11 - r22,
          d3 = 1 - r00 - r11 + r22;
  const P s0 = R(2, 1) - R(1, 2), s1 = R(0, 2) - R(2, 0), s2 = R(1, 0) - R(0, 1);
  const P p0 = R(0, 1) + R(1, 0), p1 = R(0, 2) + R(2, 0), p2 = R(1, 2) + R(2, 1);
  P c0 = d0, c1 = s0, c2 = s1, c3 = s2, dk = d0;
  const auto b1 = d1 > dk;
  c0 = select(b1, s0, c0), c1 = select(b1, d1, c1), c2 = select(b1, p0, c2), c3 = select(b1, p1, c3);
  dk = select(b1, d1, dk);
  const auto b2 = d2 > dk;
  c0 = select(b2, s1, c0), c1 = select(b2, p0, c1), c2 = select(b2, d2, c2), c3 = select(b2, p2, c3);
  dk = select(b2, d2, dk);
  const auto b3 = d3 > dk;
  c0 = select(b3, s2, c0), c1 = select(b3, p1, c1), c2 = select(b3, p2, c2), c3 = select(b3, d3, c3);
  // log_parts
  const P w = abs(c0);
  const P sign = select(c0 < P(0.0), P(-1.0), P(1.0));
  v = Vec3<P>(sign * c1, sign * c2, sign * c3);
  const P n2 = fixed_order::squared_norm(v);
  const P w2 = w * w;
  const P lim = P(tol::series_switch<double>::log * tol::series_switch<double>::log) * w2;
  bool closed = true;
  for (int i = 0; i < W; ++i) closed = closed && !(n2.v[i] < lim.v[i]);
  if (!closed) {
    for (int i = 0; i < W; ++i) {
      Vec3<double> vi;
      log_parts<double, kSe3>(simd::lane(R, i), vi, s[i], e[i]);
      simd::set_lane(v, i, vi);
    }
    return;
  }
  const P n = sqrt(n2);
  // lie_detail::atan2_pos(n, w), the octant's offset and tangent by selects.
  const auto swap = n > w;
  const P a = select(swap, w, n), b = select(swap, n, w);
  const auto m1 = a > P(static_cast<double>(0.19891236737965800691L)) * b;
  const auto m2 = a > P(static_cast<double>(0.66817863791929891999L)) * b;
  const P c = select(m2, P(1.0), select(m1, P(static_cast<double>(0.41421356237309504880L)), P(0.0)));
  constexpr double pi8 = static_cast<double>(0.39269908169872415481L);
  const P off = select(m2, P(2.0 * pi8), select(m1, P(1.0 * pi8), P(0.0 * pi8)));
  const P u = (a - c * b) / (b + c * a);
  const P z = u * u, z2 = z * z, z4 = z2 * z2;
  const P k0 = static_cast<double>(0.9999999999999999906233519L),
          k1 = static_cast<double>(-0.3333333333333029906543887L),
          k2 = static_cast<double>(0.199999999983872750647871L),
          k3 = static_cast<double>(-0.1428571395873970617610825L),
          k4 = static_cast<double>(0.1111107849632789763618881L),
          k5 = static_cast<double>(-0.09089137172696542708287215L),
          k6 = static_cast<double>(0.07638668630871697120227651L),
          k7 = static_cast<double>(-0.05809091408818539379945286L);
  const P poly = ((k0 + k1 * z) + (k2 + k3 * z) * z2) + ((k4 + k5 * z) + (k6 + k7 * z) * z2) * z4;
  const P r = off + u * poly;
  const P h = select(swap, P(static_cast<double>(1.57079632679489661923L)) - r, r);
  const P inv_n = 1 / n;
  s = 2 * h * inv_n;
  if (kSe3) {
    const P t2 = 4 * h * h;
    e = select(t2 < P(tol::series_switch<double>::jacinv * tol::series_switch<double>::jacinv),
               lie_detail::horner(t2, lie_detail::kDinv) * (s * s), (1 - h * w * inv_n) * (inv_n * inv_n));
  }
}

#define TSE3GNC_PACK_LOG(W, kSe3)                                                                  \
  template <>                                                                                      \
  inline void log_parts<simd::Pack<W>, kSe3>(const Mat3<simd::Pack<W>>& R, Vec3<simd::Pack<W>>& v, \
                                             simd::Pack<W>& s, simd::Pack<W>& e) noexcept {        \
    pack_log_parts<W, kSe3>(R, v, s, e);                                                           \
  }
TSE3GNC_PACK_LOG(4, false)
TSE3GNC_PACK_LOG(4, true)
TSE3GNC_PACK_LOG(8, false)
TSE3GNC_PACK_LOG(8, true)
#undef TSE3GNC_PACK_LOG
}  // namespace tse3gnc::so3::detail
