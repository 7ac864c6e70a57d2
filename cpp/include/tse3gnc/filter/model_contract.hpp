// What a model type must provide to be filtered, and what a measurement type must provide to be used in an
// update, as C++17 detection checks: a type that lacks a member fails to compile with a message naming it
// (docs/design.md section 6). Every member must be noexcept in effect: no throw, no heap allocation.
//
// clang-format off
// Model (the process model, with its own full-state measurement):
//   using Scalar; using State; using Input;
//   static constexpr int N, Q, M;                          error, process-noise and measurement dimensions
//   State    retract(const State& x, const Vec<N>& xi) const;              phi(x, xi)
//   Vec<N>   lift(const State& x_hat, const State& x) const;               phi^-1(x_hat, x)
//   State    propagate(const State& x, const Input& u, const Vec<Q>& w,
//                      Scalar t, Scalar dt, Status& s) const;              f(x, u, w) over dt from t
//   Vec<M>   predict_measurement(const State& x) const;                    h(x)
//   Vec<M>   residual(const Vec<M>& z_meas, const Vec<M>& z_pred) const;   z_meas (-) z_pred
// and, optionally, for the UKF (detected; a model without them takes the scalar loops):
//   Status   propagate_points(const State& x, const Vec<N>* xi, int count, const Input& u, Scalar t,
//                             Scalar dt, State* y) const;   y_k = f(phi(x, xi_k), u, 0), k < count
//   void     measurement_deviations(const State& x, const Vec<N>* xi, int count, const Vec<M>& z0,
//                                   Vec<M>* y) const;       y_k = residual(h(phi(x, xi_k)), z0)
//            (both may work in SIMD batches, lane for lane the scalar operations: tse3_model.hpp)
// and, for the linearized filters (Ekf, Iekf), two functions found by argument-dependent lookup:
//   Status   ekf_transition(const Model&, const State& x, const State& x_pred, const Input& u,
//                           Scalar t, Scalar dt, Mat<N,N>& F, Mat<N,Q>& G);
//                           // d phi^-1(x_pred, f(phi(x, xi), u, w)) / d(xi, w) at 0; x_pred = f(x, u, 0)
//   Mat<M,N> ekf_measurement_jacobian(const Model&, const State& x);
//                           // d [h(phi(x, xi)) (-) h(x)] / d xi at 0
//
// Measurement (a sensor's model, for Filter::update(meas, z)); Model is the filter's model. A measurement
// is M rows in groups of `group` rows (a camera: one group of 2 pixel coordinates per landmark slot); the
// groups are independent (block-diagonal noise) and are processed in sequence, each gated on its own:
//   static constexpr int M;       rows (the maximum, for a variable number of observations)
//   static constexpr int group;   rows per group (M: the measurement is one group)
//   bool     active(int g) const;                                         group g observed in this epoch
//   Vec<G>   predict(const Model&, const State& x, int g) const;          h_g(x)
//   Vec<G>   residual(const Model&, const Vec<G>& z, const Vec<G>& z_hat, int g) const;   z (-) z_hat
//   Mat<G,G> noise(const Model&, const Vec<G>& z_hat, int g) const;       R_g in the residual's coordinates
//   Scalar   group_gate() const;   NIS threshold of one group (<= 0: off); used when group < M
// and, for Ekf and Iekf:
//   Mat<G,N> jacobian(const Model&, const State& x, int g) const;         in the model's error coordinates
// clang-format on
#pragma once

#include <Eigen/Core>
#include <type_traits>
#include <utility>

#include "tse3gnc/status.hpp"

