// The closed loop (docs/design.md section 8): truth, sensors, filter, guidance and control at their rates.
//
//   truth       LGVI at truth_dt with the extended-body gravity wrench of the true field and the true body,
//               the small body spinning; optional process noise on the right once per filter step.
//   sensors     at the filter rate: the scenario's measurement model and noise (bias, dropouts, outliers,
//               a stuck sensor, a noise burst as options).
//   filter      the navigation filter (a template argument: UKF, EKF or invariant EKF) with the nominal body
//               and field (predict with the wrench held over the last step, then update with the new
//               measurement if there is one).
//   guidance    hover or orbit reference from the navigation state; control: the tracking law; the wrench
//               is held until the next filter step.
// nav = estimate: guidance and control see the filter's estimate. nav = truth: they see the true state (to
// separate control from estimation); the filter still runs on the same measurements, so its statistics are
// recorded.
//
// The configuration and its range checks are in sim/config.hpp. Everything is allocated at construction
// (the record included); advance() does not allocate, does not throw, and stops early with a reason if the
// truth cannot be propagated (e.g. inside the body).
#pragma once

#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <variant>
#include <vector>

#include "tse3gnc/control/tracking.hpp"
#include "tse3gnc/dynamics/propagate.hpp"
#include "tse3gnc/dynamics/srp.hpp"
#include "tse3gnc/dynamics/wrench.hpp"
#include "tse3gnc/filter/consistency.hpp"
#include "tse3gnc/filter/tse3_model.hpp"
#include "tse3gnc/filter/ukf.hpp"
#include "tse3gnc/guidance/hover.hpp"
#include "tse3gnc/guidance/orbit.hpp"
#include "tse3gnc/sim/config.hpp"
#include "tse3gnc/sim/domain.hpp"
#include "tse3gnc/sim/random.hpp"

namespace tse3gnc::sim {

/// The closed loop navigating with the filter Filter: any class template with the interface of filter::Ukf
/// (an options type, the constructor (model, x0, P0, Q, R, options, t0), predict, update, state,
/// covariance, reset, set_gate, model()). The loop itself does not depend on which filter it is.
template <class Field, template <class> class Filter = filter::Ukf>
class ClosedLoop {
 public:
  using Config = ClosedLoopConfig<Field>;
  using Checked = Domain<Field>;
  using Model = filter::Tse3Model<double, Checked>;
  using NavFilter = Filter<Model>;

  /// Per-sample record, one element per sample (K = number of filter steps + 1), named per quantity.
  /// err is the estimation error in the one frame every filter is compared in, the TSE(3) error
  /// [log(g_hat^-1 g); V - V_hat] (filter::tse3_lift); err_filter is the same error in the filter's own
  /// coordinates (its model's lift), which its covariance P describes: sigma = sqrt(diag P) and the NEES are
  /// in those coordinates. For the UKF and the Lie-group EKF the two are the same vector.
  struct Record {
    std::vector<double> t;
    std::vector<State<double>> truth, estimate;
    std::vector<Reference<double>> reference;
    std::vector<Vec12<double>> meas, sigma, err, err_filter;
    std::vector<std::uint8_t> meas_ok;
    std::vector<double> nis, nees;
    std::vector<Status> status;
    std::vector<Vec6<double>> u;
    std::vector<double> level;
    std::vector<double> track_dist;  ///< true distance to the reference: to the point (hover) or to the orbit
  };

