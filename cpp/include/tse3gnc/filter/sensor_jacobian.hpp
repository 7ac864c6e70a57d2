// A sensor's Jacobian in a filter model's error coordinates (docs/design.md, "Optical navigation"). The
// sensor models (sensors/) give d h / d xi in the TSE(3) error coordinates xi = [Theta, rho, d_omega, d_v]
// of phi(x, xi) = (g exp(xi_g^), V + xi_V), and, for the gyro, d h / d b. A model maps them to its own
// coordinates through the hook jacobian_to_model(model, x, H) (found by ADL; H has the model's N columns,
// the first 12 in TSE(3) coordinates on input, the bias columns already in the model's):
//   Tse3Model:           identity;
//   Tse3InvariantModel:  H T(x)^-1, T the first-order map xi_inv = T xi_ekf (iekf.hpp);
//   GyroBiasModel<B>:    B's map on the first 12 columns, the bias columns unchanged (the bias error is
//                        additive in both).
// model_jacobian() assembles [H_12, H_b] for the model's N and applies the hook.
#pragma once

#include <Eigen/Core>
#include <type_traits>

#include "tse3gnc/conventions.hpp"
#include "tse3gnc/dynamics/state.hpp"
#include "tse3gnc/filter/gyro_bias_model.hpp"
#include "tse3gnc/filter/iekf.hpp"
#include "tse3gnc/filter/tse3_model.hpp"

namespace tse3gnc::filter {

template <class S, class Field, int R>
inline void jacobian_to_model(const Tse3Model<S, Field>&, const tse3gnc::State<S>&,
                              Eigen::Matrix<S, R, 12>&) noexcept {}

template <class S, class Field, int R>
inline void jacobian_to_model(const Tse3InvariantModel<S, Field>&, const tse3gnc::State<S>& x,
                              Eigen::Matrix<S, R, 12>& H) noexcept {
  apply_invariant_to_ekf_right<S, R>(x.v, H);
}

template <class Base, int R>
inline void jacobian_to_model(const GyroBiasModel<Base>& m, const BiasedState<typename Base::Scalar>& x,
                              Eigen::Matrix<typename Base::Scalar, R, 15>& H) noexcept {
  Eigen::Matrix<typename Base::Scalar, R, 12> h = H.template leftCols<12>();
  jacobian_to_model(m.base(), x.pose_state(), h);
  H.template leftCols<12>() = h;
}

/// Whether a model carries the gyro bias (declares bias_index).
template <class Model, class = void>
struct has_gyro_bias : std::false_type {};
template <class Model>
struct has_gyro_bias<Model, std::void_t<decltype(Model::bias_index)>> : std::true_type {};

/// The gyro bias of the state: b for a model with the bias, zero otherwise.
template <class Model>
inline Vec3<typename Model::Scalar> gyro_bias_of(const typename Model::State& x) noexcept {
  if constexpr (has_gyro_bias<Model>::value)
    return x.b;
  else
    return Vec3<typename Model::Scalar>::Zero();
}

/// [H_12, H_b] (H_b dropped for a model without the bias) in the model's error coordinates.
template <class Model, int R>
inline Eigen::Matrix<typename Model::Scalar, R, Model::N> model_jacobian(
    const Model& m, const typename Model::State& x, const Eigen::Matrix<typename Model::Scalar, R, 12>& H12,
    const Eigen::Matrix<typename Model::Scalar, R, 3>& Hb =
        Eigen::Matrix<typename Model::Scalar, R, 3>::Zero()) noexcept {
  Eigen::Matrix<typename Model::Scalar, R, Model::N> H;
  H.template leftCols<12>() = H12;
  if constexpr (has_gyro_bias<Model>::value) {
    static_assert(Model::bias_index == 12 && Model::N == 15, "the bias follows the 12 TSE(3) components");
    H.template rightCols<3>() = Hb;
  } else {
    static_assert(Model::N == 12, "a model without the bias has the 12 TSE(3) error coordinates");
    (void)Hb;
  }
  jacobian_to_model(m, x, H);
  return H;
}

}  // namespace tse3gnc::filter
