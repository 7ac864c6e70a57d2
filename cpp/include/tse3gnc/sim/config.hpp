// The closed-loop configuration (docs/design.md section 8): one struct, its enums, and its range checks.
//
// This is the only place the configuration is range-checked. first_invalid(config) returns the first
// offending field (its C++ member path, an element index for vectors, and the expected form); the closed
// loop refuses a configuration that fails it (Termination::bad_config), the Python binding raises ValueError
// naming the field, and the scenario loader (python/tse3gnc/scenario.py) turns the field into the TOML key.
// The three checks shared with other code are one function each, one tolerance each:
//   mass properties: dynamics::check_body (rigid_body.hpp), rotations: so3::is_rotation (so3.hpp, 1e-6),
//   rates: truth_steps_per_filter_step (here, 1e-9 relative).
// Adding a field: the struct member and its check here, its key in python/tse3gnc/schema.py, one line in
// bindings/sim.cpp (docs/design.md section 10).
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <variant>

#include "tse3gnc/control/tracking.hpp"
#include "tse3gnc/dynamics/propagate.hpp"
#include "tse3gnc/dynamics/rigid_body.hpp"
#include "tse3gnc/dynamics/srp.hpp"
#include "tse3gnc/filter/measurement.hpp"
#include "tse3gnc/filter/ukf.hpp"
#include "tse3gnc/guidance/descent.hpp"
#include "tse3gnc/guidance/hover.hpp"
#include "tse3gnc/guidance/orbit.hpp"
#include "tse3gnc/lie/so3.hpp"

namespace tse3gnc::sim {

using filter::Mat12;
using filter::Vec12;

/// What guidance and control see: the navigation filter's estimate (whatever the filter), or the truth (to
/// separate control from estimation; the filter still runs on the same measurements).
enum class Nav : std::uint8_t { estimate, truth };

/// The navigation filter of the loop: the UKF on TSE(3) (the paper's), the Lie-group EKF, the invariant EKF.
enum class FilterType : std::uint8_t { ukf, ekf, iekf };

/// Sensor faults, injected at the filter rate. Times < 0 disable a window.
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

/// Hover, orbit, or a descent from a hover point down its radial line (guidance/descent.hpp).
using Guidance = std::variant<guidance::Hover<double>, guidance::Orbit<double>, guidance::Descent<double>>;
/// Solar radiation pressure on the truth: none, a cannonball, or flat plates (srp.hpp).
using Srp = std::variant<std::monostate, srp::Cannonball<double>, srp::Plates<double>>;

/// Longest run in filter steps (the record holds ~100 doubles per step; the step count is a C int).
inline constexpr double kMaxFilterSteps = 1e7;
/// A standard deviation enters the filter squared: 1e-200 squares to 0 (not PD) and 1e200 to inf.
inline constexpr double kSigmaMin = 1e-150, kSigmaMax = 1e150;
/// The UKF's spread: below ~1e-6 the sigma-point weights lose all precision (alpha^2 in a denominator).
inline constexpr double kAlphaMin = 1e-6, kAlphaMax = 1.0;
/// Relative tolerance of "filter_dt is a whole multiple of truth_dt".
inline constexpr double kRateTol = 1e-9;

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
  Nav nav = Nav::estimate;
  FilterType filter = FilterType::ukf;

