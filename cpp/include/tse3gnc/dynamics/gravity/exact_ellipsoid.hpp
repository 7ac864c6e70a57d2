// The exterior field of a homogeneous triaxial ellipsoid, semi-axes a, b, c along x, y, z of B, in closed
// form with Carlson's integrals (MacMillan, The Theory of the Potential, 1930, ch. 2):
//   lambda: the largest root of sum x_i^2/(a_i^2 + lambda) = 1 (lambda = 0 on the surface);
//   U   = 3/2 mu [R_F(A, B, C) - 1/3 sum_i x_i^2 D_i],  D_i = R_D(the other two, A_i), A_i = a_i^2 + lambda;
//   a_i = -mu x_i D_i;
//   H   = -mu diag(D) + 3 mu/(Delta Dn) q q^T,  q_i = x_i/A_i, Delta = sqrt(A B C), Dn = sum q_i^2,
// (the Hessian by differentiating a_i through lambda(x), exact, no finite differences).
#pragma once

#include <cmath>

#include "tse3gnc/dynamics/gravity/carlson.hpp"
#include "tse3gnc/dynamics/gravity/field.hpp"

namespace tse3gnc::gravity {

template <class S>
struct ExactEllipsoid : FieldBase<ExactEllipsoid<S>, S> {
  ExactEllipsoid() = default;
  ExactEllipsoid(S mu, S a, S b, S c) noexcept : mu_(mu), ax_(a, b, c), ax2_(a * a, b * b, c * c) {}

  S mu() const noexcept { return mu_; }
  S a() const noexcept { return ax_(0); }
  S b() const noexcept { return ax_(1); }
  S c() const noexcept { return ax_(2); }
  /// Strictly inside the body (the closed form here is the exterior field).
  bool inside(const Vec3<S>& x) const noexcept {
    return !(x.cwiseProduct(x).cwiseQuotient(ax2_).sum() >= S(1));
  }
  bool valid() const noexcept {
    return std::isfinite(mu_) && mu_ > S(0) && ax_.allFinite() && ax_.minCoeff() > S(0);
  }

  /// The confocal parameter lambda(x) >= 0 of an exterior point.
  S lambda(const Vec3<S>& x) const noexcept {
    using std::abs;
    using std::max;
    const Vec3<S> x2 = x.cwiseProduct(x);
    const S r2 = x2.sum();
    // f(l) = sum x_i^2/(a_i^2 + l) - 1 is convex and decreasing, and the root is >= lo = r^2 - a_max^2.
    // Start from the far-field expansion l = r^2 - sum x_i^2 a_i^2 / r^2 (error O(a^4/r^2)): Newton from
    // the right of the root overshoots once to the left (clamped at lo) and then climbs monotonically.
    const S lo = max(S(0), r2 - ax2_.maxCoeff());
    S l = max(lo, r2 - x2.dot(ax2_) / r2);
    for (int it = 0; it < 100; ++it) {
      const Vec3<S> inv = (ax2_.array() + l).inverse().matrix();
      const Vec3<S> t = x2.cwiseProduct(inv);
      const S f = t.sum() - 1;
      const S df = -t.dot(inv);
      if (!(df < S(0))) break;
      const S l1 = max(lo, l - f / df);
      const S step = abs(l1 - l);
      l = l1;
      // Quadratic convergence, e_{n+1}/l ~ (e_n/l)^2: a relative step below 1e-8 leaves round-off.
      if (step <= S(1e-8) * (l + ax2_.minCoeff())) break;
    }
    return l;
  }

  void evaluate(const Vec3<S>& x, S* U, Vec3<S>* a, Mat3<S>* H) const noexcept {
    using std::sqrt;
    const S l = lambda(x);
    const Vec3<S> A = (ax2_.array() + l).matrix();
    // R_F and the three R_D share one duplication sequence (carlson.hpp).
    S rf, rd[3];
    carlson_rf_rd3(A(0), A(1), A(2), rf, rd);
    const Vec3<S> D(rd[0], rd[1], rd[2]);
    if (U) *U = S(1.5) * mu_ * (rf - x.cwiseProduct(x).dot(D) / 3);
    if (a) *a = -mu_ * x.cwiseProduct(D);
    if (H) {
      const Vec3<S> q = x.cwiseQuotient(A);
      const S Dn = q.squaredNorm();
      const S Delta = sqrt(A(0) * A(1) * A(2));
      *H = (3 * mu_ / (Delta * Dn)) * (q * q.transpose());
      H->diagonal() -= mu_ * D;
    }
  }

  /// grad_x tr((H - H_pm) J) for symmetric J: the third derivative of U, through lambda(x), contracted
  /// with J, minus the point-mass part.
  Vec3<S> coupling_gradient(const Vec3<S>& x, const Mat3<S>& J) const noexcept {
    using std::sqrt;
    const S l = lambda(x);
    const Vec3<S> A = (ax2_.array() + l).matrix();
    const Vec3<S> e = A.cwiseInverse();
    const Vec3<S> q = x.cwiseProduct(e);
    const S Dn = q.squaredNorm();
    const S Delta = sqrt(A(0) * A(1) * A(2));
    const Vec3<S> lam_x = (2 / Dn) * q;  // d lambda / dx
    const S se = e.sum();
    // -mu sum_i J_ii dD_i/dx, dD_i/dlambda = -3/(2 A_i Delta).
    Vec3<S> g = (S(1.5) * mu_ / Delta) * J.diagonal().dot(e) * lam_x;
    // d/dx [c s], c = 3 mu/(Delta Dn), s = q^T J q; dq_i/dx_k = delta_ik e_i - q_i e_i lam_k.
    const S c = 3 * mu_ / (Delta * Dn);
    const Vec3<S> Jq = J * q;
    const S s = q.dot(Jq);
    const Vec3<S> qe = q.cwiseProduct(e);
    const Vec3<S> ds = 2 * (Jq.cwiseProduct(e) - Jq.dot(qe) * lam_x);
    const Vec3<S> dDn = 2 * (qe - q.dot(qe) * lam_x);
    const Vec3<S> dc = c * (-(se / 2) * lam_x - dDn / Dn);
    g += s * dc + c * ds;
    return g - detail::point_mass_coupling_gradient(mu_, x, J);
  }

 private:
  S mu_ = S(1);
  Vec3<S> ax_ = Vec3<S>::Ones(), ax2_ = Vec3<S>::Ones();
};

}  // namespace tse3gnc::gravity
