// The Lie-group variational integrator of Lee, Leok and McClamroch (DESIGN.md 4; T. Lee, M. Leok,
// N. H. McClamroch, "Lie group variational integrators for the full body problem", CMAME 196, 2007), for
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
// trigonometry, solved by Newton to round-off in a handful of iterations.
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

/// Solve h Pi^ = F J_d - J_d F^T for F (Cayley-Newton). Returns false if Newton did not converge.
template <class S>
inline bool lgvi_solve_rotation(const Mat3<S>& J, const Vec3<S>& hPi, Mat3<S>& F) noexcept {
  using std::abs;
  const Mat3<S> Jinv2 = J.inverse() / S(2);
  // Second-order start: f = (2J)^-1 (h Pi + h Pi x f) with f on the right from first order.
  Vec3<S> f = Jinv2 * hPi;
  f += Jinv2 * hPi.cross(f);
  const S tiny = std::numeric_limits<S>::min();
  bool converged = false;
  for (int it = 0; it < kLgviMaxNewton; ++it) {
    const S pf = hPi.dot(f);
    const Vec3<S> G = hPi + hPi.cross(f) + pf * f - 2 * (J * f);
    Mat3<S> DG = so3::hat<S>(hPi) + f * hPi.transpose() - 2 * J;
    DG.diagonal().array() += pf;
    const Vec3<S> df = DG.inverse() * G;
    if (!df.allFinite()) return false;
    f -= df;
    // Quadratic convergence with a constant ~|f|^2 (G'' ~ h Pi ~ 2 J f): after a relative correction eps the
    // error left is ~ |f|^2 eps^2, below round-off once |f| eps <= 1e-9 (eps <= 1e-4 keeps it in the
    // quadratic regime). The check costs nothing and saves the last iteration.
    const S fn = f.cwiseAbs().maxCoeff();
    const S eps_rel = df.cwiseAbs().maxCoeff() / (fn + tiny);
    if (eps_rel <= S(1e-4) && eps_rel * std::max(fn, S(1e-7)) <= S(1e-9)) {
      converged = true;
      break;
    }
  }
  if (!converged || !f.allFinite()) return false;
  // cay(f) = I + 2/(1 + |f|^2) (f^ + f^ f^).
  const Mat3<S> K = so3::hat<S>(f);
  F = Mat3<S>::Identity() + (S(2) / (1 + f.squaredNorm())) * (K + K * K);
  return true;
}

namespace detail {
/// One Newton-Schulz step towards the nearest rotation, R (3I - R^T R)/2: a round-off-level correction.
/// Without it the orthogonality error of R random-walks (2e-13 after 1e6 steps) and, because v is stored in
/// S, every step's v_N = R v, v = R^T v_N scales the velocity by R R^T != I: a systematic momentum drift.
template <class S>
inline Mat3<S> polish_rotation(const Mat3<S>& R) noexcept {
  Mat3<S> E = R.transpose() * R;
  E = -E;
  E.diagonal().array() += S(3);
  return R * E / S(2);
}

/// The gravity wrench at (t, R, r), or false if r lies in the field's invalid domain.
template <class S, class Field>
inline bool wrench_N(const Field& f, const RigidBody<S>& body, S spin_rate, S t, const Mat3<S>& R,
                     const Vec3<S>& r, Vec6<S>& w) noexcept {
  const Mat3<S> R_NB = rotation_NB(spin_rate, t);
  const Vec3<S> r_B = R_NB.transpose() * r;
  if (f.inside(r_B)) return false;
  w = gravity_wrench<S>(f, body, R_NB.transpose() * R, r_B);
  return true;
}
}  // namespace detail

/// One LGVI step of length dt from time t; u_c = [M; F] in S held over the step. On failure x is unchanged.
template <class S, class Field>
inline Status lgvi_step(const RigidBody<S>& body, const Field& f, detail::nd<S> spin_rate, detail::nd<S> t,
                        const detail::nd<Vec6<S>>& u_c, detail::nd<S> dt, State<S>& x) noexcept {
  using std::isfinite;
  if (!isfinite(dt) || !(dt > S(0)) || !isfinite(t) || !isfinite(spin_rate)) return Status::invalid_argument;
  if (!x.all_finite() || !u_c.allFinite()) return Status::non_finite_input;
  const S h = dt;
  const S m = body.mass;
  Vec6<S> w0;
  if (!detail::wrench_N(f, body, spin_rate, t, x.R, x.r, w0)) return Status::inside_body;
  w0 += u_c;
  const Vec3<S> F0 = x.R * w0.template tail<3>();  // in N
  const Vec3<S> vN = x.R * x.v;
  const Vec3<S> Pi = body.J * x.omega + (h / 2) * w0.template head<3>();
  Mat3<S> Fk;
  if (!lgvi_solve_rotation<S>(body.J, Vec3<S>(h * Pi), Fk)) return Status::not_converged;
  const Mat3<S> R1 = detail::polish_rotation<S>(x.R * Fk);
  const Vec3<S> r1 = x.r + h * vN + (h * h / (2 * m)) * F0;
  Vec6<S> w1;
  if (!detail::wrench_N(f, body, spin_rate, t + h, R1, r1, w1)) return Status::inside_body;
  w1 += u_c;
  const Vec3<S> Jw1 = Fk.transpose() * Pi + (h / 2) * w1.template head<3>();
  const Vec3<S> vN1 = vN + (h / (2 * m)) * (F0 + R1 * w1.template tail<3>());
  State<S> y;
  y.R = R1;
  y.r = r1;
  y.omega = body.J.inverse() * Jw1;  // fixed-size 3x3: closed-form inverse, no allocation
  y.v = R1.transpose() * vN1;
  if (!y.all_finite()) return Status::non_finite_input;
  x = y;
  return Status::ok;
}

}  // namespace tse3gnc::dynamics
