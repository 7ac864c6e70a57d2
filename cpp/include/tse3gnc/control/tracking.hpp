// Geometric tracking control on TSE(3): Morse-Lyapunov backstepping (paper Eq. 51-56; the derivations are in
// docs/design.md section 7).
//
// clang-format off
// Errors (Eq. 51), every quantity in one stated frame:
//   eps_R     = R_ref^T R                   (S to S_ref)
//   omega_err = omega - eps_R^T omega_ref   (in S: the reference rate carried into S)
//   e         = r - r_ref                   (in N)
//   v_err     = v - R^T v_ref               (in S)
//   e_dot     = R v - v_ref = R v_err       (in N)
// (the authors' code subtracts the inertial v_ref from the body-frame v: we never do).
//
// Rotational channel, exactly Eq. 56 (its -ad* term reduces to -(J omega_err) x omega_err):
//   psi_w = omega_err + k11 s(eps_R),
//   M     = -J k11 s_dot - (J omega_err) x omega_err - J k21 psi_w.
// With omega_ref = 0 this gives psi_w_dot = -k21 psi_w exactly (up to the gravity torque).
//
// Translational channel, selectable (the frame ambiguity of Eq. 51-56: eps_r is in N, eps_V uses the body v,
// and l_dot = [s_dot; v_err] is exact only when both are in one frame):
//   inertial (default)  backstepping in N, where m e_ddot = F_N - m a_ref has no Coriolis terms:
//                         psi_v = e_dot + k12 e,
//                         F_N   = -m k12 e_dot - m k22 psi_v - m kappa e,   F = R^T F_N.
//                       Then psi_v_dot = -k22 psi_v - kappa e exactly (up to gravity and a_ref).
//   literal             Eq. 56 as printed, mixing frames:
//                         psi_v = v_err + k12 e,
//                         F     = -m k12 v_err - m v_err x omega_err - m k22 psi_v - m kappa eps_R^T e.
//                       The paper typesets the last term as eps_R e; eps_R^T e is the one that equals the
//                       body-frame error R^T e when e is expressed in S_ref.
//   body                backstepping in S (left-invariant):
//                         e_S = R^T e,  e_S_dot = v_err - omega x e_S,  psi_v = e_S_dot + k12 e_S,
//                         F = m (omega x v_err + omega_dot x e_S + omega x e_S_dot - k12 e_S_dot
//                                - k22 psi_v - kappa e_S),
//                       so that psi_v_dot = -k22 psi_v - kappa e_S; omega_dot comes from the model
//                       J omega_dot = J omega x omega + M (+ modelled gravity).
// clang-format on
// Why inertial is the default: on the Bennu hover with perfect navigation the literal channel takes 66.6 s
// instead of 46.6 s to reach 1 % (README case-study table), and a body-frame channel, as fast on an
// independent model of the loop, needed a peak force about 25 times larger, spent on turning the body-frame
// error vector during the 2.8 rad/s tumble.
//
// Options beyond the paper: gravity compensation (subtract the modelled gravity wrench, computed by the
// caller from the navigation state), feed-forward (the reference acceleration m a_ref, rotated into S, and
// the exact rotational feed-forward for a moving attitude reference), force and torque limits (by norm or
// per axis).
//
// clang-format off
// Lyapunov function of the design (inertial and body channels; with perfect model, gravity compensated and
// feed-forward on, or a static reference):
//   V     = Phi(eps_R) + |psi_w|^2 / (2 k11 k21) + kappa |e|^2 / 2 + |psi_v|^2 / 2,
//   V_dot = -k11 |s|^2 + s.psi_w - |psi_w|^2 / k11 - kappa k12 |e|^2 - k22 |psi_v|^2
//         = -k11 |s - psi_w/(2 k11)|^2 - 3 |psi_w|^2/(4 k11) - kappa k12 |e|^2 - k22 |psi_v|^2  <= 0,
// from Phi_dot = s.omega_err (s is the gradient of Phi), omega_err = psi_w - k11 s, e_dot = psi_v - k12 e.
// The coefficient c of |psi_w|^2 in V only needs c > 1/(8 k11 k21) for the (s, psi_w) part of V_dot to be
// negative definite; c = 1/(2 k11 k21) leaves a factor 4.
// clang-format on
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <limits>

#include "tse3gnc/control/morse.hpp"
#include "tse3gnc/conventions.hpp"
#include "tse3gnc/dynamics/state.hpp"
#include "tse3gnc/guidance/reference.hpp"
#include "tse3gnc/lie/so3.hpp"

namespace tse3gnc::control {

enum class TranslationFrame : std::uint8_t { inertial, literal, body };
enum class Saturation : std::uint8_t { by_norm, per_axis };

/// K1 = blockdiag(k11 I, k12 I), K2 = blockdiag(k21 I, k22 I), kappa, A = diag(a1 > a2 > a3 >= 1).
template <class S>
struct TrackingGains {
  S k11 = S(0.2), k12 = S(1), k21 = S(1), k22 = S(0.1), kappa = S(0.001);
  S a1 = S(1.2), a2 = S(1.1), a3 = S(1);

