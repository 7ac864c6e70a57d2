// Covariance hygiene shared by the filters (ukf.hpp, ekf.hpp, iekf.hpp): symmetrization, the eigenvalue-floor
// repair that keeps P symmetric positive definite, finiteness checks on inputs and states, and the optional
// model hook that maps the measurement noise into the model's residual coordinates. No allocation, no throw.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <type_traits>
#include <utility>

namespace tse3gnc::filter {

/// A = (A + A^T) / 2: round-off makes the products of the filters slightly asymmetric.
template <class Mat>
inline void symmetrize(Mat& A) noexcept {
  A = (typename Mat::Scalar(0.5) * (A + A.transpose())).eval();
}

/// If P is not positive definite (Cholesky fails or a diagonal entry is <= 0), floor its eigenvalues at
/// max(floor_rel * largest |eigenvalue|, floor_abs) and rebuild it. Returns true if it repaired.
template <class S, int N>
inline bool repair_covariance(Eigen::Matrix<S, N, N>& P, S floor_rel, S floor_abs) noexcept {
  Eigen::LLT<Eigen::Matrix<S, N, N>> llt(P);
  if (llt.info() == Eigen::Success && P.diagonal().minCoeff() > S(0)) return false;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<S, N, N>> es(P);
  Eigen::Matrix<S, N, 1> d = es.eigenvalues();
  const S top = std::max(d.cwiseAbs().maxCoeff(), S(0));
  S floor = std::max(floor_rel * top, floor_abs);
  if (!std::isfinite(floor)) floor = S(1);
  for (int i = 0; i < N; ++i)
    if (!(d(i) >= floor)) d(i) = floor;
  P = es.eigenvectors() * d.asDiagonal() * es.eigenvectors().transpose();
  symmetrize(P);
  return true;
}

namespace detail {

template <class U>
inline bool input_finite(const U& u) noexcept {
  if constexpr (std::is_arithmetic_v<U>)
    return std::isfinite(u);
  else
    return u.allFinite();
}

template <class State>
inline bool state_finite(const State& x) noexcept {
  if constexpr (std::is_base_of_v<Eigen::MatrixBase<State>, State>)
    return x.allFinite();
  else
    return x.all_finite();
}

template <class Model, class Vec, class = void>
struct has_noise_map : std::false_type {};
template <class Model, class Vec>
struct has_noise_map<
    Model, Vec,
    std::void_t<decltype(std::declval<const Model&>().measurement_noise_map(std::declval<const Vec&>()))>>
    : std::true_type {};

}  // namespace detail

/// The measurement noise in the model's residual coordinates. A model whose residual is a linear map
/// B(z_pred) of the additive one (the invariant model rotates the position residual into the predicted body
/// frame) declares `Mat<M,M> measurement_noise_map(const Vec<M>& z_pred) const`; its noise is then B R B^T.
template <class Model, class VecM, class MatM>
inline MatM residual_noise(const Model& model, const VecM& z_pred, const MatM& R) noexcept {
  if constexpr (detail::has_noise_map<Model, VecM>::value) {
    const MatM B = model.measurement_noise_map(z_pred);
    MatM Rb = B * R * B.transpose();
    symmetrize(Rb);
    return Rb;
  } else {
    (void)model;
    (void)z_pred;
    return R;
  }
}

}  // namespace tse3gnc::filter
