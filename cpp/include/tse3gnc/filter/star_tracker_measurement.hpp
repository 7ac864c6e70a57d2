// A star-tracker attitude as a measurement of the filter core (model_contract.hpp; docs/design.md,
// "Optical navigation"): 3 rows, the rotation vector of the measured R_NT (rows()), predicted as
// log(R R_ST); the residual is formed on the group, log(exp(z_hat)^T exp(z)) in the tracker frame T
// (sensors/star_tracker.hpp), so it stays continuous when the rotation vector wraps at pi. Noise
// diag(s_c^2, s_c^2, s_b^2) in T; Jacobian [R_ST^T, 0, 0, 0] mapped to the model's coordinates
// (sensor_jacobian.hpp). A single-group measurement: the filter's `gate` option applies.
#pragma once

#include <Eigen/Core>

#include "tse3gnc/conventions.hpp"
#include "tse3gnc/filter/sensor_jacobian.hpp"
#include "tse3gnc/lie/so3.hpp"
#include "tse3gnc/sensors/star_tracker.hpp"

namespace tse3gnc::filter {

template <class S>
struct StarTrackerMeasurement {
  static constexpr int M = 3, group = 3;

  const sensors::StarTracker<S>* tracker = nullptr;

  /// The rows z of a measured attitude R_NT.
  static Vec3<S> rows(const Mat3<S>& R_NT) noexcept { return so3::log<S>(R_NT); }

  static constexpr bool active(int) noexcept { return true; }
  template <class Mo>
  Vec3<S> predict(const Mo&, const typename Mo::State& x, int) const noexcept {
    return so3::log<S>(sensors::star_tracker_predict<S>(*tracker, x));
  }
  template <class Mo>
  Vec3<S> residual(const Mo&, const Vec3<S>& z, const Vec3<S>& z_hat, int) const noexcept {
    return sensors::star_tracker_residual<S>(so3::exp<S>(z), so3::exp<S>(z_hat));
  }
  template <class Mo>
  Mat3<S> noise(const Mo&, const Vec3<S>&, int) const noexcept {
    return sensors::star_tracker_covariance<S>(*tracker);
  }
  static constexpr S group_gate() noexcept { return S(0); }
  template <class Mo>
  Eigen::Matrix<S, 3, Mo::N> jacobian(const Mo& m, const typename Mo::State& x, int) const noexcept {
    return model_jacobian<Mo, 3>(m, x, sensors::star_tracker_jacobian<S>(*tracker, x));
  }
};

}  // namespace tse3gnc::filter
