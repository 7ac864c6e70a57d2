// Carlson's symmetric elliptic integrals R_F and R_D by the duplication theorem (B. C. Carlson,
// "Numerical computation of real or complex elliptic integrals", Numer. Algorithms 10, 1995), with the
// fifth/seventh-order series at the end, so the truncation error is below the scalar's epsilon.
//   R_F(x, y, z) = 1/2 int_0^inf dt / sqrt((t+x)(t+y)(t+z))
//   R_D(x, y, z) = 3/2 int_0^inf dt / ((t+z) sqrt((t+x)(t+y)(t+z)))
// Arguments must be >= 0 with at most one zero (x, y for R_D); no checks (callers guarantee it).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

namespace tse3gnc::gravity {

template <class S>
inline S carlson_rf(S x, S y, S z) noexcept {
  using std::abs;
  using std::pow;
  using std::sqrt;
  const S A0 = (x + y + z) / 3;
  // Carlson's stopping rule: Q = (3 r)^(-1/6) max|A0 - x_i|, stop when 4^-m Q < |A_m|, r = epsilon.
  S Q = pow(3 * std::numeric_limits<S>::epsilon(), S(-1) / 6) *
        std::max({abs(A0 - x), abs(A0 - y), abs(A0 - z)});
  S A = A0, f = S(1);
  for (int m = 0; m < 64 && Q * f >= abs(A); ++m) {
    const S sx = sqrt(x), sy = sqrt(y), sz = sqrt(z);
    const S lam = sx * sy + sx * sz + sy * sz;
    A = (A + lam) / 4;
    x = (x + lam) / 4;
    y = (y + lam) / 4;
    z = (z + lam) / 4;
    f /= 4;
  }
  // X_m = (A0 - x0)/(4^m A_m) = (A_m - x_m)/A_m, since A - x shrinks by 4 each duplication.
  const S Xm = (A - x) / A, Ym = (A - y) / A, Zm = -(Xm + Ym);
  const S E2 = Xm * Ym - Zm * Zm, E3 = Xm * Ym * Zm;
  return (1 - E2 / 10 + E3 / 14 + E2 * E2 / 24 - 3 * E2 * E3 / 44) / sqrt(A);
}

template <class S>
inline S carlson_rd(S x, S y, S z) noexcept {
  using std::abs;
  using std::pow;
  using std::sqrt;
  const S A0 = (x + y + 3 * z) / 5;
  S Q = pow(std::numeric_limits<S>::epsilon() / 4, S(-1) / 6) *
        std::max({abs(A0 - x), abs(A0 - y), abs(A0 - z)});
  S A = A0, f = S(1), sum = S(0);
  for (int m = 0; m < 64 && Q * f >= abs(A); ++m) {
    const S sx = sqrt(x), sy = sqrt(y), sz = sqrt(z);
    const S lam = sx * sy + sx * sz + sy * sz;
    sum += f / (sz * (z + lam));
    A = (A + lam) / 4;
    x = (x + lam) / 4;
    y = (y + lam) / 4;
    z = (z + lam) / 4;
    f /= 4;
  }
  const S X = (A - x) / A, Y = (A - y) / A, Z = -(X + Y) / 3;
  const S XY = X * Y, Z2 = Z * Z;
  const S E2 = XY - 6 * Z2, E3 = (3 * XY - 8 * Z2) * Z, E4 = 3 * (XY - Z2) * Z2, E5 = XY * Z2 * Z;
  const S series = 1 - 3 * E2 / 14 + E3 / 6 + 9 * E2 * E2 / 88 - 3 * E4 / 22 - 9 * E2 * E3 / 52 + 3 * E5 / 26;
  return f * series / (A * sqrt(A)) + 3 * sum;
}

/// R_F(x0, x1, x2) and the three R_D(x_j, x_k, x_i) (i = 0, 1, 2) together. The duplication step is
/// symmetric in its three arguments, so all four integrals share one sequence x_m (three square roots per
/// step instead of twelve); each keeps its own weighted mean A_m and, for R_D, its own sum. Stops when every
/// one of the four has met Carlson's criterion. All three arguments must be > 0.
template <class S>
inline void carlson_rf_rd3(S x0, S x1, S x2, S& rf, S (&rd)[3]) noexcept {
  using std::abs;
  using std::pow;
  using std::sqrt;
  const S x[3] = {x0, x1, x2};
  const S AF0 = (x0 + x1 + x2) / 3;
  S AD0[3];
  for (int i = 0; i < 3; ++i) AD0[i] = (x0 + x1 + x2 + 2 * x[i]) / 5;
  const S spread = std::max({x0, x1, x2}) - std::min({x0, x1, x2});
  // max |A0 - x_i| <= spread for every weighting; take the stricter R_D constant (r/4)^(-1/6).
  const S Q = pow(std::numeric_limits<S>::epsilon() / 4, S(-1) / 6) * spread;
  S y0 = x0, y1 = x1, y2 = x2, f = S(1);
  S sum[3] = {S(0), S(0), S(0)};
  for (int m = 0; m < 64 && Q * f >= std::min({y0, y1, y2}); ++m) {
    const S s0 = sqrt(y0), s1 = sqrt(y1), s2 = sqrt(y2);
    const S lam = s0 * s1 + s0 * s2 + s1 * s2;
    sum[0] += f / (s0 * (y0 + lam));
    sum[1] += f / (s1 * (y1 + lam));
    sum[2] += f / (s2 * (y2 + lam));
    y0 = (y0 + lam) / 4;
    y1 = (y1 + lam) / 4;
    y2 = (y2 + lam) / 4;
    f /= 4;
  }
  {
    // A_m is the same weighted mean of the x_m as A_0 of the x_0 (every x and A obey u <- (u + lam)/4).
    const S A = (y0 + y1 + y2) / 3;
    const S X = (AF0 - x0) * f / A, Y = (AF0 - x1) * f / A, Z = -(X + Y);
    const S E2 = X * Y - Z * Z, E3 = X * Y * Z;
    rf = (1 - E2 / 10 + E3 / 14 + E2 * E2 / 24 - 3 * E2 * E3 / 44) / sqrt(A);
  }
  const S y[3] = {y0, y1, y2};
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    const S A = (y0 + y1 + y2 + 2 * y[i]) / 5;
    const S X = (AD0[i] - x[j]) * f / A, Y = (AD0[i] - x[k]) * f / A, Z = -(X + Y) / 3;
    const S XY = X * Y, Z2 = Z * Z;
    const S E2 = XY - 6 * Z2, E3 = (3 * XY - 8 * Z2) * Z, E4 = 3 * (XY - Z2) * Z2, E5 = XY * Z2 * Z;
    const S series =
        1 - 3 * E2 / 14 + E3 / 6 + 9 * E2 * E2 / 88 - 3 * E4 / 22 - 9 * E2 * E3 / 52 + 3 * E5 / 26;
    rd[i] = f * series / (A * sqrt(A)) + 3 * sum[i];
  }
}

}  // namespace tse3gnc::gravity
