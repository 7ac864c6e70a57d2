// Analytic Jacobians of the TSE(3) filter model (filter/tse3_model.hpp) for the EKF (filter/ekf.hpp), in the
// retraction coordinates xi = [Theta, rho, omega, v] of phi(x, xi) = (g exp(xi_g^), V + xi_V).
//
// Error dynamics. With g = g_hat exp(xi_g^) and V = V_hat + xi_V, g_dot = g V^ gives, to first order,
//   xi_g_dot = -ad_{V_hat} xi_g + xi_V,
// and I V_dot = ad*_V I V + w_grav(g, t) + u (Eq. 11) gives xi_V_dot = D_V xi_V + I^-1 dw/dxi_g xi_g with
//   D_V = [J^-1 ((J w)^ - w^ J), 0; v^, -w^]              (Euler's equation; the v x w term in S),
//   dw/dxi_g = [dM/dTheta, dM/drho; dF/dTheta, dF/drho]   (the gravity wrench of wrench.hpp):
//     dM/dTheta: column j = axial2(J (H_S e_j^ - e_j^ H_S)), H_S = R_SB^T H R_SB (M_S = axial2(J H_S));
//     dM/drho  = D R_SB, row i of D = grad_x tr(H(x) K_i)^T (third derivatives of U through the field's
//                coupling_gradient plus the point-mass part), K_i = R_SB sym(C_i) R_SB^T, C_i(l, j) =
//                sum_k eps_ijk J_kl, since M_i = <C_i, H_S>;
//     dF/dTheta = F_S^ + R_SB^T D^T (F and M derive from one energy V(x, R), so d F_B/dTheta = D^T);
//     dF/drho  = m H_S (the gravity gradient). The Hessian of the second-order term -1/2 grad tr(H J_B) is
//                dropped: it is tr(J)/(m r^2) ~ 1e-7 of m H at 1 km from Bennu (fourth derivatives of U).
// The control wrench u is held in S, so it does not enter A. A is state dependent (gravity, Euler, ad_V):
// this is a plain (not an invariant) linearization.
//
// Discrete transition. Phi_dot = A(t) Phi, Phi(0) = I, by classical RK4 with A evaluated at the RKMK4 stage
// states (dynamics/rkmk4.hpp): the RK4 of the augmented system (x, Phi), so F matches the derivative of the
// rkmk4 step to O(h^5) (tests: central differences of the model's propagation, ~1e-7 relative on a 2.8 rad/s
// tumble at 0.1 s). With method lgvi, F is still this RK4 flow Jacobian (of the continuous dynamics). Process
// noise enters on the right after the step: f(x, u, w) = phi(f(x, u, 0), w), so its Jacobian is the identity.
//
// Measurement Jacobians H = d/dxi [h(phi(x, xi)) (-) h(x)] (measurement.hpp), exact at xi = 0:
//   pose:    blockdiag(Rb^T, R, I, I) with Rb = exp(b_Theta^) (the bias' rotation; I without a bias);
//   se3_log: blockdiag(Ad(exp(b_g^))^-1, I, I) (identity without a bias).
#pragma once

#include <cmath>

#include "tse3gnc/conventions.hpp"
#include "tse3gnc/dynamics/propagate.hpp"
#include "tse3gnc/dynamics/rkmk4.hpp"
#include "tse3gnc/dynamics/wrench.hpp"
#include "tse3gnc/filter/measurement.hpp"
#include "tse3gnc/filter/tse3_model.hpp"
#include "tse3gnc/lie/se3.hpp"
#include "tse3gnc/lie/so3.hpp"