  // Filter.
  Vec12<double> P0_sigma = Vec12<double>::Ones();
  Vec12<double> Q_sigma = Vec12<double>::Constant(1e-3);  ///< process noise per filter step (Eq. 21, 32)
  Vec12<double> R_sigma = Vec12<double>::Ones();          ///< sensor standard deviations
  Vec12<double> bias = Vec12<double>::Zero();             ///< sensor bias, modelled by the filter (Eq. 29)
  bool truth_process_noise = false;
  filter::Measurement measurement = filter::Measurement::pose;
  dynamics::Method method = dynamics::Method::rkmk4;
  int substeps = 1;
  filter::UkfOptions<double> ukf{};  ///< the UKF's spreads (used by the UKF only)
  double gate_probability = 0.0;     ///< chi-square gate at this probability (0: off)
  /// Sensor-health checks: a measurement bit-identical to the previous output is a stale (stuck) sensor and
  /// is not used; after this many consecutive gated updates the estimate is taken as lost and the filter is
  /// re-initialised from the measurement (0: never). The default, 30 s at 10 Hz, lets the gate ride out
  /// noise bursts (re-initialising from a burst's noisy output would be worse).
  bool reject_stale = true;
  int gate_recovery_after = 300;
  SensorFaults faults{};

  Guidance guidance = guidance::Hover<double>{};
  control::TrackingGains<double> gains{};
  control::TrackingOptions<double> control{};

  /// A disturbance on the truth, with the sun fixed in N: the filter and the controller do not model it.
  Srp srp{};
  Vec3<double> sun_direction_N = Vec3<double>::UnitX();
  double sun_distance = srp::kAU;

  /// The body's surface (semi-axes in B) for the collision check; zeros: no surface check.
  Vec3<double> surface_semi_axes = Vec3<double>::Zero();
  /// true: the run ends when the truth hits the surface or leaves the field's domain (the physical answer);
  /// false: it is flagged in the record and the run goes on with the field's exterior expansion.
  bool stop_on_collision = true;

  std::uint64_t seed = 0;
};

/// Truth steps per filter step: round(filter_dt / truth_dt) if that is a whole number >= 1 within kRateTol
/// (relative), else 0.
inline int truth_steps_per_filter_step(double filter_dt, double truth_dt) noexcept {
  if (!(truth_dt > 0) || !(filter_dt > 0) || !std::isfinite(truth_dt) || !std::isfinite(filter_dt)) return 0;
  const double ratio = filter_dt / truth_dt;
  const double n = std::round(ratio);
  if (!(n >= 1) || n > std::numeric_limits<int>::max() || std::abs(ratio - n) > kRateTol * ratio) return 0;
  return static_cast<int>(n);
}

/// Filter steps of a run (0 if the rates are invalid).
inline int filter_steps(double duration, double filter_dt) noexcept {
  if (!(filter_dt > 0) || !(duration > 0) || duration / filter_dt > kMaxFilterSteps) return 0;
  return static_cast<int>(std::floor(duration / filter_dt + 1e-9));
}

/// The first offending field of a configuration; field == nullptr: none. index: the element of a vector
/// field (-1 for a scalar or a whole field).
struct Invalid {
  const char* field = nullptr;
  int index = -1;
  const char* expected = nullptr;
  explicit operator bool() const noexcept { return field != nullptr; }
};

namespace detail {
inline bool positive(double x) noexcept {
  return std::isfinite(x) && x > 0;
}
inline bool probability(double x) noexcept {
  return x >= 0 && x < 1;
}
inline bool sigma(double x) noexcept {
  return x >= kSigmaMin && x <= kSigmaMax;
}
inline const char* body_expected(dynamics::BodyCheck c) noexcept {
  switch (c) {
    case dynamics::BodyCheck::mass_not_positive:
      return "a number (> 0)";
    case dynamics::BodyCheck::inertia_not_finite:
      return "a symmetric positive-definite inertia (finite numbers)";
    case dynamics::BodyCheck::inertia_not_symmetric:
      return "a symmetric positive-definite inertia, got a matrix that is not symmetric";
    case dynamics::BodyCheck::inertia_not_positive:
      return "a symmetric positive-definite inertia (all principal moments > 0)";
    case dynamics::BodyCheck::triangle_inequality:
      return "a symmetric positive-definite inertia whose principal moments obey the triangle inequality "
             "(J1 + J2 >= J3)";
    case dynamics::BodyCheck::ok:
      break;
  }
  return nullptr;
}
inline Invalid check_body(const RigidBody<double>& b, const char* mass, const char* inertia) noexcept {
  const dynamics::BodyCheck c = dynamics::check_body(b);
  if (c == dynamics::BodyCheck::ok) return {};
  return {c == dynamics::BodyCheck::mass_not_positive ? mass : inertia, -1, body_expected(c)};
}
inline Invalid check_sigmas(const Vec12<double>& s, const char* name) noexcept {
  for (int k = 0; k < 12; ++k)
    if (!sigma(s(k))) return {name, k, "a number (in [1e-150, 1e150])"};
  return {};
}
}  // namespace detail