  explicit ClosedLoop(const Config& cfg)
      : cfg_(cfg),
        invalid_(first_invalid(cfg)),
        rng_(cfg.seed),
        truth_field_(cfg.truth_field, cfg.stop_on_collision),
        controller_(cfg.body, cfg.gains, cfg.control),
        filter_(make_model(cfg), cfg.x0, Mat12<double>::Identity(), diag_sq(cfg.Q_sigma),
                diag_sq(cfg.R_sigma), filter_options(cfg)) {
    n_truth_ = truth_steps_per_filter_step(cfg.filter_dt, cfg.truth_dt);
    steps_total_ = filter_steps(cfg.duration, cfg.filter_dt);
    if (invalid_) {
      termination_ = Termination::bad_config;
      steps_total_ = 0;
    }
    const auto K = static_cast<size_t>(steps_total_ + 1);
    auto& r = rec_;
    r.t.assign(K, std::nan(""));
    r.truth.assign(K, State<double>{});
    r.estimate.assign(K, State<double>{});
    r.reference.assign(K, Reference<double>{});
    for (auto* v : {&r.meas, &r.sigma, &r.err, &r.err_filter})
      v->assign(K, Vec12<double>::Constant(std::nan("")));
    r.meas_ok.assign(K, 0);
    r.nis.assign(K, std::nan(""));
    r.nees.assign(K, std::nan(""));
    r.status.assign(K, Status::ok);
    r.u.assign(K, Vec6<double>::Constant(std::nan("")));
    r.level.assign(K, std::nan(""));
    r.track_dist.assign(K, std::nan(""));
    if (cfg.gate_probability > 0 && cfg.gate_probability < 1)
      filter_.set_gate(filter::chi2_quantile(cfg.gate_probability, 12.0));
    // Noise square roots, once.
    LQ_ = cfg.Q_sigma.asDiagonal();
    // The initial estimate is drawn from N(x0, P0) with the run's seed, through the filter's own retraction
    // (P0 is a covariance in its error coordinates).
    x_ = cfg.x0;
    const Vec12<double> d0 = cfg.P0_sigma.cwiseProduct(rng_.normal_vector<12>());
    filter_.reset(filter_.model().retract(cfg.x0, d0), diag_sq(cfg.P0_sigma), 0.0);
    last_meas_ = filter::measure<double>(cfg.measurement, cfg.x0);
  }

