// The closed loop (docs/design.md section 8): truth, sensors, filter, guidance and control at their rates.
//
//   truth       LGVI at truth_dt with the extended-body gravity wrench of the true field and the true body,
//               the small body spinning; optional process noise on the right once per filter step.
//   sensors     at the filter rate: the scenario's measurement model and noise (bias, dropouts, outliers,
//               a stuck sensor, a noise burst as options).
//   filter      the UKF on TSE(3) with the nominal body and field (predict with the wrench held over the
//               last step, then update with the new measurement if there is one).
//   guidance    hover or orbit reference from the navigation state; control: the tracking law; the wrench
//               is held until the next filter step.
// nav = ukf: guidance and control see the filter's estimate. nav = truth: they see the true state (to
// separate control from estimation); the filter still runs on the same measurements, so its statistics are
// recorded.
//
// Everything is allocated at construction (the record buffers included); advance() does not allocate,
// does not throw, and stops early with a reason if the truth cannot be propagated (e.g. inside the body).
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
#include "tse3gnc/sim/domain.hpp"
#include "tse3gnc/sim/random.hpp"

namespace tse3gnc::sim {

using filter::Mat12;
using filter::Vec12;

enum class Nav : std::uint8_t { ukf, truth };

/// Sensor faults, injected at the filter rate (issue 8). Times < 0 disable a window.
struct SensorFaults {
  double dropout_probability = 0.0;  ///< a measurement is missing (predict only)
  double outlier_probability = 0.0;  ///< a measurement carries outlier_sigma times the noise
  double outlier_sigma = 20.0;
  double stuck_start = -1.0;  ///< from here the sensor repeats its last output ...
  double stuck_duration = 0.0;
  double burst_start = -1.0;  ///< ... and here its noise is multiplied by burst_factor
  double burst_duration = 0.0;
  double burst_factor = 10.0;
};

using Guidance = std::variant<guidance::Hover<double>, guidance::Orbit<double>>;

template <class Field>
struct ClosedLoopConfig {
  // Nominal models (filter, controller, gravity compensation).
  RigidBody<double> body{};
  Field field{};
  double spin_rate = 0.0;
  // The truth (dispersions in Monte Carlo); equal to the nominal models unless set.
  RigidBody<double> truth_body{};
  Field truth_field{};
  State<double> x0{};  ///< true initial state

  double duration = 300.0, truth_dt = 0.01, filter_dt = 0.1;
  Nav nav = Nav::ukf;

  // Filter.
  Vec12<double> P0_sigma = Vec12<double>::Ones();
  Vec12<double> Q_sigma = Vec12<double>::Constant(1e-3);  ///< process noise per filter step (Eq. 21, 32)
  Vec12<double> R_sigma = Vec12<double>::Ones();          ///< sensor standard deviations
  Vec12<double> bias = Vec12<double>::Zero();             ///< sensor bias, modelled by the filter (Eq. 29)
  bool truth_process_noise = false;
  filter::Measurement measurement = filter::Measurement::pose;
  dynamics::Method method = dynamics::Method::rkmk4;
  int substeps = 1;
  filter::UkfOptions<double> ukf{};
  double gate_probability = 0.0;  ///< chi-square gate at this probability (0: off)
  /// Sensor-health checks (issue 8): a measurement bit-identical to the previous output is a stale
  /// (stuck) sensor and is not used; after this many consecutive gated updates the estimate is taken as
  /// lost and the filter is re-initialised from the measurement (0: never). The default, 30 s at 10 Hz, lets
  /// the gate ride out noise bursts (re-initialising from a burst's noisy output would be worse).
  bool reject_stale = true;
  int gate_recovery_after = 300;
  SensorFaults faults{};

  Guidance guidance = guidance::Hover<double>{};
  control::TrackingGains<double> gains{};
  control::TrackingOptions<double> control{};

  /// Solar radiation pressure on the truth (issue 9): none, a cannonball or flat plates, with the sun fixed
  /// in N. It is a disturbance: the filter and the controller do not model it.
  std::variant<std::monostate, srp::Cannonball<double>, srp::Plates<double>> srp{};
  Vec3<double> sun_direction_N = Vec3<double>::UnitX();
  double sun_distance = srp::kAU;

  /// The body's surface (semi-axes in B) for the collision check; zeros: no surface check.
  Vec3<double> surface_semi_axes = Vec3<double>::Zero();
  /// true: the run ends when the truth hits the surface or leaves the field's domain (the physical answer);
  /// false: it is flagged in the record and the run goes on with the field's exterior expansion.
  bool stop_on_collision = true;