namespace tse3gnc::filter {

/// d[M_S; F_S]/d[Theta; rho] of the gravity wrench at (R_SB, r_B) for R_SB -> R_SB exp(Theta^) and
/// r_B -> r_B + R_SB rho (both the right perturbation of g). Also returns the wrench itself.
template <class S, class Field>
inline Mat6<S> gravity_wrench_jacobian(const Field& f, const RigidBody<S>& body, const Mat3<S>& R_SB,
                                       const Vec3<S>& r_B, Vec6<S>* wrench = nullptr) noexcept {
  Mat3<S> H;
  f.evaluate(r_B, nullptr, nullptr, &H);
  const Vec6<S> w = dynamics::gravity_wrench<S>(f, body, R_SB, r_B);
  if (wrench) *wrench = w;
  const Mat3<S> H_S = R_SB.transpose() * H * R_SB;
  const Mat3<S>& J = body.J;
  Mat6<S> D6;
  // dM/dTheta: H_S -> H_S + H_S Theta^ - Theta^ H_S.
  for (int j = 0; j < 3; ++j) {
    const Mat3<S> E = so3::hat<S>(Vec3<S>::Unit(j));
    D6.template block<3, 1>(0, j) = dynamics::detail::axial2<S>(Mat3<S>(J * (H_S * E - E * H_S)));
  }
  // D = dM_S/dr_B from M_i = tr(H K_i).
  Mat3<S> D;
  for (int i = 0; i < 3; ++i) {
    Mat3<S> C;
    for (int l = 0; l < 3; ++l)
      for (int jj = 0; jj < 3; ++jj) {
        S c = S(0);
        for (int k = 0; k < 3; ++k) {
          // Levi-Civita eps_{i jj k}.
          const int e = (i == jj || jj == k || i == k) ? 0 : (((jj - i + 3) % 3 == 1) ? 1 : -1);
          if (e != 0) c += S(e) * J(k, l);
        }
        C(l, jj) = c;
      }
    const Mat3<S> K = R_SB * (S(0.5) * (C + C.transpose())) * R_SB.transpose();
    Vec3<S> g = gravity::detail::point_mass_coupling_gradient<S>(f.mu(), r_B, K);
    if constexpr (dynamics::detail::has_coupling<Field, S>::value) g += f.coupling_gradient(r_B, K);
    D.row(i) = g.transpose();
  }
  D6.template block<3, 3>(0, 3) = D * R_SB;
  D6.template block<3, 3>(3, 0) =
      so3::hat<S>(Vec3<S>(w.template tail<3>())) + R_SB.transpose() * D.transpose();
  D6.template block<3, 3>(3, 3) = body.mass * H_S;
  return D6;
}

/// The error-dynamics matrix A of d/dt xi = A xi at the state x (in N) and time t (module header).
template <class S, class Field>
inline Mat12<S> tse3_error_dynamics(const RigidBody<S>& body, const Field& f, S spin_rate, S t,
                                    const State<S>& x) noexcept {
  const Mat3<S> R_NB = dynamics::rotation_NB<S>(spin_rate, t);
  const Mat6<S> Dw =
      gravity_wrench_jacobian<S>(f, body, Mat3<S>(R_NB.transpose() * x.R), Vec3<S>(R_NB.transpose() * x.r));
  const Mat3<S> Jinv = body.J.inverse();
  Mat12<S> A = Mat12<S>::Zero();
  A.template topLeftCorner<6, 6>() = -se3::ad<S>(x.twist());
  A.template block<6, 6>(0, 6).setIdentity();
  A.template block<3, 6>(6, 0) = Jinv * Dw.template topRows<3>();
  A.template block<3, 6>(9, 0) = Dw.template bottomRows<3>() / body.mass;
  const Mat3<S> W = so3::hat<S>(x.omega);
  A.template block<3, 3>(6, 6) = Jinv * (so3::hat<S>(Vec3<S>(body.J * x.omega)) - W * body.J);
  A.template block<3, 3>(9, 6) = so3::hat<S>(x.v);
  A.template block<3, 3>(9, 9) = -W;
  return A;
}

/// Transition F over one RKMK4 step of length h from (x, t) with the control wrench u held: RK4 on
/// Phi_dot = A Phi at the RKMK4 stage states. False if a stage lies inside the field's domain.
template <class S, class Field>
inline bool tse3_step_transition(const RigidBody<S>& body, const Field& f, S spin_rate, S t, const Vec6<S>& u,
                                 S h, const State<S>& x, Mat12<S>& F) noexcept {
  auto accel = [&](S ts, const State<S>& xs, Vec6<S>& out) noexcept {
    if (dynamics::inside_at<S>(f, spin_rate, ts, xs.r)) return false;
    const Vec6<S> w = dynamics::gravity_wrench_at<S>(f, body, spin_rate, ts, xs) + u;
    out = dynamics::twist_rate<S>(body, xs.twist(), w);
    return true;
  };
  auto stage = [&](const Vec6<S>& xi, const Vec6<S>& V) noexcept {
    const se3::Pose<S> e = se3::exp<S>(xi);
    State<S> s;
    s.R = x.R * e.R;
    s.r = x.r + x.R * e.t;
    s.omega = V.template head<3>();
    s.v = V.template tail<3>();
    return s;
  };
  const Vec6<S> V0 = x.twist();
  Vec6<S> L1, L2, L3;
  if (!accel(t, x, L1)) return false;
  const Mat12<S> A1 = tse3_error_dynamics<S>(body, f, spin_rate, t, x);
  // Stage 2.
  Vec6<S> xi = (h / 2) * V0;
  Vec6<S> Vs = V0 + (h / 2) * L1;
  const Vec6<S> K2 = dynamics::detail::dexpinv_right<S>(xi, Vs);
  State<S> s = stage(xi, Vs);
  if (!accel(t + h / 2, s, L2)) return false;
  const Mat12<S> A2 = tse3_error_dynamics<S>(body, f, spin_rate, t + h / 2, s);
  // Stage 3.
  xi = (h / 2) * K2;
  Vs = V0 + (h / 2) * L2;
  const Vec6<S> K3 = dynamics::detail::dexpinv_right<S>(xi, Vs);
  s = stage(xi, Vs);
  if (!accel(t + h / 2, s, L3)) return false;
  const Mat12<S> A3 = tse3_error_dynamics<S>(body, f, spin_rate, t + h / 2, s);
  // Stage 4.
  xi = h * K3;
  Vs = V0 + h * L3;
  s = stage(xi, Vs);
  if (dynamics::inside_at<S>(f, spin_rate, t + h, s.r)) return false;
  const Mat12<S> A4 = tse3_error_dynamics<S>(body, f, spin_rate, t + h, s);
  // RK4 on Phi' = A Phi from Phi = I.
  const Mat12<S> k1 = A1;
  const Mat12<S> k2 = A2 + (h / 2) * (A2 * k1);
  const Mat12<S> k3 = A3 + (h / 2) * (A3 * k2);
  const Mat12<S> k4 = A4 + h * (A4 * k3);
  F = Mat12<S>::Identity() + (h / 6) * (k1 + 2 * k2 + 2 * k3 + k4);
  return F.allFinite();
}

/// Transition F of the model's noise-free propagation over dt (its substeps; each substep's start state from
/// the model's integrator, so the stages follow the trajectory the filter propagates).
template <class S, class Field>
inline Status tse3_transition(const Tse3Model<S, Field>& m, const State<S>& x, const Vec6<S>& u, S t, S dt,
                              Mat12<S>& F) noexcept {
  if (m.substeps < 1 || !(dt > S(0))) return Status::invalid_argument;
  const S h = dt / static_cast<S>(m.substeps);
  State<S> y = x;
  F.setIdentity();
  for (int i = 0; i < m.substeps; ++i) {
    const S ti = t + static_cast<S>(i) * h;
    Mat12<S> Fi;
    if (!tse3_step_transition<S>(m.body, m.field, m.spin_rate, ti, u, h, y, Fi)) return Status::inside_body;
    F = (Fi * F).eval();
    if (i + 1 < m.substeps) {
      const Status st = dynamics::step<S>(m.method, m.body, m.field, m.spin_rate, ti, u, h, y);
      if (st != Status::ok) return st;
    }
  }
  return Status::ok;
}

/// H = d/dxi [h(phi(x, xi)) (-) h(x)] at xi = 0 for the model's measurement and bias (module header).
template <class S, class Field>
inline Mat12<S> tse3_measurement_jacobian(const Tse3Model<S, Field>& m, const State<S>& x) noexcept {
  Mat12<S> H = Mat12<S>::Identity();
  const bool biased = !m.bias.isZero(S(0));
  if (m.measurement == Measurement::pose) {
    if (biased)
      H.template topLeftCorner<3, 3>() = so3::exp<S>(Vec3<S>(m.bias.template head<3>())).transpose();
    H.template block<3, 3>(3, 3) = x.R;
  } else if (biased) {
    H.template topLeftCorner<6, 6>() =
        se3::adjoint<S>(se3::exp<S>(Vec6<S>(m.bias.template head<6>())).inverse());
  }
  return H;
}

/// The EKF's hooks for the TSE(3) model (found by argument-dependent lookup from filter/ekf.hpp).
template <class S, class Field>
inline Status ekf_transition(const Tse3Model<S, Field>& m, const State<S>& x, const State<S>& /*x_pred*/,
                             const Vec6<S>& u, S t, S dt, Mat12<S>& F, Mat12<S>& G) noexcept {
  G.setIdentity();  // f(x, u, w) = phi(f(x, u, 0), w)
  return tse3_transition<S, Field>(m, x, u, t, dt, F);
}
template <class S, class Field>
inline Mat12<S> ekf_measurement_jacobian(const Tse3Model<S, Field>& m, const State<S>& x) noexcept {
  return tse3_measurement_jacobian<S, Field>(m, x);
}

}  // namespace tse3gnc::filter
