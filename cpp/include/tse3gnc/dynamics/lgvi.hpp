// The Lie-group variational integrator of Lee, Leok and McClamroch (T. Lee, M. Leok, N. H. McClamroch, "Lie
// group variational integrators for the full body problem", CMAME 196, 2007; docs/design.md section 4), for
// the rigid spacecraft in a gravity field rotating about z. With h = dt, Pi = J omega_k + h/2 M_k:
//   h Pi^ = F J_d - J_d F^T,  J_d = tr(J)/2 I - J          (implicit, F in SO(3))
//   R_{k+1} = R_k F
//   r_{k+1} = r_k + h v_k + h^2/(2m) F_k                   (v, F in N)
//   J omega_{k+1} = F^T Pi + h/2 M_{k+1}
//   v_{k+1} = v_k + h/(2m) (F_k + F_{k+1})
// M and F are the gravity wrench at (t_k, x_k) and (t_{k+1}, x_{k+1}) plus the control wrench, held over the
// step. The map is symplectic (a kick-drift-kick splitting whose drift is the discrete free rigid body), so
// R stays in SO(3) (to round-off, with a Newton-Schulz polish per step) and the energy (the Jacobi integral
// when the field spins) has no drift.
//
// The implicit equation is solved in the Cayley parameter F = (I + f^)(I - f^)^-1, for which it reads
//   G(f) = h Pi + h Pi x f + (h Pi . f) f - 2 J f = 0
// (multiply h Pi^ = F J_d - J_d F^T by (I - f^) on the left and (I + f^) on the right): a polynomial, no
// trigonometry, solved by Newton (chord steps between Newton steps) to round-off: two iterations for the
// Table 2 tumble at dt = 0.01 s. The discrete map has a solution only while the step's rotation is
// moderate (for an isotropic body sin(angle) = |h Pi|/J, so |omega| dt <= 1); beyond it: not_converged.
//
// In a spinning field the potential depends on t; the splitting is then symplectic on the extended phase
// space and equivariant under the joint rotation of space and time, so the Jacobi integral
// E - spin_rate e_z . L is the quantity whose error stays bounded.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "tse3gnc/conventions.hpp"
#include "tse3gnc/dynamics/state.hpp"
#include "tse3gnc/dynamics/wrench.hpp"
#include "tse3gnc/lie/so3.hpp"

