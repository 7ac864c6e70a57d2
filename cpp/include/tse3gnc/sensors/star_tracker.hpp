// Star tracker (docs/design.md, sensors): the attitude of the tracker frame T in N,
//   z = R_NT_m = R R_ST exp(delta^) exp(zeta^),   zeta ~ N(0, diag(s_c^2, s_c^2, s_b^2)) in T,
// with R_ST the nominal mounting (T to S), delta a fixed misalignment the filter does not know (truth only)
// and the noise larger about the boresight (T's z axis: roll about the line of sight is seen from the
// small displacements of stars near the centre, s_b ~ 5-10 x s_c).
// Prediction h(x) = R R_ST; residual on the group, in T: y = log(h(x)^T z) (3-vector, continuous through
// pi). With x = phi(x_hat, xi), y = log((R_hat R_ST)^T R_hat exp(Theta^) R_ST) = log(exp((R_ST^T Theta)^))
// = R_ST^T Theta (|Theta| < pi), so dy/dxi = [R_ST^T, 0, 0, 0], exact in Theta, zero in rho, omega, v.
#pragma once

#include <Eigen/Core>

#include "tse3gnc/conventions.hpp"
#include "tse3gnc/dynamics/state.hpp"
#include "tse3gnc/lie/so3.hpp"
#include "tse3gnc/sensors/check.hpp"

namespace tse3gnc::sensors {

template <class S>
struct StarTracker {
  Mat3<S> R_ST = Mat3<S>::Identity();               ///< mounting: tracker frame T to S (boresight = T's z)
  Vec3<S> misalignment = Vec3<S>::Zero();           ///< fixed rotation vector in T [rad], truth only
  S sigma_cross = S(5e-6 * 4.84813681109536);       ///< 1-sigma about T's x and y [rad] (5 arcsec)
  S sigma_boresight = S(40 * 4.84813681109536e-6);  ///< 1-sigma about T's z [rad] (40 arcsec)

  void validate() const {
    check::rotation<S>(R_ST, "star_tracker.R_ST");
    check::finite<S, 3>(misalignment, "star_tracker.misalignment");
    check::positive<S>(sigma_cross, "star_tracker.sigma_cross");
    check::positive<S>(sigma_boresight, "star_tracker.sigma_boresight");
  }
};

/// Noise-free, as the filter models it: R_NT = R R_ST (no misalignment).
template <class S>
inline Mat3<S> star_tracker_predict(const StarTracker<S>& st, const State<S>& x) noexcept {
  return x.R * st.R_ST;
}

/// z (-) z_pred = log(z_pred^T z) in T.
template <class S>
inline Vec3<S> star_tracker_residual(const Mat3<S>& z_meas, const Mat3<S>& z_pred) noexcept {
  return so3::log<S>(Mat3<S>(z_pred.transpose() * z_meas));
}

/// d residual(h(phi(x, xi)), h(x)) / d xi at xi = 0: [R_ST^T, 0, 0, 0].
template <class S>
inline Eigen::Matrix<S, 3, 12> star_tracker_jacobian(const StarTracker<S>& st, const State<S>&) noexcept {
  Eigen::Matrix<S, 3, 12> H = Eigen::Matrix<S, 3, 12>::Zero();
  H.template leftCols<3>() = st.R_ST.transpose();
  return H;
}

/// Noise covariance of the residual (in T): diag(s_c^2, s_c^2, s_b^2).
template <class S>
inline Mat3<S> star_tracker_covariance(const StarTracker<S>& st) noexcept {
  return Vec3<S>(st.sigma_cross * st.sigma_cross, st.sigma_cross * st.sigma_cross,
                 st.sigma_boresight * st.sigma_boresight)
      .asDiagonal();
}

/// Simulated measurement from the true state and standard-normal draws n: R R_ST exp(delta^) exp(zeta^),
/// zeta = diag(s_c, s_c, s_b) n.
template <class S>
inline Mat3<S> star_tracker_measure(const StarTracker<S>& st, const State<S>& x, const Vec3<S>& n) noexcept {
  const Vec3<S> zeta(st.sigma_cross * n(0), st.sigma_cross * n(1), st.sigma_boresight * n(2));
  return Mat3<S>(x.R * st.R_ST * so3::exp<S>(st.misalignment) * so3::exp<S>(zeta));
}

}  // namespace tse3gnc::sensors
