// A gravity field with a switchable domain check, and the small body's surface for collision checks.
//
// The closed loop can either stop when the truth enters a field's domain of invalidity (the physical
// answer: the spacecraft has hit the body) or flag it and go on with the field's exterior expansion (to
// reproduce cases such as the paper's Bennu transfer, whose straight path crosses the body). Either way the
// record says so: nothing computed inside the body is passed off as valid.
#pragma once

#include "tse3gnc/dynamics/gravity/field.hpp"
#include "tse3gnc/dynamics/wrench.hpp"

namespace tse3gnc::sim {

template <class Field>
struct Domain : gravity::FieldBase<Domain<Field>, typename Field::Scalar> {
  using S = typename Field::Scalar;
  Field field{};
  bool check = true;  ///< false: inside() is never reported (flag-and-continue mode)

  Domain() = default;
  Domain(const Field& f, bool check_domain) : field(f), check(check_domain) {}

  void evaluate(const Vec3<S>& x, S* U, Vec3<S>* a, Mat3<S>* H) const noexcept { field.evaluate(x, U, a, H); }
  S mu() const noexcept { return field.mu(); }
  bool inside(const Vec3<S>& x) const noexcept { return check && field.inside(x); }
  bool valid() const noexcept { return field.valid(); }
  Vec3<S> coupling_gradient(const Vec3<S>& x, const Mat3<S>& J) const noexcept {
    return field.coupling_gradient(x, J);
  }
  bool wrench_terms(const Vec3<S>& x, const Mat3<S>& J, Vec3<S>& a, Mat3<S>& H, Vec3<S>& cg) const noexcept {
    const bool in = gravity::wrench_terms(field, x, J, a, H, cg);
    return check && in;
  }
};

/// (x/a)^2 + (y/b)^2 + (z/c)^2 of a point in B: < 1 inside the body's ellipsoid.
template <class S>
inline S ellipsoid_level(const Vec3<S>& x_B, const Vec3<S>& semi_axes) noexcept {
  return x_B.cwiseQuotient(semi_axes).squaredNorm();
}

}  // namespace tse3gnc::sim