  Vec3<S> a() const noexcept { return Vec3<S>(a1, a2, a3); }
  bool valid() const noexcept {
    const S g[5] = {k11, k12, k21, k22, kappa};
    for (S x : g)
      if (!(std::isfinite(x) && x > 0)) return false;
    return std::isfinite(a1) && a1 > a2 && a2 > a3 && a3 >= 1;
  }
};

template <class S>
struct TrackingOptions {
  TranslationFrame frame = TranslationFrame::inertial;
  bool gravity_compensation = false;
  bool feedforward = false;
  S max_force = std::numeric_limits<S>::infinity();   ///< N (norm or per axis, see saturation)
  S max_torque = std::numeric_limits<S>::infinity();  ///< N m
  Saturation saturation = Saturation::by_norm;
};

/// The tracking errors and the backstepping variables, as the chosen law uses them.
template <class S>
struct TrackingErrors {
  Mat3<S> eps_R;     ///< R_ref^T R
  Vec3<S> eps_r;     ///< r - r_ref, in N
  Vec6<S> eps_V;     ///< [omega_err; v_err], in S
  Vec3<S> e_dot;     ///< R v - v_ref, in N
  Vec3<S> s;         ///< Morse gradient s(eps_R)
  Vec3<S> s_dot;     ///< its rate (Eq. 55)
  Vec6<S> psi;       ///< [psi_w; psi_v]; psi_v in N (inertial), mixed (literal) or S (body)
  Vec3<S> e_trans;   ///< the position error the translational channel uses: e (N) or e_S (S)
  S attitude_error;  ///< angle of eps_R, rad
  S position_error;  ///< |eps_r|, m
};

template <class S>
class TrackingController {
 public:
  TrackingController() = default;
  TrackingController(const RigidBody<S>& body, const TrackingGains<S>& gains,
                     const TrackingOptions<S>& options = TrackingOptions<S>()) noexcept
      : body_(body), gains_(gains), options_(options), Jinv_(body.J.inverse()) {}

  const RigidBody<S>& body() const noexcept { return body_; }
  const TrackingGains<S>& gains() const noexcept { return gains_; }
  const TrackingOptions<S>& options() const noexcept { return options_; }

  TrackingErrors<S> errors(const State<S>& x, const Reference<S>& ref) const noexcept {
    const S k11 = gains_.k11, k12 = gains_.k12;
    TrackingErrors<S> er;
    er.eps_R = ref.R.transpose() * x.R;
    const Vec3<S> w_err = x.omega - er.eps_R.transpose() * ref.omega;
    er.eps_r = x.r - ref.r;
    const Vec3<S> v_err = x.v - x.R.transpose() * ref.v;
    er.eps_V << w_err, v_err;
    er.e_dot = x.R * v_err;
    const Vec3<S> a = gains_.a();
    er.s = morse_gradient<S>(er.eps_R, a);
    er.s_dot = morse_rate<S>(er.eps_R, a, w_err);
    er.psi.template head<3>() = w_err + k11 * er.s;
    switch (options_.frame) {
      case TranslationFrame::inertial:
        er.e_trans = er.eps_r;
        er.psi.template tail<3>() = er.e_dot + k12 * er.eps_r;
        break;
      case TranslationFrame::literal:
        er.e_trans = er.eps_r;
        er.psi.template tail<3>() = v_err + k12 * er.eps_r;  // Eq. 52 as printed: S and N mixed
        break;
      case TranslationFrame::body: {
        er.e_trans = x.R.transpose() * er.eps_r;
        const Vec3<S> eS_dot = v_err - x.omega.cross(er.e_trans);
        er.psi.template tail<3>() = eS_dot + k12 * er.e_trans;
        break;
      }
    }
    er.attitude_error = so3::log<S>(er.eps_R).norm();
    er.position_error = er.eps_r.norm();
    return er;
  }

