// The field of a point mass (or a sphere, outside it): U = mu/r (docs/design.md section 4).
#pragma once

#include "tse3gnc/dynamics/gravity/field.hpp"

namespace tse3gnc::gravity {

template <class S>
struct PointMass : FieldBase<PointMass<S>, S> {
  PointMass() = default;
  explicit PointMass(S mu) noexcept : mu_(mu) {}

  S mu() const noexcept { return mu_; }
  /// A point mass is valid everywhere except at the origin itself (where nothing is finite).
  bool inside(const Vec3<S>& x_B) const noexcept { return !(x_B.squaredNorm() > S(0)); }
  bool valid() const noexcept { return std::isfinite(mu_) && mu_ > S(0); }

  void evaluate(const Vec3<S>& x_B, S* U, Vec3<S>* a, Mat3<S>* H) const noexcept {
    detail::point_mass_terms(mu_, x_B, U, a, H);
  }
  /// No non-central part.
  Vec3<S> coupling_gradient(const Vec3<S>&, const Mat3<S>&) const noexcept { return Vec3<S>::Zero(); }

 private:
  S mu_ = S(1);
};

}  // namespace tse3gnc::gravity