/// The first field of cfg that is out of range (see Invalid), most basic first.
template <class Field>
Invalid first_invalid(const ClosedLoopConfig<Field>& c) noexcept {
  using detail::positive;
  if (!positive(c.duration)) return {"duration", -1, "a number (> 0)"};
  if (!positive(c.truth_dt)) return {"truth_dt", -1, "a number (> 0)"};
  if (!positive(c.filter_dt)) return {"filter_dt", -1, "a number (> 0)"};
  if (truth_steps_per_filter_step(c.filter_dt, c.truth_dt) < 1)
    return {"filter_dt", -1, "a whole multiple of truth_dt"};
  if (c.duration < c.filter_dt) return {"duration", -1, "at least one filter step (>= filter_dt)"};
  if (c.duration / c.filter_dt > kMaxFilterSteps)
    return {"duration", -1, "at most 10000000 filter steps (duration / filter_dt)"};
  if (Invalid e = detail::check_body(c.body, "body.mass", "body.inertia")) return e;
  if (Invalid e = detail::check_body(c.truth_body, "truth_body.mass", "truth_body.inertia")) return e;
  if (!c.field.valid()) return {"field", -1, "a valid gravity field"};
  if (!c.truth_field.valid()) return {"truth_field", -1, "a valid gravity field"};
  if (!std::isfinite(c.spin_rate)) return {"spin_rate", -1, "a finite number (rad/s)"};
  const Vec3<double>& ax = c.surface_semi_axes;
  if (!(ax.isZero(0) || (ax.minCoeff() > 0 && ax.allFinite())))
    return {"surface_semi_axes", -1, "3 numbers > 0 (the semi-axes), or zeros (no surface)"};
  const double a_max = ax.maxCoeff();  // 0 without a surface
  if (!c.x0.R.allFinite() || !so3::is_rotation(c.x0.R))
    return {"x0.R", -1, "a rotation matrix (R^T R = I and det R = 1 within 1e-6)"};
  if (!c.x0.r.allFinite()) return {"x0.r", -1, "finite numbers"};
  if (a_max > 0 && !(c.x0.r.norm() > a_max)) return {"x0.r", -1, "a position outside the body (|r| > a)"};
  if (!c.x0.omega.allFinite()) return {"x0.omega", -1, "finite numbers"};
  if (!c.x0.v.allFinite()) return {"x0.v", -1, "finite numbers"};
  if (Invalid e = detail::check_sigmas(c.P0_sigma, "P0_sigma")) return e;
  if (Invalid e = detail::check_sigmas(c.Q_sigma, "Q_sigma")) return e;
  if (Invalid e = detail::check_sigmas(c.R_sigma, "R_sigma")) return e;
  for (int k = 0; k < 12; ++k)
    if (!std::isfinite(c.bias(k))) return {"bias", k, "finite numbers"};
  if (c.substeps < 1) return {"substeps", -1, "an integer (>= 1)"};
  for (double a : {c.ukf.alpha_state, c.ukf.alpha_noise, c.ukf.alpha_measurement})
    if (!(a >= kAlphaMin && a <= kAlphaMax)) return {"ukf.alpha", -1, "a number (in [1e-6, 1])"};
  if (!(c.gate_probability == 0 || (c.gate_probability > 0 && c.gate_probability < 1)))
    return {"gate_probability", -1, "0 (off) or a number in (0, 1)"};
  if (c.gate_recovery_after < 0) return {"gate_recovery_after", -1, "an integer (>= 0)"};
  const SensorFaults& f = c.faults;
  if (!detail::probability(f.dropout_probability))
    return {"faults.dropout_probability", -1, "a number (in [0, 1))"};
  if (!detail::probability(f.outlier_probability))
    return {"faults.outlier_probability", -1, "a number (in [0, 1))"};
  if (!detail::sigma(f.outlier_sigma)) return {"faults.outlier_sigma", -1, "a number (in [1e-150, 1e150])"};
  if (!detail::sigma(f.burst_factor)) return {"faults.burst_factor", -1, "a number (in [1e-150, 1e150])"};
  if (!std::isfinite(f.stuck_start)) return {"faults.stuck_start", -1, "a number (>= 0, or < 0: off)"};
  if (!(f.stuck_duration >= 0 && std::isfinite(f.stuck_duration)))
    return {"faults.stuck_duration", -1, "a number (>= 0)"};
  if (!std::isfinite(f.burst_start)) return {"faults.burst_start", -1, "a number (>= 0, or < 0: off)"};
  if (!(f.burst_duration >= 0 && std::isfinite(f.burst_duration)))
    return {"faults.burst_duration", -1, "a number (>= 0)"};
  if (const auto* h = std::get_if<guidance::Hover<double>>(&c.guidance)) {
    if (!h->point.allFinite()) return {"guidance.point", -1, "finite numbers"};
    if (!so3::is_rotation(h->attitude)) return {"guidance.attitude", -1, "a rotation matrix"};
    if (a_max > 0 && !(h->point.norm() > a_max))
      return {"guidance.point", -1, "a point outside the body (|p| > a)"};
  } else if (const auto* d = std::get_if<guidance::Descent<double>>(&c.guidance)) {
    if (!d->valid())
      return {
          "guidance.descent", -1,
          "a descent with a finite point != 0, 0 <= distance < |point|, duration > 0, a rotation attitude"};
    if (a_max > 0 && !(d->end_point().norm() > a_max))
      return {"guidance.descent.distance", -1, "a final point outside the body (|point| - distance > a)"};
  } else {
    const auto& o = std::get<guidance::Orbit<double>>(c.guidance);
    if (!o.valid()) return {"guidance.orbit", -1, "an orbit with a > 0 and 0 <= e < 1"};
    if (a_max > 0 && !(o.elements().a * (1 - o.elements().e) > a_max))
      return {"guidance.orbit", -1, "an orbit whose periapsis lies outside the body (a (1 - e) > a_body)"};
  }
  const auto& g = c.gains;
  const std::pair<const char*, double> gains[5] = {{"gains.k11", g.k11},
                                                   {"gains.k12", g.k12},
                                                   {"gains.k21", g.k21},
                                                   {"gains.k22", g.k22},
                                                   {"gains.kappa", g.kappa}};
  for (const auto& [name, x] : gains)
    if (!positive(x)) return {name, -1, "a number (> 0)"};
  if (!g.valid()) return {"gains.a", -1, "a1 > a2 > a3 >= 1"};  // the gains are > 0: the Morse weights
  if (!(c.control.max_force > 0)) return {"control.max_force", -1, "a number (> 0 (N), inf: no limit)"};
  if (!(c.control.max_torque > 0)) return {"control.max_torque", -1, "a number (> 0 (N m), inf: no limit)"};
  if (c.srp.index() != 0) {
    if (!(c.sun_direction_N.norm() > 0) || !c.sun_direction_N.allFinite())
      return {"sun_direction_N", -1, "a non-zero vector toward the sun in N"};
    if (!positive(c.sun_distance)) return {"sun_distance", -1, "a number (> 0 (m))"};
  }
  return {};
}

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

}  // namespace tse3gnc::sim
