// The model's own full-state measurement (its predict_measurement and residual, noise R) as a measurement
// of the filter core's update (model_contract.hpp): Filter::update(z) is update(ModelMeasurement{&R}, z).
// One group, always active, gated as a whole by the filter's `gate` option.
#pragma once

#include <Eigen/Core>

#include "tse3gnc/filter/covariance.hpp"

namespace tse3gnc::filter {

template <class Model>
struct ModelMeasurement {
  using S = typename Model::Scalar;
  static constexpr int M = Model::M, group = Model::M;
  using VecM = Eigen::Matrix<S, M, 1>;
  using MatM = Eigen::Matrix<S, M, M>;

  const MatM* R = nullptr;  ///< the filter's measurement noise (additive coordinates)

  static constexpr bool active(int) noexcept { return true; }
  VecM predict(const Model& m, const typename Model::State& x, int) const noexcept {
    return m.predict_measurement(x);
  }
  VecM residual(const Model& m, const VecM& z, const VecM& z_hat, int) const noexcept {
    return m.residual(z, z_hat);
  }
  MatM noise(const Model& m, const VecM& z_hat, int) const noexcept { return residual_noise(m, z_hat, *R); }
  static constexpr S group_gate() noexcept { return S(0); }  ///< one group: the filter's gate applies
  template <class Mo>
  auto jacobian(const Mo& m, const typename Mo::State& x, int) const noexcept {
    return ekf_measurement_jacobian(m, x);
  }
};

}  // namespace tse3gnc::filter
