// The closed loop on optical navigation (docs/design.md, "Optical navigation"): sim::ClosedLoop's truth,
// guidance and control, with the navigation filter on the gyro-bias model (N = 15) fed by the camera,
// laser altimeter, star tracker and gyro of sim/optical_epoch.hpp instead of the paper's full-state sensor.
//
//   truth     LGVI at truth_dt with the true field (e.g. the v20 polyhedron), the true body, SRP on the
//             truth only (a disturbance the filter and controller do not model), the wrench held over the
//             filter step; the gyro's true bias a random walk (sensors/gyro.hpp), drawn at the start from
//             its turn-on sigma.
//   filter    FilterT<GyroBiasModel<Tse3Model>> with the nominal body and field: predict with the held
//             wrench, then the epoch's sensors in sequence (optical_epoch).
//   guidance  hover or orbit from the navigation state; control: the tracking law (with its force and torque
//             limits) on the estimate (nav = ukf, "navigate on the filter's estimate" whatever the filter)
//             or on the truth (nav = truth).
//
// Configuration: the closed loop's own (ClosedLoopConfig; its 12 P0 and Q sigmas are the TSE(3) part, the
// bias part comes from the gyro: P0_b = initial_bias_sigma^2, Q_b = rrw^2 dt) and the optical part
// (OpticalConfig: the sensor suite, its rates and the Sun-set window). Not used here: R_sigma, bias,
// measurement, faults, gate_probability (each sensor has its own noise and gate). The Sun direction is the
// SRP's (ClosedLoopConfig::sun_direction_N), so lighting and pressure agree.
//
// Everything is allocated at construction; advance() does not allocate or throw.
#pragma once

#include <chrono>
#include <cmath>
#include <limits>
#include <type_traits>
#include <vector>

#include "tse3gnc/filter/gyro_bias_model.hpp"
#include "tse3gnc/filter/ukf.hpp"
#include "tse3gnc/sim/closed_loop.hpp"
#include "tse3gnc/sim/optical_epoch.hpp"

namespace tse3gnc::sim {

/// The optical part of a closed-loop configuration (module header).
struct OpticalConfig {
  OpticalSuite<double> suite{};  ///< shape, maps (pointers: they outlive the loop), sensors, rates
  double sunset_start = -1.0;    ///< [s]: in [start, end) the Sun is behind the body (no landmark lit)
  double sunset_end = -1.0;
};

/// The first invalid field of an optical configuration, or nullptr (messages name the field).
inline const char* first_invalid(const OpticalConfig& c) noexcept {
  const OpticalSuite<double>& s = c.suite;
  if (s.shape == nullptr) return "optical.shape: a mesh or an ellipsoid is required";
  if (s.map == nullptr || s.truth_map == nullptr) return "optical.landmarks: a landmark map is required";
  if (s.map->size() != s.truth_map->size()) return "optical.landmarks: the truth's map differs in size";
  for (int e : {s.gyro_every, s.tracker_every, s.altimeter_every, s.camera_every})
    if (e < 0) return "optical.*_every: expected an integer >= 0 (filter steps; 0 = off)";
  if (!(s.spin_rate == s.spin_rate)) return "optical.spin_rate: expected a finite number";
  if (c.sunset_end < c.sunset_start) return "optical.sunset_end: expected >= sunset_start";
  return nullptr;
}

template <class Field, template <class> class FilterT = filter::Ukf, int Max = 40>
class OpticalClosedLoop {
 public:
  using Config = ClosedLoopConfig<Field>;
  using Checked = Domain<Field>;
  using BaseModel = filter::Tse3Model<double, Checked>;
  using Model = filter::GyroBiasModel<BaseModel>;
  using Filter = FilterT<Model>;
  using BState = filter::BiasedState<double>;
  using Vec15 = filter::Vec15<double>;
  using Mat15 = filter::Mat15<double>;
  static constexpr int kMaxLandmarks = Max;

  /// Per-sample record, one element per sample (K = steps + 1), named per quantity (as ClosedLoop's). err
  /// is the error in the filter's own coordinates, lift(x_hat, x), which its P describes (sigma, nees);
  /// r_err_N and v_err_N are the position and velocity errors in N, the frame common to all filters. NaN
  /// where a sensor had no update or was not due.
  struct Record {
    std::vector<double> t;
    std::vector<BState> truth, estimate;  ///< with the true and the estimated gyro bias
    std::vector<Vec15> err, sigma;
    std::vector<double> nees;                    ///< 15 dof
    std::vector<Vec3<double>> r_err_N, v_err_N;  ///< r - r_hat, R v - R_hat v_hat
    std::vector<double> nis_gyro, nis_tracker, nis_camera, nis_altimeter;
    std::vector<double> dof_camera;       ///< 2 x landmarks used
    std::vector<double> landmarks_seen;   ///< visible in the image (NaN: no image this epoch)
    std::vector<double> landmarks_used;   ///< in the update, after the per-landmark gate
    std::vector<double> altimeter_range;  ///< measured range [m] (NaN: no return, or not due)
    std::vector<Status> status;           ///< first status other than ok/repaired/gated
    std::vector<Vec6<double>> u;          ///< commanded wrench [M; F] in S
    std::vector<double> track_dist;       ///< |r - r_ref| of the truth (hover) or distance to the orbit
  };

