// Spherical-harmonic gravity of degree and order n (docs/design.md section 4, "beyond the paper"):
//   U = mu/R sum_{n,m} (C_nm V_nm + S_nm W_nm),  V_nm + i W_nm = (R/r)^(n+1) P_nm(sin phi) e^(i m lambda),
// with the unnormalized associated Legendre functions P_nm (no Condon-Shortley phase), so that degree 2 is
// exactly Degree2's U = mu/r + mu R^2/r^3 [C20 (3z^2/r^2 - 1)/2 + 3 C22 (x^2 - y^2)/r^2].
//
// The solid harmonics come from Cunningham's Cartesian recursion (Montenbruck & Gill, Satellite Orbits, 3.2):
// no latitude/longitude, hence no singularity at the poles. Derivatives of solid harmonics are again solid
// harmonics one degree up: with Z_nm = V_nm + i W_nm and d+ = dx + i dy, d- = dx - i dy,
//   d+ Z_nm = -Z_{n+1,m+1}/R,   d- Z_nm = (n-m+2)(n-m+1) Z_{n+1,m-1}/R,   dz Z_nm = -(n-m+1) Z_{n+1,m}/R,
// valid for every m once Z_{n,-j} = (-1)^j (n-j)!/(n+j)! conj(Z_nj). Applying them twice gives the Hessian
// from degree n+2, so one recursion to degree N+2 serves potential, acceleration and Hessian.
// Coefficients given fully normalized (4 pi geodesy normalization) are converted once at construction;
// unnormalized values keep the range of doubles up to about degree 150, far beyond Nmax.
#pragma once

#include <array>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "tse3gnc/dynamics/gravity/field.hpp"
#include "tse3gnc/invalid_argument.hpp"

namespace tse3gnc::gravity {

/// Normalization factor N_nm with C_nm(unnormalized) = N_nm * Cbar_nm:
/// N_nm = sqrt((2 - delta_m0) (2n + 1) (n - m)!/(n + m)!).
inline double sh_normalization(int n, int m) {
  double ratio = 1.0;  // (n-m)!/(n+m)!
  for (int k = n - m + 1; k <= n + m; ++k) ratio /= static_cast<double>(k);
  return std::sqrt((m == 0 ? 1.0 : 2.0) * (2.0 * n + 1.0) * ratio);
}

/// Spherical harmonics up to a runtime degree <= Nmax. Nmax fixes the size of the stack scratch used by
/// evaluate() (no heap there); the coefficients are stored (heap) at construction.
template <class S, int Nmax = 48>
class SphericalHarmonics : public FieldBase<SphericalHarmonics<S, Nmax>, S> {
  static_assert(Nmax >= 0 && Nmax <= 120, "Nmax: degree range of the unnormalized recursion");
  static constexpr int kTop = Nmax + 2;                     // Hessian needs degree N + 2
  static constexpr int kTri = (kTop + 1) * (kTop + 2) / 2;  // packed (n, m), 0 <= m <= n <= kTop
  static constexpr int idx(int n, int m) noexcept { return n * (n + 1) / 2 + m; }

 public:
  using Matrix = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;
  static constexpr int max_degree = Nmax;

  SphericalHarmonics() : SphericalHarmonics(S(1), S(1), Matrix::Ones(1, 1), Matrix::Zero(1, 1), false) {}

