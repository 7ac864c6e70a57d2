// Extended Kalman filter on a manifold (Lie-group EKF), generic over the same models as the UKF (ukf.hpp),
// with the same interface, so the two are interchangeable (docs/design.md section 6).
//   predict: x_hat+ = f(x_hat, u, 0),  P+ = F P F^T + G Q G^T
//   update:  r = z (-) h(x_hat),  S = H P H^T + R,  K = P H^T S^-1,  x_hat = phi(x_hat, K r),
//            P = (I - K H) P (I - K H)^T + K R K^T (Joseph form: symmetric PSD by construction).
// F, G and H are the Jacobians in the retraction coordinates of phi (the error xi = phi^-1(x_hat, x)); the
// model provides them through ekf_transition and ekf_measurement_jacobian (model_contract.hpp), which
// receive the already-propagated mean. The TSE(3) model's analytic ones are in tse3_jacobians.hpp. The
// state, checks, gate, gain, retraction and repair are the filter core's (filter_core.hpp).
#pragma once

#include <Eigen/Core>

#include "tse3gnc/conventions.hpp"
#include "tse3gnc/filter/filter_core.hpp"
#include "tse3gnc/filter/options.hpp"
#include "tse3gnc/filter/tse3_jacobians.hpp"

namespace tse3gnc::filter {

template <class Model>
class Ekf : public FilterCore<Ekf<Model>, Model, EkfOptions<typename Model::Scalar>> {
  using Core = FilterCore<Ekf<Model>, Model, EkfOptions<typename Model::Scalar>>;
  friend Core;
  static_assert(contract::check_linearized_model<Model>(), "see filter/model_contract.hpp");

 public:
  using Core::N;
  using typename Core::Input;
  using typename Core::MatM;
  using typename Core::MatN;
  using typename Core::MatNQ;
  using typename Core::MatQ;
  using typename Core::Options;
  using typename Core::S;
  using typename Core::State;
  static constexpr bool joseph = true;  ///< Joseph-form covariance update (filter_core.hpp)

  Ekf(const Model& model, const State& x0, const MatN& P0, const MatQ& Qn, const MatM& Rn,
      const Options& opt = Options{}, S t0 = S(0)) noexcept
      : Core(model, x0, P0, Qn, Rn, opt, t0) {}

 private:
  using Core::model_;
  using Core::P_;
  using Core::Q_;
  using Core::t_;
  using Core::x_;

  /// P+ = F P F^T + G Q G^T with the model's Jacobians at (x_hat, x_pred).
  Status predicted_covariance(const Input& u, S dt, const State& x_pred, MatN& Pn) const noexcept {
    MatN F;
    MatNQ G;
    if (ekf_transition(model_, x_, x_pred, u, t_, dt, F, G) != Status::ok) return Status::rejected;
    Pn = F * P_ * F.transpose();
    Pn.noalias() += G * Q_ * G.transpose();
    return Status::ok;
  }

  /// r = z (-) h(x), P_zz = H P H^T + R, P_xz = P H^T for one group of the measurement.
  template <class Meas, int G>
  bool innovation(const Meas& meas, const State& x, const MatN& P, const Eigen::Matrix<S, G, 1>& z, int g,
                  Innovation<S, N, G>& in) const noexcept {
    static_assert(contract::check_linearized_measurement<Meas, Model>(), "see filter/model_contract.hpp");
    const Eigen::Matrix<S, G, 1> z0 = meas.predict(model_, x, g);
    in.H = meas.jacobian(model_, x, g);
    in.Pxz = P * in.H.transpose();
    in.Rz = meas.noise(model_, z0, g);  // R in the residual's coordinates
    in.Pzz = in.H * in.Pxz + in.Rz;
    in.r = meas.residual(model_, z, z0, g);
    return true;
  }
};

}  // namespace tse3gnc::filter
