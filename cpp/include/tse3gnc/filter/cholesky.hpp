// Cholesky factorization A = L L^T of a small fixed-size symmetric matrix (the filters' N x N covariances
// and G x G innovation covariances, docs/design.md section 6), column by column as Eigen's unblocked LLT
// (left-looking: column k of L from the k columns before it), but with every block of compile-time size so
// that the whole factorization is unrolled and vectorised (Eigen's LLT takes its dynamic-size kernels on
// the blocks of a fixed-size matrix: about 0.3 us for 12 x 12). It reads the lower triangle of A only. No
// allocation, no throw.
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace tse3gnc::filter {

namespace detail {
/// Column K of L (K < N) and the ones after it; false if a pivot is not positive (or NaN).
template <class S, int N, int K>
inline bool cholesky_columns(Eigen::Matrix<S, N, N>& L) noexcept {
  using std::sqrt;
  if constexpr (K == N) {
    return true;
  } else {
    S x = L(K, K);
    if constexpr (K > 0) x -= L.template block<1, K>(K, 0).squaredNorm();
    if (!(x > S(0))) return false;
    x = sqrt(x);
    L(K, K) = x;
    if constexpr (K + 1 < N) {
      auto below = L.template block<N - K - 1, 1>(K + 1, K);
      if constexpr (K > 0)
        below -=
            L.template block<N - K - 1, K>(K + 1, 0).lazyProduct(L.template block<1, K>(K, 0).transpose());
      below /= x;
    }
    return cholesky_columns<S, N, K + 1>(L);
  }
}
}  // namespace detail

/// The lower factor of A = L L^T, with the interface of Eigen::LLT that the filters use (info(),
/// matrixL()), so innovation_nis (covariance.hpp) takes either.
template <class S, int N>
class Cholesky {
 public:
  using MatN = Eigen::Matrix<S, N, N>;
  explicit Cholesky(const MatN& A) noexcept : L_(A) {
    ok_ = detail::cholesky_columns<S, N, 0>(L_);
    L_.template triangularView<Eigen::StrictlyUpper>().setZero();
  }
  /// Eigen::Success if A was positive definite (every pivot > 0), else Eigen::NumericalIssue.
  Eigen::ComputationInfo info() const noexcept { return ok_ ? Eigen::Success : Eigen::NumericalIssue; }
  bool ok() const noexcept { return ok_; }
  /// L, lower triangular (its strictly upper part is zero), meaningful when ok().
  const MatN& lower() const noexcept { return L_; }
  auto matrixL() const noexcept { return L_.template triangularView<Eigen::Lower>(); }

 private:
  MatN L_;
  bool ok_ = false;
};

}  // namespace tse3gnc::filter