  /// u_c = [M; F] in S (Eq. 56 with the chosen translational channel and options), saturated.
  /// gravity_wrench_model is the modelled gravity wrench [M_g; F_g] in S, subtracted if gravity_compensation.
  Vec6<S> wrench(const State<S>& x, const Reference<S>& ref,
                 const Vec6<S>& gravity_wrench_model = Vec6<S>::Zero()) const noexcept {
    const TrackingErrors<S> er = errors(x, ref);
    const Mat3<S>& J = body_.J;
    const S m = body_.mass;
    const S k11 = gains_.k11, k12 = gains_.k12, k21 = gains_.k21, k22 = gains_.k22, kappa = gains_.kappa;
    const Vec3<S> w_err = er.eps_V.template head<3>(), v_err = er.eps_V.template tail<3>();
    const Vec3<S> psi_w = er.psi.template head<3>(), psi_v = er.psi.template tail<3>();
    const bool gc = options_.gravity_compensation;
    const Vec3<S> Mg = gc ? Vec3<S>(gravity_wrench_model.template head<3>()) : Vec3<S>::Zero();
    const Vec3<S> Fg = gc ? Vec3<S>(gravity_wrench_model.template tail<3>()) : Vec3<S>::Zero();

    // Rotation: Eq. 56 (the rotational part of ad*_{eps_V} I eps_V is (J w_err) x w_err; m v x v = 0).
    Vec3<S> M = -J * (k11 * er.s_dot) - (J * w_err).cross(w_err) - J * (k21 * psi_w);
    if (options_.feedforward) {
      // Exact rotational feed-forward for a moving attitude reference (zero when omega_ref = 0).
      const Vec3<S> wr = er.eps_R.transpose() * ref.omega;
      M += -(J * x.omega).cross(x.omega) + (J * w_err).cross(w_err) - J * w_err.cross(wr) +
           J * (er.eps_R.transpose() * ref.omega_dot);
    }
    M -= Mg;
    M = saturate(M, options_.max_torque);

    Vec3<S> F = Vec3<S>::Zero();
    switch (options_.frame) {
      case TranslationFrame::inertial: {
        Vec3<S> FN = -m * k12 * er.e_dot - m * k22 * psi_v - m * kappa * er.eps_r;
        if (options_.feedforward) FN += m * ref.a;
        F = x.R.transpose() * FN;
        break;
      }
      case TranslationFrame::literal: {
        // Translational part of -ad*_{eps_V} I eps_V is -m v_err x w_err.
        F = -m * k12 * v_err - m * v_err.cross(w_err) - m * k22 * psi_v -
            m * kappa * (er.eps_R.transpose() * er.eps_r);
        if (options_.feedforward) F += m * (x.R.transpose() * ref.a);
        break;
      }
      case TranslationFrame::body: {
        const Vec3<S>& eS = er.e_trans;
        const Vec3<S> eS_dot = v_err - x.omega.cross(eS);
        // omega_dot predicted from the model with the torque actually commanded.
        const Vec3<S> w_dot = Jinv_ * ((J * x.omega).cross(x.omega) + M + Mg);
        F = m * (x.omega.cross(v_err) + w_dot.cross(eS) + x.omega.cross(eS_dot) - k12 * eS_dot - k22 * psi_v -
                 kappa * eS);
        if (options_.feedforward) F += m * (x.R.transpose() * ref.a);
        break;
      }
    }
    F -= Fg;
    F = saturate(F, options_.max_force);
    Vec6<S> u;
    u << M, F;
    return u;
  }

  /// The design's Lyapunov function (see the header comment); for the literal channel it is evaluated with
  /// the literal psi_v and is not guaranteed to decrease.
  S lyapunov(const TrackingErrors<S>& er) const noexcept {
    const S k11 = gains_.k11, k21 = gains_.k21, kappa = gains_.kappa;
    return morse_potential<S>(er.eps_R, gains_.a()) +
           er.psi.template head<3>().squaredNorm() / (2 * k11 * k21) + kappa * er.e_trans.squaredNorm() / 2 +
           er.psi.template tail<3>().squaredNorm() / 2;
  }
  S lyapunov(const State<S>& x, const Reference<S>& ref) const noexcept { return lyapunov(errors(x, ref)); }

  /// The rate the design promises for V in closed loop (exact model, no saturation, static reference or
  /// gravity compensation and feed-forward on): negative definite.
  S lyapunov_rate_design(const TrackingErrors<S>& er) const noexcept {
    const S k11 = gains_.k11, k12 = gains_.k12, k22 = gains_.k22, kappa = gains_.kappa;
    const Vec3<S> psi_w = er.psi.template head<3>();
    return -k11 * er.s.squaredNorm() + er.s.dot(psi_w) - psi_w.squaredNorm() / k11 -
           kappa * k12 * er.e_trans.squaredNorm() - k22 * er.psi.template tail<3>().squaredNorm();
  }

  /// Limit a force or torque: scale to the norm (by_norm, keeps the direction) or clamp each axis (per_axis).
  Vec3<S> saturate(const Vec3<S>& f, S limit) const noexcept {
    if (!(limit < std::numeric_limits<S>::infinity())) return f;
    if (options_.saturation == Saturation::per_axis) return f.cwiseMax(-limit).cwiseMin(limit);
    const S n = f.norm();
    return n > limit ? Vec3<S>(f * (limit / n)) : f;
  }

 private:
  RigidBody<S> body_{};
  TrackingGains<S> gains_{};
  TrackingOptions<S> options_{};
  Mat3<S> Jinv_ = Mat3<S>::Identity();
};

}  // namespace tse3gnc::control
