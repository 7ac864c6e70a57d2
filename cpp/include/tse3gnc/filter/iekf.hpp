// Invariant EKF on the TSE(3) model (docs/design.md section 6): the EKF of ekf.hpp on a model whose error is
// the left-invariant error of the extended pose group SE_2(3) (Barrau and Bonnabel), the angular velocity
// kept Euclidean.
//
// State. The same State (R, r, omega, v) as Tse3Model, read as the extended pose X = (R, r, u) with the
// inertial velocity u = R v, and omega. Error xi = [Theta, rho, d_omega, nu] (docs/design.md section 2
// ordering: rotation, translation, angular rate, linear velocity) of the retraction
//   phi(x, xi) = (R E, r + R J rho, omega + d_omega, v'),  E = exp(Theta^), J = J_l(Theta),
//   u' = u + R J nu, so v' = R'^T u' = E^T (v + J nu)          (X' = X exp_SE2(3)([Theta, rho, nu]))
// and its inverse phi^-1(x_hat, x) = [log(E); J^-1 R_hat^T (r - r_hat); omega - omega_hat; J^-1 (E v -
// v_hat)] with E = R_hat^T R. To first order the error differs from the EKF's [Theta, rho, omega, v - v_hat]
// only in the velocity, nu = dv - v_hat^ Theta: xi_inv = T(x_hat) xi_ekf with T = I except the block (nu,
// Theta) = -v_hat^. The EKF's Jacobians (tse3_jacobians.hpp, checked against finite differences) are
// therefore mapped exactly, to first order, by  F_inv = T(f(x_hat)) F T(x_hat)^-1,  G_inv = T(f(x_hat))  (the
// process noise keeps its TSE(3) meaning, shared with the truth and the other filters),  H_inv = B H
// T(x_hat)^-1.
//
// What is invariant here. The kinematics R_dot = R omega^, r_dot = u, u_dot = R F_S / m are group affine in
// X with the body-frame inputs (omega, F_S / m): their left-invariant error dynamics do not depend on the
// estimate (no v_hat term, unlike the EKF's -ad_V and v^ blocks). Gravity (depends on r) and Euler's equation
// are not group affine, so the transition still depends on the estimate there ("where the model allows").
// The pose measurement is made a left-invariant observation: the position residual is rotated into the
// predicted body frame, r_res = R_p^T (r_m - r_p) (R_p the predicted measured attitude), whose Jacobian is
// constant (I without a bias); its noise is B R B^T with B = blockdiag(I, R_p^T, I, I) (covariance.hpp). The
// attitude residual log(R_p^T R_m) is invariant already; the body-velocity rows keep a v_hat^ term.
//
// Iekf<Tse3Model<S, F>> takes the same constructor arguments as Ekf and Ukf on Tse3Model, so the closed loop
// (sim/closed_loop.hpp) and the bindings use it as a drop-in FilterT. Fixed size, no allocation, no throw.
#pragma once

#include "tse3gnc/conventions.hpp"
#include "tse3gnc/filter/ekf.hpp"
#include "tse3gnc/filter/measurement.hpp"
#include "tse3gnc/filter/tse3_jacobians.hpp"
#include "tse3gnc/filter/tse3_model.hpp"
#include "tse3gnc/lie/so3.hpp"

namespace tse3gnc::filter {

/// phi(x, xi) of the left-invariant SE_2(3) error (module header).
template <class S>
inline State<S> se23_retract(const State<S>& x, const Vec12<S>& xi) noexcept {
  const Vec3<S> th = xi.template head<3>();
  const Mat3<S> E = so3::exp<S>(th);
  const Mat3<S> J = so3::left_jacobian<S>(th);
  State<S> y;
  y.R = x.R * E;
  y.r = x.r + x.R * (J * xi.template segment<3>(3));
  y.omega = x.omega + xi.template segment<3>(6);
  y.v = E.transpose() * (x.v + J * xi.template segment<3>(9));
  return y;
}

/// phi^-1(x_hat, x) of the left-invariant SE_2(3) error (module header).
template <class S>
inline Vec12<S> se23_lift(const State<S>& x_hat, const State<S>& x) noexcept {
  const Mat3<S> E = x_hat.R.transpose() * x.R;
  const Vec3<S> th = so3::log<S>(E);
  const Mat3<S> Jinv = so3::left_jacobian_inv<S>(th);
  Vec12<S> e;
  e.template head<3>() = th;
  e.template segment<3>(3) = Jinv * (x_hat.R.transpose() * (x.r - x_hat.r));
  e.template segment<3>(6) = x.omega - x_hat.omega;
  e.template segment<3>(9) = Jinv * (E * x.v - x_hat.v);
  return e;
}

/// T(x_hat): xi_inv = T xi_ekf to first order (identity but the block (nu, Theta) = -v_hat^).
template <class S>
inline Mat12<S> ekf_to_invariant(const State<S>& x_hat) noexcept {
  Mat12<S> T = Mat12<S>::Identity();
  T.template block<3, 3>(9, 0) = -so3::hat<S>(x_hat.v);
  return T;
}

/// T(x_hat)^-1 (identity but the block (v, Theta) = +v_hat^).
template <class S>
inline Mat12<S> invariant_to_ekf(const State<S>& x_hat) noexcept {
  Mat12<S> T = Mat12<S>::Identity();
  T.template block<3, 3>(9, 0) = so3::hat<S>(x_hat.v);
  return T;
}

/// Tse3Model with the left-invariant SE_2(3) error and the invariant pose residual (module header).
template <class S, class Field>
struct Tse3InvariantModel : Tse3Model<S, Field> {
  using Base = Tse3Model<S, Field>;
  using typename Base::Input;
  using typename Base::Scalar;
  using typename Base::State;
  /// The process noise keeps the TSE(3) retraction of Tse3Model::propagate (the truth's), which is not this
  /// model's phi: a UKF on this model propagates its noise sigma points.
  static constexpr bool noise_is_retraction = false;