  /// C and Sn are (N+1) x (N+1); entries (n, m) with m <= n are used, the rest ignored. C(0,0) must be 1
  /// (mu carries the mass). Throws std::invalid_argument naming the bad argument.
  SphericalHarmonics(S mu, S r_ref, const Matrix& C, const Matrix& Sn, bool normalized) {
    using std::isfinite;
    if (!(isfinite(mu) && mu > S(0))) raise_invalid_argument("mu must be a finite number > 0");
    if (!(isfinite(r_ref) && r_ref > S(0))) raise_invalid_argument("r_ref must be a finite number > 0");
    if (C.rows() < 1 || C.rows() != C.cols())
      raise_invalid_argument("C must be a square (N+1, N+1) matrix with N >= 0");
    if (Sn.rows() != C.rows() || Sn.cols() != C.cols())
      raise_invalid_argument("S must have the same shape as C, (N+1, N+1)");
    const int N = static_cast<int>(C.rows()) - 1;
    if (N > Nmax)
      raise_invalid_argument("C: degree " + std::to_string(N) + " exceeds the compiled maximum " +
                             std::to_string(Nmax));
    for (int n = 0; n <= N; ++n)
      for (int m = 0; m <= n; ++m)
        if (!isfinite(C(n, m)) || !isfinite(Sn(n, m))) raise_invalid_argument("C and S must be finite");
    if (std::abs(static_cast<double>(C(0, 0)) - 1.0) > 1e-12)
      raise_invalid_argument("C[0,0] must be 1 (mu carries the mass)");
    mu_ = mu;
    R_ = r_ref;
    N_ = N;
    auto t = std::make_shared<Tables>();
    auto& C_ = t->C;
    auto& S_ = t->Sn;
    auto& ka_ = t->ka;
    auto& kb_ = t->kb;
    C_.assign(static_cast<size_t>(idx(N, N) + 1), S(0));
    S_.assign(C_.size(), S(0));
    for (int n = 0; n <= N; ++n)
      for (int m = 0; m <= n; ++m) {
        const S f = normalized ? S(sh_normalization(n, m)) : S(1);
        C_[static_cast<size_t>(idx(n, m))] = f * C(n, m);
        S_[static_cast<size_t>(idx(n, m))] = m == 0 ? S(0) : f * Sn(n, m);  // S_n0 multiplies W_n0 = 0
      }
    // Recursion factors (2n-1)/(n-m) and (n+m-1)/(n-m), tabulated so that evaluate() does no division.
    const int top = N + 2;
    ka_.assign(static_cast<size_t>(idx(top, top) + 1), S(0));
    kb_.assign(ka_.size(), S(0));
    for (int m = 0; m <= top; ++m)
      for (int n = m + 1; n <= top; ++n) {
        ka_[static_cast<size_t>(idx(n, m))] = S(2 * n - 1) / S(n - m);
        kb_[static_cast<size_t>(idx(n, m))] = S(n + m - 1) / S(n - m);
      }
    t_ = std::move(t);
  }

  S mu() const noexcept { return mu_; }
  S r_ref() const noexcept { return R_; }
  int degree() const noexcept { return N_; }
  bool valid() const noexcept { return std::isfinite(mu_) && mu_ > S(0); }
  /// The expansion converges outside the Brillouin sphere; here: |x| < r_ref.
  bool inside(const Vec3<S>& x_B) const noexcept { return x_B.squaredNorm() < R_ * R_; }

  /// Unnormalized coefficients (the stored form).
  S C(int n, int m) const noexcept { return t_->C[static_cast<size_t>(idx(n, m))]; }
  S Sc(int n, int m) const noexcept { return t_->Sn[static_cast<size_t>(idx(n, m))]; }

