// SO(3): hat/vee, exp/log, left and right Jacobians and their inverses (docs/design.md section 3).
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
#include "tse3gnc/simd/fixed_order.hpp"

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
  const S t2 = fixed_order::squared_norm(theta);  // one order for every scalar (simd/fixed_order.hpp)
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

namespace detail {

/// A positive multiple c q of the unit quaternion q = (w, x, y, z) of R, with w of either sign, by
/// Shepperd's method without branches: 4 q q^T is assembled from R, and its column k with the largest
/// diagonal entry d_k = 4 q_k^2 (>= 1, since the four sum to 4) is c q with c = 4 q_k > 0. Choosing the
/// largest keeps full precision near 0 and near pi; the selection is made by conditional moves, not
/// branches, so random rotations cost no mispredictions. Also returns d_k, so q = col / (2 sqrt(d_k)).
/// R: a Mat3<S> or any 3x3 Eigen expression of scalar S (e.g. a view of a row-major array, read in place).
template <class S, class M>
inline Eigen::Matrix<S, 4, 1> scaled_quaternion(const M& R, S& dk) noexcept {
  const S r00 = R(0, 0), r11 = R(1, 1), r22 = R(2, 2);
  const S d[4] = {1 + r00 + r11 + r22, 1 + r00 - r11 - r22, 1 - r00 + r11 - r22, 1 - r00 - r11 + r22};
  const S s0 = R(2, 1) - R(1, 2), s1 = R(0, 2) - R(2, 0), s2 = R(1, 0) - R(0, 1);
  const S p0 = R(0, 1) + R(1, 0), p1 = R(0, 2) + R(2, 0), p2 = R(1, 2) + R(2, 1);
  // Columns of 4 q q^T: {d0, s0, s1, s2}, {s0, d1, p0, p1}, {s1, p0, d2, p2}, {s2, p1, p2, d3}. The running
  // selection of the one with the largest diagonal entry (the first on ties) as conditional moves: indexing
  // a stack array by k costs 2x as much under -march=native (docs/benchmarks.md, "Lie batched").
  S c0 = d[0], c1 = s0, c2 = s1, c3 = s2;
  dk = d[0];
  const bool b1 = d[1] > dk;
  c0 = b1 ? s0 : c0, c1 = b1 ? d[1] : c1, c2 = b1 ? p0 : c2, c3 = b1 ? p1 : c3, dk = b1 ? d[1] : dk;
  const bool b2 = d[2] > dk;
  c0 = b2 ? s1 : c0, c1 = b2 ? p0 : c1, c2 = b2 ? d[2] : c2, c3 = b2 ? p2 : c3, dk = b2 ? d[2] : dk;
  const bool b3 = d[3] > dk;
  c0 = b3 ? s2 : c0, c1 = b3 ? p1 : c1, c2 = b3 ? p2 : c2, c3 = b3 ? d[3] : c3, dk = b3 ? d[3] : dk;
  return Eigen::Matrix<S, 4, 1>(c0, c1, c2, c3);
}

/// The rotation vector of R as s v, with v the vector part of the scaled quaternion (w >= 0, so the angle
/// is in [0, pi]); for the SE(3) log also e = s^2 (1 - (t/2)cot(t/2))/t^2, the coefficient of
/// v x (v x t) in J_l^-1 t, from the same quaternion (cot(t/2) = w/n) instead of a new sin and cos.
/// Returning v and s separately lets the caller's cross products with v start before the atan is done.
template <class S, bool kSe3, class M>
inline void log_parts(const M& R, Vec3<S>& v, S& s, S& e) noexcept {
  using std::abs;
  using std::sqrt;
  S dk;
  const Eigen::Matrix<S, 4, 1> q = scaled_quaternion(R, dk);
  // Flip to w >= 0; the log is invariant under positive scaling of (w, v).
  const S w = abs(q(0));
  const S sign = q(0) < 0 ? S(-1) : S(1);
  v = sign * q.template tail<3>();
  const S n2 = fixed_order::squared_norm(v);  // one order for every scalar (the SIMD packs' log_parts)
  const S w2 = w * w;
  if (n2 < static_cast<S>(tol::series_switch<S>::log * tol::series_switch<S>::log) * w2) {
    // atan2(n, w)/n = (1/w)(1 - x^2/3 + ...), x = n/w < 1e-8: the next term is below 1e-32.
    s = (S(2) / w) * (1 - n2 / (3 * w2));
    if (kSe3) e = lie_detail::horner(s * s * n2, lie_detail::kDinv) * (s * s);
    return;
  }
  const S n = sqrt(n2);
  const S h = lie_detail::atan2_pos(n, w);  // half the angle
  const S inv_n = 1 / n;
  s = 2 * h * inv_n;
  if (kSe3) {
    const S t2 = 4 * h * h;
    e = t2 < static_cast<S>(tol::series_switch<S>::jacinv * tol::series_switch<S>::jacinv)
            ? lie_detail::horner(t2, lie_detail::kDinv) * (s * s)
            : (1 - h * w * inv_n) * (inv_n * inv_n);
  }
}

}  // namespace detail

/// Unit quaternion (w, x, y, z) with w >= 0 from a rotation matrix (Shepperd's method, see detail::).
template <class S>
inline Eigen::Matrix<S, 4, 1> to_quaternion(const Mat3<S>& R) noexcept {
  using std::sqrt;
  S dk;
  const Eigen::Matrix<S, 4, 1> c = detail::scaled_quaternion(R, dk);
  const S f = (c(0) < 0 ? S(-1) : S(1)) / (2 * sqrt(dk));
  return c * f;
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
  Vec3<S> v;
  S s, e;
  detail::log_parts<S, false>(R, v, s, e);
  return s * v;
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

/// The tolerance of "R is a rotation" (every input check of a rotation uses it): |R^T R - I| and
/// |det R - 1| within 1e-6, entry-wise.
inline constexpr double kRotationTol = 1e-6;

/// True if R is a rotation within kRotationTol (orthogonality and determinant); false for NaN or Inf.
template <class S>
inline bool is_rotation(const Mat3<S>& R) noexcept {
  using std::abs;
  return (R.transpose() * R - Mat3<S>::Identity()).cwiseAbs().maxCoeff() <= S(kRotationTol) &&
         abs(R.determinant() - S(1)) <= S(kRotationTol);
}

}  // namespace tse3gnc::so3
