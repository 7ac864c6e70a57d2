// Measurement models of the TSE(3) filter (docs/design.md section 5): a measurement is a 12-vector z, the
// model h(x), a composition z (+) d that applies a tangent perturbation d (noise zeta or a constant bias b)
// and the residual z_meas (-) z_pred, its inverse: residual(compose(z, d), z) = d. Residuals are formed
// through the group, so no component wraps when the rotation angle passes pi.
//
//  pose (default):  z = [Theta_m; r_m; omega_m; v_m], Theta_m the rotation vector of R_m = R exp(zeta_Theta^)
//                   (a star tracker: a rotation), r_m = r + zeta_r in N, omega, v in S plus additive noise.
//                   residual = [log(R_pred^T R_m); r_m - r_pred; omega_m - omega_pred; v_m - v_pred].
//  se3_log:         z = [log_SE3(g_m); V_m] with g_m = g exp(zeta_g^) (the paper's Eq. 25-27, [Theta; p] with
//                   p = J_l(Theta)^-1 r; the noise is put on the group so that the residual below is exact).
//                   residual = [log(exp(xi_pred)^-1 exp(xi_m)); V_m - V_pred].
// The paper adds its zeta to the log coordinates; for small noise the two agree, and only the group form
// has a residual that stays continuous through theta = pi.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "tse3gnc/conventions.hpp"
#include "tse3gnc/dynamics/state.hpp"
#include "tse3gnc/lie/se3.hpp"
#include "tse3gnc/lie/so3.hpp"
#include "tse3gnc/simd/fixed_order.hpp"

namespace tse3gnc::filter {

template <class S>
using Vec12 = Eigen::Matrix<S, 12, 1>;
template <class S>
using Mat12 = Eigen::Matrix<S, 12, 12>;

enum class Measurement : std::uint8_t { pose = 0, se3_log = 1 };

inline const char* to_string(Measurement m) noexcept {
  return m == Measurement::pose ? "pose" : "se3_log";
}

/// Noise-free measurement h(x) (no bias).
template <class S>
inline Vec12<S> measure(Measurement kind, const State<S>& x) noexcept {
  Vec12<S> z;
  if (kind == Measurement::pose) {
    z.template segment<3>(0) = so3::log<S>(x.R);
    z.template segment<3>(3) = x.r;
  } else {
    z.template head<6>() = se3::log<S>(se3::Pose<S>{x.R, x.r});
  }
  z.template segment<3>(6) = x.omega;
  z.template segment<3>(9) = x.v;
  return z;
}

/// z (+) d: the measurement z perturbed by d in the residual's tangent space (noise or bias on the right).
template <class S>
inline Vec12<S> compose(Measurement kind, const Vec12<S>& z, const Vec12<S>& d) noexcept {
  Vec12<S> out = z + d;
  if (kind == Measurement::pose) {
    const Vec3<S> th = z.template head<3>(), dth = d.template head<3>();
    out.template head<3>() = so3::log<S>(Mat3<S>(so3::exp<S>(th) * so3::exp<S>(dth)));
  } else {
    const Vec6<S> xi = z.template head<6>(), dxi = d.template head<6>();
    out.template head<6>() = se3::log<S>(se3::exp<S>(xi) * se3::exp<S>(dxi));
  }
  return out;
}

/// The pose residual (below) with R_p = exp(Theta_p^) of z_pred given, for many z_meas against one z_pred.
template <class S>
inline Vec12<S> pose_residual(const Vec12<S>& z_meas, const Vec12<S>& z_pred, const Mat3<S>& Rp) noexcept {
  Vec12<S> y = z_meas - z_pred;
  const Vec3<S> tm = z_meas.template head<3>();
  // R_p^T R_m in a fixed order: the batched update sigma points equal it (simd/fixed_order.hpp).
  y.template head<3>() = so3::log<S>(fixed_order::tmul33(Rp, so3::exp<S>(tm)));
  return y;
}

/// z_meas (-) z_pred in R^12, formed through the group for the attitude (pose) or the pose (se3_log).
template <class S>
inline Vec12<S> residual(Measurement kind, const Vec12<S>& z_meas, const Vec12<S>& z_pred) noexcept {
  if (kind == Measurement::pose)
    return pose_residual<S>(z_meas, z_pred, so3::exp<S>(Vec3<S>(z_pred.template head<3>())));
  Vec12<S> y = z_meas - z_pred;
  const Vec6<S> xm = z_meas.template head<6>(), xp = z_pred.template head<6>();
  y.template head<6>() = se3::log<S>(se3::exp<S>(xp).inverse() * se3::exp<S>(xm));
  return y;
}

/// A measurement of x with noise zeta (and optional bias b): compose(compose(h(x), b), zeta).
template <class S>
inline Vec12<S> measure_noisy(Measurement kind, const State<S>& x, const Vec12<S>& zeta,
                              const Vec12<S>& bias = Vec12<S>::Zero()) noexcept {
  return compose<S>(kind, compose<S>(kind, measure<S>(kind, x), bias), zeta);
}

}  // namespace tse3gnc::filter
