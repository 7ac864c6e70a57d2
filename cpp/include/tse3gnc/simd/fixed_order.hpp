// 3-vector and 3x3 products written out term by term, in one order of operations for every scalar type:
// ((a0 b0 + a1 b1) + a2 b2). Eigen evaluates the same product in an order that depends on the scalar and on
// the vector width it compiles for (for double under SSE2 a 3x3 product sums rows 0-1 left to right in
// packets and row 2 as a0 b0 + (a1 b1 + a2 b2); for a SIMD pack, simd/pack.hpp, every coefficient the second
// way), so the lanes of a pack would differ from the double results by an ulp, and the UKF's small spread
// amplifies that (filter/ukf.hpp, docs/design.md section 6). The templates on the path of the batched
// sigma points (the retraction, se3::exp, the RKMK4 step, the degree-2 field and the gravity wrench) use
// these, so that each lane of a pack performs exactly the double operations.
#pragma once

#include <Eigen/Core>

namespace tse3gnc::fixed_order {

/// a . b for 3-vectors (any Eigen expressions of 3 coefficients).
template <class A, class B>
inline typename A::Scalar dot(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& b) noexcept {
  return a(0) * b(0) + a(1) * b(1) + a(2) * b(2);
}

/// |a|^2 of a 3-vector.
template <class A>
inline typename A::Scalar squared_norm(const Eigen::MatrixBase<A>& a) noexcept {
  return a(0) * a(0) + a(1) * a(1) + a(2) * a(2);
}

/// trace of a 3x3 matrix.
template <class A>
inline typename A::Scalar trace(const Eigen::MatrixBase<A>& a) noexcept {
  return a(0, 0) + a(1, 1) + a(2, 2);
}

/// A v.
template <class A, class V>
inline Eigen::Matrix<typename A::Scalar, 3, 1> mul(const Eigen::MatrixBase<A>& m,
                                                   const Eigen::MatrixBase<V>& v) noexcept {
  Eigen::Matrix<typename A::Scalar, 3, 1> r;
  for (int i = 0; i < 3; ++i) r(i) = m(i, 0) * v(0) + m(i, 1) * v(1) + m(i, 2) * v(2);
  return r;
}

/// A^T v.
template <class A, class V>
inline Eigen::Matrix<typename A::Scalar, 3, 1> tmul(const Eigen::MatrixBase<A>& m,
                                                    const Eigen::MatrixBase<V>& v) noexcept {
  Eigen::Matrix<typename A::Scalar, 3, 1> r;
  for (int i = 0; i < 3; ++i) r(i) = m(0, i) * v(0) + m(1, i) * v(1) + m(2, i) * v(2);
  return r;
}

/// A B for 3x3 matrices.
template <class A, class B>
inline Eigen::Matrix<typename A::Scalar, 3, 3> mul33(const Eigen::MatrixBase<A>& a,
                                                     const Eigen::MatrixBase<B>& b) noexcept {
  Eigen::Matrix<typename A::Scalar, 3, 3> r;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) r(i, j) = a(i, 0) * b(0, j) + a(i, 1) * b(1, j) + a(i, 2) * b(2, j);
  return r;
}

/// A^T B for 3x3 matrices.
template <class A, class B>
inline Eigen::Matrix<typename A::Scalar, 3, 3> tmul33(const Eigen::MatrixBase<A>& a,
                                                      const Eigen::MatrixBase<B>& b) noexcept {
  Eigen::Matrix<typename A::Scalar, 3, 3> r;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) r(i, j) = a(0, i) * b(0, j) + a(1, i) * b(1, j) + a(2, i) * b(2, j);
  return r;
}

/// A B^T for 3x3 matrices.
template <class A, class B>
inline Eigen::Matrix<typename A::Scalar, 3, 3> mul33t(const Eigen::MatrixBase<A>& a,
                                                      const Eigen::MatrixBase<B>& b) noexcept {
  Eigen::Matrix<typename A::Scalar, 3, 3> r;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) r(i, j) = a(i, 0) * b(j, 0) + a(i, 1) * b(j, 1) + a(i, 2) * b(j, 2);
  return r;
}

}  // namespace tse3gnc::fixed_order
