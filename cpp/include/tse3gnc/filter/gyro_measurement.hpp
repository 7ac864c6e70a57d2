// A gyro sample as a measurement of the filter core (model_contract.hpp; docs/design.md, "Optical
// navigation"): z = omega + b + n, 3 rows [rad/s, in S], noise (N^2 / dt) I (the angle random walk
// averaged over the sample interval dt, sensors/gyro.hpp). The bias b is the state's on a GyroBiasModel
// (Jacobian [0, 0, I, 0 | I]) and zero on a 12-state model (the bias not estimated: [0, 0, I, 0]); mapped
// to the model's coordinates (sensor_jacobian.hpp). The gyro is a measurement, not the propagation's input:
// the models propagate omega with Euler's equation and the known control torque (gyro_bias_model.hpp).
// A single-group measurement: the filter's `gate` option applies.
#pragma once

#include <Eigen/Core>

#include "tse3gnc/conventions.hpp"
#include "tse3gnc/filter/sensor_jacobian.hpp"
#include "tse3gnc/sensors/gyro.hpp"

namespace tse3gnc::filter {

template <class S>
struct GyroMeasurement {
  static constexpr int M = 3, group = 3;

  const sensors::Gyro<S>* gyro = nullptr;
  S dt = S(0.1);  ///< the sample interval [s]

  static constexpr bool active(int) noexcept { return true; }
  template <class Mo>
  Vec3<S> predict(const Mo&, const typename Mo::State& x, int) const noexcept {
    return sensors::gyro_predict<S>(x, gyro_bias_of<Mo>(x));
  }
  template <class Mo>
  Vec3<S> residual(const Mo&, const Vec3<S>& z, const Vec3<S>& z_hat, int) const noexcept {
    return z - z_hat;
  }
  template <class Mo>
  Mat3<S> noise(const Mo&, const Vec3<S>&, int) const noexcept {
    return sensors::gyro_covariance<S>(*gyro, dt);
  }
  static constexpr S group_gate() noexcept { return S(0); }
  template <class Mo>
  Eigen::Matrix<S, 3, Mo::N> jacobian(const Mo& m, const typename Mo::State& x, int) const noexcept {
    return model_jacobian<Mo, 3>(m, x, sensors::gyro_jacobian<S>(x), sensors::gyro_bias_jacobian<S>());
  }
};

}  // namespace tse3gnc::filter
