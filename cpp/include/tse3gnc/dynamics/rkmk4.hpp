// Classical fourth-order Runge-Kutta-Munthe-Kaas on SE(3) x R^6 (H. Munthe-Kaas, "High order Runge-Kutta
// methods on manifolds", Appl. Numer. Math. 29, 1999), for comparison with the LGVI and for the filter's
// prediction (docs/design.md section 4).
// g = (R, r) evolves as g = g_0 exp(xi), xi_dot = dexp^-1_{-xi}(V) = V + 1/2 [xi, V] + 1/12 [xi, [xi, V]]
// (the series truncated after the terms that order 4 needs), V = [omega; v] by Eq. 11 with the gravity
// wrench evaluated at each stage's pose and time (the field rotates) and the control wrench held.
#pragma once

#include <cmath>

#include "tse3gnc/conventions.hpp"
#include "tse3gnc/dynamics/lgvi.hpp"  // detail::wrench_cs, SpinPair, polish_rotation, finite_state
#include "tse3gnc/dynamics/rigid_body.hpp"
#include "tse3gnc/dynamics/state.hpp"
#include "tse3gnc/lie/se3.hpp"
#include "tse3gnc/simd/fixed_order.hpp"

namespace tse3gnc::dynamics {

namespace detail {
/// [xi, V] = ad_xi V for xi = [th; rho], V = [w; v]: [th x w; rho x w + th x v].
template <class S>
inline Vec6<S> bracket(const Vec6<S>& xi, const Vec6<S>& V) noexcept {
  const Vec3<S> th = xi.template head<3>(), rho = xi.template tail<3>();
  const Vec3<S> w = V.template head<3>(), v = V.template tail<3>();
  Vec6<S> out;
  out.template head<3>() = th.cross(w);
  out.template tail<3>() = rho.cross(w) + th.cross(v);
  return out;
}

template <class S>
inline Vec6<S> dexpinv_right(const Vec6<S>& xi, const Vec6<S>& V) noexcept {
  const Vec6<S> b1 = bracket<S>(xi, V);
  return V + b1 / S(2) + bracket<S>(xi, b1) / S(12);
}
}  // namespace detail

/// One RKMK4 step of length dt from time t; u_c = [M; F] in S held over the step. On failure x is unchanged.
template <class S, class Field>
inline Status rkmk4_step(const RigidBody<S>& body, const Field& f, detail::nd<S> spin_rate, detail::nd<S> t,
                         const detail::nd<Vec6<S>>& u_c, detail::nd<S> dt, State<S>& x) noexcept {
  using std::isfinite;
  if (!isfinite(dt) || !(dt > S(0)) || !isfinite(t) || !isfinite(spin_rate)) return Status::invalid_argument;
  if (!detail::finite_state(x) || !isfinite(u_c.sum())) return Status::non_finite_input;
  const Mat3<S> Jinv = body.J.inverse();
  const S im = S(1) / body.mass;
  const S h = dt;
  const Vec6<S> V0 = x.twist();
  // The body's rotation at t, t + h/2 and t + h from one sincos (then twice the small rotation spin h/2).
  const detail::SpinPair<S> half(spin_rate, t, h / 2);
  const S c2 = half.c1 * half.cd - half.s1 * half.sd, s2 = half.s1 * half.cd + half.c1 * half.sd;

  // V_dot at a stage (c_s, s_s, R_s, r_s, V_s); false if inside the field's domain.
  auto accel = [&](S cs, S ss, const Mat3<S>& Rs, const Vec3<S>& rs, const Vec6<S>& Vs,
                   Vec6<S>& out) noexcept {
    Vec6<S> w;
    if (!detail::wrench_cs(f, body, cs, ss, Rs, rs, w)) return false;
    w += u_c;
    const Vec3<S> om = Vs.template head<3>(), v = Vs.template tail<3>();
    // The products in a fixed order, as the batched lanes perform them (simd/fixed_order.hpp).
    out.template head<3>() =
        fixed_order::mul(Jinv, fixed_order::mul(body.J, om).cross(om) + w.template head<3>());
    out.template tail<3>() = v.cross(om) + im * w.template tail<3>();
    return true;
  };
  auto pose_at = [&](const Vec6<S>& xi, Mat3<S>& Rs, Vec3<S>& rs) noexcept {
    const se3::Pose<S> e = se3::exp<S>(xi);
    Rs = fixed_order::mul33(x.R, e.R);
    rs = x.r + fixed_order::mul(x.R, e.t);
  };

  Mat3<S> Rs;
  Vec3<S> rs;
  Vec6<S> L1, L2, L3, L4;
  // Stage 1: xi = 0.
  const Vec6<S> K1 = V0;
  if (!accel(half.c0, half.s0, x.R, x.r, V0, L1)) return Status::inside_body;
  // Stage 2.
  Vec6<S> xi = (h / 2) * K1;
  Vec6<S> Vs = V0 + (h / 2) * L1;
  const Vec6<S> K2 = detail::dexpinv_right<S>(xi, Vs);
  pose_at(xi, Rs, rs);
  if (!accel(half.c1, half.s1, Rs, rs, Vs, L2)) return Status::inside_body;
  // Stage 3.
  xi = (h / 2) * K2;
  Vs = V0 + (h / 2) * L2;
  const Vec6<S> K3 = detail::dexpinv_right<S>(xi, Vs);
  pose_at(xi, Rs, rs);
  if (!accel(half.c1, half.s1, Rs, rs, Vs, L3)) return Status::inside_body;
  // Stage 4.
  xi = h * K3;
  Vs = V0 + h * L3;
  const Vec6<S> K4 = detail::dexpinv_right<S>(xi, Vs);
  pose_at(xi, Rs, rs);
  if (!accel(c2, s2, Rs, rs, Vs, L4)) return Status::inside_body;

  xi = (h / 6) * (K1 + 2 * K2 + 2 * K3 + K4);
  const Vec6<S> V1 = V0 + (h / 6) * (L1 + 2 * L2 + 2 * L3 + L4);
  State<S> y;
  pose_at(xi, y.R, y.r);
  y.R = detail::polish_rotation<S>(y.R);
  y.omega = V1.template head<3>();
  y.v = V1.template tail<3>();
  if (!detail::finite_state(y)) return Status::non_finite_input;
  x = y;
  return Status::ok;
}

}  // namespace tse3gnc::dynamics