namespace tse3gnc::filter::contract {

template <class...>
using void_t = void;

#define TSE3GNC_DETECT(name, expr)  \
  template <class T, class = void>  \
  struct name : std::false_type {}; \
  template <class T>                \
  struct name<T, void_t<decltype(expr)>> : std::true_type {};

TSE3GNC_DETECT(has_scalar, std::declval<typename T::Scalar>())
TSE3GNC_DETECT(has_state, std::declval<typename T::State>())
TSE3GNC_DETECT(has_input, std::declval<typename T::Input>())
TSE3GNC_DETECT(has_dims, (std::integral_constant<int, T::N + T::Q + T::M>{}))
TSE3GNC_DETECT(has_retract, std::declval<const T&>().retract(
                                std::declval<const typename T::State&>(),
                                std::declval<const Eigen::Matrix<typename T::Scalar, T::N, 1>&>()))
TSE3GNC_DETECT(has_lift, std::declval<const T&>().lift(std::declval<const typename T::State&>(),
                                                       std::declval<const typename T::State&>()))
TSE3GNC_DETECT(has_propagate,
               std::declval<const T&>().propagate(
                   std::declval<const typename T::State&>(), std::declval<const typename T::Input&>(),
                   std::declval<const Eigen::Matrix<typename T::Scalar, T::Q, 1>&>(),
                   std::declval<typename T::Scalar>(), std::declval<typename T::Scalar>(),
                   std::declval<Status&>()))
TSE3GNC_DETECT(has_predict_measurement,
               std::declval<const T&>().predict_measurement(std::declval<const typename T::State&>()))
TSE3GNC_DETECT(has_residual, std::declval<const T&>().residual(
                                 std::declval<const Eigen::Matrix<typename T::Scalar, T::M, 1>&>(),
                                 std::declval<const Eigen::Matrix<typename T::Scalar, T::M, 1>&>()))
TSE3GNC_DETECT(has_ekf_transition,
               ekf_transition(std::declval<const T&>(), std::declval<const typename T::State&>(),
                              std::declval<const typename T::State&>(),
                              std::declval<const typename T::Input&>(), std::declval<typename T::Scalar>(),
                              std::declval<typename T::Scalar>(),
                              std::declval<Eigen::Matrix<typename T::Scalar, T::N, T::N>&>(),
                              std::declval<Eigen::Matrix<typename T::Scalar, T::N, T::Q>&>()))
TSE3GNC_DETECT(has_ekf_measurement_jacobian,
               ekf_measurement_jacobian(std::declval<const T&>(), std::declval<const typename T::State&>()))

// The UKF's optional hooks (ukf.hpp).
TSE3GNC_DETECT(has_propagate_points,
               std::declval<const T&>().propagate_points(
                   std::declval<const typename T::State&>(),
                   std::declval<const Eigen::Matrix<typename T::Scalar, T::N, 1>*>(), 0,
                   std::declval<const typename T::Input&>(), std::declval<typename T::Scalar>(),
                   std::declval<typename T::Scalar>(), std::declval<typename T::State*>()))
TSE3GNC_DETECT(has_measurement_deviations,
               std::declval<const T&>().measurement_deviations(
                   std::declval<const typename T::State&>(),
                   std::declval<const Eigen::Matrix<typename T::Scalar, T::N, 1>*>(), 0,
                   std::declval<const Eigen::Matrix<typename T::Scalar, T::M, 1>&>(),
                   std::declval<Eigen::Matrix<typename T::Scalar, T::M, 1>*>()))

/// The process model's contract; every filter checks it (Ukf, Ekf, Iekf through FilterCore).
template <class T>
constexpr bool check_model() {
  static_assert(has_scalar<T>::value, "filter model: missing `using Scalar`");
  static_assert(has_state<T>::value, "filter model: missing `using State`");
  static_assert(has_input<T>::value, "filter model: missing `using Input`");
  static_assert(has_dims<T>::value, "filter model: missing `static constexpr int N, Q, M`");
  static_assert(has_retract<T>::value,
                "filter model: missing `State retract(const State&, const Vec<N>&) const`");
  static_assert(has_lift<T>::value, "filter model: missing `Vec<N> lift(const State&, const State&) const`");
  static_assert(has_propagate<T>::value,
                "filter model: missing `State propagate(const State&, const Input&, const Vec<Q>&, Scalar t, "
                "Scalar dt, Status&) const`");
  static_assert(has_predict_measurement<T>::value,
                "filter model: missing `Vec<M> predict_measurement(const State&) const`");
  static_assert(has_residual<T>::value,
                "filter model: missing `Vec<M> residual(const Vec<M>&, const Vec<M>&) const`");
  return true;
}

/// The linearized filters' extra contract (Ekf, Iekf).
template <class T>
constexpr bool check_linearized_model() {
  static_assert(has_ekf_transition<T>::value,
                "filter model: missing `Status ekf_transition(const Model&, const State& x, const State& "
                "x_pred, const Input&, Scalar t, Scalar dt, Mat<N,N>& F, Mat<N,Q>& G)` (found by ADL)");
  static_assert(
      has_ekf_measurement_jacobian<T>::value,
      "filter model: missing `Mat<M,N> ekf_measurement_jacobian(const Model&, const State&)` (found "
      "by ADL)");
  return true;
}

// Measurement contract (T the measurement, Mo the filter's model).
template <class T, class Mo>
using MeasVec = Eigen::Matrix<typename Mo::Scalar, T::group, 1>;

#define TSE3GNC_DETECT_MEAS(name, expr)      \
  template <class T, class Mo, class = void> \
  struct name : std::false_type {};          \
  template <class T, class Mo>               \
  struct name<T, Mo, void_t<decltype(expr)>> : std::true_type {};

TSE3GNC_DETECT_MEAS(meas_has_dims, (std::integral_constant<int, T::M + T::group>{}))
TSE3GNC_DETECT_MEAS(meas_has_active, bool(std::declval<const T&>().active(0)))
TSE3GNC_DETECT_MEAS(meas_has_predict,
                    std::declval<const T&>().predict(std::declval<const Mo&>(),
                                                     std::declval<const typename Mo::State&>(), 0))
TSE3GNC_DETECT_MEAS(meas_has_residual,
                    std::declval<const T&>().residual(std::declval<const Mo&>(),
                                                      std::declval<const MeasVec<T, Mo>&>(),
                                                      std::declval<const MeasVec<T, Mo>&>(), 0))
TSE3GNC_DETECT_MEAS(meas_has_noise, std::declval<const T&>().noise(std::declval<const Mo&>(),
                                                                   std::declval<const MeasVec<T, Mo>&>(), 0))
TSE3GNC_DETECT_MEAS(meas_has_group_gate, typename Mo::Scalar(std::declval<const T&>().group_gate()))
TSE3GNC_DETECT_MEAS(meas_has_jacobian,
                    std::declval<const T&>().jacobian(std::declval<const Mo&>(),
                                                      std::declval<const typename Mo::State&>(), 0))

template <class T, class Mo>
constexpr bool check_measurement() {
  static_assert(meas_has_dims<T, Mo>::value, "measurement: missing `static constexpr int M, group`");
  static_assert(meas_has_active<T, Mo>::value, "measurement: missing `bool active(int g) const`");
  static_assert(meas_has_predict<T, Mo>::value,
                "measurement: missing `Vec<group> predict(const Model&, const State&, int g) const`");
  static_assert(meas_has_residual<T, Mo>::value,
                "measurement: missing `Vec<group> residual(const Model&, const Vec<group>& z, const "
                "Vec<group>& z_hat, int g) const`");
  static_assert(meas_has_noise<T, Mo>::value,
                "measurement: missing `Mat<group,group> noise(const Model&, const Vec<group>& z_hat, int g) "
                "const`");
  static_assert(meas_has_group_gate<T, Mo>::value, "measurement: missing `Scalar group_gate() const`");
  return true;
}

template <class T, class Mo>
constexpr bool check_linearized_measurement() {
  static_assert(meas_has_jacobian<T, Mo>::value,
                "measurement: missing `Mat<group,N> jacobian(const Model&, const State&, int g) const` (Ekf, "
                "Iekf)");
  return true;
}

#undef TSE3GNC_DETECT_MEAS
#undef TSE3GNC_DETECT

}  // namespace tse3gnc::filter::contract