  void evaluate(const Vec3<S>& x, S* U, Vec3<S>* a, Mat3<S>* H) const noexcept {
    using std::sqrt;
    const int N = N_;
    const std::vector<S>&C_ = t_->C, &S_ = t_->Sn, &ka_ = t_->ka, &kb_ = t_->kb;
    const int top = N + (H ? 2 : (a ? 1 : 0));
    std::array<S, kTri> V, W;
    const S r2 = x.squaredNorm();
    const S ir2 = S(1) / r2;
    const S x0 = R_ * x.x() * ir2, y0 = R_ * x.y() * ir2, z0 = R_ * x.z() * ir2, rho2 = R_ * R_ * ir2;
    V[0] = R_ / sqrt(r2);
    W[0] = S(0);
    for (int m = 0; m <= top; ++m) {
      if (m > 0) {
        const int p = idx(m - 1, m - 1), q = idx(m, m);
        V[q] = S(2 * m - 1) * (x0 * V[p] - y0 * W[p]);
        W[q] = S(2 * m - 1) * (x0 * W[p] + y0 * V[p]);
      }
      if (m + 1 <= top) {
        const int p = idx(m, m), q = idx(m + 1, m);
        V[q] = S(2 * m + 1) * z0 * V[p];
        W[q] = S(2 * m + 1) * z0 * W[p];
      }
      for (int n = m + 2; n <= top; ++n) {
        const int q = idx(n, m), p1 = idx(n - 1, m), p2 = idx(n - 2, m);
        const S A = ka_[static_cast<size_t>(q)], B = kb_[static_cast<size_t>(q)];
        V[q] = A * z0 * V[p1] - B * rho2 * V[p2];
        W[q] = A * z0 * W[p1] - B * rho2 * W[p2];
      }
    }
    // Z_{n,m} for -2 <= m <= n (only m = -1, -2 need the conjugation, with (n-j)!/(n+j)! written out).
    auto Z = [&](int n, int m, S& zr, S& zi) {
      if (m >= 0) {
        zr = V[static_cast<size_t>(idx(n, m))];
        zi = W[static_cast<size_t>(idx(n, m))];
        return;
      }
      const S nn = S(n);
      const S f = m == -1 ? -S(1) / ((nn + 1) * nn) : S(1) / ((nn + 2) * (nn + 1) * nn * (nn - 1));
      zr = f * V[static_cast<size_t>(idx(n, -m))];
      zi = -f * W[static_cast<size_t>(idx(n, -m))];
    };
    S u = S(0), gx = S(0), gy = S(0), gz = S(0);
    S hxx = S(0), hyy = S(0), hxy = S(0), hxz = S(0), hyz = S(0), hzz = S(0);
    for (int n = 0; n <= N; ++n) {
      for (int m = 0; m <= n; ++m) {
        const S c = C_[static_cast<size_t>(idx(n, m))], s = S_[static_cast<size_t>(idx(n, m))];
        if (c == S(0) && s == S(0)) continue;
        // Re[(c - i s) z] = c Re z + s Im z.
        auto re = [&](S zr, S zi) { return c * zr + s * zi; };
        // Re[(c - i s)(-i) z] = c Im z - s Re z.
        auto rei = [&](S zr, S zi) { return c * zi - s * zr; };
        const S d = S(n - m);
        if (U) u += re(V[static_cast<size_t>(idx(n, m))], W[static_cast<size_t>(idx(n, m))]);
        if (a) {
          S pr, pi, mr, mi, zr, zi;
          Z(n + 1, m + 1, pr, pi);
          Z(n + 1, m - 1, mr, mi);
          Z(n + 1, m, zr, zi);
          const S k1 = (d + 2) * (d + 1);
          pr = -pr, pi = -pi, mr *= k1, mi *= k1;  // d+ Z and d- Z (times R)
          gx += re(pr + mr, pi + mi);
          gy += rei(pr - mr, pi - mi);
          gz += -(d + 1) * re(zr, zi) * 2;  // x2: the sum is halved below with gx, gy
        }
        if (H) {
          const S k1 = (d + 2) * (d + 1), k2 = (d + 4) * (d + 3);
          S ppr, ppi, pmr, pmi, mmr, mmi, zpr, zpi, zmr, zmi, zzr, zzi;
          Z(n + 2, m + 2, ppr, ppi);
          Z(n + 2, m, zzr, zzi);
          Z(n + 2, m - 2, mmr, mmi);
          Z(n + 2, m + 1, zpr, zpi);
          Z(n + 2, m - 1, zmr, zmi);
          pmr = -k1 * zzr, pmi = -k1 * zzi;                                          // d+ d- Z
          mmr *= k1 * k2, mmi *= k1 * k2;                                            // d- d- Z
          zpr *= (d + 1), zpi *= (d + 1);                                            // d+ dz Z
          zmr *= -(d + 1) * (d + 3) * (d + 2), zmi *= -(d + 1) * (d + 3) * (d + 2);  // d- dz Z
          zzr *= (d + 1) * (d + 2), zzi *= (d + 1) * (d + 2);                        // dz dz Z
          // dxx = (d+^2 + 2 d+d- + d-^2)/4, dyy = (-d+^2 + 2 d+d- - d-^2)/4, dxy = -i (d+^2 - d-^2)/4,
          // dxz = (d+ + d-) dz/2, dyz = -i (d+ - d-) dz/2.
          hxx += re(ppr + 2 * pmr + mmr, ppi + 2 * pmi + mmi);
          hyy += re(-ppr + 2 * pmr - mmr, -ppi + 2 * pmi - mmi);
          hxy += rei(ppr - mmr, ppi - mmi);
          hxz += re(zpr + zmr, zpi + zmi) * 2;
          hyz += rei(zpr - zmr, zpi - zmi) * 2;
          hzz += re(zzr, zzi) * 4;
        }
      }
    }
    const S k0 = mu_ / R_;
    if (U) *U = k0 * u;
    if (a) *a = (k0 / (2 * R_)) * Vec3<S>(gx, gy, gz);
    if (H) {
      const S k = k0 / (4 * R_ * R_);
      *H << hxx, hxy, hxz, hxy, hyy, hyz, hxz, hyz, hzz;
      *H *= k;
    }
  }

  /// Third-derivative coupling term of the wrench (field.hpp): not provided here (zero), ~1e-10 of the force.
  Vec3<S> coupling_gradient(const Vec3<S>&, const Mat3<S>&) const noexcept { return Vec3<S>::Zero(); }

 private:
  S mu_ = S(1), R_ = S(1);
  int N_ = 0;
  // Coefficients (unnormalized, packed) and recursion factors: immutable and shared, so copies (e.g. inside a
  // gravity Model) cost no allocation.
  struct Tables {
    std::vector<S> C, Sn, ka, kb;
  };
  std::shared_ptr<const Tables> t_;
};

}  // namespace tse3gnc::gravity
