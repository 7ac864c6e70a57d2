// The TSE(3) model of the navigation filter (docs/design.md sections 5-6): state x = (g, V), 12-dimensional
// tangent ordered [Theta, rho, omega, v] as the retraction
//   phi(x, xi) = (g exp(xi_g^), V + xi_V),   phi^-1(x_hat, x) = [log(g_hat^-1 g); V - V_hat]
// (the paper's Eq. 35-36; Eq. 36 has V_hat - V, which flips the pose-velocity cross-covariance).
// Propagation: the dynamics' integrator over `substeps` equal substeps with the control wrench u = [M; F]
// (in S) held, then the process noise on the right, (g exp(eta_g^), V + eta_V), once per filter step (Eq.
// 21). Measurements: measurement.hpp (pose or se3_log), with an optional constant bias modelled in h (Eq.
// 29).
#pragma once

#include <type_traits>

#include "tse3gnc/dynamics/propagate.hpp"
#include "tse3gnc/dynamics/propagate_batch.hpp"
#include "tse3gnc/dynamics/state.hpp"
#include "tse3gnc/filter/measurement.hpp"
#include "tse3gnc/lie/se3.hpp"
#include "tse3gnc/simd/fixed_order.hpp"

namespace tse3gnc::filter {

/// phi(x, xi) = (g exp(xi_g^), V + xi_V).
template <class S>
inline State<S> tse3_retract(const State<S>& x, const Vec12<S>& xi) noexcept {
  const se3::Pose<S> d = se3::exp<S>(Vec6<S>(xi.template head<6>()));
  State<S> y;
  y.R = fixed_order::mul33(x.R, d.R);  // in a fixed order: the batched lanes equal it (fixed_order.hpp)
  y.r = x.r + fixed_order::mul(x.R, d.t);
  y.omega = x.omega + xi.template segment<3>(6);
  y.v = x.v + xi.template segment<3>(9);
  return y;
}

/// phi^-1(x_hat, x) = [log(g_hat^-1 g); V - V_hat].
template <class S>
inline Vec12<S> tse3_lift(const State<S>& x_hat, const State<S>& x) noexcept {
  // R_hat^T R and R_hat^T (r - r_hat) in a fixed order: the batched lanes equal it (fixed_order.hpp).
  const se3::Pose<S> d{fixed_order::tmul33(x_hat.R, x.R), fixed_order::tmul(x_hat.R, Vec3<S>(x.r - x_hat.r))};
  Vec12<S> e;
  e.template head<6>() = se3::log<S>(d);
  e.template segment<3>(6) = x.omega - x_hat.omega;
  e.template segment<3>(9) = x.v - x_hat.v;
  return e;
}

/// W: the lanes of the packs of the batched paths (simd::kLanes = 4 by default; 8 fills an AVX-512 register);
/// the results do not depend on it (every lane gives the scalar result, test_ukf_batch.cpp).
template <class S, class Field, int W = simd::kLanes>
struct Tse3Model {
  using Scalar = S;
  using State = tse3gnc::State<S>;
  using Input = Vec6<S>;  ///< control wrench u = [M; F] in S, held over the filter step
  static constexpr int N = 12, Q = 12, M = 12;
  /// f(x, u, w) = phi(f(x, u, 0), w): the UKF adds Q without propagating the noise sigma points (ukf.hpp).
  static constexpr bool noise_is_retraction = true;

  RigidBody<S> body{};
  Field field{};
  S spin_rate = S(0);
  /// Default chosen by measurement (docs/design.md section 5): on Bennu's tumbling state over 0.1 s one RK4
  /// step errs by ~1e-6 rad, one LGVI step by ~4e-3 rad (above the process noise); the LGVI is for long truth
  /// runs.
  dynamics::Method method = dynamics::Method::rkmk4;
  int substeps = 1;
  Measurement measurement = Measurement::pose;
  Vec12<S> bias = Vec12<S>::Zero();  ///< constant measurement bias b: h(x) = h0(x) (+) b
  bool batched = true;  ///< propagate the UKF's sigma points in packs where possible (propagate_points)

  State retract(const State& x, const Vec12<S>& xi) const noexcept { return tse3_retract<S>(x, xi); }
  Vec12<S> lift(const State& x_hat, const State& x) const noexcept { return tse3_lift<S>(x_hat, x); }

  /// f(x, u, w): the deterministic propagation over dt from time t, then the noise w on the right.
  State propagate(const State& x, const Input& u, const Vec12<S>& w, S t, S dt,
                  Status& status) const noexcept {
    State y = x;
    status = dynamics::propagate<S>(method, body, field, spin_rate, t, u, dt, substeps, y);
    if (status != Status::ok) return x;
    return tse3_retract<S>(y, w);
  }

  /// y_k = f(phi(x, xi_k), u, 0) for k < count (the UKF's state sigma points propagated). With RKMK4 and a
  /// field that has a pack form (dynamics/propagate_batch.hpp) they are propagated W at a time
  /// through the same templates, lane for lane the scalar operations; otherwise, or with `batched = false`,
  /// one at a time. The first failing status is returned.
  Status propagate_points(const State& x, const Vec12<S>* xi, int count, const Input& u, S t, S dt,
                          State* y) const noexcept {
    Status st = Status::ok;
    if constexpr (std::is_same_v<S, double>) {
      if (in_packs(x, xi, count, u, t, dt, st, [&](int k0, const tse3gnc::State<simd::Pack<W>>& xs) {
            State lanes[W];
            dynamics::scatter<W>(xs, lanes);
            for (int i = 0; i < W && k0 + i < count; ++i) y[k0 + i] = lanes[i];
          }))
        return st;
    }
    const Vec12<S> w0 = Vec12<S>::Zero();
    for (int k = 0; k < count; ++k) {
      y[k] = propagate(retract(x, xi[k]), u, w0, t, dt, st);
      if (st != Status::ok) return st;
    }
    return Status::ok;
  }