  OpticalClosedLoop(const Config& cfg, const OpticalConfig& opt)
      : cfg_(cfg),
        opt_(opt),
        rng_(cfg.seed),
        truth_field_(cfg.truth_field, cfg.stop_on_collision),
        controller_(cfg.body, cfg.gains, cfg.control),
        f_(make_model(cfg), BState(cfg.x0, Vec3<double>::Zero()), Mat15::Identity(), q15(cfg, opt),
           Mat12<double>::Identity(), filter_options(cfg)) {
    const double ratio = cfg.filter_dt / cfg.truth_dt;
    n_truth_ = static_cast<int>(std::lround(ratio));
    steps_total_ = static_cast<int>(std::floor(cfg.duration / cfg.filter_dt + 1e-9));
    if (!(cfg.truth_dt > 0) || !(cfg.filter_dt > 0) || n_truth_ < 1 ||
        std::abs(ratio - n_truth_) > 1e-6 * ratio || steps_total_ < 1 || !cfg.x0.all_finite() ||
        first_invalid(opt) != nullptr) {
      termination_ = Termination::bad_config;
      steps_total_ = 0;
    }
    const size_t K = static_cast<size_t>(steps_total_) + 1;
    const double nan = std::nan("");
    rec_.truth.assign(K, BState{});
    rec_.estimate.assign(K, BState{});
    rec_.err.assign(K, Vec15::Constant(nan));
    rec_.sigma.assign(K, Vec15::Constant(nan));
    rec_.r_err_N.assign(K, Vec3<double>::Constant(nan));
    rec_.v_err_N.assign(K, Vec3<double>::Constant(nan));
    rec_.status.assign(K, Status::ok);
    rec_.u.assign(K, Vec6<double>::Constant(nan));
    for (auto* v : {&rec_.t, &rec_.nees, &rec_.nis_gyro, &rec_.nis_tracker, &rec_.nis_camera,
                    &rec_.nis_altimeter, &rec_.dof_camera, &rec_.landmarks_seen, &rec_.landmarks_used,
                    &rec_.altimeter_range, &rec_.track_dist})
      v->assign(K, nan);
    // The true state and bias; the initial estimate drawn from N(truth, P0) through the filter's retraction.
    const Vec15 s0 = p0_sigma(cfg, opt);
    x_ = BState(cfg.x0, Vec3<double>(opt.suite.gyro.initial_bias_sigma * rng_.normal_vector<3>()));
    const Vec15 d0 = s0.cwiseProduct(rng_.normal_vector<15>());
    // The estimate's bias starts at 0 (the turn-on bias is unknown): its error is the truth's bias.
    BState xh = f_.model().retract(x_, d0);
    xh.b.setZero();
    f_.reset(xh, Mat15(s0.cwiseAbs2().asDiagonal()), 0.0);
  }

  int steps_total() const noexcept { return steps_total_; }
  int steps_done() const noexcept { return k_; }
  bool done() const noexcept { return termination_ != Termination::running; }
  Termination termination() const noexcept { return termination_; }
  double wall_seconds() const noexcept { return wall_s_; }
  int samples() const noexcept { return recorded_; }
  const Record& record() const noexcept { return rec_; }
  const BState& truth() const noexcept { return x_; }
  const Filter& filter() const noexcept { return f_; }
  bool collided() const noexcept { return collided_; }

  /// Run up to n filter steps (the first call also records t = 0); returns how many were run.
  int advance(int n) noexcept {
    if (done()) return 0;
    const auto t0 = std::chrono::steady_clock::now();
    int ran = 0;
    if (k_ == 0 && recorded_ == 0) sample(/*first=*/true);
    while (ran < n && k_ < steps_total_ && termination_ == Termination::running) {
      if (!propagate_truth()) {
        termination_ = collided_ ? Termination::collision : Termination::truth_failed;
        break;
      }
      ++k_;
      ++ran;
      sample(false);
    }
    if (k_ >= steps_total_ && termination_ == Termination::running) termination_ = Termination::completed;
    wall_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return ran;
  }

 private:
  static Vec15 p0_sigma(const Config& c, const OpticalConfig& o) {
    Vec15 s;
    s << c.P0_sigma, Vec3<double>::Constant(o.suite.gyro.initial_bias_sigma);
    return s;
  }
  static Mat15 q15(const Config& c, const OpticalConfig& o) {
    Vec15 s;
    s << c.Q_sigma, Vec3<double>::Constant(o.suite.gyro.rrw * std::sqrt(c.filter_dt));
    return s.cwiseAbs2().asDiagonal();
  }
  static typename Filter::Options filter_options(const Config& cfg) {
    if constexpr (std::is_same_v<typename Filter::Options, filter::UkfOptions<double>>)
      return cfg.ukf;
    else
      return typename Filter::Options{};
  }
  static Model make_model(const Config& cfg) {
    BaseModel m;
    m.body = cfg.body;
    m.field = Checked(cfg.field, cfg.stop_on_collision);
    m.spin_rate = cfg.spin_rate;
    m.method = cfg.method;
    m.substeps = cfg.substeps;
    return Model(m);
  }

