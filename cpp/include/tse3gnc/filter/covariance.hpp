// Covariance hygiene shared by the filters (ukf.hpp, ekf.hpp, iekf.hpp): symmetrization, the eigenvalue-floor
// repair that keeps P symmetric positive definite, finiteness checks on inputs and states, and the optional
// model hook that maps the measurement noise into the model's residual coordinates. No allocation, no throw.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>
#include <utility>

#include "tse3gnc/filter/cholesky.hpp"

namespace tse3gnc::filter {

/// A = (A + A^T) / 2: round-off makes the products of the filters slightly asymmetric.
template <class Mat>
inline void symmetrize(Mat& A) noexcept {
  A = (typename Mat::Scalar(0.5) * (A + A.transpose())).eval();
}

/// Sum of the outer products a_k b_k^T of the columns of A (R x K) and B (C x K), K rank-1 updates in
/// fixed size (Eigen's A B^T takes its dynamic-size GEMM kernel, slower for these 12 x 24 blocks).
template <class S, int R, int C, int K>
inline Eigen::Matrix<S, R, C> sum_outer(const Eigen::Matrix<S, R, K>& A,
                                        const Eigen::Matrix<S, C, K>& B) noexcept {
  Eigen::Matrix<S, R, C> out = Eigen::Matrix<S, R, C>::Zero();
  for (int k = 0; k < K; ++k) out.noalias() += A.col(k) * B.col(k).transpose();
  return out;
}

/// B = L^-1 B and B = L^-T B for a lower-triangular G x G factor L: forward and back substitution in fixed
/// size, a row of B at a time (Eigen's triangular solve of a matrix takes its dynamic-size kernel).
template <class S, int G, int C>
inline void lower_solve_in_place(const Eigen::Matrix<S, G, G>& L,
                                 Eigen::Matrix<S, G, C, Eigen::RowMajor>& B) noexcept {
  for (int i = 0; i < G; ++i) {
    Eigen::Matrix<S, 1, C> r = B.row(i);
    for (int k = 0; k < i; ++k) r -= L(i, k) * B.row(k);
    B.row(i) = r / L(i, i);
  }
}
template <class S, int G, int C>
inline void lower_transpose_solve_in_place(const Eigen::Matrix<S, G, G>& L,
                                           Eigen::Matrix<S, G, C, Eigen::RowMajor>& B) noexcept {
  for (int i = G - 1; i >= 0; --i) {
    Eigen::Matrix<S, 1, C> r = B.row(i);
    for (int k = i + 1; k < G; ++k) r -= L(k, i) * B.row(k);
    B.row(i) = r / L(i, i);
  }
}

/// |L^-1|_F^2 of a lower-triangular N x N matrix with a non-zero diagonal (L^-1 by lower_solve_in_place).
template <class S, int N>
inline S inverse_squared_norm(const Eigen::Matrix<S, N, N>& L) noexcept {
  Eigen::Matrix<S, N, N, Eigen::RowMajor> X = Eigen::Matrix<S, N, N, Eigen::RowMajor>::Identity();
  lower_solve_in_place<S, N, N>(L, X);
  return X.squaredNorm();
}

/// Keep P symmetric positive definite, in a way that does not depend on the units of its coordinates.
/// With D = diag(P) > 0, take the correlation matrix C = D^-1/2 P D^-1/2 (unit diagonal) and its Cholesky
/// factor L. P is accepted if trace(C^-1) = |L^-1|_F^2 <= 1 / floor_rel, which bounds the smallest
/// eigenvalue of C below by floor_rel: P is then positive definite robustly (round-off of 1e-16 moves C's
/// eigenvalues by ~1e-15), so every Cholesky of it succeeds, whatever the scaling. (The Cholesky pivots
/// alone do not bound it: a C with pivots >= 3e-12 can have an eigenvalue of -1e-16.) Otherwise the
/// eigenvalues of C are floored at 2 N floor_rel times its largest and P = D^1/2 C D^1/2 is rebuilt, so a
/// well-known coordinate (1e-11 rad^2 beside 1e4 m^2) keeps its variance. A non-positive or non-finite
/// diagonal has no scale: then P's own eigenvalues are floored at max(floor_rel * largest |eigenvalue|,
/// floor_abs). Returns true if it repaired. If P is accepted and `chol` is given, *chol = D^1/2 L, the
/// lower Cholesky factor of P itself (P = D^1/2 C D^1/2), for the filter's next use of chol(P); `*chol_ok`
/// says whether it was set (not after a repair).
template <class S, int N>
inline bool repair_covariance(Eigen::Matrix<S, N, N>& P, S floor_rel, S floor_abs,
                              Eigen::Matrix<S, N, N>* chol = nullptr, bool* chol_ok = nullptr) noexcept {
  if (chol_ok) *chol_ok = false;
  using MatN = Eigen::Matrix<S, N, N>;
  const Eigen::Matrix<S, N, 1> d = P.diagonal();
  if (d.allFinite() && d.minCoeff() > S(0)) {
    const Eigen::Matrix<S, N, 1> s = d.cwiseSqrt().cwiseInverse();
    MatN C = s.asDiagonal() * P * s.asDiagonal();
    const Cholesky<S, N> llt(C);  // fixed size (cholesky.hpp)
    if (llt.ok()) {
      const MatN& L = llt.lower();
      if (inverse_squared_norm<S, N>(L) <= S(1) / floor_rel) {
        if (chol) {
          *chol = d.cwiseSqrt().asDiagonal() * L;
          if (chol_ok) *chol_ok = true;
        }
        return false;
      }
    }
    if (C.allFinite()) {
      Eigen::SelfAdjointEigenSolver<MatN> es(C);
      Eigen::Matrix<S, N, 1> ev = es.eigenvalues();
      const S fl = S(2 * N) * floor_rel * std::max(ev.maxCoeff(), S(1));
      for (int i = 0; i < N; ++i)
        if (!(ev(i) >= fl)) ev(i) = fl;
      C = es.eigenvectors() * ev.asDiagonal() * es.eigenvectors().transpose();
      const Eigen::Matrix<S, N, 1> r = d.cwiseSqrt();
      P = r.asDiagonal() * C * r.asDiagonal();
      symmetrize(P);
      return true;
    }
  }
  Eigen::SelfAdjointEigenSolver<MatN> es(P);
  Eigen::Matrix<S, N, 1> ev = es.eigenvalues();
  const S top = std::max(ev.cwiseAbs().maxCoeff(), S(0));
  S floor = std::max(floor_rel * top, floor_abs);
  if (!std::isfinite(floor)) floor = S(1);
  for (int i = 0; i < N; ++i)
    if (!(ev(i) >= floor)) ev(i) = floor;
  P = es.eigenvectors() * ev.asDiagonal() * es.eigenvectors().transpose();
  symmetrize(P);
  return true;
}

/// NIS r^T S^-1 r from the Cholesky factor of S = L L^T, as |L^-1 (r / m)|^2 m^2 with m = max |r_i|: a sum
/// of squares of bounded terms, so an absurd (but finite) innovation gives a large NIS or +inf, never the
/// NaN that r . S^-1 r can give (inf - inf) when its terms overflow.
template <class LLT, class Vec>
inline typename Vec::Scalar innovation_nis(const LLT& llt, const Vec& r) noexcept {
  using S = typename Vec::Scalar;
  const S m = r.cwiseAbs().maxCoeff();
  if (!(m > S(0))) return S(0);
  Vec w = r / m;
  llt.matrixL().solveInPlace(w);
  const S q = w.squaredNorm();
  const S nis = q * m * m;
  return nis >= S(0) ? nis : std::numeric_limits<S>::infinity();  // NaN only from overflow: saturate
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