  Tse3InvariantModel() = default;
  explicit Tse3InvariantModel(const Base& m) : Base(m) {}

  State retract(const State& x, const Vec12<S>& xi) const noexcept { return se23_retract<S>(x, xi); }
  Vec12<S> lift(const State& x_hat, const State& x) const noexcept { return se23_lift<S>(x_hat, x); }

  /// B(z_pred): identity, but R_p^T on the position rows of the pose measurement.
  Mat12<S> measurement_noise_map(const Vec12<S>& z_pred) const noexcept {
    Mat12<S> B = Mat12<S>::Identity();
    if (this->measurement == Measurement::pose)
      B.template block<3, 3>(3, 3) = so3::exp<S>(Vec3<S>(z_pred.template head<3>())).transpose();
    return B;
  }
  /// B(z_pred) (z_meas (-) z_pred): the position residual in the predicted body frame (pose).
  Vec12<S> residual(const Vec12<S>& z_meas, const Vec12<S>& z_pred) const noexcept {
    Vec12<S> y = Base::residual(z_meas, z_pred);
    if (this->measurement == Measurement::pose)
      y.template segment<3>(3) =
          (so3::exp<S>(Vec3<S>(z_pred.template head<3>())).transpose() * y.template segment<3>(3)).eval();
    return y;
  }
};

/// T A for T = ekf_to_invariant(v_hat): rows nu -= v_hat^ rows Theta (T is I but one 3x3 block).
template <class S, int C>
inline void apply_ekf_to_invariant_left(const Vec3<S>& v_hat, Eigen::Matrix<S, 12, C>& A) noexcept {
  const Eigen::Matrix<S, 3, C> top = A.template topRows<3>();
  A.template middleRows<3>(9).noalias() -= so3::hat<S>(v_hat) * top;
}
/// A T^-1 for T^-1 = invariant_to_ekf(v_hat): columns Theta += columns v * v_hat^.
template <class S, int R>
inline void apply_invariant_to_ekf_right(const Vec3<S>& v_hat, Eigen::Matrix<S, R, 12>& A) noexcept {
  const Eigen::Matrix<S, R, 3> cols_v = A.template rightCols<3>();
  A.template leftCols<3>().noalias() += cols_v * so3::hat<S>(v_hat);
}

/// F_inv = T(x_pred) F_ekf T(x)^-1 and G_inv = T(x_pred) (module header), x_pred = f(x, u, 0) as the filter
/// core propagated it. Found by ADL from Ekf; a better match than the Tse3Model overload. T's one
/// off-diagonal block is applied directly (3 x 12 work).
template <class S, class Field>
inline Status ekf_transition(const Tse3InvariantModel<S, Field>& m, const State<S>& x, const State<S>& x_pred,
                             const Vec6<S>& u, S t, S dt, Mat12<S>& F, Mat12<S>& G) noexcept {
  const Status st = tse3_transition<S, Field>(m, x, u, t, dt, F);
  if (st != Status::ok) return st;
  G = ekf_to_invariant<S>(x_pred);
  apply_ekf_to_invariant_left<S, 12>(x_pred.v, F);
  apply_invariant_to_ekf_right<S, 12>(x.v, F);
  return F.allFinite() ? Status::ok : Status::rejected;
}

/// H_inv = B(h(x)) H_ekf T(x)^-1: constant (I) on the pose rows without a bias.
template <class S, class Field>
inline Mat12<S> ekf_measurement_jacobian(const Tse3InvariantModel<S, Field>& m, const State<S>& x) noexcept {
  Mat12<S> H = m.measurement_noise_map(m.predict_measurement(x)) * tse3_measurement_jacobian<S, Field>(m, x);
  apply_invariant_to_ekf_right<S, 12>(x.v, H);
  return H;
}

template <class M>
struct invariant_model_of;
template <class S, class Field>
struct invariant_model_of<Tse3Model<S, Field>> {
  using type = Tse3InvariantModel<S, Field>;
};
template <class S, class Field>
struct invariant_model_of<Tse3InvariantModel<S, Field>> {
  using type = Tse3InvariantModel<S, Field>;
};

/// The invariant EKF, constructed from a Tse3Model like Ekf and Ukf (module header).
template <class BaseModel>
class Iekf : public Ekf<typename invariant_model_of<BaseModel>::type> {
 public:
  using Base = Ekf<typename invariant_model_of<BaseModel>::type>;
  using InvariantModel = typename invariant_model_of<BaseModel>::type;
  using typename Base::MatM;
  using typename Base::MatN;
  using typename Base::MatQ;
  using typename Base::Options;
  using typename Base::S;
  using typename Base::State;

  Iekf(const BaseModel& model, const State& x0, const MatN& P0, const MatQ& Qn, const MatM& Rn,
       const Options& opt = Options{}, S t0 = S(0)) noexcept
      : Base(InvariantModel(model), x0, P0, Qn, Rn, opt, t0) {}
};

}  // namespace tse3gnc::filter
