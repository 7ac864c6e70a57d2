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

}  // namespace tse3gnc::gravity
