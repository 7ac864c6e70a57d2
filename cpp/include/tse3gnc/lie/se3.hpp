// SE(3): poses, hat/vee, exp/log, Ad, ad, ad*, left and right Jacobians and their inverses (docs/design.md
// section 3).
//
// clang-format off
// Tangent vectors xi = [Theta; rho] and twists V = [omega; v]: rotation first.
//   xi^     = [Theta^ rho; 0 0],        exp(xi) = (exp(Theta), J_l(Theta) rho)
//   Ad_g    = [R 0; t^ R  R]
//   ad_xi   = [Theta^ 0; rho^ Theta^],  ad*_xi = ad_xi^T   (paper Eq. 13; Eq. 14's signs are wrong)
//   J_l(xi) = sum_n ad_xi^n/(n+1)! = [J_l(Theta) 0; Q(Theta, rho) J_l(Theta)],   J_r(xi) = J_l(-xi)
// clang-format on
#pragma once

#include "tse3gnc/lie/so3.hpp"
#include "tse3gnc/simd/fixed_order.hpp"

namespace tse3gnc::se3 {

/// A rigid transformation g = (R, t): x -> R x + t.
template <class S>
struct Pose {
  Mat3<S> R = Mat3<S>::Identity();
  Vec3<S> t = Vec3<S>::Zero();

