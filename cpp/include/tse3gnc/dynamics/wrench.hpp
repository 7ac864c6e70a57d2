// The gravity wrench on the extended spacecraft, written once for every field (docs/design.md section 4).
//
// clang-format off
// Potential energy of the body to second order in its size (rho = offset of a mass element from the centre
// of mass, int rho rho^T dm = tr(J)/2 I - J):
//   V(x, R) = -int U(x + R rho) dm = -m U(x) - 1/2 tr(H(x) (tr(J)/2 I - J_B)),   J_B = R J R^T,
// with x the centre of mass in B and R = R_SB. For a harmonic field (tr H = 0) V = -m U + 1/2 tr(H J_B).
//   Force   F_B = -grad_x V = m a - 1/2 grad tr(H J_B)
//               = F_pm + m (a - a_pm) - 1/2 grad tr(H_nc J_B)   (the last term: field.coupling_gradient)
//           with the point-mass part, the corrected Eq. 18,
//               F_pm = -(m mu/r^3) (x + 3/(m r^2) (J_B x + (tr J - 5 x^T J_B x / r^2) x / 2)).
//   Torque  M_S = -dV/dTheta for R -> R exp(Theta^):
//               M_S = sum eps_ijk (J H_S)_kj e_i,   H_S = R^T H R,
//           which for U = mu/r is Eq. 20, 3 mu/r^5 (R^T x) x J (R^T x).
// clang-format on
// Force and torque are therefore the exact derivatives of one energy V (tests check this by finite
// differences), which the variational integrator needs for its conservation properties.
#pragma once

#include <cmath>
#include <type_traits>

#include "tse3gnc/conventions.hpp"
#include "tse3gnc/dynamics/gravity/field.hpp"
#include "tse3gnc/dynamics/state.hpp"
#include "tse3gnc/simd/fixed_order.hpp"

