// Descent guidance: from a point fixed in B (the hover point) straight down the radial line through it,
// by `distance` metres, starting at `start_time` and lasting `duration` seconds, on a smooth profile (the
// quintic smoothstep, so the reference velocity and acceleration are zero and continuous at both ends).
// Before the start it is the hover at `point`, after the end the hover at the final point (docs/design.md,
// section 7, "Descent").
//
//   tau = clamp((t - start_time) / duration, 0, 1),   s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5,
//   p_B(t) = point - distance s(tau) u,   u = point / |point|;
//   ds/dt = 30 tau^2 (1 - tau)^2 / duration,   d2s/dt2 = 60 tau (1 - tau) (1 - 2 tau) / duration^2,
//   peak descent rate 15/8 distance / duration (at tau = 1/2).
// In N (B spins about z at spin_rate, w = spin_rate e_z, R_NB(t) as in hover.hpp):
//   r = R_NB p_B,   v = R_NB p_B' + w x r,   a = R_NB p_B'' + 2 w x (R_NB p_B') + w x (w x r).
// Attitude: `attitude` is S_ref to N at t = 0; with attitude_frame = body it turns with the body,
// R_ref(t) = R_NB(t) attitude, so a camera aimed at the surface keeps its target through the descent
// (omega_ref = attitude^T w, constant in S_ref, omega_dot = 0); with inertial it stays constant (as Hover's).
#pragma once

#include <algorithm>
#include <cmath>

#include "tse3gnc/conventions.hpp"
#include "tse3gnc/dynamics/state.hpp"
#include "tse3gnc/guidance/hover.hpp"
#include "tse3gnc/guidance/reference.hpp"
#include "tse3gnc/lie/so3.hpp"

namespace tse3gnc::guidance {

template <class S>
struct Descent {
  Vec3<S> point = Vec3<S>::UnitX();              ///< start point in B (the hover point), m; != 0
  S distance = S(0);                             ///< descent along -point/|point|, m, in [0, |point|)
  S start_time = S(0);                           ///< s
  S duration = S(1);                             ///< s, > 0
  S spin_rate = S(0);                            ///< the small body's spin about z, rad/s
  Mat3<S> attitude = Mat3<S>::Identity();        ///< S_ref to N at t = 0
  PointFrame attitude_frame = PointFrame::body;  ///< body: the attitude turns with B; inertial: constant

  /// The final point in B.
  Vec3<S> end_point() const noexcept { return point - distance * point.normalized(); }
  /// The peak descent rate, m/s (at mid-descent).
  S peak_rate() const noexcept { return S(15) / S(8) * distance / duration; }
  /// Finite fields, point != 0, 0 <= distance < |point|, duration > 0, start_time finite, attitude a
  /// rotation.
  bool valid() const noexcept {
    using std::isfinite;
    const S n = point.norm();
    return point.allFinite() && n > S(0) && isfinite(distance) && distance >= S(0) && distance < n &&
           isfinite(duration) && duration > S(0) && isfinite(start_time) && isfinite(spin_rate) &&
           so3::is_rotation(attitude);
  }

  /// The point in B and its first two time derivatives at t.
  void profile(S t, Vec3<S>& p, Vec3<S>& dp, Vec3<S>& ddp) const noexcept {
    const Vec3<S> u = point.normalized();
    const S tau = std::clamp((t - start_time) / duration, S(0), S(1));
    const S s = tau * tau * tau * (S(10) + tau * (S(-15) + S(6) * tau));
    const S om = S(1) - tau;
    const S ds = S(30) * tau * tau * om * om / duration;
    const S dds = S(60) * tau * om * (S(1) - S(2) * tau) / (duration * duration);
    p = point - (distance * s) * u;
    dp = -(distance * ds) * u;
    ddp = -(distance * dds) * u;
  }

  /// The reference at time t (the state is not used).
  Reference<S> reference(S t, const State<S>& /*x_hat*/) const noexcept {
    using std::cos;
    using std::sin;
    Vec3<S> p, dp, ddp;
    profile(t, p, dp, ddp);
    const S c = cos(spin_rate * t), s = sin(spin_rate * t);
    auto rot = [c, s](const Vec3<S>& y) { return Vec3<S>(c * y(0) - s * y(1), s * y(0) + c * y(1), y(2)); };
    const Vec3<S> w(S(0), S(0), spin_rate);
    Reference<S> ref;
    ref.r = rot(p);
    const Vec3<S> dpN = rot(dp);
    ref.v = dpN + w.cross(ref.r);
    ref.a = rot(ddp) + S(2) * w.cross(dpN) + w.cross(w.cross(ref.r));
    if (attitude_frame == PointFrame::body) {
      Mat3<S> R_NB;
      R_NB << c, -s, S(0), s, c, S(0), S(0), S(0), S(1);
      ref.R = R_NB * attitude;
      ref.omega = attitude.transpose() * w;
    } else {
      ref.R = attitude;
    }
    return ref;
  }
};

}  // namespace tse3gnc::guidance
