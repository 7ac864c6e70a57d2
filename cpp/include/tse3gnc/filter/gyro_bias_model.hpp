// The TSE(3) filter models augmented with the gyro bias (docs/design.md, "Optical navigation"): N = 15, the
// bias b (rad/s, in S) after the 12 TSE(3) components (rotation first, as everywhere):
//   error  xi = [xi_12; d_b],   phi(x, xi) = (phi_12(x, xi_12), b + d_b),   phi^-1 = [phi^-1_12; b - b_hat],
// with phi_12 the base model's retraction (Tse3Model: TSE(3); Tse3InvariantModel: left-invariant SE_2(3)).
// Propagation: the base model's (the dynamics with the held control wrench, noise w_12 on the right in
// TSE(3)), and the bias random walk b+ = b + w_b, Q_b = K^2 dt I (sensors/gyro.hpp). The gyro is a
// measurement (z = omega + b, filter/gyro_measurement.hpp), not the propagation's input: the model keeps
// omega in the state and propagates it with Euler's equation and the known control torque, as the paper's
// filter does, so the bias does not enter the dynamics and
//   F = blockdiag(F_12, I3),   G = blockdiag(G_12, I3)
// with F_12, G_12 the base model's (tse3_jacobians.hpp, iekf.hpp). The model's own full-state measurement
// (the paper's, 12 rows) is the base model's; its Jacobian has zero bias columns.
#pragma once

#include <Eigen/Core>

#include "tse3gnc/conventions.hpp"
#include "tse3gnc/dynamics/state.hpp"
#include "tse3gnc/filter/iekf.hpp"
#include "tse3gnc/filter/tse3_jacobians.hpp"
#include "tse3gnc/filter/tse3_model.hpp"

namespace tse3gnc::filter {

template <class S>
using Vec15 = Eigen::Matrix<S, 15, 1>;
template <class S>
using Mat15 = Eigen::Matrix<S, 15, 15>;

/// The TSE(3) state with the gyro bias b [rad/s, in S]. A State<S> (the sensors and the controller read it
/// as one).
template <class S>
struct BiasedState : tse3gnc::State<S> {
  Vec3<S> b = Vec3<S>::Zero();

  BiasedState() = default;
  BiasedState(const tse3gnc::State<S>& x, const Vec3<S>& bias) : tse3gnc::State<S>(x), b(bias) {}
  const tse3gnc::State<S>& pose_state() const noexcept { return *this; }
  bool all_finite() const noexcept { return tse3gnc::State<S>::all_finite() && b.allFinite(); }
};

/// A 12-state TSE(3) model (Tse3Model or Tse3InvariantModel) with the gyro bias appended (module header).
template <class Base>
struct GyroBiasModel : Base {
  using Scalar = typename Base::Scalar;
  using S = Scalar;
  using State = BiasedState<S>;
  using Input = typename Base::Input;
  using BaseModel = Base;
  static constexpr int N = 15, Q = 15, M = Base::M;
  static constexpr int bias_index = 12;  ///< first error coordinate of the bias
  /// f(x, u, w) = phi(f(x, u, 0), w) when the base model's is (the bias part is additive).
  static constexpr bool noise_is_retraction = Base::noise_is_retraction;

  GyroBiasModel() = default;
  explicit GyroBiasModel(const Base& m) : Base(m) {}
  /// From the same augmentation of another base (e.g. Tse3Model to Tse3InvariantModel, for the Iekf).
  template <class Other, class = std::enable_if_t<std::is_constructible_v<Base, const Other&>>>
  explicit GyroBiasModel(const GyroBiasModel<Other>& m) : Base(static_cast<const Other&>(m)) {}

  const Base& base() const noexcept { return *this; }

  State retract(const State& x, const Vec15<S>& xi) const noexcept {
    return State(Base::retract(x, Vec12<S>(xi.template head<12>())), Vec3<S>(x.b + xi.template tail<3>()));
  }
  Vec15<S> lift(const State& x_hat, const State& x) const noexcept {
    Vec15<S> e;
    e.template head<12>() = Base::lift(x_hat, x);
    e.template tail<3>() = x.b - x_hat.b;
    return e;
  }
  State propagate(const State& x, const Input& u, const Vec15<S>& w, S t, S dt,
                  Status& status) const noexcept {
    const tse3gnc::State<S> y = Base::propagate(x, u, Vec12<S>(w.template head<12>()), t, dt, status);
    if (status != Status::ok) return x;
    return State(y, Vec3<S>(x.b + w.template tail<3>()));
  }
  Eigen::Matrix<S, M, 1> predict_measurement(const State& x) const noexcept {
    return Base::predict_measurement(x);
  }
  // residual and (for the invariant base) measurement_noise_map: the base model's.
};

/// F = blockdiag(F_12, I), G = blockdiag(G_12, I) (module header); found by ADL from Ekf.
template <class Base>
inline Status ekf_transition(const GyroBiasModel<Base>& m, const BiasedState<typename Base::Scalar>& x,
                             const BiasedState<typename Base::Scalar>& x_pred, const typename Base::Input& u,
                             typename Base::Scalar t, typename Base::Scalar dt,
                             Mat15<typename Base::Scalar>& F, Mat15<typename Base::Scalar>& G) noexcept {
  using S = typename Base::Scalar;
  Mat12<S> F12, G12;
  const Status st = ekf_transition(m.base(), x.pose_state(), x_pred.pose_state(), u, t, dt, F12, G12);
  if (st != Status::ok) return st;
  F.setIdentity();
  G.setIdentity();
  F.template topLeftCorner<12, 12>() = F12;
  G.template topLeftCorner<12, 12>() = G12;
  return Status::ok;
}

/// The full-state measurement's Jacobian: the base model's, zero in the bias columns.
template <class Base>
inline Eigen::Matrix<typename Base::Scalar, Base::M, 15> ekf_measurement_jacobian(
    const GyroBiasModel<Base>& m, const BiasedState<typename Base::Scalar>& x) noexcept {
  Eigen::Matrix<typename Base::Scalar, Base::M, 15> H;
  H.setZero();
  H.template leftCols<12>() = ekf_measurement_jacobian(m.base(), x.pose_state());
  return H;
}

/// Iekf<GyroBiasModel<Tse3Model>> runs on GyroBiasModel<Tse3InvariantModel> (iekf.hpp).
template <class S, class Field>
struct invariant_model_of<GyroBiasModel<Tse3Model<S, Field>>> {
  using type = GyroBiasModel<Tse3InvariantModel<S, Field>>;
};
template <class S, class Field>
struct invariant_model_of<GyroBiasModel<Tse3InvariantModel<S, Field>>> {
  using type = GyroBiasModel<Tse3InvariantModel<S, Field>>;
};

}  // namespace tse3gnc::filter