namespace tse3gnc::dynamics {

namespace detail {
/// Deduce S from the body only, so that Eigen expressions and plain numbers convert at the call.
template <class T>
struct nondeduced {
  using type = T;
};
template <class T>
using nd = typename nondeduced<T>::type;

/// The axial vector of the antisymmetric part times 2: [A32 - A23, A13 - A31, A21 - A12].
template <class S>
inline Vec3<S> axial2(const Mat3<S>& A) noexcept {
  return Vec3<S>(A(2, 1) - A(1, 2), A(0, 2) - A(2, 0), A(1, 0) - A(0, 1));
}
}  // namespace detail

/// R_NB(t) = exp(spin_rate t e_z^): B components to N components.
template <class S>
inline Mat3<S> rotation_NB(S spin_rate, S t) noexcept {
  using std::cos;
  using std::sin;
  const S th = spin_rate * t;
  const S c = cos(th), s = sin(th);
  Mat3<S> R;
  R << c, -s, S(0), s, c, S(0), S(0), S(0), S(1);
  return R;
}

/// The gravity wrench (gravity_wrench below) into w, and false if r_B is inside the field's domain
/// (field.inside; w is then computed all the same). The field's three queries in one call
/// (FieldBase::wrench_terms).
template <class S, class Field>
inline bool gravity_wrench_outside(const Field& f, const RigidBody<S>& body, const detail::nd<Mat3<S>>& R_SB,
                                   const detail::nd<Vec3<S>>& r_B, Vec6<S>& w) noexcept {
  using std::sqrt;
  // The products in a fixed order, as the batched lanes perform them (simd/fixed_order.hpp).
  namespace fo = fixed_order;
  const Mat3<S> J_B = fo::mul33t(fo::mul33(R_SB, body.J), R_SB);
  Vec3<S> a, cg;
  Mat3<S> H;
  const bool inside = gravity::wrench_terms(f, r_B, J_B, a, H, cg);  // (field.hpp: whose queries)
  const S mu = f.mu();
  const S m = body.mass;
  const S r2 = fo::squared_norm(r_B);
  const S ir2 = S(1) / r2;
  const S ir3 = ir2 / sqrt(r2);
  const Vec3<S> Jx = fo::mul(J_B, r_B);
  // Corrected Eq. 18 (exact second-order force of a point mass) plus the non-central acceleration.
  const S k = (3 * ir2 / m) * (fo::trace(body.J) - 5 * fo::dot(r_B, Jx) * ir2) / 2;
  Vec3<S> F_B = (-m * mu * ir3) * ((1 + k) * r_B + (3 * ir2 / m) * Jx) + m * (a + mu * ir3 * r_B);
  F_B -= cg / 2;  // every field provides it (field.hpp: zero for a point mass)
  // M_S = R^T axial2(J_B H): the axial vector of an antisymmetric part transforms as a vector. Only the six
  // off-diagonal entries of J_B H are needed: row i of J_B (= column i, symmetric) times column j of H.
  const Vec3<S> ax(fo::dot(J_B.col(2), H.col(1)) - fo::dot(J_B.col(1), H.col(2)),
                   fo::dot(J_B.col(0), H.col(2)) - fo::dot(J_B.col(2), H.col(0)),
                   fo::dot(J_B.col(1), H.col(0)) - fo::dot(J_B.col(0), H.col(1)));
  w.template head<3>() = fo::tmul(R_SB, ax);
  w.template tail<3>() = fo::tmul(R_SB, F_B);
  return !inside;
}

/// Gravity wrench [M_S; F_S] in S on a body at r_B (in B) with attitude R_SB (S to B). Valid outside the
/// field's domain only (check field.inside(r_B) first).
template <class S, class Field>
inline Vec6<S> gravity_wrench(const Field& f, const RigidBody<S>& body, const detail::nd<Mat3<S>>& R_SB,
                              const detail::nd<Vec3<S>>& r_B) noexcept {
  Vec6<S> w;
  gravity_wrench_outside<S>(f, body, R_SB, r_B, w);
  return w;
}

/// The second-order potential energy V(x, R) of the extended body (see the header comment); for tests and
/// the Jacobi integral.
template <class S, class Field>
inline S gravity_potential_energy(const Field& f, const RigidBody<S>& body, const detail::nd<Mat3<S>>& R_SB,
                                  const detail::nd<Vec3<S>>& r_B) noexcept {
  S U;
  Mat3<S> H;
  f.evaluate(r_B, &U, nullptr, &H);
  const Mat3<S> J_B = R_SB * body.J * R_SB.transpose();
  return -body.mass * U - H.trace() * body.J.trace() / 4 + (H.cwiseProduct(J_B)).sum() / 2;
}

/// The wrench in S for a state in N at time t (the field rotates: r_B = R_NB^T r, R_SB = R_NB^T R).
template <class S, class Field>
inline Vec6<S> gravity_wrench_at(const Field& f, const RigidBody<S>& body, detail::nd<S> spin_rate,
                                 detail::nd<S> t, const State<S>& x) noexcept {
  const Mat3<S> R_NB = rotation_NB(spin_rate, t);
  return gravity_wrench<S>(f, body, R_NB.transpose() * x.R, R_NB.transpose() * x.r);
}

/// The acceleration of a point at r_N (in N) at time t, in N.
template <class S, class Field>
inline Vec3<S> gravity_acceleration_N(const Field& f, S spin_rate, S t, const Vec3<S>& r_N) noexcept {
  const Mat3<S> R_NB = rotation_NB(spin_rate, t);
  return R_NB * f.acceleration(Vec3<S>(R_NB.transpose() * r_N));
}

/// True if the state's position lies in the field's invalid domain at time t.
template <class S, class Field>
inline bool inside_at(const Field& f, S spin_rate, S t, const Vec3<S>& r_N) noexcept {
  return f.inside(Vec3<S>(rotation_NB(spin_rate, t).transpose() * r_N));
}

/// Total energy T + V(t) of the uncontrolled motion (V is time dependent when the body spins).
template <class S, class Field>
inline S total_energy(const Field& f, const RigidBody<S>& body, detail::nd<S> spin_rate, detail::nd<S> t,
                      const State<S>& x) noexcept {
  const Mat3<S> R_NB = rotation_NB(spin_rate, t);
  const S T = (x.omega.dot(body.J * x.omega) + body.mass * x.v.squaredNorm()) / 2;
  return T + gravity_potential_energy<S>(f, body, R_NB.transpose() * x.R, R_NB.transpose() * x.r);
}

/// The Jacobi integral E - spin_rate e_z . L_N (L the total angular momentum about the origin of N),
/// conserved by the uncontrolled motion in a field rotating uniformly about z.
template <class S, class Field>
inline S jacobi_integral(const Field& f, const RigidBody<S>& body, detail::nd<S> spin_rate, detail::nd<S> t,
                         const State<S>& x) noexcept {
  const Vec3<S> L = x.r.cross(body.mass * (x.R * x.v)) + x.R * (body.J * x.omega);
  return total_energy<S>(f, body, spin_rate, t, x) - spin_rate * L(2);
}

}  // namespace tse3gnc::dynamics