  std::uint64_t seed = 0;
};

/// Why a run ended.
enum class Termination : std::uint8_t { running, completed, truth_failed, collision, bad_config };

inline const char* to_string(Termination t) noexcept {
  switch (t) {
    case Termination::running:
      return "running";
    case Termination::completed:
      return "completed";
    case Termination::truth_failed:
      return "truth_failed";
    case Termination::collision:
      return "collision";
    case Termination::bad_config:
      return "bad_config";
  }
  return "unknown";
}

/// FilterT: the navigation filter, any class template with the interface of filter::Ukf (an options type,
/// the constructor (model, x0, P0, Q, R, options), predict, update, state, covariance, reset, set_gate).
template <class Field, template <class> class FilterT = filter::Ukf>
class ClosedLoop {
 public:
  using Config = ClosedLoopConfig<Field>;
  using Checked = Domain<Field>;
  using Model = filter::Tse3Model<double, Checked>;
  using Filter = FilterT<Model>;

  /// Per-sample record; arrays are K x width, row-major, K = number of filter steps + 1.
  struct Record {
    std::vector<double> t, true_state, est_state, meas, meas_ok, sigma, err, nis, nees, status, ref, u, level,
        track_dist;  ///< true distance to the reference: to the point (hover) or to the whole orbit
  };
  static constexpr int kStateWidth = 18;  ///< R (9, row-major), r, omega, v
  static constexpr int kRefWidth = 15;    ///< R (9), r, v

  explicit ClosedLoop(const Config& cfg)
      : cfg_(cfg),
        rng_(cfg.seed),
        truth_field_(cfg.truth_field, cfg.stop_on_collision),
        controller_(cfg.body, cfg.gains, cfg.control),
        ukf_(make_model(cfg), cfg.x0, Mat12<double>::Identity(), diag_sq(cfg.Q_sigma), diag_sq(cfg.R_sigma),
             filter_options(cfg)) {
    const double ratio = cfg.filter_dt / cfg.truth_dt;
    n_truth_ = static_cast<int>(std::lround(ratio));
    steps_total_ = static_cast<int>(std::floor(cfg.duration / cfg.filter_dt + 1e-9));
    if (!(cfg.truth_dt > 0) || !(cfg.filter_dt > 0) || n_truth_ < 1 ||
        std::abs(ratio - n_truth_) > 1e-6 * ratio || steps_total_ < 1 || !cfg.x0.all_finite()) {
      termination_ = Termination::bad_config;
      steps_total_ = 0;
    }
    const int K = steps_total_ + 1;
    auto alloc = [K](std::vector<double>& v, int w) { v.assign(static_cast<size_t>(K) * w, std::nan("")); };
    alloc(rec_.t, 1);
    alloc(rec_.true_state, kStateWidth);
    alloc(rec_.est_state, kStateWidth);
    alloc(rec_.meas, 12);
    alloc(rec_.meas_ok, 1);
    alloc(rec_.sigma, 12);
    alloc(rec_.err, 12);
    alloc(rec_.nis, 1);
    alloc(rec_.nees, 1);
    alloc(rec_.status, 1);
    alloc(rec_.ref, kRefWidth);
    alloc(rec_.u, 6);
    alloc(rec_.level, 1);
    alloc(rec_.track_dist, 1);
    if (cfg.gate_probability > 0 && cfg.gate_probability < 1)
      ukf_.set_gate(filter::chi2_quantile(cfg.gate_probability, 12.0));
    // Noise square roots, once.
    LQ_ = cfg.Q_sigma.asDiagonal();
    // The initial estimate is drawn from N(x0, P0) with the run's seed, through the filter's own retraction
    // (P0 is a covariance in its error coordinates).
    x_ = cfg.x0;
    const Vec12<double> d0 = cfg.P0_sigma.cwiseProduct(rng_.normal_vector<12>());
    ukf_.reset(ukf_.model().retract(cfg.x0, d0), diag_sq(cfg.P0_sigma), 0.0);
    last_meas_ = filter::measure<double>(cfg.measurement, cfg.x0);
  }