namespace tse3gnc::dynamics {

inline constexpr int kLgviMaxNewton = 30;

/// Solve h Pi^ = F J_d - J_d F^T for F (Cayley-Newton), with Jinv = J^-1 given. False if not converged.
template <class S>
inline bool lgvi_solve_rotation(const Mat3<S>& J, const Mat3<S>& Jinv, const Vec3<S>& hPi,
                                Mat3<S>& F) noexcept {
  // Second-order start: f = (2J)^-1 (h Pi + h Pi x f) with f on the right from first order.
  Vec3<S> f = (Jinv * hPi) / S(2);
  f += (Jinv * hPi.cross(f)) / S(2);
  const S tiny = std::numeric_limits<S>::min();
  Mat3<S> DGinv = Mat3<S>::Zero();  // set on the first (Newton) iteration
  bool converged = false;
  for (int it = 0; it < kLgviMaxNewton; ++it) {
    const S pf = hPi.dot(f);
    const Vec3<S> G = hPi + hPi.cross(f) + pf * f - 2 * (J * f);
    // Newton on the first iteration and every third one; chord steps (the same Jacobian) in between: from the
    // second-order start the Jacobian hardly changes, so a chord step converges as fast as a Newton step.
    const bool newton = it % 3 == 0;
    if (newton) {
      Mat3<S> DG = so3::hat<S>(hPi) + f * hPi.transpose() - 2 * J;
      DG.diagonal().array() += pf;
      DGinv = DG.inverse();
    }
    const Vec3<S> df = DGinv * G;
    f -= df;
    // After a Newton correction eps (relative) the error left is ~ |f|^2 eps^2 (G'' ~ h Pi ~ 2 J f), after a
    // chord correction ~ |f| eps_prev eps: both below round-off under these bounds (eps <= 1e-4 keeps the
    // iteration in its asymptotic regime). Testing them costs nothing and saves the last iteration.
    const S fn = f.cwiseAbs().maxCoeff();
    const S eps_rel = df.cwiseAbs().maxCoeff() / (fn + tiny);
    if (!(eps_rel == eps_rel)) return false;  // NaN: singular Jacobian
    const S bound = newton ? S(1e-9) : S(1e-12);
    if (eps_rel <= S(1e-4) && eps_rel * std::max(fn, S(1e-7)) <= bound) {
      converged = true;
      break;
    }
  }
  if (!converged || !f.allFinite()) return false;
  // cay(f) = I + 2/(1 + |f|^2) (f^ + f^ f^), with f^ f^ = f f^T - |f|^2 I.
  const S f2 = f.squaredNorm();
  const S c = S(2) / (1 + f2);
  F = (c * f) * f.transpose();
  F.diagonal().array() += 1 - c * f2;
  const Vec3<S> cf = c * f;
  F(0, 1) -= cf(2);
  F(1, 0) += cf(2);
  F(0, 2) += cf(1);
  F(2, 0) -= cf(1);
  F(1, 2) -= cf(0);
  F(2, 1) += cf(0);
  return true;
}

/// As above, inverting J here.
template <class S>
inline bool lgvi_solve_rotation(const Mat3<S>& J, const Vec3<S>& hPi, Mat3<S>& F) noexcept {
  return lgvi_solve_rotation<S>(J, Mat3<S>(J.inverse()), hPi, F);
}

namespace detail {
/// One Newton-Schulz step towards the nearest rotation, R (3I - R^T R)/2: a round-off-level correction.
/// Without it the orthogonality error of R random-walks (2e-13 after 1e6 steps) and, because v is stored in
/// S, every step's v_N = R v, v = R^T v_N scales the velocity by R R^T != I: a systematic momentum drift.
template <class S>
inline Mat3<S> polish_rotation(const Mat3<S>& R) noexcept {
  Mat3<S> E = fixed_order::tmul33(R, R);  // fixed order: the batched lanes equal it (simd/fixed_order.hpp)
  E = -E;
  E.diagonal().array() += S(3);
  return fixed_order::mul33(R, E) / S(2);
}

/// cos and sin of the body's rotation angle at t and at t + h; the second from the first by the small
/// rotation spin_rate h (a series below 1e-3 rad, exact to 1e-21), so a step costs one sincos.
template <class S>
struct SpinPair {
  S c0, s0, c1, s1;
  S cd, sd;  // the small rotation spin_rate h
  SpinPair(S spin_rate, S t, S h) noexcept {
    using std::cos;
    using std::sin;
    const S a = spin_rate * t, d = spin_rate * h;
    c0 = cos(a);
    s0 = sin(a);
    if (std::abs(d) < S(1e-3)) {
      const S d2 = d * d;
      cd = 1 - d2 / 2 * (1 - d2 / 12);
      sd = d * (1 - d2 / 6 * (1 - d2 / 20));
    } else {
      cd = cos(d);
      sd = sin(d);
    }
    c1 = c0 * cd - s0 * sd;
    s1 = s0 * cd + c0 * sd;
  }
};

/// The gravity wrench at (R, r) with R_NB = Rz(angle), given by (c, s); false if r is in the invalid domain.
template <class S, class Field>
inline bool wrench_cs(const Field& f, const RigidBody<S>& body, S c, S s, const Mat3<S>& R, const Vec3<S>& r,
                      Vec6<S>& w) noexcept {
  // R_NB^T v = [c v0 + s v1, -s v0 + c v1, v2], row by row for R.
  const Vec3<S> r_B(c * r(0) + s * r(1), -s * r(0) + c * r(1), r(2));
  Mat3<S> R_SB;
  R_SB.row(0) = c * R.row(0) + s * R.row(1);
  R_SB.row(1) = -s * R.row(0) + c * R.row(1);
  R_SB.row(2) = R.row(2);
  return gravity_wrench_outside<S>(f, body, R_SB, r_B, w);  // the domain check and the wrench in one call
}

/// NaN and Inf propagate through a sum, so one isfinite covers the state (a finite state whose entries sum
/// past the overflow threshold, 1e308, is refused too).
template <class S>
inline bool finite_state(const State<S>& x) noexcept {
  using std::isfinite;
  return isfinite(x.R.sum() + x.r.sum() + x.omega.sum() + x.v.sum());
}
}  // namespace detail

/// One LGVI step of length dt from time t; u_c = [M; F] in S held over the step. On failure x is unchanged.
template <class S, class Field>
inline Status lgvi_step(const RigidBody<S>& body, const Field& f, detail::nd<S> spin_rate, detail::nd<S> t,
                        const detail::nd<Vec6<S>>& u_c, detail::nd<S> dt, State<S>& x) noexcept {
  using std::isfinite;
  if (!isfinite(dt) || !(dt > S(0)) || !isfinite(t) || !isfinite(spin_rate)) return Status::invalid_argument;
  if (!detail::finite_state(x) || !isfinite(u_c.sum())) return Status::non_finite_input;
  const S h = dt;
  const S m = body.mass;
  const detail::SpinPair<S> sc(spin_rate, t, h);
  Vec6<S> w0;
  if (!detail::wrench_cs(f, body, sc.c0, sc.s0, x.R, x.r, w0)) return Status::inside_body;
  w0 += u_c;
  const Vec3<S> F0 = x.R * w0.template tail<3>();  // in N
  const Vec3<S> vN = x.R * x.v;
  const Vec3<S> Pi = body.J * x.omega + (h / 2) * w0.template head<3>();
  const Mat3<S> Jinv = body.J.inverse();  // fixed-size 3x3: closed form, no allocation
  Mat3<S> Fk;
  if (!lgvi_solve_rotation<S>(body.J, Jinv, Vec3<S>(h * Pi), Fk)) return Status::not_converged;
  const Mat3<S> R1 = detail::polish_rotation<S>(x.R * Fk);
  const Vec3<S> r1 = x.r + h * vN + (h * h / (2 * m)) * F0;
  Vec6<S> w1;
  if (!detail::wrench_cs(f, body, sc.c1, sc.s1, R1, r1, w1)) return Status::inside_body;
  w1 += u_c;
  const Vec3<S> Jw1 = Fk.transpose() * Pi + (h / 2) * w1.template head<3>();
  const Vec3<S> vN1 = vN + (h / (2 * m)) * (F0 + R1 * w1.template tail<3>());
  State<S> y;
  y.R = R1;
  y.r = r1;
  y.omega = Jinv * Jw1;
  y.v = R1.transpose() * vN1;
  if (!detail::finite_state(y)) return Status::non_finite_input;
  x = y;
  return Status::ok;
}

}  // namespace tse3gnc::dynamics
