// The degree-2 (C20, C22) field (docs/design.md section 4; the paper's Eq. 15-16 corrected):
//   U = mu/r + mu R^2/r^3 [C20 (3 z^2/r^2 - 1)/2 + 3 C22 (x^2 - y^2)/r^2],  C20, C22 dimensionless.
// The non-central part is written as a solid harmonic mu x^T Q x / r^5 with the traceless
// Q = R^2 diag(3 C22 - C20/2, -3 C22 - C20/2, C20), so all derivatives are short closed forms.
#pragma once

#include <cmath>

#include "tse3gnc/dynamics/gravity/field.hpp"
#include "tse3gnc/simd/fixed_order.hpp"

namespace tse3gnc::gravity {

template <class S>
struct Degree2 : FieldBase<Degree2<S>, S> {
  Degree2() = default;
  Degree2(S mu, S c20, S c22, S r_ref) noexcept : mu_(mu), c20_(c20), c22_(c22), r_ref_(r_ref) {
    const S r2 = r_ref * r_ref;
    q_ = Vec3<S>(r2 * (3 * c22 - c20 / 2), r2 * (-3 * c22 - c20 / 2), r2 * c20);
  }

  /// The degree-2 field of a homogeneous ellipsoid with semi-axes a >= b >= c (x along a):
  /// C20 R^2 = (2c^2 - a^2 - b^2)/10, C22 R^2 = (a^2 - b^2)/20, R = a (docs/design.md section 4).
  static Degree2 from_ellipsoid(S mu, S a, S b, S c) noexcept {
    S c20, c22, r_ref;
    ellipsoid_coefficients(a, b, c, c20, c22, r_ref);
    return Degree2(mu, c20, c22, r_ref);
  }
  static void ellipsoid_coefficients(S a, S b, S c, S& c20, S& c22, S& r_ref) noexcept {
    r_ref = a;
    const S r2 = a * a;
    c20 = (2 * c * c - a * a - b * b) / (10 * r2);
    c22 = (a * a - b * b) / (20 * r2);
  }

  S mu() const noexcept { return mu_; }
  S c20() const noexcept { return c20_; }
  S c22() const noexcept { return c22_; }
  S r_ref() const noexcept { return r_ref_; }
  /// The series is only valid outside the reference (Brillouin) sphere.
  bool inside(const Vec3<S>& x_B) const noexcept {
    return !(fixed_order::squared_norm(x_B) >= r_ref_ * r_ref_);
  }
  bool valid() const noexcept {
    return std::isfinite(mu_) && mu_ > S(0) && std::isfinite(c20_) && std::isfinite(c22_) &&
           std::isfinite(r_ref_) && r_ref_ > S(0);
  }

  void evaluate(const Vec3<S>& x, S* U, Vec3<S>* a, Mat3<S>* H) const noexcept {
    using std::sqrt;
    // Sums in a fixed order, as the batched lanes perform them (simd/fixed_order.hpp).
    const S r2 = fixed_order::squared_norm(x);
    const S ir2 = S(1) / r2;
    const S ir = sqrt(ir2);
    const S ir3 = ir * ir2;
    const S ir5 = ir3 * ir2;
    const Vec3<S> Qx = q_.cwiseProduct(x);
    const S q = fixed_order::dot(x, Qx);
    const S mq5 = mu_ * q * ir5;  // non-central potential mu q / r^5
    if (U) *U = mu_ * ir + mq5;
    if (a) *a = (2 * mu_ * ir5) * Qx - (mu_ * ir3 + 5 * mq5 * ir2) * x;
    if (H) {
      // Point mass: mu (3 x x^T/r^5 - I/r^3). Non-central: mu [2Q/r^5 - 10 (Qx x^T + x x^T Q)/r^7
      //   - 5 q I/r^7 + 35 q x x^T/r^9].
      const S m5 = mu_ * ir5, m7 = m5 * ir2;
      *H = (3 * m5 + 35 * mq5 * ir2 * ir2) * (x * x.transpose()) -
           (10 * m7) * (Qx * x.transpose() + x * Qx.transpose());
      H->diagonal() += 2 * m5 * q_;
      H->diagonal().array() -= mu_ * ir3 + 5 * mq5 * ir2;
    }
  }

  /// grad_x tr(H_nc(x) J) for symmetric J (third derivative of the non-central part, contracted with J).
  Vec3<S> coupling_gradient(const Vec3<S>& x, const Mat3<S>& J) const noexcept {
    using std::sqrt;
    namespace fo = fixed_order;
    const S r2 = fo::squared_norm(x);
    const S ir2 = S(1) / r2;
    const S ir7 = ir2 * ir2 * ir2 / sqrt(r2);
    const S ir9 = ir7 * ir2;
    const Vec3<S> Qx = q_.cwiseProduct(x);
    const Vec3<S> Jx = fo::mul(J, x);
    const S q = fo::dot(x, Qx);
    const S trJ = fo::trace(J);
    const S trQJ = fo::dot(q_, J.diagonal());
    const S xJQx = fo::dot(Jx, Qx);
    const S xJx = fo::dot(x, Jx);
    const Vec3<S> QJx = q_.cwiseProduct(Jx);
    const Vec3<S> JQx = fo::mul(J, Qx);
    Vec3<S> g = (-10 * trQJ * ir7 + 140 * xJQx * ir9 + 35 * q * trJ * ir9 - 315 * q * xJx * ir9 * ir2) * x;
    g += (-20 * ir7) * (QJx + JQx) + (-10 * trJ * ir7 + 70 * xJx * ir9) * Qx + (70 * q * ir9) * Jx;
    return mu_ * g;
  }

 private:
  S mu_ = S(1), c20_ = S(0), c22_ = S(0), r_ref_ = S(1);
  Vec3<S> q_ = Vec3<S>::Zero();  // the diagonal of Q
};

}  // namespace tse3gnc::gravity