  int steps_total() const noexcept { return steps_total_; }
  int steps_done() const noexcept { return k_; }
  bool done() const noexcept { return termination_ != Termination::running; }
  Termination termination() const noexcept { return termination_; }
  /// The configuration's first offending field (see first_invalid); set iff termination() is bad_config.
  const Invalid& invalid() const noexcept { return invalid_; }
  double wall_seconds() const noexcept { return wall_s_; }
  int samples() const noexcept { return recorded_; }
  const Record& record() const noexcept { return rec_; }
  const Config& config() const noexcept { return cfg_; }
  const State<double>& truth() const noexcept { return x_; }
  const NavFilter& filter() const noexcept { return filter_; }
  /// True once the truth has touched the surface or left the field's domain (flagged or stopped).
  bool collided() const noexcept { return collided_; }
  int stale_rejected() const noexcept { return stale_rejected_; }  ///< stale measurements not used
  int gate_recoveries() const noexcept { return recoveries_; }     ///< re-initialisations after lock-out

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
      if (collided_ && cfg_.stop_on_collision) {
        termination_ = Termination::collision;
        break;
      }
    }
    if (k_ >= steps_total_ && termination_ == Termination::running) termination_ = Termination::completed;
    wall_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return ran;
  }

 private:
  static Mat12<double> diag_sq(const Vec12<double>& s) { return s.cwiseAbs2().asDiagonal(); }

  static typename NavFilter::Options filter_options(const Config& cfg) {
    if constexpr (std::is_same_v<typename NavFilter::Options, filter::UkfOptions<double>>)
      return cfg.ukf;
    else
      return typename NavFilter::Options{};
  }

  static Model make_model(const Config& cfg) {
    Model m;
    m.body = cfg.body;
    m.field = Checked(cfg.field, cfg.stop_on_collision);
    m.spin_rate = cfg.spin_rate;
    m.method = cfg.method;
    m.substeps = cfg.substeps;
    m.measurement = cfg.measurement;
    m.bias = cfg.bias;
    return m;
  }

  /// The state a measurement observes (both models measure the full state), its bias removed.
  State<double> state_from_measurement(const Vec12<double>& z) const noexcept {
    const Vec12<double> y = filter::compose<double>(cfg_.measurement, z, Vec12<double>(-cfg_.bias));
    State<double> x;
    if (cfg_.measurement == filter::Measurement::pose) {
      x.R = so3::exp<double>(Vec3<double>(y.head<3>()));
      x.r = y.segment<3>(3);
    } else {
      const se3::Pose<double> g = se3::exp<double>(Vec6<double>(y.head<6>()));
      x.R = g.R;
      x.r = g.t;
    }
    x.omega = y.segment<3>(6);
    x.v = y.segment<3>(9);
    return x;
  }

  static bool in_window(double t, double start, double duration) noexcept {
    return start >= 0 && t >= start && t < start + duration;
  }

  /// The sensor output at time t, or false for a dropout.
  bool sense(double t, Vec12<double>& z) noexcept {
    const SensorFaults& f = cfg_.faults;
    // Draw every random number every step, so a fault option does not shift the other streams.
    const Vec12<double> n = rng_.normal_vector<12>();
    const double u_drop = rng_.uniform(), u_out = rng_.uniform();
    if (in_window(t, f.stuck_start, f.stuck_duration)) {
      z = last_meas_;
      return true;
    }
    double scale = in_window(t, f.burst_start, f.burst_duration) ? f.burst_factor : 1.0;
    if (u_out < f.outlier_probability) scale *= f.outlier_sigma;
    const Vec12<double> zeta = scale * cfg_.R_sigma.cwiseProduct(n);
    z = filter::measure_noisy<double>(cfg_.measurement, x_, zeta, cfg_.bias);
    if (u_drop < f.dropout_probability) return false;
    last_meas_ = z;
    return true;
  }

  void sample(bool first) noexcept {
    const double t = k_ * cfg_.filter_dt;
    const size_t i = static_cast<size_t>(recorded_);
    Vec12<double> z;
    bool have = sense(t, z);
    const bool stale = have && has_output_ && z == prev_output_;
    if (have) {
      prev_output_ = z;
      has_output_ = true;
    }
    if (stale && cfg_.reject_stale) {
      have = false;
      ++stale_rejected_;
    }
    Status st = Status::ok;
    double nis = std::nan("");
    if (!first) st = filter_.predict(u_, cfg_.filter_dt);
    if (have) {
      const auto res = filter_.update(z);
      nis = res.nis;
      if (st == Status::ok || res.status != Status::ok) st = res.status;
      consecutive_gated_ = res.status == Status::gated ? consecutive_gated_ + 1 : 0;
      if (cfg_.gate_recovery_after > 0 && consecutive_gated_ >= cfg_.gate_recovery_after) {
        // Gate lock-out: every live measurement disagrees with a lost estimate. The measurement observes the
        // full state, so re-initialise from it (bias removed) with the sensor covariance, and re-acquire.
        filter_.reset(state_from_measurement(z), diag_sq(cfg_.R_sigma), filter_.time());
        consecutive_gated_ = 0;
        ++recoveries_;
      }
    }
    const State<double>& xh = filter_.state();
    const State<double>& xn = cfg_.nav == Nav::estimate ? xh : x_;
    const Reference<double> ref =
        std::visit([&](const auto& g) { return g.reference(t, xn); }, cfg_.guidance);
    Vec6<double> gw = Vec6<double>::Zero();
    if (cfg_.control.gravity_compensation)
      gw = dynamics::gravity_wrench_at<double>(cfg_.field, cfg_.body, cfg_.spin_rate, t, xn);
    u_ = controller_.wrench(xn, ref, gw);
    if (!u_.allFinite()) u_.setZero();  // never command NaN; the record shows the state that caused it

    const Mat12<double>& P = filter_.covariance();
    // The error in the filter's own coordinates (its model's lift), which its P describes, and in the common
    // TSE(3) frame in which every filter's error is recorded (the same vector for the UKF and the EKF).
    const Vec12<double> e = filter_.model().lift(xh, x_);
    Eigen::LLT<Mat12<double>> llt(P);
    Record& r = rec_;
    r.t[i] = t;
    r.truth[i] = x_;
    r.estimate[i] = xh;
    r.reference[i] = ref;
    r.meas[i] = z;
    r.meas_ok[i] = have ? 1 : 0;
    r.sigma[i] = P.diagonal().cwiseMax(0.0).cwiseSqrt();
    r.err[i] = filter::tse3_lift<double>(xh, x_);
    r.err_filter[i] = e;
    r.nis[i] = nis;
    r.nees[i] = llt.info() == Eigen::Success ? e.dot(llt.solve(e)) : std::nan("");
    r.status[i] = st;
    r.u[i] = u_;
    r.level[i] = level();
    // For an orbit the tracking error is the distance to the orbit (continuous closest point), not to the
    // sampled reference point the controller is handed (whose spacing would add up to half a sample).
    const auto* orbit = std::get_if<guidance::Orbit<double>>(&cfg_.guidance);
    r.track_dist[i] = orbit ? orbit->distance(x_.r) : (x_.r - ref.r).norm();
    ++recorded_;
  }

  /// Ellipsoid level of the truth (< 1 inside the surface); +inf without a surface.
  double level() const noexcept {
    if (!(cfg_.surface_semi_axes.minCoeff() > 0)) return std::numeric_limits<double>::infinity();
    const double t = k_ * cfg_.filter_dt;
    const Vec3<double> rB = dynamics::rotation_NB<double>(cfg_.spin_rate, t).transpose() * x_.r;
    return ellipsoid_level<double>(rB, cfg_.surface_semi_axes);
  }

  bool propagate_truth() noexcept {
    const double t0 = k_ * cfg_.filter_dt;
    for (int j = 0; j < n_truth_; ++j) {
      Vec6<double> u = u_;
      if (cfg_.srp.index() == 1)
        u += std::get<1>(cfg_.srp).wrench(x_.R, cfg_.sun_direction_N, cfg_.sun_distance);
      else if (cfg_.srp.index() == 2)
        u += std::get<2>(cfg_.srp).wrench(x_.R, cfg_.sun_direction_N, cfg_.sun_distance);
      const Status s = dynamics::lgvi_step<double>(cfg_.truth_body, truth_field_, cfg_.spin_rate,
                                                   t0 + j * cfg_.truth_dt, u, cfg_.truth_dt, x_);
      if (s == Status::inside_body) collided_ = true;
      if (s != Status::ok) return false;
      if (cfg_.surface_semi_axes.minCoeff() > 0) {
        const Vec3<double> rB =
            dynamics::rotation_NB<double>(cfg_.spin_rate, t0 + (j + 1) * cfg_.truth_dt).transpose() * x_.r;
        if (ellipsoid_level<double>(rB, cfg_.surface_semi_axes) < 1.0) collided_ = true;
      }
    }
    if (cfg_.truth_process_noise)
      x_ = filter::tse3_retract<double>(x_, Vec12<double>(LQ_ * rng_.normal_vector<12>()));
    else
      rng_.normal_vector<12>();  // keep the streams aligned with and without truth noise
    return x_.all_finite();
  }

  Config cfg_;
  Invalid invalid_;
  Rng rng_;
  Checked truth_field_;
  bool collided_ = false;
  control::TrackingController<double> controller_;
  NavFilter filter_;
  Mat12<double> LQ_;
  State<double> x_;
  Vec12<double> last_meas_;
  Vec12<double> prev_output_ = Vec12<double>::Zero();
  bool has_output_ = false;
  int consecutive_gated_ = 0, stale_rejected_ = 0, recoveries_ = 0;
  Vec6<double> u_ = Vec6<double>::Zero();
  Record rec_;
  int n_truth_ = 1, steps_total_ = 0, k_ = 0, recorded_ = 0;
  double wall_s_ = 0.0;
  Termination termination_ = Termination::running;
};

}  // namespace tse3gnc::sim
