// Monte Carlo of optical navigation without the controller (docs/design.md, "Optical navigation"): the
// truth drifts with the model's dynamics (4 substeps per filter step, not the filter's integrator) and the
// process noise drawn from Q (the gyro bias a random walk with Q_b), the filter starts from a draw of P0
// about the truth, and every epoch runs sim/optical_epoch.hpp. Statistics: the run-averaged NEES per
// epoch and its 95 % band (15 dof), the NIS per sensor per dof, the RMS estimation errors at the end
// (position, velocity, attitude, gyro bias) and the filter's own sigmas, the landmarks seen, and a Sun-set
// window (no landmark lit: the Sun behind the body) with the position sigma before, at the end of and after
// it. Setup-time code (allocates the per-epoch arrays); each epoch is the allocation-free optical_epoch.
#pragma once

#include <cmath>
#include <vector>

#include "tse3gnc/conventions.hpp"
#include "tse3gnc/filter/consistency.hpp"
#include "tse3gnc/filter/gyro_bias_model.hpp"
#include "tse3gnc/sim/optical_epoch.hpp"
#include "tse3gnc/sim/random.hpp"

namespace tse3gnc::sim {

template <class S>
struct OpticalMcConfig {
  int runs = 100;
  S duration = S(120), dt = S(0.1);
  Eigen::Matrix<S, 15, 15> P0, Q;    ///< initial covariance; process noise per step (bias: K^2 dt)
  State<S> x0;                       ///< the nominal initial state (the filter's initial estimate's mean)
  Vec3<S> sun_N = Vec3<S>::UnitX();  ///< the Sun direction (unit, in N)
  S sunset_start = S(-1), sunset_end = S(-1);  ///< [s]: the Sun behind the body (-sun_N) in [start, end)
  std::uint64_t seed = 1;
};

template <class S>
struct SensorStats {
  double nis = 0;  ///< sum of NIS
  long dof = 0;    ///< sum of degrees of freedom
  long updates = 0;
  double lo = 0, hi = 0;  ///< 95 % band of the run-average NIS per dof (dof per update x runs)
  double per_dof() const { return dof > 0 ? nis / static_cast<double>(dof) : 0.0; }
};

template <class S>
struct OpticalMcResult {
  double mean_nees = 0, lo = 0, hi = 0, frac_inside = 0, max_avg_nees = 0;
  double mean_nees_late = 0;     ///< time average of the run-averaged NEES over the second half
  double frac_inside_late = 0;   ///< fraction of the second half's epochs inside [lo, hi]
  std::vector<double> avg_nees;  ///< run-averaged NEES per epoch
  std::vector<double> sigma_r;   ///< run-averaged sqrt(trace P_rr / 3) per epoch [m]
  SensorStats<S> gyro, tracker, altimeter, camera;
  double rms_r = 0, rms_v = 0, rms_theta = 0, rms_b = 0;  ///< RMS errors at the end (per axis)
  double sig_r = 0, sig_v = 0, sig_theta = 0, sig_b = 0;  ///< filter sigmas at the end (RMS per axis)
  double sig_b0 = 0;                                      ///< initial bias sigma (per axis)
  double mean_landmarks = 0;                              ///< landmarks used per image (lit periods)
  long images = 0, empty_images = 0, sunset_images_with_landmarks = 0, not_ok = 0, gated_landmarks = 0;
  double nees_sunset = 0, nees_after = 0;  ///< run-avg NEES averaged over the Sun-set window and after it
};

/// The Sun direction at time t: sun_N, or -sun_N (behind the body) inside the Sun-set window.
template <class S>
inline Vec3<S> sun_at(const OpticalMcConfig<S>& c, S t) noexcept {
  return (t >= c.sunset_start && t < c.sunset_end) ? Vec3<S>(-c.sun_N) : c.sun_N;
}

/// The Monte Carlo of a filter on a GyroBiasModel: `model` is the filter's (the truth uses it with 4
/// substeps), `make` builds a filter from (model, x_hat0, P0, Q).
template <int Max, class Filter, class TruthModel, class Make, class S>
OpticalMcResult<S> optical_monte_carlo(const OpticalMcConfig<S>& c, const TruthModel& model,
                                       const OpticalSuite<S>& suite, Make make) {
  TruthModel truth = model;
  truth.substeps = 4;
  const long steps = std::lround(c.duration / c.dt);
  OpticalMcResult<S> out;
  out.avg_nees.assign(static_cast<size_t>(steps), 0.0);
  out.sigma_r.assign(static_cast<size_t>(steps), 0.0);
  Rng rng(c.seed);
  const Eigen::LLT<Eigen::Matrix<S, 15, 15>> L0(c.P0), LQ(c.Q);
  double landmarks = 0;
  long lit_images = 0;
  for (int run = 0; run < c.runs; ++run) {
    const filter::BiasedState<S> x_hat0(c.x0, Vec3<S>::Zero());
    filter::BiasedState<S> xt = truth.retract(
        x_hat0, Eigen::Matrix<S, 15, 1>(L0.matrixL() * rng.normal_vector<15>().template cast<S>()));
    Filter f = make(model, x_hat0, c.P0, c.Q);
    S t = S(0);
    for (long k = 0; k < steps; ++k) {
      Status st;
      const Eigen::Matrix<S, 15, 1> w = LQ.matrixL() * rng.normal_vector<15>().template cast<S>();
      xt = truth.propagate(xt, Vec6<S>::Zero(), w, t, c.dt, st);
      t += c.dt;
      if (st != Status::ok || f.predict(Vec6<S>::Zero(), c.dt) != Status::ok) ++out.not_ok;
      OpticalEpoch<S> e;
      if (optical_epoch<Max>(f, suite, xt, xt.b, k, t, c.dt, sun_at(c, t), rng, e) != Status::ok)
        ++out.not_ok;
      auto add = [](SensorStats<S>& s, const SensorUpdate<S>& u) {
        if (!u.updated) return;
        s.nis += static_cast<double>(u.nis);
        s.dof += u.dof;
        ++s.updates;
      };
      add(out.gyro, e.gyro);
      add(out.tracker, e.tracker);
      add(out.altimeter, e.altimeter);
      add(out.camera, e.camera);
      if (e.camera.due) {
        ++out.images;
        out.gated_landmarks += e.landmarks_gated;
        if (e.landmarks_seen == 0) ++out.empty_images;
        const bool dark = t >= c.sunset_start && t < c.sunset_end;
        if (dark && e.landmarks_seen > 0) ++out.sunset_images_with_landmarks;
        if (!dark) {
          landmarks += e.landmarks_used;
          ++lit_images;
        }
      }
      const double nees = static_cast<double>(filter::nees(f.model(), xt, f.state(), f.covariance()));
      out.avg_nees[static_cast<size_t>(k)] += (std::isfinite(nees) ? nees : 1e300) / c.runs;
      out.sigma_r[static_cast<size_t>(k)] +=
          std::sqrt(static_cast<double>(f.covariance().template block<3, 3>(3, 3).trace()) / 3) / c.runs;
    }
    const Eigen::Matrix<S, 15, 1> e = f.model().lift(f.state(), xt);
    // Errors in N for position and velocity (the filter's rho and v are in S).
    const Vec3<S> dr = xt.r - f.state().r, dv = xt.R * xt.v - f.state().R * f.state().v;
    out.rms_r += static_cast<double>(dr.squaredNorm()) / 3;
    out.rms_v += static_cast<double>(dv.squaredNorm()) / 3;
    out.rms_theta += static_cast<double>(e.template head<3>().squaredNorm()) / 3;
    out.rms_b += static_cast<double>(e.template tail<3>().squaredNorm()) / 3;
    const auto& P = f.covariance();
    out.sig_theta += static_cast<double>(P.template block<3, 3>(0, 0).trace()) / 3;
    out.sig_r += static_cast<double>(P.template block<3, 3>(3, 3).trace()) / 3;
    out.sig_v += static_cast<double>(P.template block<3, 3>(9, 9).trace()) / 3;
    out.sig_b += static_cast<double>(P.template block<3, 3>(12, 12).trace()) / 3;
  }
  auto rms = [&](double& x) { x = std::sqrt(x / c.runs); };
  rms(out.rms_r), rms(out.rms_v), rms(out.rms_theta), rms(out.rms_b);
  rms(out.sig_r), rms(out.sig_v), rms(out.sig_theta), rms(out.sig_b);
  out.sig_b0 = std::sqrt(static_cast<double>(c.P0.template block<3, 3>(12, 12).trace()) / 3);
  filter::chi2_interval(15, c.runs, 0.95, out.lo, out.hi);
  long inside = 0, n_dark = 0, n_after = 0, inside_late = 0, n_late = 0;
  for (long k = 0; k < steps; ++k) {
    const double a = out.avg_nees[static_cast<size_t>(k)], t = static_cast<double>(c.dt) * (k + 1);
    out.mean_nees += a / steps;
    out.max_avg_nees = std::max(out.max_avg_nees, a);
    inside += (a >= out.lo && a <= out.hi) ? 1 : 0;
    if (2 * k >= steps) {
      out.mean_nees_late += a;
      inside_late += (a >= out.lo && a <= out.hi) ? 1 : 0;
      ++n_late;
    }
    if (t >= c.sunset_start && t < c.sunset_end) out.nees_sunset += a, ++n_dark;
    if (c.sunset_end > 0 && t >= c.sunset_end) out.nees_after += a, ++n_after;
  }
  if (n_dark) out.nees_sunset /= n_dark;
  if (n_after) out.nees_after /= n_after;
  out.frac_inside = static_cast<double>(inside) / steps;
  if (n_late) out.mean_nees_late /= n_late, out.frac_inside_late = static_cast<double>(inside_late) / n_late;
  out.mean_landmarks = lit_images ? landmarks / lit_images : 0;
  for (SensorStats<S>* s : {&out.gyro, &out.tracker, &out.altimeter, &out.camera}) {
    if (s->updates == 0) continue;
    // The band of the average NIS per dof over `runs` updates of the mean size (the convention of the
    // existing filter tests: the average over runs, not over every update, which is far tighter).
    const double dof_per = static_cast<double>(s->dof) / s->updates;
    filter::chi2_interval(dof_per, c.runs, 0.95, s->lo, s->hi);
    s->lo /= dof_per;
    s->hi /= dof_per;
  }
  return out;
}

}  // namespace tse3gnc::sim