  Vec3<double> sun_at(double t) const noexcept {
    const bool dark = t >= opt_.sunset_start && t < opt_.sunset_end;
    return dark ? Vec3<double>(-cfg_.sun_direction_N) : cfg_.sun_direction_N;
  }

  void sample(bool first) noexcept {
    const double t = k_ * cfg_.filter_dt;
    const size_t i = static_cast<size_t>(recorded_);
    Status st = Status::ok;
    OpticalEpoch<double> e;
    if (!first) {
      st = f_.predict(u_, cfg_.filter_dt);
      // Epoch k_ - 1 of optical_epoch's rates (its index counts from the first step, as in the Monte Carlo).
      const Status se =
          optical_epoch<Max>(f_, opt_.suite, x_, x_.b, k_ - 1, t, cfg_.filter_dt, sun_at(t), rng_, e);
      if (st == Status::ok) st = se;
    }
    const BState& xh = f_.state();
    const State<double>& xn = cfg_.nav == Nav::truth ? static_cast<const State<double>&>(x_) : xh;
    const Reference<double> ref =
        std::visit([&](const auto& g) { return g.reference(t, xn); }, cfg_.guidance);
    Vec6<double> gw = Vec6<double>::Zero();
    if (cfg_.control.gravity_compensation)
      gw = dynamics::gravity_wrench_at<double>(cfg_.field, cfg_.body, cfg_.spin_rate, t, xn);
    u_ = controller_.wrench(xn, ref, gw);
    if (!u_.allFinite()) u_.setZero();

    const Mat15& P = f_.covariance();
    const Vec15 err = f_.model().lift(xh, x_);
    const Eigen::LLT<Mat15> llt(P);
    rec_.t[i] = t;
    rec_.truth[i] = x_;
    rec_.estimate[i] = xh;
    rec_.err[i] = err;
    rec_.sigma[i] = P.diagonal().cwiseMax(0.0).cwiseSqrt();
    rec_.nees[i] = llt.info() == Eigen::Success ? err.dot(llt.solve(err)) : std::nan("");
    rec_.r_err_N[i] = x_.r - xh.r;
    rec_.v_err_N[i] = x_.R * x_.v - xh.R * xh.v;
    auto nis = [](const SensorUpdate<double>& s) { return s.updated ? double(s.nis) : std::nan(""); };
    rec_.nis_gyro[i] = nis(e.gyro);
    rec_.nis_tracker[i] = nis(e.tracker);
    rec_.nis_camera[i] = nis(e.camera);
    rec_.nis_altimeter[i] = nis(e.altimeter);
    rec_.dof_camera[i] = e.camera.updated ? e.camera.dof : std::nan("");
    if (e.camera.due) {
      rec_.landmarks_seen[i] = e.landmarks_seen;
      rec_.landmarks_used[i] = e.landmarks_used;
    }
    if (e.altimeter.due) rec_.altimeter_range[i] = e.altimeter_range;
    rec_.status[i] = st;
    rec_.u[i] = u_;
    const auto* orbit = std::get_if<guidance::Orbit<double>>(&cfg_.guidance);
    rec_.track_dist[i] = orbit ? orbit->distance(x_.r) : (x_.r - ref.r).norm();
    ++recorded_;
  }

  bool propagate_truth() noexcept {
    const double t0 = k_ * cfg_.filter_dt;
    for (int j = 0; j < n_truth_; ++j) {
      Vec6<double> u = u_;
      if (cfg_.srp.index() == 1)
        u += std::get<1>(cfg_.srp).wrench(x_.R, cfg_.sun_direction_N, cfg_.sun_distance);
      else if (cfg_.srp.index() == 2)
        u += std::get<2>(cfg_.srp).wrench(x_.R, cfg_.sun_direction_N, cfg_.sun_distance);
      State<double>& xs = x_;
      const Status s = dynamics::lgvi_step<double>(cfg_.truth_body, truth_field_, cfg_.spin_rate,
                                                   t0 + j * cfg_.truth_dt, u, cfg_.truth_dt, xs);
      if (s == Status::inside_body) collided_ = true;
      if (s != Status::ok) return false;
    }
    x_.b = sensors::gyro_bias_step<double>(opt_.suite.gyro, x_.b, rng_.normal_vector<3>(), cfg_.filter_dt);
    return x_.all_finite();
  }

  Config cfg_;
  OpticalConfig opt_;
  Rng rng_;
  Checked truth_field_;
  bool collided_ = false;
  control::TrackingController<double> controller_;
  Filter f_;
  BState x_;
  Vec6<double> u_ = Vec6<double>::Zero();
  Record rec_;
  int n_truth_ = 1, steps_total_ = 0, k_ = 0, recorded_ = 0;
  double wall_s_ = 0.0;
  Termination termination_ = Termination::running;
};

}  // namespace tse3gnc::sim
