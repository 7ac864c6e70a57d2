// Coefficient functions of the SO(3)/SE(3) closed forms, each with its own small-angle series.
//
// Every coefficient is a function of t^2 (t = rotation angle). Below its switch point (conventions.hpp,
// tol::) a Horner polynomial in t^2 with long-double coefficients is used; its truncation error at the
// switch is below 1e-20 relative, so the same code serves as an extended-precision reference when
// instantiated with long double. Above the switch the closed form is used.
#pragma once

#include <cmath>
#include <cstddef>
#include <type_traits>

#include "tse3gnc/conventions.hpp"

namespace tse3gnc::lie_detail {

constexpr long double factorial(int n) {
  long double f = 1.0L;
  for (int i = 2; i <= n; ++i) f *= static_cast<long double>(i);
  return f;
}

/// Coefficients c_k = (-1)^k * num(k) / (2k + off)!, k = 0..N-1.
template <std::size_t N, class F>
struct AltSeries {
  long double c[N]{};
  constexpr AltSeries(int off, F num) {
    for (std::size_t k = 0; k < N; ++k) {
      const long double sign = (k % 2 == 0) ? 1.0L : -1.0L;
      c[k] = sign * num(static_cast<int>(k)) / factorial(2 * static_cast<int>(k) + off);
    }
  }
};

template <class S, std::size_t N>
inline S horner(S x, const long double (&c)[N]) noexcept {
  S acc = static_cast<S>(c[N - 1]);
  for (std::size_t k = N - 1; k-- > 0;) acc = acc * x + static_cast<S>(c[k]);
  return acc;
}

constexpr long double one(int) {
  return 1.0L;
}
constexpr long double kplus1(int k) {
  return static_cast<long double>(k + 1);
}

// 12 terms: at t^2 = 0.25 the 13th term of the slowest series is below 1e-24 relative.
inline constexpr AltSeries<12, long double (*)(int)> kSinc(1, one);   // sin t / t
inline constexpr AltSeries<12, long double (*)(int)> kCosc(2, one);   // (1 - cos t)/t^2
inline constexpr AltSeries<12, long double (*)(int)> kC1(3, one);     // (t - sin t)/t^3
inline constexpr AltSeries<12, long double (*)(int)> kC2(4, one);     // (t^2 + 2 cos t - 2)/(2 t^4)
inline constexpr AltSeries<12, long double (*)(int)> kC3(5, kplus1);  // (2t - 3 sin t + t cos t)/(2 t^5)

// (1 - (t/2) cot(t/2)) / t^2 = sum_{n>=1} -(-1)^n B_2n t^(2n-2) / (2n)!, Bernoulli numbers B_2n.
inline constexpr long double kDinv[12] = {
    1.0L / 12.0L,
    1.0L / 720.0L,
    1.0L / 30240.0L,
    1.0L / 1209600.0L,
    (5.0L / 66.0L) / factorial(10),
    (691.0L / 2730.0L) / factorial(12),
    (7.0L / 6.0L) / factorial(14),
    (3617.0L / 510.0L) / factorial(16),
    (43867.0L / 798.0L) / factorial(18),
    (174611.0L / 330.0L) / factorial(20),
    (854513.0L / 138.0L) / factorial(22),
    (236364091.0L / 2730.0L) / factorial(24),
};

// sin and cos in double without a library call, from operations a SIMD pack performs lane by lane too
// (simd/pack.hpp), so that the batched sigma points give the scalar results exactly: x = k pi/2 + y with
// k = round(2x/pi) (exact for |x| <= kSinCosMax) and y by the two-term Cody-Waite reduction of FreeBSD
// msun's e_rem_pio2.c, then msun's kernels k_sin.c and k_cos.c on |y| <= pi/4 (error below 1 ulp) and the
// quadrant. The reduction's rounding (0.5 ulp of y) is not carried into the kernels as msun does, so the
// error is below 1.5 ulp for |x| > pi/4 (1.48 measured against long double; at most 1 ulp from glibc's).
// Beyond kSinCosMax (and for NaN or Inf) the library's sin and cos.
inline constexpr double kSinCosMax = 65536.0;  // k < 2^17: k pio2_1 (33 bits) is exact
inline constexpr double kTwoOverPi = 6.36619772367581382433e-01;
inline constexpr double kPio2_1 = 1.57079632673412561417e+00;   // first 33 bits of pi/2
inline constexpr double kPio2_1t = 6.07710050650619224932e-11;  // pi/2 - kPio2_1
inline constexpr double kRoundMagic = 6755399441055744.0;       // 1.5 2^52: x + m - m rounds to an integer

/// y = x - k pi/2 with k = round(2x/pi), for |x| <= kSinCosMax (any scalar with + - *).
template <class S>
inline S reduce_pio2(S x, S& k) noexcept {
  k = (x * S(kTwoOverPi) + S(kRoundMagic)) - S(kRoundMagic);
  return (x - k * S(kPio2_1)) - k * S(kPio2_1t);
}

/// sin y and cos y for |y| <= pi/4 (msun k_sin.c and k_cos.c, without the tail y of the reduction).
template <class S>
inline void sin_cos_kernel(S y, S& s, S& c) noexcept {
  const S z = y * y, w = z * z;
  const S rs = (S(8.33333333332248946124e-03) +
                z * (S(-1.98412698298579493134e-04) + z * S(2.75573137070700676789e-06))) +
               z * w * (S(-2.50507602534068634195e-08) + z * S(1.58969099521155010221e-10));
  s = y + (z * y) * (S(-1.66666666666666324348e-01) + z * rs);
  const S rc = z * (S(4.16666666666666019037e-02) +
                    z * (S(-1.38888888888741095749e-03) + z * S(2.48015872894767294178e-05))) +
               w * w *
                   (S(-2.75573143513906633035e-07) +
                    z * (S(2.08757232129817482790e-09) + z * S(-1.13596475577881948265e-11)));
  const S hz = S(0.5) * z, wc = S(1) - hz;
  c = wc + (((S(1) - wc) - hz) + z * rc);
}

/// (s, c) = (sin x, cos x) from the reduced (sin y, cos y) and the quadrant q = k mod 4.
template <class S>
inline void sin_cos_quadrant(int q, S sy, S cy, S& s, S& c) noexcept {
  s = q == 0 ? sy : (q == 1 ? cy : (q == 2 ? -sy : -cy));
  c = q == 0 ? cy : (q == 1 ? -sy : (q == 2 ? -cy : sy));
}

/// sin x and cos x (the library's for other scalars than double; see above).
template <class S>
inline void sin_cos(S x, S& s, S& c) noexcept {
  using std::cos;
  using std::sin;
  if constexpr (std::is_same_v<S, double>) {
    if (std::abs(x) <= kSinCosMax) {
      double k;
      const double y = reduce_pio2(x, k);
      double sy, cy;
      sin_cos_kernel(y, sy, cy);
      sin_cos_quadrant(static_cast<int>(k) & 3, sy, cy, s, c);
      return;
    }
  }
  s = sin(x);
  c = cos(x);
}

/// sin t / t and (1 - cos t)/t^2 from t^2 (no cancellation in the closed forms; series only near 0).
template <class S>
inline void sinc_cosc(S t2, S& a, S& b) noexcept {
  using std::sqrt;
  if (t2 < static_cast<S>(tol::series_switch<S>::exp * tol::series_switch<S>::exp)) {
    a = horner(t2, kSinc.c);
    b = horner(t2, kCosc.c);
  } else {
    const S t = sqrt(t2);
    const S h = t / 2;
    S sh, ch;
    sin_cos(h, sh, ch);
    const S sinch = sh / h;
    a = sinch * ch;         // sin t / t = sin(h) cos(h) / h
    b = sinch * sinch / 2;  // (1 - cos t)/t^2 = 2 sin^2(h) / t^2
  }
}

/// (t - sin t)/t^3.
template <class S>
inline S coeff_c1(S t2, S a) noexcept {
  if (t2 < static_cast<S>(tol::series_switch<S>::jac * tol::series_switch<S>::jac)) return horner(t2, kC1.c);
  return (1 - a) / t2;
}

/// (t^2 + 2 cos t - 2)/(2 t^4) = (1/2 - (1 - cos t)/t^2) / t^2.
template <class S>
inline S coeff_c2(S t2, S b) noexcept {
  if (t2 < static_cast<S>(tol::series_switch<S>::jac * tol::series_switch<S>::jac)) return horner(t2, kC2.c);
  return (S(0.5) - b) / t2;
}

/// (2t - 3 sin t + t cos t)/(2 t^5) = (3 c1 - b) / (2 t^2).
template <class S>
inline S coeff_c3(S t2, S b, S c1) noexcept {
  if (t2 < static_cast<S>(tol::series_switch<S>::jac * tol::series_switch<S>::jac)) return horner(t2, kC3.c);
  return (3 * c1 - b) / (2 * t2);
}

/// (1 - (t/2) cot(t/2)) / t^2, the K^2 coefficient of the inverse Jacobians.
template <class S>
inline S coeff_dinv(S t2) noexcept {
  using std::cos;
  using std::sin;
  using std::sqrt;
  if (t2 < static_cast<S>(tol::series_switch<S>::jacinv * tol::series_switch<S>::jacinv))
    return horner(t2, kDinv);
  const S t = sqrt(t2);
  const S h = t / 2;
  return (1 - h * cos(h) / sin(h)) / t2;
}

/// atan2(y, x) for y >= 0, x >= 0 (a half angle in [0, pi/2]), without a library call: glibc's correctly
/// rounded atan2 costs ~25 ns in the log's dependency chain, half of the whole SO(3) log. The ratio
/// min/max is reduced to |u| <= tan(pi/16) around one of 0, pi/8, pi/4 (u = (a - c b)/(b + c a),
/// c = tan(j pi/8), one division), then atan(u) = u P(u^2) with P the degree-7 Chebyshev fit of
/// atan(sqrt z)/sqrt z on [0, tan^2(pi/16)] (mpmath.chebyfit at 40 digits, max error 9.4e-18),
/// evaluated by Estrin's scheme for a short dependency chain. Extended types fall back to std::atan2.
template <class S>
inline S atan2_pos(S y, S x) noexcept {
  if constexpr (!std::is_same_v<S, double> && !std::is_same_v<S, float>) {
    using std::atan2;
    return atan2(y, x);
  } else {
    const bool swap = y > x;
    const S a = swap ? x : y;                              // min
    const S b = swap ? y : x;                              // max
    const S t1 = static_cast<S>(0.19891236737965800691L);  // tan(pi/16)
    const S t3 = static_cast<S>(0.66817863791929891999L);  // tan(3 pi/16)
    const int j = (a > t1 * b) + (a > t3 * b);
    const S c = j == 0 ? S(0) : (j == 1 ? static_cast<S>(0.41421356237309504880L) : S(1));  // tan(j pi/8)
    const S off = static_cast<S>(j) * static_cast<S>(0.39269908169872415481L);              // j pi/8
    const S u = (a - c * b) / (b + c * a);  // no std::fma: it is a library call without -mfma
    const S z = u * u, z2 = z * z, z4 = z2 * z2;
    constexpr S k[8] = {S(0.9999999999999999906233519L),  S(-0.3333333333333029906543887L),
                        S(0.199999999983872750647871L),   S(-0.1428571395873970617610825L),
                        S(0.1111107849632789763618881L),  S(-0.09089137172696542708287215L),
                        S(0.07638668630871697120227651L), S(-0.05809091408818539379945286L)};
    const S p =
        ((k[0] + k[1] * z) + (k[2] + k[3] * z) * z2) + ((k[4] + k[5] * z) + (k[6] + k[7] * z) * z2) * z4;
    const S r = off + u * p;  // atan(a / b) in [0, pi/4]
    return swap ? static_cast<S>(1.57079632679489661923L) - r : r;
  }
}

}  // namespace tse3gnc::lie_detail
