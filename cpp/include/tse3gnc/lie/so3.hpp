// SO(3): hat/vee, exp/log, left and right Jacobians and their inverses (DESIGN.md section 3).
//
// Rotation vectors Theta = angle * axis (paper Eq. 5), R = exp(Theta^) (Eq. 8).
// J_l(theta) = sum_n (theta^)^n/(n+1)!  so that exp(theta + d) = exp(J_l d) exp(theta) to first order;
// J_r(theta) = J_l(-theta)             so that exp(theta + d) = exp(theta) exp(J_r d).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products (se3.hpp)
#include <Eigen/LU>        // inverse() in project()
#include <algorithm>
#include <cmath>

#include "tse3gnc/conventions.hpp"
#include "tse3gnc/lie/series.hpp"

namespace tse3gnc::so3 {

/// The skew-symmetric matrix w^ with w^ x = w x x.
template <class S>
inline Mat3<S> hat(const Vec3<S>& w) noexcept {
  Mat3<S> K;
  K << S(0), -w(2), w(1), w(2), S(0), -w(0), -w(1), w(0), S(0);
  return K;
}

/// Inverse of hat, from the antisymmetric part (so a slightly non-skew input is projected).
template <class S>
inline Vec3<S> vee(const Mat3<S>& K) noexcept {
  return Vec3<S>(K(2, 1) - K(1, 2), K(0, 2) - K(2, 0), K(1, 0) - K(0, 1)) / S(2);
}

/// R = I + sin(t)/t K + (1 - cos t)/t^2 K^2, with K^2 = theta theta^T - t^2 I.
template <class S>
inline Mat3<S> exp(const Vec3<S>& theta) noexcept {
  const S t2 = theta.squaredNorm();
  S a, b;
  lie_detail::sinc_cosc(t2, a, b);
  Mat3<S> R = b * (theta * theta.transpose());
  const S diag = 1 - b * t2;  // = cos t
  R(0, 0) += diag;
  R(1, 1) += diag;
  R(2, 2) += diag;
  const Vec3<S> at = a * theta;
  R(0, 1) -= at(2);
  R(1, 0) += at(2);
  R(0, 2) += at(1);
  R(2, 0) -= at(1);
  R(1, 2) -= at(0);
  R(2, 1) += at(0);
  return R;
}

/// Unit quaternion (w, x, y, z) with w >= 0 from a rotation matrix, Shepperd's method: the largest of
/// the four candidates is taken from the diagonal, so no branch loses precision (near 0 nor near pi).
template <class S>
inline Eigen::Matrix<S, 4, 1> to_quaternion(const Mat3<S>& R) noexcept {
  using std::sqrt;
  const S tr = R(0, 0) + R(1, 1) + R(2, 2);
  Eigen::Matrix<S, 4, 1> q;
  if (tr >= R(0, 0) && tr >= R(1, 1) && tr >= R(2, 2)) {
    const S w = sqrt(std::max(S(0), 1 + tr)) / 2;
    const S f = S(1) / (4 * w);
    q << w, (R(2, 1) - R(1, 2)) * f, (R(0, 2) - R(2, 0)) * f, (R(1, 0) - R(0, 1)) * f;
  } else if (R(0, 0) >= R(1, 1) && R(0, 0) >= R(2, 2)) {
    const S x = sqrt(std::max(S(0), 1 + R(0, 0) - R(1, 1) - R(2, 2))) / 2;
    const S f = S(1) / (4 * x);
    q << (R(2, 1) - R(1, 2)) * f, x, (R(0, 1) + R(1, 0)) * f, (R(0, 2) + R(2, 0)) * f;
  } else if (R(1, 1) >= R(2, 2)) {
    const S y = sqrt(std::max(S(0), 1 - R(0, 0) + R(1, 1) - R(2, 2))) / 2;
    const S f = S(1) / (4 * y);
    q << (R(0, 2) - R(2, 0)) * f, (R(0, 1) + R(1, 0)) * f, y, (R(1, 2) + R(2, 1)) * f;
  } else {
    const S z = sqrt(std::max(S(0), 1 - R(0, 0) - R(1, 1) + R(2, 2))) / 2;
    const S f = S(1) / (4 * z);
    q << (R(1, 0) - R(0, 1)) * f, (R(0, 2) + R(2, 0)) * f, (R(1, 2) + R(2, 1)) * f, z;
  }
  if (q(0) < 0) q = -q;
  return q;
}

/// Rotation matrix of a unit quaternion (w, x, y, z).
template <class S>
inline Mat3<S> from_quaternion(const Eigen::Matrix<S, 4, 1>& q) noexcept {
  const S w = q(0), x = q(1), y = q(2), z = q(3);
  Mat3<S> R;
  R << 1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y),  //
      2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x),   //
      2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y);
  return R;
}

/// Rotation vector of R, angle in [0, pi]; accurate near 0 and near pi (quaternion/atan2 form).
template <class S>
inline Vec3<S> log(const Mat3<S>& R) noexcept {
  using std::atan2;
  using std::sqrt;
  const Eigen::Matrix<S, 4, 1> q = to_quaternion(R);
  const Vec3<S> v = q.template tail<3>();
  const S n2 = v.squaredNorm();
  const S w = q(0);
  if (n2 < static_cast<S>(tol::log_series * tol::log_series)) {
    // atan2(n, w)/n = (1/w)(1 - n^2/(3 w^2)); here w ~ 1.
    return (S(2) / w) * (1 - n2 / (3 * w * w)) * v;
  }
  const S n = sqrt(n2);
  return (S(2) * atan2(n, w) / n) * v;
}

/// Left Jacobian J_l = I + (1 - cos t)/t^2 K + (t - sin t)/t^3 K^2.
template <class S>
inline Mat3<S> left_jacobian(const Vec3<S>& theta) noexcept {
  const S t2 = theta.squaredNorm();
  S a, b;
  lie_detail::sinc_cosc(t2, a, b);
  const S c = lie_detail::coeff_c1(t2, a);
  const Mat3<S> K = hat(theta);
  return Mat3<S>::Identity() + b * K + c * (K * K);
}

/// Right Jacobian J_r(theta) = J_l(-theta).
template <class S>
inline Mat3<S> right_jacobian(const Vec3<S>& theta) noexcept {
  return left_jacobian<S>(-theta);
}

/// Inverse left Jacobian J_l^-1 = I - K/2 + (1 - (t/2)cot(t/2))/t^2 K^2 (singular at t = 2 pi).
template <class S>
inline Mat3<S> left_jacobian_inv(const Vec3<S>& theta) noexcept {
  const S d = lie_detail::coeff_dinv(theta.squaredNorm());
  const Mat3<S> K = hat(theta);
  return Mat3<S>::Identity() - K / S(2) + d * (K * K);
}

/// Inverse right Jacobian J_r^-1(theta) = J_l^-1(-theta).
template <class S>
inline Mat3<S> right_jacobian_inv(const Vec3<S>& theta) noexcept {
  return left_jacobian_inv<S>(-theta);
}

/// Distance between rotations: the angle of R1^T R2, in [0, pi].
template <class S>
inline S angle_between(const Mat3<S>& R1, const Mat3<S>& R2) noexcept {
  return log<S>(R1.transpose() * R2).norm();
}

/// Nearest rotation (polar factor) by a few Newton iterations R <- (R + R^-T)/2; for re-orthonormalising.
template <class S>
inline Mat3<S> project(const Mat3<S>& M) noexcept {
  Mat3<S> R = M;
  for (int i = 0; i < 3; ++i) R = (R + R.inverse().transpose()) / S(2);
  return R;
}

}  // namespace tse3gnc::so3