  int steps_total() const noexcept { return steps_total_; }
  int steps_done() const noexcept { return k_; }
  bool done() const noexcept { return termination_ != Termination::running; }
  Termination termination() const noexcept { return termination_; }
  double wall_seconds() const noexcept { return wall_s_; }
  int samples() const noexcept { return recorded_; }
  const Record& record() const noexcept { return rec_; }
  const Config& config() const noexcept { return cfg_; }
  const State<double>& truth() const noexcept { return x_; }
  const Filter& filter() const noexcept { return ukf_; }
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

  static typename Filter::Options filter_options(const Config& cfg) {
    if constexpr (std::is_same_v<typename Filter::Options, filter::UkfOptions<double>>)
      return cfg.ukf;
    else
      return typename Filter::Options{};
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
    if (!first) st = ukf_.predict(u_, cfg_.filter_dt);
    if (have) {
      const auto res = ukf_.update(z);
      nis = res.nis;
      if (st == Status::ok || res.status != Status::ok) st = res.status;
      consecutive_gated_ = res.status == Status::gated ? consecutive_gated_ + 1 : 0;
      if (cfg_.gate_recovery_after > 0 && consecutive_gated_ >= cfg_.gate_recovery_after) {
        // Gate lock-out: every live measurement disagrees with a lost estimate. The measurement observes the
        // full state, so re-initialise from it (bias removed) with the sensor covariance, and re-acquire.
        ukf_.reset(state_from_measurement(z), diag_sq(cfg_.R_sigma), ukf_.time());
        consecutive_gated_ = 0;
        ++recoveries_;
      }
    }
    const State<double>& xh = ukf_.state();
    const State<double>& xn = cfg_.nav == Nav::ukf ? xh : x_;
    const Reference<double> ref =
        std::visit([&](const auto& g) { return g.reference(t, xn); }, cfg_.guidance);
    Vec6<double> gw = Vec6<double>::Zero();
    if (cfg_.control.gravity_compensation)
      gw = dynamics::gravity_wrench_at<double>(cfg_.field, cfg_.body, cfg_.spin_rate, t, xn);
    u_ = controller_.wrench(xn, ref, gw);
    if (!u_.allFinite()) u_.setZero();  // never command NaN; the record shows the state that caused it

    const Mat12<double>& P = ukf_.covariance();
    // The error in the filter's own coordinates (its model's phi^-1), which its P describes.
    const Vec12<double> e = ukf_.model().lift(xh, x_);
    Eigen::LLT<Mat12<double>> llt(P);
    rec_.t[i] = t;
    put_state(rec_.true_state, i, x_);
    put_state(rec_.est_state, i, xh);
    put(rec_.meas, i, z);
    rec_.meas_ok[i] = have ? 1.0 : 0.0;
    put(rec_.sigma, i, Vec12<double>(P.diagonal().cwiseMax(0.0).cwiseSqrt()));
    put(rec_.err, i, e);
    rec_.nis[i] = nis;
    rec_.nees[i] = llt.info() == Eigen::Success ? e.dot(llt.solve(e)) : std::nan("");
    rec_.status[i] = static_cast<double>(st);
    double* rr = &rec_.ref[i * kRefWidth];
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) rr[3 * a + b] = ref.R(a, b);
    for (int a = 0; a < 3; ++a) {
      rr[9 + a] = ref.r(a);
      rr[12 + a] = ref.v(a);
    }
    put(rec_.u, i, u_);
    rec_.level[i] = level();
    // For an orbit the tracking error is the distance to the orbit (continuous closest point), not to the
    // sampled reference point the controller is handed (whose spacing would add up to half a sample).
    const auto* orbit = std::get_if<guidance::Orbit<double>>(&cfg_.guidance);
    rec_.track_dist[i] = orbit ? orbit->distance(x_.r) : (x_.r - ref.r).norm();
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

  template <int W>
  static void put(std::vector<double>& v, size_t i, const Eigen::Matrix<double, W, 1>& x) noexcept {
    for (int k = 0; k < W; ++k) v[i * W + k] = x(k);
  }
  static void put_state(std::vector<double>& v, size_t i, const State<double>& x) noexcept {
    double* p = &v[i * kStateWidth];
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) p[3 * a + b] = x.R(a, b);
    for (int a = 0; a < 3; ++a) {
      p[9 + a] = x.r(a);
      p[12 + a] = x.omega(a);
      p[15 + a] = x.v(a);
    }
  }

  Config cfg_;
  Rng rng_;
  Checked truth_field_;
  bool collided_ = false;
  control::TrackingController<double> controller_;
  Filter ukf_;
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