  /// Optional hook (ukf.hpp): e_k = phi^-1(x_hat, f(phi(x, xi_k), u, 0)) for k < count, the deviations of
  /// the propagated sigma points from the predicted mean, formed in the packs of propagate_points (the
  /// lift lane for lane the scalar operations) or one at a time as propagate_points.
  Status propagate_deviations(const State& x, const Vec12<S>* xi, int count, const Input& u, S t, S dt,
                              const State& x_hat, Vec12<S>* e) const noexcept {
    Status st = Status::ok;
    if constexpr (std::is_same_v<S, double>) {
      using P = simd::Pack<W>;
      const tse3gnc::State<P> hb{x_hat.R.template cast<P>(), x_hat.r.template cast<P>(),
                                 x_hat.omega.template cast<P>(), x_hat.v.template cast<P>()};
      if (in_packs(x, xi, count, u, t, dt, st, [&](int k0, const tse3gnc::State<P>& xs) {
            const Vec12<P> eb = tse3_lift<P>(hb, xs);
            for (int i = 0; i < W && k0 + i < count; ++i) e[k0 + i] = simd::lane(eb, i);
          }))
        return st;
    }
    const Vec12<S> w0 = Vec12<S>::Zero();
    for (int k = 0; k < count; ++k) {
      const State y = propagate(retract(x, xi[k]), u, w0, t, dt, st);
      if (st != Status::ok) return st;
      e[k] = lift(x_hat, y);
    }
    return Status::ok;
  }

  /// Optional hook (ukf.hpp): y_k = residual(h(phi(x, xi_k)), z0) for k < count, the deviations of the
  /// UKF's update sigma points from the predicted measurement z0 = h(x) (the model's own measurement). For
  /// the pose measurement without bias they are formed W at a time through the same templates
  /// (lane for lane the scalar operations); otherwise, or with `batched = false`, one at a time.
  void measurement_deviations(const State& x, const Vec12<S>* xi, int count, const Vec12<S>& z0,
                              Vec12<S>* y) const noexcept {
    if constexpr (std::is_same_v<S, double>) {
      if (batched && measurement == Measurement::pose && bias.isZero(S(0))) {
        using P = simd::Pack<W>;
        const tse3gnc::State<P> xb{x.R.template cast<P>(), x.r.template cast<P>(), x.omega.template cast<P>(),
                                   x.v.template cast<P>()};
        const Vec12<P> z0b = z0.template cast<P>();
        // exp of the predicted attitude once (every lane would compute the same; pose_residual).
        const Mat3<P> Rp = so3::exp<S>(Vec3<S>(z0.template head<3>())).template cast<P>();
        for (int k0 = 0; k0 < count; k0 += W) {
          Vec12<P> xib;
          for (int i = 0; i < W; ++i)
            simd::set_lane(xib, i, k0 + i < count ? xi[k0 + i] : Vec12<S>::Zero().eval());
          const Vec12<P> yb = pose_residual<P>(measure<P>(measurement, tse3_retract<P>(xb, xib)), z0b, Rp);
          for (int i = 0; i < W && k0 + i < count; ++i) y[k0 + i] = simd::lane(yb, i);
        }
        return;
      }
    }
    for (int k = 0; k < count; ++k) y[k] = residual(predict_measurement(retract(x, xi[k])), z0);
  }

  Vec12<S> predict_measurement(const State& x) const noexcept {
    const Vec12<S> z = measure<S>(measurement, x);
    return bias.isZero(S(0)) ? z : compose<S>(measurement, z, bias);
  }
  Vec12<S> residual(const Vec12<S>& z_meas, const Vec12<S>& z_pred) const noexcept {
    return filter::residual<S>(measurement, z_meas, z_pred);
  }

 private:
  /// The batched path of propagate_points and propagate_deviations: f(phi(x, xi_k), u, 0) in packs of
  /// W (the last one padded with xi = 0), each handed to out(k0, pack). False (nothing done) if
  /// it does not apply (not double, `batched` off, not RKMK4, a field without a pack form); else true, with
  /// st the first failing status.
  template <class Out>
  bool in_packs(const State& x, const Vec12<S>* xi, int count, const Input& u, S t, S dt, Status& st,
                Out&& out) const noexcept {
    if constexpr (std::is_same_v<S, double> && dynamics::BatchField<W, Field>::exists) {
      dynamics::BatchDynamics<W, Field> d;
      if (batched) d.make(method, body, field);
      if (!d.ok) return false;
      using P = simd::Pack<W>;
      const tse3gnc::State<P> xb{x.R.template cast<P>(), x.r.template cast<P>(), x.omega.template cast<P>(),
                                 x.v.template cast<P>()};
      for (int k0 = 0; k0 < count; k0 += W) {
        Vec12<P> xib;
        for (int i = 0; i < W; ++i)
          simd::set_lane(xib, i, k0 + i < count ? xi[k0 + i] : Vec12<S>::Zero().eval());
        // The noise w = 0 of propagate() is an exact identity (exp(0) = I), so it is not applied.
        tse3gnc::State<P> xs = tse3_retract<P>(xb, xib);
        st = dynamics::propagate_batch<W>(d, spin_rate, t, u, dt, substeps, xs);
        if (st != Status::ok) return true;
        out(k0, xs);
      }
      st = Status::ok;
      return true;
    } else {
      (void)x, (void)xi, (void)count, (void)u, (void)t, (void)dt, (void)st, (void)out;
      return false;
    }
  }
};

}  // namespace tse3gnc::filter
