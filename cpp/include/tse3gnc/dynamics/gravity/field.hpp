// The common interface of the gravity fields (docs/design.md section 4), as a CRTP base.
//
// Every field is expressed in the small-body frame B. U > 0 is the gravitational potential (per unit mass),
// a = +grad U the acceleration and H = Hess U its Hessian. A derived class provides
//   void evaluate(const Vec3<S>& x_B, S* U, Vec3<S>* a, Mat3<S>* H) const noexcept;  // null = not wanted
//   S mu() const noexcept;                       // GM of the body (the point-mass term of the wrench)
//   bool inside(const Vec3<S>& x_B) const noexcept;  // true where the model is not valid
//   Vec3<S> coupling_gradient(const Vec3<S>& x_B, const Mat3<S>& J_B) const noexcept;
// and may replace the base's wrench_terms (the three queries of the wrench in one call).
// where coupling_gradient = grad_x tr((H(x) - H_pm(x)) J_B), the gradient of the non-central Hessian
// contracted with a symmetric matrix (third derivatives of U). The wrench uses it so that the force and the
// torque derive from one second-order potential energy; a field may return zero there (the term is ~1e-10 of
// the force at 1 km from Bennu), at the price of that small inconsistency.
#pragma once

#include <cmath>
#include <type_traits>

#include "tse3gnc/conventions.hpp"

namespace tse3gnc::gravity {

template <class Derived, class S>
struct FieldBase {
  using Scalar = S;

  const Derived& derived() const noexcept { return static_cast<const Derived&>(*this); }

  S potential(const Vec3<S>& x_B) const noexcept {
    S U;
    derived().evaluate(x_B, &U, nullptr, nullptr);
    return U;
  }
  Vec3<S> acceleration(const Vec3<S>& x_B) const noexcept {
    Vec3<S> a;
    derived().evaluate(x_B, nullptr, &a, nullptr);
    return a;
  }
  Mat3<S> hessian(const Vec3<S>& x_B) const noexcept {
    Mat3<S> H;
    derived().evaluate(x_B, nullptr, nullptr, &H);
    return H;
  }
  /// What the extended-body wrench needs at x_B (dynamics/wrench.hpp): a, H and coupling_gradient(x_B, J_B),
  /// and whether x_B is inside (the return value). Always computes the three; a field may do it in one pass
  /// (Polyhedron: one loop over the edges and one over the faces instead of five).
  bool wrench_terms(const Vec3<S>& x_B, const Mat3<S>& J_B, Vec3<S>& a, Mat3<S>& H,
                    Vec3<S>& coupling) const noexcept {
    derived().evaluate(x_B, nullptr, &a, &H);
    coupling = derived().coupling_gradient(x_B, J_B);
    return derived().inside(x_B);
  }
};

namespace detail {
template <class T>
struct member_class {};
template <class C, class R, class... A>
struct member_class<R (C::*)(A...) const noexcept> {
  using type = C;
};
/// True when F itself declares wrench_terms (not inherited from the FieldBase of another type).
template <class F, class = void>
struct declares_wrench_terms : std::false_type {};
template <class F>
struct declares_wrench_terms<F, std::void_t<typename member_class<decltype(&F::wrench_terms)>::type>>
    : std::is_same<typename member_class<decltype(&F::wrench_terms)>::type, F> {};
}  // namespace detail

/// The wrench's three queries of f at x_B (a, H, coupling_gradient(x_B, J_B)) and whether x_B is inside: in
/// one call where f's own type declares wrench_terms (Polyhedron: one pass over the edges and one over the
/// faces), else through f's own evaluate, coupling_gradient and inside, so that a type derived from a field
/// that hides one of them (e.g. a different domain check) keeps its own; FieldBase::wrench_terms would call
/// the base field's.
template <class F, class S>
inline bool wrench_terms(const F& f, const Vec3<S>& x_B, const Mat3<S>& J_B, Vec3<S>& a, Mat3<S>& H,
                         Vec3<S>& coupling) noexcept {
  if constexpr (detail::declares_wrench_terms<F>::value) {
    return f.wrench_terms(x_B, J_B, a, H, coupling);
  } else {
    f.evaluate(x_B, nullptr, &a, &H);
    coupling = f.coupling_gradient(x_B, J_B);
    return f.inside(x_B);
  }
}

namespace detail {

/// Point-mass terms mu/r, -mu x/r^3, mu (3 x x^T - r^2 I)/r^5, written into the requested outputs.
template <class S>
inline void point_mass_terms(S mu, const Vec3<S>& x, S* U, Vec3<S>* a, Mat3<S>* H) noexcept {
  using std::sqrt;
  const S r2 = x.squaredNorm();
  const S ir = S(1) / sqrt(r2);
  const S mu_ir3 = mu * ir * ir * ir;
  if (U) *U = mu * ir;
  if (a) *a = -mu_ir3 * x;
  if (H) {
    const S k = 3 * mu_ir3 * ir * ir;
    *H = k * (x * x.transpose());
    H->diagonal().array() -= mu_ir3;
  }
}

/// grad_x tr(H_pm(x) J) for U = mu/r and a symmetric J: the third derivative of mu/r contracted with J.
/// With r = |x|: mu [ 3 tr(J) x/r^5 + 6 J x/r^5 - 15 (x^T J x) x/r^7 ].
template <class S>
inline Vec3<S> point_mass_coupling_gradient(S mu, const Vec3<S>& x, const Mat3<S>& J) noexcept {
  using std::sqrt;
  const S r2 = x.squaredNorm();
  const S ir2 = S(1) / r2;
  const S ir5 = ir2 * ir2 / sqrt(r2);
  const Vec3<S> Jx = J * x;
  return mu * ir5 * ((3 * J.trace() - 15 * x.dot(Jx) * ir2) * x + 6 * Jx);
}

}  // namespace detail

}  // namespace tse3gnc::gravity