  static Pose identity() noexcept { return Pose{}; }
  static Pose from_matrix(const Mat4<S>& T) noexcept {
    return Pose{T.template topLeftCorner<3, 3>(), T.template topRightCorner<3, 1>()};
  }
  Mat4<S> matrix() const noexcept {
    Mat4<S> T = Mat4<S>::Identity();
    T.template topLeftCorner<3, 3>() = R;
    T.template topRightCorner<3, 1>() = t;
    return T;
  }
  Pose operator*(const Pose& o) const noexcept { return Pose{R * o.R, R * o.t + t}; }
  Pose inverse() const noexcept {
    const Mat3<S> Rt = R.transpose();
    return Pose{Rt, -(Rt * t)};
  }
  Vec3<S> act(const Vec3<S>& p) const noexcept { return R * p + t; }
};

/// 4x4 matrix xi^ of xi = [Theta; rho].
template <class S>
inline Mat4<S> hat(const Vec6<S>& xi) noexcept {
  Mat4<S> X = Mat4<S>::Zero();
  X.template topLeftCorner<3, 3>() = so3::hat<S>(xi.template head<3>());
  X.template topRightCorner<3, 1>() = xi.template tail<3>();
  return X;
}

/// Inverse of hat (rotation part from the antisymmetric part).
template <class S>
inline Vec6<S> vee(const Mat4<S>& X) noexcept {
  Vec6<S> xi;
  xi.template head<3>() = so3::vee<S>(X.template topLeftCorner<3, 3>());
  xi.template tail<3>() = X.template topRightCorner<3, 1>();
  return xi;
}

/// exp(xi) = (exp(Theta), rho + (1-cos t)/t^2 Theta x rho + (t - sin t)/t^3 Theta x (Theta x rho)).
template <class S>
inline Pose<S> exp(const Vec6<S>& xi) noexcept {
  const Vec3<S> th = xi.template head<3>();
  const Vec3<S> rho = xi.template tail<3>();
  const S t2 = fixed_order::squared_norm(th);  // one order for every scalar (simd/fixed_order.hpp)
  S a, b;
  lie_detail::sinc_cosc(t2, a, b);
  const S c = lie_detail::coeff_c1(t2, a);
  Pose<S> g;
  g.R = b * (th * th.transpose());
  const S diag = 1 - b * t2;
  g.R.diagonal().array() += diag;
  const Vec3<S> at = a * th;
  g.R(0, 1) -= at(2);
  g.R(1, 0) += at(2);
  g.R(0, 2) += at(1);
  g.R(2, 0) -= at(1);
  g.R(1, 2) -= at(0);
  g.R(2, 1) += at(0);
  const Vec3<S> tr = th.cross(rho);
  g.t = rho + b * tr + c * th.cross(tr);
  return g;
}

/// log(g) = [Theta; J_l(Theta)^-1 t], Theta = log(R) with angle in [0, pi], for g = (R, t) given as any
/// Eigen 3x3 and 3x1 expressions of scalar S, read in place (the Python bindings pass views of a row-major
/// 4x4 array: copying them into a Pose first doubled the cost under -march=native).
/// With Theta = s v (see so3::detail::log_parts): J_l^-1 t = t - (s/2) v x t + e v x (v x t).
template <class S, class MR, class VT>
inline Vec6<S> log_rt(const MR& R, const VT& t_in) noexcept {
  Vec3<S> v;
  S s, e;
  so3::detail::log_parts<S, true>(R, v, s, e);
  const Vec3<S> t = t_in;
  const Vec3<S> vt = v.cross(t);
  Vec6<S> xi;
  xi.template head<3>() = s * v;
  xi.template tail<3>() = t - (s / 2) * vt + e * v.cross(vt);
  return xi;
}

/// log(g) of a Pose (log_rt above).
template <class S>
inline Vec6<S> log(const Pose<S>& g) noexcept {
  return log_rt<S>(g.R, g.t);
}

/// Ad_g = [R 0; t^ R R], so that Ad_g xi = vee(g xi^ g^-1).
template <class S>
inline Mat6<S> adjoint(const Pose<S>& g) noexcept {
  Mat6<S> A = Mat6<S>::Zero();
  A.template topLeftCorner<3, 3>() = g.R;
  A.template bottomRightCorner<3, 3>() = g.R;
  A.template bottomLeftCorner<3, 3>() = so3::hat<S>(g.t) * g.R;
  return A;
}

/// ad_xi = [Theta^ 0; rho^ Theta^]: ad_xi eta = [xi, eta] (the Lie bracket).
template <class S>
inline Mat6<S> ad(const Vec6<S>& xi) noexcept {
  Mat6<S> A = Mat6<S>::Zero();
  const Mat3<S> W = so3::hat<S>(xi.template head<3>());
  A.template topLeftCorner<3, 3>() = W;
  A.template bottomRightCorner<3, 3>() = W;
  A.template bottomLeftCorner<3, 3>() = so3::hat<S>(xi.template tail<3>());
  return A;
}

/// ad*_xi = ad_xi^T = [-Theta^ -rho^; 0 -Theta^] (the paper's Eq. 14 has sign errors; docs/design.md
/// section 3).
template <class S>
inline Mat6<S> coad(const Vec6<S>& xi) noexcept {
  return ad<S>(xi).transpose();
}

/// ad*_V p without forming the matrix: [p_w x w + p_v x v; p_v x w] for V = [w; v], p = [p_w; p_v].
template <class S>
inline Vec6<S> coad_apply(const Vec6<S>& V, const Vec6<S>& p) noexcept {
  const Vec3<S> w = V.template head<3>(), v = V.template tail<3>();
  const Vec3<S> pw = p.template head<3>(), pv = p.template tail<3>();
  Vec6<S> out;
  out.template head<3>() = pw.cross(w) + pv.cross(v);
  out.template tail<3>() = pv.cross(w);
  return out;
}

/// The Q block of the SE(3) left Jacobian (Barfoot's Q_l), in the [Theta; rho] ordering.
template <class S>
inline Mat3<S> q_block(const Vec3<S>& th, const Vec3<S>& rho) noexcept {
  const S t2 = th.squaredNorm();
  S a, b;
  lie_detail::sinc_cosc(t2, a, b);
  const S c1 = lie_detail::coeff_c1(t2, a);
  const S c2 = lie_detail::coeff_c2(t2, b);
  const S c3 = lie_detail::coeff_c3(t2, b, c1);
  const Mat3<S> T = so3::hat<S>(th);
  const Mat3<S> P = so3::hat<S>(rho);
  const Mat3<S> TP = T * P, PT = P * T;
  const Mat3<S> TPT = TP * T;
  return P / S(2) + c1 * (TP + PT + TPT) + c2 * (T * TP + PT * T - 3 * TPT) + c3 * (TPT * T + T * TPT);
}

/// Left Jacobian of SE(3): exp(xi + d) = exp(J_l(xi) d) exp(xi) to first order.
template <class S>
inline Mat6<S> left_jacobian(const Vec6<S>& xi) noexcept {
  const Vec3<S> th = xi.template head<3>();
  Mat6<S> J = Mat6<S>::Zero();
  const Mat3<S> Jl = so3::left_jacobian<S>(th);
  J.template topLeftCorner<3, 3>() = Jl;
  J.template bottomRightCorner<3, 3>() = Jl;
  J.template bottomLeftCorner<3, 3>() = q_block<S>(th, xi.template tail<3>());
  return J;
}

/// Right Jacobian of SE(3): exp(xi + d) = exp(xi) exp(J_r(xi) d); J_r(xi) = J_l(-xi).
template <class S>
inline Mat6<S> right_jacobian(const Vec6<S>& xi) noexcept {
  return left_jacobian<S>(Vec6<S>(-xi));
}

/// Inverse left Jacobian: [J^-1 0; -J^-1 Q J^-1 J^-1].
template <class S>
inline Mat6<S> left_jacobian_inv(const Vec6<S>& xi) noexcept {
  const Vec3<S> th = xi.template head<3>();
  const Mat3<S> Ji = so3::left_jacobian_inv<S>(th);
  Mat6<S> J = Mat6<S>::Zero();
  J.template topLeftCorner<3, 3>() = Ji;
  J.template bottomRightCorner<3, 3>() = Ji;
  J.template bottomLeftCorner<3, 3>() = -Ji * q_block<S>(th, xi.template tail<3>()) * Ji;
  return J;
}

/// Inverse right Jacobian: J_r^-1(xi) = J_l^-1(-xi).
template <class S>
inline Mat6<S> right_jacobian_inv(const Vec6<S>& xi) noexcept {
  return left_jacobian_inv<S>(Vec6<S>(-xi));
}

}  // namespace tse3gnc::se3
